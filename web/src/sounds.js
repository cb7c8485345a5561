// Short cues in the headset (Web Audio, no files): grasp, commit, release. A Quest's browser starts
// audio only after a user gesture; entering XR is one, so the context is made then.
const TONES = {
  grasp: [660, 0.07],
  commit: [880, 0.05],
  release: [440, 0.09],
};

export class Cues {
  constructor() {
    this.ctx = null;
    this.played = { grasp: 0, commit: 0, release: 0 }; // for the tests and the HUD
  }

  /** Call from the user gesture that enters XR. */
  start() {
    const Ctx = globalThis.AudioContext || globalThis.webkitAudioContext;
    if (!this.ctx && Ctx) this.ctx = new Ctx();
    this.ctx?.resume?.();
  }

  play(kind) {
    const tone = TONES[kind];
    if (!tone) return;
    this.played[kind] += 1;
    const ctx = this.ctx;
    if (!ctx) return;
    const [hz, seconds] = tone;
    const osc = ctx.createOscillator();
    const gain = ctx.createGain();
    osc.frequency.value = hz;
    gain.gain.setValueAtTime(0.15, ctx.currentTime);
    gain.gain.exponentialRampToValueAtTime(0.001, ctx.currentTime + seconds);
    osc.connect(gain).connect(ctx.destination);
    osc.start();
    osc.stop(ctx.currentTime + seconds);
  }
}
