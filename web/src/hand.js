// The operator's hand drawn from protocol frames: 26 joint spheres and the finger bones as lines,
// in the twin's world group (so the protocol's Unity positions go through frames.js like the scene).
import * as THREE from 'three';
import { unityToXrPosition } from './frames.js';

// Bones in protocol joint indices (docs/protocol.md "Hand joints"): wrist 1, thumb 2-5, index 6-10,
// middle 11-15, ring 16-20, little 21-25; each finger chain starts at the wrist.
const CHAINS = [
  [1, 2, 3, 4, 5],
  [1, 6, 7, 8, 9, 10],
  [1, 11, 12, 13, 14, 15],
  [1, 16, 17, 18, 19, 20],
  [1, 21, 22, 23, 24, 25],
];
const BONES = CHAINS.flatMap((c) => c.slice(1).map((j, k) => [c[k], j]));

export class HandView {
  constructor({ colour = 0xf2c6a0, lostColour = 0x777777 } = {}) {
    this.group = new THREE.Group();
    this.group.visible = false;
    this.colour = new THREE.Color(colour);
    this.lostColour = new THREE.Color(lostColour);
    this.material = new THREE.MeshStandardMaterial({ color: this.colour, roughness: 0.7 });
    const ball = new THREE.SphereGeometry(1, 10, 8);
    this.spheres = Array.from({ length: 26 }, (_, i) => {
      const m = new THREE.Mesh(ball, this.material);
      m.scale.setScalar(i === 0 ? 0.012 : 0.007);
      m.userData = { kind: 'handJoint', index: i };
      this.group.add(m);
      return m;
    });
    this.lineGeometry = new THREE.BufferGeometry();
    this.linePositions = new Float32Array(BONES.length * 6);
    this.lineGeometry.setAttribute('position', new THREE.BufferAttribute(this.linePositions, 3));
    this.lines = new THREE.LineSegments(this.lineGeometry, new THREE.LineBasicMaterial({ color: this.colour }));
    this.group.add(this.lines);
    this.tracked = false;
  }

  /** Draw a protocol frame's joints (Unity frame); an untracked frame greys the held hand out. */
  update(frame) {
    if (!frame || !frame.joints) {
      this.group.visible = false;
      return;
    }
    const pts = frame.joints.map((p) => unityToXrPosition(p));
    pts.forEach((p, i) => this.spheres[i].position.set(p[0], p[1], p[2]));
    BONES.forEach(([a, b], k) => {
      this.linePositions.set(pts[a], 6 * k);
      this.linePositions.set(pts[b], 6 * k + 3);
    });
    this.lineGeometry.attributes.position.needsUpdate = true;
    this.lineGeometry.computeBoundingSphere();
    this.tracked = frame.tracked !== false;
    const c = this.tracked ? this.colour : this.lostColour;
    this.material.color.copy(c);
    this.lines.material.color.copy(c);
    this.group.visible = true;
  }
}
