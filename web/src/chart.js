// The intent timeline: each candidate's probability over the last WINDOW_S seconds of the session's
// clock (the headset's t), one line per candidate in its twin colour, with the controller's
// transitions as ticks (amber preview, green commit/grasp/place, red hold). A 2D canvas, redrawn at
// most once per animation frame.
export const WINDOW_S = 8;
const TICK = { preview: '#ffb000', commit: '#22c55e', grasp: '#22c55e', place: '#22c55e', hold: '#f87171' };

export class IntentChart {
  constructor(canvas, colourOf = () => '#9aa3b2') {
    this.canvas = canvas;
    this.colourOf = colourOf;
    this.reset();
  }

  reset() {
    this.points = []; // {t, phase, probs: Map id -> p}
    this.ticks = []; // {t, state}
    this._dirty = true;
    this._request();
  }

  push(intent) {
    if (!intent.ready) return;
    const probs = new Map(intent.candidates.map((id, i) => [id, intent.probs[i] ?? 0]));
    this.points.push({ t: intent.t, phase: intent.phase, probs });
    this._trim(intent.t);
    this._request();
  }

  mark(controller) {
    if (TICK[controller.state]) this.ticks.push({ t: controller.t, state: controller.state });
    this._request();
  }

  _trim(now) {
    const from = now - WINDOW_S;
    let k = 0;
    while (k < this.points.length && this.points[k].t < from) k++;
    if (k) this.points.splice(0, k);
    let j = 0;
    while (j < this.ticks.length && this.ticks[j].t < from) j++;
    if (j) this.ticks.splice(0, j);
  }

  _request() {
    this._dirty = true;
    if (this._scheduled || typeof requestAnimationFrame === 'undefined') return;
    this._scheduled = true;
    requestAnimationFrame(() => {
      this._scheduled = false;
      if (this._dirty) this.draw();
    });
  }

  draw() {
    this._dirty = false;
    const c = this.canvas;
    const w = (c.width = c.clientWidth || 356);
    const h = (c.height = c.clientHeight || 96);
    const g = c.getContext('2d');
    g.clearRect(0, 0, w, h);
    g.strokeStyle = '#2a2f3a';
    g.lineWidth = 1;
    for (const y of [0, 0.5, 1]) {
      g.beginPath();
      g.moveTo(0, h - 2 - y * (h - 4));
      g.lineTo(w, h - 2 - y * (h - 4));
      g.stroke();
    }
    if (!this.points.length) return;
    const now = this.points[this.points.length - 1].t;
    const x = (t) => w - ((now - t) / WINDOW_S) * w;
    const y = (p) => h - 2 - p * (h - 4);
    for (const tick of this.ticks) {
      g.strokeStyle = TICK[tick.state];
      g.beginPath();
      g.moveTo(x(tick.t), 0);
      g.lineTo(x(tick.t), h);
      g.stroke();
    }
    const ids = new Set();
    for (const p of this.points) for (const id of p.probs.keys()) ids.add(id);
    g.lineWidth = 1.5;
    for (const id of ids) {
      g.strokeStyle = this.colourOf(id);
      g.beginPath();
      let open = false;
      for (const p of this.points) {
        const v = p.probs.get(id);
        if (v === undefined) {
          open = false; // not a candidate in this phase: a gap
          continue;
        }
        if (open) g.lineTo(x(p.t), y(v));
        else g.moveTo(x(p.t), y(v));
        open = true;
      }
      g.stroke();
    }
  }
}
