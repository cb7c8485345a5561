// The immersive XR mode (a Quest's browser, or any WebXR runtime): the page becomes the controller.
//
// Each XR frame: the viewer pose and the operating hand's 25 joints (XRHand) in the 'local-floor'
// space -> the table's world (placement.js) -> a protocol `frame` (xrframe.js: the WebXR -> Unity
// mirror, the palm) sent to the service; the same joints drive the interaction rules (interaction.js),
// whose `event`s and `select`s go out with the frame's time. The twin (twin.js) draws the scene, the
// robot and the intents from what the service sends, under the placed world group.
//
// Before the table is placed, the world hangs in front of the viewer and nothing is sent: the operator
// pinches (right hand, held PLACE_HOLD_S) on the real table's near edge. The placement is kept for the
// page's life, through reconnects and later XR sessions.
import { frameFromXR, MIDDLE_METACARPAL, MIDDLE_PROXIMAL, XR_JOINTS } from './xrframe.js';
import { placementFromEdge, placementFromViewer, toWorld, toWorldQuaternion } from './placement.js';
import { Interaction, DwellProgress, Grip } from './interaction.js';
import { unityToXrPosition } from './frames.js';
import { TextPanel, ExecuteButton, DwellBar } from './xrpanel.js';

export const PLACE_HOLD_S = 0.5;
const PANEL_AT = [0, 0.42, 0.55]; // Unity: above the far side of the table, facing the operator
const BUTTON_AT = [0.32, 0.02, -0.4]; // Unity: the ui interface's execute button, near right corner

/** The session modes this browser offers, best first: passthrough AR, then VR. */
export async function xrModes(xr = navigator.xr) {
  if (!xr) return [];
  const modes = [];
  for (const mode of ['immersive-ar', 'immersive-vr']) {
    try {
      if (await xr.isSessionSupported(mode)) modes.push(mode);
    } catch {
      // a runtime that throws for a mode does not offer it
    }
  }
  return modes;
}

export class XrMode {
  /**
   * twin: the Twin; state: window.ahead; connect(role, options): a bound AheadClient in that role;
   * options: {hand: 'right' | 'left', mode: preferred session mode or null, scale: framebuffer scale}.
   */
  constructor({ twin, state, connect, hand = 'right', mode = null, scale = 1 }) {
    this.twin = twin;
    this.state = state;
    this.connect = connect;
    this.handedness = hand === 'left' ? 'left' : 'right';
    this.preferred = mode;
    this.scale = scale; // the XR framebuffer scale (an emulated headset renders on the CPU: draw less)
    this.session = null;
    this.client = null;
    this.placement = null; // kept across sessions
    this.panel = new TextPanel();
    this.button = new ExecuteButton();
    this.dwellBar = new DwellBar();
    this.interaction = new Interaction();
    this.dwell = null;
    this.placeGrip = new Grip();
    this.pinchSince = null;
    this.last = null; // the previous frame's 26 protocol joints (held through tracking loss)
    this.lastT = -1;
    // what the tests and the HUD read (window.ahead.xr)
    this.status = { active: false, mode: null, placed: false, sent: { frames: 0, untracked: 0, events: [], selects: [] }, lastFrame: null, lastJointsXr: null, recent: [], hands: 0 };
  }

  /** Enter the immersive session (call from a user gesture on a headset). */
  async start() {
    const modes = await xrModes();
    if (!modes.length) throw new Error('this browser offers no immersive WebXR session');
    const mode = modes.includes(this.preferred) ? this.preferred : modes[0];
    const session = await navigator.xr.requestSession(mode, {
      requiredFeatures: ['local-floor'],
      optionalFeatures: ['hand-tracking'],
    });
    this.session = session;
    this.status.active = true;
    this.status.mode = mode;
    const renderer = this.twin.renderer;
    renderer.xr.setReferenceSpaceType('local-floor');
    renderer.xr.setFramebufferScaleFactor(this.scale);
    await renderer.xr.setSession(session);
    this.twin.setPassthrough(mode === 'immersive-ar');
    const world = this.twin.world;
    world.add(this.panel.mesh, this.dwellBar.group);
    this.panel.mesh.position.set(...unityToXrPosition(PANEL_AT));
    const rate = Number.isFinite(session.frameRate) && session.frameRate > 0 ? session.frameRate : 72;
    this.client = this.connect('controller', { trackingHz: Math.min(120, Math.max(30, rate)), handedness: this.handedness });
    this.client.on('welcome', (m) => this._welcome(m));
    this.client.on('scene', (m) => this.interaction.setScene(m));
    session.addEventListener('end', () => this._ended());
    this.twin.onFrame = (time, frame) => frame && this._frame(time, frame);
  }

