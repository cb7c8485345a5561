// In-headset text and indicators for the XR mode: a text panel (a canvas texture on a plane), the ui
// interface's execute button and the dwell interface's progress bar. All in the twin's world group.
import * as THREE from 'three';

export class TextPanel {
  constructor({ width = 0.5, height = 0.14, px = 1024 } = {}) {
    this.canvas = document.createElement('canvas');
    this.canvas.width = px;
    this.canvas.height = Math.round((px * height) / width);
    this.texture = new THREE.CanvasTexture(this.canvas);
    this.texture.colorSpace = THREE.SRGBColorSpace;
    const material = new THREE.MeshBasicMaterial({ map: this.texture, transparent: true, depthTest: false });
    this.mesh = new THREE.Mesh(new THREE.PlaneGeometry(width, height), material);
    this.mesh.renderOrder = 10;
    this.mesh.userData = { kind: 'panel' };
    this.lines = [];
  }

  /** Lines of [text, colour]; redrawn only when they change. */
  show(lines) {
    const key = JSON.stringify(lines);
    if (key === this._key) return;
    this._key = key;
    this.lines = lines;
    const g = this.canvas.getContext('2d');
    const { width, height } = this.canvas;
    g.clearRect(0, 0, width, height);
    g.fillStyle = 'rgba(20, 23, 30, 0.82)';
    g.beginPath();
    g.roundRect(0, 0, width, height, 24);
    g.fill();
    const size = Math.floor(height / Math.max(3, lines.length + 0.5));
    g.font = `${Math.floor(size * 0.72)}px system-ui, sans-serif`;
    g.textBaseline = 'middle';
    lines.forEach(([text, colour], i) => {
      g.fillStyle = colour || '#e6e9ef';
      g.fillText(text, 24, size * (i + 0.75), width - 48);
    });
    this.texture.needsUpdate = true;
  }
}

export class ExecuteButton {
  constructor(radius = 0.03, { color = 0x3b6fd6, emissive = 0x0b1a3a, kind = 'executeButton' } = {}) {
    this.radius = radius;
    this.material = new THREE.MeshStandardMaterial({ color, emissive });
    this.mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 0.015, 32), this.material);
    this.mesh.userData = { kind };
  }
}

export class DwellBar {
  constructor() {
    this.group = new THREE.Group();
    const back = new THREE.Mesh(new THREE.BoxGeometry(0.1, 0.008, 0.008), new THREE.MeshBasicMaterial({ color: 0x333a46 }));
    this.fill = new THREE.Mesh(new THREE.BoxGeometry(0.1, 0.01, 0.01), new THREE.MeshBasicMaterial({ color: 0x22c55e }));
    this.group.add(back, this.fill);
    this.group.visible = false;
    this.group.userData = { kind: 'dwell' };
    this.progress = 0;
  }

  /** Above `position` (three.js world frame), `progress` in [0, 1]; null hides it. */
  show(position, progress) {
    this.group.visible = Boolean(position) && progress > 0;
    this.progress = position ? progress : 0;
    if (!position) return;
    this.group.position.set(position[0], position[1] + 0.1, position[2]);
    this.fill.scale.x = Math.max(progress, 1e-3);
    this.fill.position.x = -0.05 * (1 - progress);
  }
}
