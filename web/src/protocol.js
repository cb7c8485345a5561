// A small observer client of the AHEAD protocol (docs/protocol.md): same-origin WebSocket, hello,
// dispatch by message type, reconnect with back-off after a dropped socket.
import { Emitter } from './emitter.js';
export const VERSION = '0.1.0';
export const PROTOCOL = '1.4';
const TYPES = ['welcome', 'scene', 'intent', 'controller', 'robot', 'cue', 'error'];
// Fatal errors that a retry cannot fix: stop reconnecting and show them.
const FINAL = new Set(['unsupported_version', 'auth_failed']);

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
        this._setState('session');
      }
      if (msg.type === 'error') {
        this.lastError = msg;
        if (msg.fatal && FINAL.has(msg.code)) this.stopped = true;
      }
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

  /** Send a client message while in a session; false (nothing sent) otherwise. */
  send(msg) {
    if (this.state !== 'session' || !this.ws || this.ws.readyState !== WebSocket.OPEN) return false;
    this.ws.send(JSON.stringify(msg));
    return true;
  }

  close() {
    this.stopped = true;
    clearTimeout(this._timer);
    if (this.ws) this.ws.close();
  }
}