  async stop() {
    if (this.session) await this.session.end();
  }

  _ended() {
    this.twin.onFrame = null;
    this.twin.setPlacement(null);
    this.twin.setPassthrough(false);
    this.twin.world.remove(this.panel.mesh, this.dwellBar.group, this.button.mesh);
    this.session = null;
    this.status.active = false;
    this.connect('observer', {});
  }

  _welcome(m) {
    const collect = m.mode === 'collect';
    this.interaction = new Interaction({ interfaceName: m.interface ?? null, collect });
    if (this.state.sceneMsg) this.interaction.setScene(this.state.sceneMsg);
    this.dwell = m.interface === 'dwell' && m.dwell ? new DwellProgress(m.dwell) : null;
    this.twin.world.remove(this.button.mesh);
    if (m.interface === 'ui') {
      this.button.mesh.position.set(...unityToXrPosition(BUTTON_AT));
      this.twin.world.add(this.button.mesh);
      this.interaction.executeButton = { position: BUTTON_AT, radius: this.button.radius };
    }
    this.last = null;
  }

  /** The operating hand's (and the other hand's) 25 joint positions in the reference space, or null. */
  _hands(frame, ref) {
    const out = { hand: null, other: null, count: 0 };
    for (const source of this.session.inputSources) {
      if (!source.hand) continue;
      out.count += 1;
      const joints = [];
      let any = false;
      for (const space of source.hand.values()) {
        const pose = frame.getJointPose(space, ref);
        const p = pose ? [pose.transform.position.x, pose.transform.position.y, pose.transform.position.z] : null;
        any ||= p !== null;
        joints.push(p);
      }
      if (!any || joints.length !== XR_JOINTS) continue;
      if (source.handedness === this.handedness) out.hand = joints;
      else out.other = joints;
    }
    return out;
  }

  _frame(time, frame) {
    const ref = this.twin.renderer.xr.getReferenceSpace();
    const pose = ref && frame.getViewerPose(ref);
    if (!pose) return; // the headset lost its own tracking: no frame to send
    const p = pose.transform.position;
    const o = pose.transform.orientation;
    const viewer = { position: [p.x, p.y, p.z], orientation: [o.x, o.y, o.z, o.w] };
    const hands = this._hands(frame, ref);
    this.status.hands = hands.count;
    this.status.lastJointsXr = hands.hand;
    this.status.viewer = viewer;
    const t = time / 1000;
    if (!this.placement) {
      this._place(t, viewer, hands.hand);
      return;
    }
    const world = (joints) => joints && joints.map((q) => (q === null ? null : toWorld(this.placement, q)));
    const worldViewer = { position: toWorld(this.placement, viewer.position), orientation: toWorldQuaternion(this.placement, viewer.orientation) };
    const msg = frameFromXR(t, world(hands.hand), worldViewer, this.last);
    this.last = msg.joints;
    this.twin.setHand(msg);
    this.status.lastFrame = msg;
    if (this.client?.state !== 'session' || t <= this.lastT) {
      this._show();
      return;
    }
    this.lastT = t;
    this.client.send(msg);
    this.status.sent.frames += 1;
    // the raw XR middle metacarpal and proximal of the last frames sent: the tests recompute the palm
    const raw = hands.hand;
    this.status.recent.push({ t, metacarpal: raw?.[MIDDLE_METACARPAL] ?? null, proximal: raw?.[MIDDLE_PROXIMAL] ?? null });
    if (this.status.recent.length > 600) this.status.recent.shift();
    if (!msg.tracked) this.status.sent.untracked += 1;
    const other = hands.other ? frameFromXR(t, world(hands.other), worldViewer).joints : null;
    const step = this.interaction.step(msg.tracked ? msg.joints : null, other, this.state.cue);
    for (const e of step.events) this._send({ type: 'event', t, ...e }, this.status.sent.events);
    for (const s of step.selects) this._send({ type: 'select', t, ...s }, this.status.sent.selects);
    if (step.carried) this.twin.moveObject(step.carried.id, step.carried.position);
    if (this.dwell) {
      const d = this.dwell.step(t, msg.tracked ? msg.joints : null, this.interaction.objects);
      const at = d.id ? unityToXrPosition(this.interaction.objects.get(d.id).position) : null;
      this.dwellBar.show(this.interaction.phase === 'object' ? at : null, d.progress);
    }
    this._show();
  }

