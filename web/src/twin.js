// The three.js digital twin: table, objects, slots and the UR10e with its gripper, in the WebXR frame
// (three.js: right-handed, y up, -z forward). Everything the protocol sends is in the Unity frame and
// goes through frames.js on the way in.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { unityToXrPosition, unityToXrQuaternion, unityToXrPose } from './frames.js';
import { fkFrames, basePoseFromTcp, TCP_OFFSET_M, GRIPPER_STROKE_M } from './kinematics.js';
import { HandView } from './hand.js';

const AMBER = new THREE.Color(0xffb000); // the controller's preview candidates
const GREEN = new THREE.Color(0x22c55e); // the committed / grasped / placed target (the paper's green)
const INTENT = new THREE.Color(0x88aaff); // subtle tint by intent probability
const NAMED = { red: 0xd64545, blue: 0x3b6fd6, green: 0x3f9e4d, yellow: 0xe0c341, cyan: 0x3fc0c9, gray: 0x8a8f98, grey: 0x8a8f98, orange: 0xe08a3c, purple: 0x8d5ad6, white: 0xe8e8e8, black: 0x333333 };
const PALETTE = [0xd64545, 0x3b6fd6, 0x3f9e4d, 0xe0c341, 0x3fc0c9, 0x8a8f98, 0xe08a3c, 0x8d5ad6];

function colourFor(id, index) {
  const word = Object.keys(NAMED).find((w) => id.toLowerCase().includes(w));
  return new THREE.Color(word ? NAMED[word] : PALETTE[index % PALETTE.length]);
}

function toMatrix4(m) {
  return new THREE.Matrix4().set(...m[0], ...m[1], ...m[2], ...m[3]);
}

const UP = new THREE.Vector3(0, 1, 0);
/** Place a unit-height cylinder (along its y) between points a and b. */
function span(mesh, a, b) {
  const dir = new THREE.Vector3().subVectors(b, a);
  const len = dir.length();
  mesh.position.copy(a).addScaledVector(dir, 0.5);
  mesh.scale.set(1, Math.max(len, 1e-6), 1);
  if (len > 1e-9) mesh.quaternion.setFromUnitVectors(UP, dir.divideScalar(len));
}

