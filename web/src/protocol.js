// A small observer client of the AHEAD protocol (docs/protocol.md): same-origin WebSocket, hello,
// dispatch by message type, reconnect with back-off after a dropped socket.
import { Emitter } from './emitter.js';
export const VERSION = '0.1.0';
export const PROTOCOL = '1.7';
const TYPES = ['welcome', 'scene', 'intent', 'controller', 'robot', 'operator', 'cue', 'load', 'error'];
// Fatal errors that a retry cannot fix: stop reconnecting and show them.
const FINAL = new Set(['unsupported_version', 'auth_failed']);
// `controller_busy` is final for a client that never had a session (a second headset: it would retry
// forever); one that had a session retries this long, since after a Wi-Fi drop the server may hold its
// old, dead connection until the keepalive (websockets: 20 s ping, 20 s timeout) ends it.
export const BUSY_GRACE_MS = 45000;
// A frame is not written while this much is still queued in the socket (a stalled link): the robot
// would act on a burst of stale hands later. Events and selects are always written, in order.
export const MAX_BUFFERED_BYTES = 16384; // about ten frames
// bufferedAmount alone misses most stalls: Chromium gives a WebSocket's TCP socket a send buffer of
// about 4 MB (measured here, tests/web/test_xr.py), some 40 s of frames, before bufferedAmount grows.
// The service answers each frame it handles with an `intent` for its t (of frames that backed up, only
// the newest: protocol 1.7 sheds the others), so the newest answered t says how far
// behind the far end is, whatever sits in the buffers: when a frame is STALL_S newer than the newest
// answer, only one frame per PROBE_S goes out (the probe that shows when the link is back).
export const STALL_S = 0.5; // the model's window: a hand older than this is history, not intent
export const PROBE_S = 0.25;

/**
 * Settings from the URL fragment: #token=...&ws=ws://host:port/ (ws: only for development),
 * &operator=NAME (who operates: the server adapts its intent model to each operator, protocol 1.4), or
 * #replay=URL: play the recording timeline at URL (`ahead view`) instead of joining a live session.
 */
export function fragmentParams(hash) {
  const params = new URLSearchParams((hash || '').replace(/^#/, ''));
  return { token: params.get('token'), ws: params.get('ws'), replay: params.get('replay'), operator: params.get('operator') };
}

export function defaultUrl(loc) {
  return `${loc.protocol === 'https:' ? 'wss' : 'ws'}://${loc.host}/`;
}

export class AheadClient extends Emitter {
  constructor({ url, token = null, role = 'observer', trackingHz = 60, handedness = 'right', operator = null, minDelay = 500, maxDelay = 10000 } = {}) {
    super('ahead');
    this.url = url;
    this.token = token;
    this.operator = operator;
    this.role = role;
    this.handedness = handedness;
    this.trackingHz = trackingHz;
    this.minDelay = minDelay;
    this.maxDelay = maxDelay;
    this.delay = minDelay;
    this.ws = null;
    this.state = 'idle'; // idle | connecting | open | session | closed | stopped
    this.stopped = false;
    this.connections = 0;
    this.lastError = null;
    this.sessions = 0; // welcomes received (this page's life)
    this.busySince = null; // the first controller_busy since the last session
    this.finalReason = null; // why it stopped reconnecting, for the operator
    this.droppedFrames = 0; // frames not written behind a stalled socket
    this.answeredT = null; // the newest frame t the service answered in this session (its intent's t)
    this.sentT = null; // the newest frame t written in this session
    this.probeT = null; // the last frame written while stalled
    this._timer = null;
  }



  _setState(state) {
    this.state = state;
    this._emit('state', state);
  }

  hello() {
    const msg = { type: 'hello', protocol: PROTOCOL, client: `ahead-web ${VERSION}`, tracking_hz: this.trackingHz, role: this.role };
    if (this.role === 'controller') msg.handedness = this.handedness;
    if (this.role === 'controller' && this.operator) msg.operator = this.operator;
    if (this.token) msg.auth_token = this.token;
    return msg;
  }

  connect() {
    this.stopped = false;
    clearTimeout(this._timer);
    this._setState('connecting');
    let ws;
    try {
      ws = new WebSocket(this.url);
    } catch (err) {
      this.lastError = { code: 'connect_failed', message: String(err) };
      this._scheduleReconnect();
      return;
    }
    this.ws = ws;
    ws.onopen = () => {
      this.connections += 1;
      this._setState('open');
      ws.send(JSON.stringify(this.hello()));
    };
    ws.onmessage = (ev) => {
      let msg;
      try {
        msg = JSON.parse(ev.data);
      } catch {
        return;
      }
      if (msg.type === 'welcome') {
        this.delay = this.minDelay; // a session: back-off starts over
        this.sessions += 1;
        this.busySince = null;
        this.answeredT = this.sentT = this.probeT = null;
        this._setState('session');
      }
      if (msg.type === 'error') {
        this.lastError = msg;
        if (msg.fatal && FINAL.has(msg.code)) this._stop(msg.message);
        if (msg.code === 'controller_busy') {
          this.busySince ??= Date.now();
          if (this.sessions === 0) this._stop(`${msg.message}. This page stopped trying: close the other client, then reload.`);
          else if (Date.now() - this.busySince > BUSY_GRACE_MS) this._stop(`${msg.message}. Still busy after ${BUSY_GRACE_MS / 1000} s: close the other client, then reload.`);
        }
      }
      if (msg.type === 'intent' && Number.isFinite(msg.t)) this.answeredT = Math.max(this.answeredT ?? msg.t, msg.t);
      if (TYPES.includes(msg.type)) this._emit(msg.type, msg);
      else this._emit('other', msg);
    };
    ws.onclose = () => {
      if (this.ws !== ws) return;
      this.ws = null;
      if (this.stopped) this._setState('stopped');
      else this._scheduleReconnect();
    };
    ws.onerror = () => {}; // onclose follows
  }

  _scheduleReconnect() {
    this._setState('closed');
    const wait = this.delay * (0.8 + 0.4 * Math.random());
    this.delay = Math.min(this.maxDelay, this.delay * 2);
    this._timer = setTimeout(() => this.connect(), wait);
  }

  _stop(reason) {
    this.stopped = true;
    this.finalReason = reason;
  }

  /** Frames are held back: the socket is full, or the service's answers lag the frames (STALL_S). */
  get stalled() {
    if (!this.ws) return false;
    if (this.ws.bufferedAmount > MAX_BUFFERED_BYTES) return true;
    return this.answeredT !== null && this.sentT !== null && this.sentT - this.answeredT > STALL_S;
  }

  /** Send a client message while in a session; false (nothing sent) otherwise, and for a frame
   *  behind a stalled link (counted in droppedFrames; the newest hand goes out once it moves again).
   *  Events and selects are always written, in order. */
  send(msg) {
    if (this.state !== 'session' || !this.ws || this.ws.readyState !== WebSocket.OPEN) return false;
    if (msg.type === 'frame' && !this._writeFrame(msg.t)) {
      this.droppedFrames += 1;
      return false;
    }
    this.ws.send(JSON.stringify(msg));
    return true;
  }

  _writeFrame(t) {
    if (this.ws.bufferedAmount > MAX_BUFFERED_BYTES) return false;
    const behind = this.answeredT !== null && t - this.answeredT > STALL_S;
    if (behind && this.probeT !== null && t - this.probeT < PROBE_S) return false;
    this.probeT = behind ? t : null;
    this.sentT = t;
    return true;
  }

  close() {
    this.stopped = true;
    clearTimeout(this._timer);
    if (this.ws) this.ws.close();
  }
}
