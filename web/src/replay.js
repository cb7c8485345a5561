// A recording played back as a message source (`ahead view`): the same on(type, fn) as AheadClient,
// fed from the JSON timeline the view server makes of the recording (ahead/recording/timeline.py):
// {duration_s, complete, messages: [{t, type, msg}]}, t in seconds since the first message.
//
// Playing emits every message in time order on the player's clock (speed 0.25x-4x). A seek emits only
// what the state needs: every scene/controller/cue/error/event message up to the seek point, and only
// the latest robot, intent and frame, so seeking across a long session is fast; seeking backwards
// first rewinds the page (the `rewind` option, see rewind() below) and replays from the start that way.
// Counters such as intents.count therefore count from the last backwards seek, decimated across seeks.
import { Emitter } from './emitter.js';
import { resetState } from './bind.js';

export const SPEEDS = [0.25, 0.5, 1, 2, 4];
/** Types of which a seek replays only the latest: their last message is the whole state. */
export const HIGH_RATE = new Set(['frame', 'intent', 'robot']);
// The session's opening (welcome, scene) is shown as soon as the timeline loads, before play.
const OPENING = new Set(['welcome', 'scene']);
const MAX_STEP_MS = 250; // a tick covers at most this much wall time (a background tab does not jump)

/** Index of the first message later than `t` (messages sorted by t). */
export function upperBound(messages, t) {
  let lo = 0;
  let hi = messages.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (messages[mid].t <= t) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

export class Replay extends Emitter {
  constructor(url, { rewind = () => {}, fetch = (u) => globalThis.fetch(u), now = () => performance.now(), schedule = (fn) => requestAnimationFrame(fn) } = {}) {
    super('ahead replay');
    this.url = url;
    this.rewind = rewind;
    this.fetch = fetch;
    this.now = now;
    this.schedule = schedule;
    this.timeline = null;
    this.messages = [];
    this.index = 0; // messages[0, index) have been emitted
    this.time = 0; // the player's clock, seconds since the first message
    this.duration = 0;
    this.speed = 1;
    this.playing = false;
    this.state = 'idle'; // idle | loading | paused | playing | ended | failed
    this._opening = 0;
    this._last = 0;
    this._ticking = false;
  }



  _setState(state) {
    this.state = state;
    this._emit('state', state);
  }

  /** Fetch the timeline, then show its opening (the scene) paused at 0. Resolves to the timeline. */
  async load() {
    this._setState('loading');
    let timeline;
    try {
      const res = await this.fetch(this.url);
      if (!res.ok) throw new Error(`HTTP ${res.status} ${(await res.text()).trim()}`);
      timeline = await res.json();
    } catch (err) {
      this._setState('failed');
      this._emit('error', { type: 'error', code: 'replay_failed', field: '$', message: `cannot load the recording ${this.url}: ${err.message || err}` });
      return null;
    }
    this.timeline = timeline;
    this.messages = timeline.messages || [];
    this.duration = timeline.duration_s || 0;
    this._opening = 0;
    while (this._opening < this.messages.length && OPENING.has(this.messages[this._opening].type)) this._opening += 1;
    this._emit('loaded', timeline);
    this._setState('paused');
    this.seek(0);
    return timeline;
  }

  play() {
    if (!this.timeline || this.playing) return;
    if (this.time >= this.duration) this.seek(0);
    this.playing = true;
    this._last = this.now();
    this._setState('playing');
    if (!this._ticking) {
      this._ticking = true;
      this.schedule(() => this._tick());
    }
  }

  pause() {
    if (!this.playing) return;
    this._advance(); // up to this instant
    this.playing = false;
    this._setState('paused');
    this._emit('time', this.time);
  }

  toggle() {
    if (this.playing) this.pause();
    else this.play();
  }

  setSpeed(speed) {
    const s = Number(speed);
    if (!(s > 0)) return;
    if (this.playing) this._advance(); // the time so far at the old speed
    this.speed = s;
    this._emit('speed', s);
  }

  /** Jump to `t` seconds (clamped to the recording); playing carries on from there. */
  seek(t) {
    if (!this.timeline) return;
    const time = Math.min(this.duration, Math.max(0, Number(t) || 0));
    const target = Math.max(upperBound(this.messages, time), this._opening);
    if (target < this.index) {
      this.rewind();
      this.index = 0;
    }
    this._catchUp(target);
    this.time = time;
    this._last = this.now();
    if (this.state === 'ended' && time < this.duration) this._setState('paused');
    this._emit('time', this.time);
  }

  /** Emit messages[index, target): each low-rate message, and the last one of each high-rate type. */
  _catchUp(target) {
    const latest = new Map();
    for (let i = this.index; i < target; i++) {
      const m = this.messages[i];
      if (HIGH_RATE.has(m.type)) latest.set(m.type, i);
      else this._emit(m.type, m.msg);
    }
    for (const i of [...latest.values()].sort((a, b) => a - b)) this._emit(this.messages[i].type, this.messages[i].msg);
    this.index = Math.max(this.index, target);
  }

  /** Move the clock to now and emit every message up to it, in order. */
  _advance() {
    const now = this.now();
    this.time = Math.min(this.duration, this.time + (Math.min(now - this._last, MAX_STEP_MS) / 1000) * this.speed);
    this._last = now;
    while (this.index < this.messages.length && this.messages[this.index].t <= this.time) {
      const m = this.messages[this.index++];
      this._emit(m.type, m.msg);
    }
  }

  _tick() {
    if (!this.playing) {
      this._ticking = false;
      return;
    }
    this._advance();
    this._emit('time', this.time);
    if (this.time >= this.duration) {
      this.playing = false;
      this._ticking = false;
      this._setState('ended');
      return;
    }
    this.schedule(() => this._tick());
  }

  /** Slider marks: controller transitions (commit, grasp, place, hold) and grasp/release events. */
  markers() {
    const out = [];
    for (const { t, type, msg } of this.messages) {
      if (type === 'controller' && ['commit', 'grasp', 'place', 'hold'].includes(msg.state)) out.push({ t, kind: msg.state, label: `${msg.phase}: ${msg.state}${msg.target_id ? ` ${msg.target_id}` : ''}` });
      else if (type === 'event' && (msg.kind === 'grasp' || msg.kind === 'release')) out.push({ t, kind: msg.kind, label: `${msg.kind} ${msg.object_id ?? ''}` });
    }
    return out;
  }
}

/** Start the page over before a backwards seek: its state, the timeline list, the twin's highlights. */
export function rewind(state, twin, ui = {}) {
  resetState(state);
  ui.clear?.();
  twin.setIntent(null);
  twin.setController(null);
  twin.setHand(null);
  twin.setCue?.(null);
  if (twin.armBase) twin.armBase.visible = false; // until the next robot message poses it
}

function clock(s) {
  const m = Math.floor(s / 60);
  return `${m}:${(s - 60 * m).toFixed(1).padStart(4, '0')}`;
}

/** Wire the #transport bar (play/pause, seek slider with markers, time, speed) to `replay`. */
export function transport(replay, doc = document) {
  const $ = (id) => doc.getElementById(id);
  const bar = $('transport');
  const button = $('play');
  const slider = $('seek');
  const time = $('clock');
  const speed = $('speed');
  const marks = $('markers');
  let dragging = false;
  const show = () => {
    if (!dragging) slider.value = String(replay.time);
    time.textContent = `${clock(replay.time)} / ${clock(replay.duration)}`;
    button.textContent = replay.playing ? '\u275a\u275a' : '\u25b6';
    button.title = replay.playing ? 'pause (space)' : 'play (space)';
  };
  speed.replaceChildren(...SPEEDS.map((s) => new Option(`${s}x`, String(s), s === 1, s === replay.speed)));
  replay.on('loaded', (timeline) => {
    bar.hidden = false;
    slider.max = String(replay.duration);
    marks.replaceChildren(
      ...replay.markers().map((m) => {
        const tick = doc.createElement('span');
        tick.className = `mark ${m.kind}`;
        tick.style.left = `${(100 * m.t) / (replay.duration || 1)}%`;
        tick.title = `${clock(m.t)} ${m.label}`;
        return tick;
      }),
    );
    if (!timeline.complete) $('incomplete').hidden = false;
    show();
  });
  replay.on('time', show);
  replay.on('state', show);
  button.addEventListener('click', () => replay.toggle());
  slider.addEventListener('pointerdown', () => (dragging = true));
  slider.addEventListener('pointerup', () => (dragging = false));
  slider.addEventListener('input', () => replay.seek(Number(slider.value)));
  speed.addEventListener('change', () => replay.setSpeed(Number(speed.value)));
  doc.addEventListener('keydown', (ev) => {
    if (ev.code !== 'Space' || ['BUTTON', 'SELECT'].includes(ev.target?.tagName)) return; // a button clicks itself
    ev.preventDefault();
    replay.toggle();
  });
}