export class Twin {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, alpha: true, preserveDrawingBuffer: true });
    this.renderer.xr.enabled = true;
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(0x1b1f27);
    container.appendChild(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(50, 1, 0.01, 50);
    // behind and above the operator, who stands at the near edge (Unity -z, here +z) facing the robot
    this.camera.position.set(0.9, 1.1, 1.3);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0.15, -0.15);
    this.controls.enableDamping = true;
    this.controls.update();

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.0);
    sun.position.set(1, 3, 2);
    this.scene.add(sun);

    // Everything in the protocol's world frame hangs under `world`: identity on a screen; in XR its
    // matrix is the table placement (the world's pose in the XR reference space, see placement.js).
    this.world = new THREE.Group();
    this.scene.add(this.world);
    this._table();
    this.items = new Map(); // id -> {kind, mesh, material, colour}
    this.sceneRoot = new THREE.Group();
    this.world.add(this.sceneRoot);
    this._arm();
    this.hand = new HandView();
    this.world.add(this.hand.group);
    // The operator's headset (observers and replays; never drawn in the operator's own XR view)
    this.head = new THREE.Group();
    const visor = new THREE.Mesh(new THREE.BoxGeometry(0.18, 0.1, 0.1), new THREE.MeshStandardMaterial({ color: 0xd8dde6, roughness: 0.5 }));
    const lens = new THREE.Mesh(new THREE.BoxGeometry(0.16, 0.06, 0.01), new THREE.MeshStandardMaterial({ color: 0x1f2937 }));
    lens.position.z = -0.051; // three.js forward is -z
    this.head.add(visor, lens);
    this.head.userData = { kind: 'operatorHead' };
    this.head.visible = false;
    this.world.add(this.head);

    this.intent = null;
    this.controllerMsg = null;
    this.resize();
    window.addEventListener('resize', () => this.resize());
    this.onFrame = null; // (time ms, XRFrame | undefined) before each render: the XR mode's hook
    this.renderer.setAnimationLoop((time, frame) => {
      if (this.onFrame) this.onFrame(time, frame);
      if (!this.renderer.xr.isPresenting) this.controls.update();
      this.renderer.render(this.scene, this.camera);
    });
  }

  resize() {
    const w = this.container.clientWidth || window.innerWidth;
    const h = this.container.clientHeight || window.innerHeight;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    // a side panel `coverRight` px wide covers the right of the view: centre the scene in the rest
    const cover = Math.min(this.coverRight ?? 0, w / 2);
    if (cover > 0) this.camera.setViewOffset(w + cover, h, cover, 0, w, h);
    else this.camera.clearViewOffset();
    this.camera.updateProjectionMatrix();
  }

  /** The side panel's width over the view (0: none or collapsed), so the robot stays in the clear. */
  setCover(px) {
    this.coverRight = px;
    this.resize();
  }

  /** Camera presets: the operator's eyes, straight above the table, or behind the robot. */
  view(name) {
    const views = {
      operator: [[0, 0.47, 0.65], [0, 0.0, -0.1]], // three.js frame: Unity z mirrored (protocol EYES)
      top: [[0, 1.9, -0.15], [0, 0, -0.16]],
      robot: [[0.0, 0.95, -1.55], [0, 0.05, -0.05]],
    };
    const v = views[name];
    if (!v) throw new Error(`view ${name}: one of ${Object.keys(views).join(', ')}`);
    this.camera.position.set(...v[0]);
    this.controls.target.set(...v[1]);
    this.controls.update();
    this.viewName = name;
  }

  _table() {
    // table top y = 0 (docs/protocol.md); it spans the example layouts and the robot's side
    const top = new THREE.Mesh(
      new THREE.BoxGeometry(2.0, 0.03, 1.5),
      new THREE.MeshStandardMaterial({ color: 0x6b5b4b, roughness: 0.9 }),
    );
    top.position.set(0, -0.015, -0.2);
    top.userData.kind = 'table';
    this.world.add(top);
    this.tableTop = top;
    const grid = new THREE.GridHelper(2.0, 20, 0x8c7b69, 0x7a6a5a);
    grid.position.set(0, 0.0005, -0.2);
    grid.scale.set(1, 1, 0.75);
    this.world.add(grid);
    this.grid = grid;
  }

  /** Build the objects and slots of a `scene` message (replacing the previous ones). */
  setScene(msg) {
    // The same objects and slots again (the service's scene following the simulated boxes, several
    // times a second): move the meshes, do not rebuild them.
    const key = JSON.stringify([msg.objects.map((o) => [o.id, o.size, o.tracked ?? null]), msg.slots.map((x) => [x.id, x.radius, x.centre])]);
    if (key === this._sceneKey) {
      for (const o of msg.objects) {
        const item = this.items.get(o.id);
        item.mesh.position.set(...unityToXrPosition(o.position));
        item.mesh.quaternion.set(...unityToXrQuaternion(o.rotation)).normalize();
      }
      return;
    }
    this._sceneKey = key;
    for (const child of [...this.sceneRoot.children]) {
      this.sceneRoot.remove(child);
      child.geometry?.dispose();
      child.material?.dispose();
    }
    this.items.clear();
    msg.objects.forEach((o, i) => {
      const colour = colourFor(o.id, i);
      // an object the camera has lost (perception: tracked false) is drawn faded at its last pose
      const lost = o.tracked === false;
      const material = new THREE.MeshStandardMaterial({ color: colour, roughness: 0.6, transparent: lost, opacity: lost ? 0.4 : 1 });
      const mesh = new THREE.Mesh(new THREE.BoxGeometry(...o.size), material);
      mesh.position.set(...unityToXrPosition(o.position));
      mesh.quaternion.set(...unityToXrQuaternion(o.rotation)).normalize();
      mesh.userData = { kind: 'object', id: o.id, tracked: o.tracked ?? null };
      this.sceneRoot.add(mesh);
      this.items.set(o.id, { kind: 'object', mesh, material, colour });
    });
    msg.slots.forEach((s, i) => {
      // a hue of its own per slot (the chart draws each candidate in its item's colour)
      const colour = new THREE.Color().setHSL((0.52 + 0.17 * i) % 1, 0.6, 0.62);
      const material = new THREE.MeshStandardMaterial({ color: colour, transparent: true, opacity: 0.16, depthWrite: false });
      const mesh = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 32, 16), material);
      mesh.position.set(...unityToXrPosition(s.centre));
      mesh.renderOrder = 1;
      mesh.userData = { kind: 'slot', id: s.id };
      this.sceneRoot.add(mesh);
      this.items.set(s.id, { kind: 'slot', mesh, material, colour });
    });
    if (this.cue) this.setCue(this.cue);
    else this._highlight();
  }

  _arm() {
    const linkMat = new THREE.MeshStandardMaterial({ color: 0xc9ced6, metalness: 0.2, roughness: 0.5 });
    const jointMat = new THREE.MeshStandardMaterial({ color: 0x4a90c8, metalness: 0.2, roughness: 0.4 });
    const darkMat = new THREE.MeshStandardMaterial({ color: 0x2b2f36, roughness: 0.6 });
    this.armBase = new THREE.Group(); // the robot base frame (z up), placed from the robot message
    this.armBase.matrixAutoUpdate = false;
    this.armBase.visible = false;
    this.world.add(this.armBase);
    const unitCylinder = (r) => new THREE.CylinderGeometry(r, r, 1, 24);
    const radii = [0.075, 0.06, 0.05, 0.045, 0.045, 0.04];
    this.links = radii.map((r, i) => {
      const m = new THREE.Mesh(unitCylinder(r), linkMat);
      m.userData = { kind: 'armLink', index: i + 1 };
      this.armBase.add(m);
      return m;
    });
    this.joints = radii.slice(0, 6).map((r) => {
      const m = new THREE.Mesh(new THREE.SphereGeometry(r * 1.15, 20, 12), jointMat);
      m.userData = { kind: 'armJoint' };
      this.armBase.add(m);
      return m;
    });
    const pedestal = new THREE.Mesh(unitCylinder(0.1), darkMat);
    span(pedestal, new THREE.Vector3(0, 0, 0), new THREE.Vector3(0, 0, 0.02));
    this.armBase.add(pedestal);

    // Robotiq 2F-85 in the flange frame (z out of the flange; fingers open along y)
    this.gripper = new THREE.Group();
    this.gripper.matrixAutoUpdate = false;
    this.armBase.add(this.gripper);
    const coupling = new THREE.Mesh(unitCylinder(0.038), darkMat);
    span(coupling, new THREE.Vector3(0, 0, 0), new THREE.Vector3(0, 0, 0.05));
    this.gripper.add(coupling);
    const palm = new THREE.Mesh(new THREE.BoxGeometry(0.05, 0.12, 0.05), darkMat);
    palm.position.set(0, 0, 0.075);
    this.gripper.add(palm);
    this.fingers = [-1, 1].map((side) => {
      const f = new THREE.Mesh(new THREE.BoxGeometry(0.022, 0.012, TCP_OFFSET_M - 0.1 + 0.01), linkMat);
      f.userData = { kind: 'finger', side };
      this.gripper.add(f);
      return f;
    });
    this._setGripper(GRIPPER_STROKE_M);
    this.basePose = null;
  }

  _setGripper(width) {
    const w = Math.max(0, Math.min(GRIPPER_STROKE_M, width));
    for (const f of this.fingers) {
      f.position.set(0, f.userData.side * (w / 2 + 0.006), (0.1 + TCP_OFFSET_M) / 2 + 0.005);
    }
    this.gripperWidth = w;
  }

  /** Pose the arm from a `robot` message: FK of its joints, aligned with its tcp (see kinematics.js). */
  setRobot(msg) {
    const frames = fkFrames(msg.joints);
    const base = basePoseFromTcp(msg.joints, unityToXrPose(msg.tcp));
    this.basePose = base;
    this.armBase.matrix.copy(toMatrix4(base));
    this.armBase.matrixWorldNeedsUpdate = true;
    const origin = (m) => new THREE.Vector3(m[0][3], m[1][3], m[2][3]);
    for (let i = 0; i < 6; i++) {
      span(this.links[i], origin(frames[i]), origin(frames[i + 1]));
      this.joints[i].position.copy(origin(frames[i + 1])); // joint i+2 sits at frame i+1's origin
    }
    this.gripper.matrix.copy(toMatrix4(frames[6]));
    this.gripper.matrixWorldNeedsUpdate = true;
    this._setGripper(msg.gripper?.width_m ?? GRIPPER_STROKE_M);
    this.armBase.visible = true;
  }

  /** The world's pose in the XR reference space (placement.js), or null for the identity. */
  setPlacement(placement) {
    this.world.position.set(...(placement ? placement.origin : [0, 0, 0]));
    this.world.quaternion.set(...(placement ? placement.quaternion : [0, 0, 0, 1]));
  }

  /** Passthrough AR: the real table shows, so the virtual one is drawn as its grid only. */
  setPassthrough(on) {
    this.tableTop.visible = !on;
    this.renderer.setClearAlpha(on ? 0 : 1);
  }

  /** `ahead collect`'s cue: a sphere above the target object (red idle, green recording, orange
   * confirm) and the target slot in red (docs/protocol.md "Data collection"). */
  setCue(msg) {
    this.cue = msg && msg.state !== 'done' ? msg : null;
    if (!this.cueMarker) {
      this.cueMarker = new THREE.Mesh(new THREE.SphereGeometry(0.02, 16, 12), new THREE.MeshStandardMaterial({ color: 0xd64545 }));
      this.cueMarker.userData = { kind: 'cue' };
      this.world.add(this.cueMarker);
    }
    const target = this.cue && this.items.get(this.cue.object_id);
    this.cueMarker.visible = Boolean(target);
    if (target) {
      const colour = { idle: 0xd64545, recording: 0x22c55e, confirm: 0xe08a3c }[this.cue.state] ?? 0xd64545;
      this.cueMarker.material.color.setHex(colour);
      this.cueMarker.material.emissive.setHex(colour).multiplyScalar(0.4);
      const box = target.mesh;
      this.cueMarker.position.set(box.position.x, box.position.y + 0.12, box.position.z);
    }
    this._highlight();
  }

  /** The operator's hand from a protocol `frame` (replay, or the XR mode's own frames). */
  setHand(frame) {
    this.hand.update(frame);
  }

  /** The operator as others see them: the hand and the headset from a protocol `frame` (a replay) or
   *  an `operator` message (a live observer, protocol 1.5). */
  setOperator(m) {
    this.hand.update(m);
    if (!m?.head) return;
    this.head.position.set(...unityToXrPosition(m.head.position));
    this.head.quaternion.set(...unityToXrQuaternion(m.head.rotation));
    this.head.visible = true;
  }

  /** Move an object (the one the operator carries) to a protocol-frame position. */
  moveObject(id, unityPosition) {
    const item = this.items.get(id);
    if (item) item.mesh.position.set(...unityToXrPosition(unityPosition));
  }

  setIntent(msg) {
    this.intent = msg;
    this._highlight();
  }

  setController(msg) {
    this.controllerMsg = msg;
    this._highlight();
  }

  /** Colours: commit/grasp/place target green > preview candidates amber > a subtle intent tint. */
  _highlight() {
    const probs = new Map();
    if (this.intent?.ready) this.intent.candidates.forEach((id, i) => probs.set(id, this.intent.probs[i] ?? 0));
    const c = this.controllerMsg;
    const amber = new Set(c?.state === 'preview' ? c.candidates || [] : []);
    const green = c && ['commit', 'grasp', 'place'].includes(c.state) ? c.target_id : null;
    for (const [id, item] of this.items) {
      const m = item.material;
      m.color.copy(item.colour);
      m.emissive.setRGB(0, 0, 0);
      if (item.kind === 'slot') m.opacity = 0.16;
      if (id === green) {
        m.color.copy(GREEN);
        m.emissive.copy(GREEN).multiplyScalar(0.45);
        if (item.kind === 'slot') m.opacity = 0.42;
      } else if (amber.has(id)) {
        m.color.copy(AMBER);
        m.emissive.copy(AMBER).multiplyScalar(0.3);
        if (item.kind === 'slot') m.opacity = 0.32;
      } else if (probs.has(id)) {
        m.emissive.copy(INTENT).multiplyScalar(0.35 * probs.get(id));
        if (item.kind === 'slot') m.opacity = 0.16 + 0.2 * probs.get(id);
      }
      if (this.cue && id === this.cue.slot_id && id !== green) {
        m.color.setHex(0xd64545);
        m.opacity = 0.3;
      }
      item.mesh.userData.highlight = id === green ? 'commit' : amber.has(id) ? 'preview' : null;
    }
  }

  /** Counts read from the scene graph (what is drawn), for tests and the HUD. */
  sceneGraph() {
    const counts = { objects: 0, slots: 0, armLinks: 0, highlighted: { preview: 0, commit: 0 } };
    this.scene.traverse((o) => {
      const k = o.userData?.kind;
      if (k === 'object') counts.objects += 1;
      else if (k === 'slot') counts.slots += 1;
      else if (k === 'armLink') counts.armLinks += 1;
      const h = o.userData?.highlight;
      if (h) counts.highlighted[h] += 1;
    });
    counts.armVisible = this.armBase.visible;
    counts.handVisible = this.hand.group.visible;
    counts.headVisible = this.head.visible;
    counts.gripperWidth = this.gripperWidth;
    counts.basePosition = this.basePose ? [this.basePose[0][3], this.basePose[1][3], this.basePose[2][3]] : null;
    return counts;
  }
}