  _send(msg, log) {
    if (this.client.send(msg)) log.push(msg);
  }

  /** Table placement: the world follows the viewer until a pinch held PLACE_HOLD_S fixes it there. */
  _place(t, viewer, hand) {
    const preview = placementFromViewer(viewer);
    this.twin.setPlacement(preview);
    let joints = null;
    if (hand && hand[0] && hand[11]) {
      // the grip rules read protocol joints; for a pinch only distances matter, so XR positions do
      joints = frameFromXR(t, hand, viewer).joints;
    }
    this.placeGrip.update(joints);
    if (this.placeGrip.pinch && joints) {
      this.pinchSince ??= t;
      if (t - this.pinchSince >= PLACE_HOLD_S) {
        const tip = [4, 9].map((i) => hand[i]); // thumb and index tips (WebXR indices)
        const point = [0, 1, 2].map((k) => (tip[0][k] + tip[1][k]) / 2);
        this.placement = placementFromEdge(point, viewer.orientation);
        this.twin.setPlacement(this.placement);
        this.status.placed = true;
        this.status.placement = this.placement;
        // the placing pinch must open before it can grasp anything
        this.interaction.grip.pinch = true;
      }
    } else {
      this.pinchSince = null;
    }
    this.panel.show([
      ['Place the table', '#ffb000'],
      ['Pinch on the near edge of the real table with your right hand and hold it.'],
      [hand ? (this.pinchSince !== null ? 'Hold...' : 'Hand tracked.') : 'Show your hand to the headset.', hand ? '#4ade80' : '#f87171'],
    ]);
  }

  _show() {
    const s = this.state;
    const lines = [];
    const conn = this.client?.state ?? 'idle';
    lines.push([conn === 'session' ? `AHEAD: connected (${s.welcome?.interface ?? 'no robot'})` : `AHEAD: ${conn}`, conn === 'session' ? '#4ade80' : '#f87171']);
    if (s.cue) lines.push([`${s.cue.state}: ${s.cue.message}`, { idle: '#f87171', recording: '#4ade80', confirm: '#ffb000' }[s.cue.state]]);
    const c = s.controller[s.controller.length - 1];
    if (c) lines.push([`robot: ${c.phase} ${c.state}${c.target_id ? ` ${c.target_id}` : ''}`]);
    if (this.last && this.status.lastFrame && !this.status.lastFrame.tracked) lines.push(['hand not tracked: the robot holds', '#f87171']);
    if (this.interaction.interfaceName === 'ui') {
      const sel = this.interaction.selected;
      lines.push([`touch ${this.interaction.uiHeld ? 'a slot' : 'an object'}, then the blue button` + (sel.object || sel.slot ? ` (selected ${sel.object || sel.slot})` : '')]);
    }
    const e = s.errors[s.errors.length - 1];
    if (e) lines.push([`${e.code}: ${e.message}`.slice(0, 90), '#f87171']);
    this.panel.show(lines);
  }
}
