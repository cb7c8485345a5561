// Page wiring: the observer client, the twin, the HUD and the controller timeline; window.ahead for tests.
import { AheadClient, defaultUrl, fragmentParams, VERSION } from './protocol.js';
import { Twin } from './twin.js';

const $ = (id) => document.getElementById(id);
const params = fragmentParams(location.hash);
const twin = new Twin($('view'));
const client = new AheadClient({ url: params.ws || defaultUrl(location), token: params.token });

const state = {
  version: VERSION,
  connected: false,
  connection: 'idle',
  sessionId: null,
  welcome: null,
  scene: { objects: 0, slots: 0 },
  robot: { joints: null, firstJoints: null, updates: 0, basePosition: null, baseMin: null, baseMax: null, state: null, tcp: null, gripper: null, holdingId: null },
  intents: { count: 0, phase: null, top1: null, prob: null, ready: false },
  controller: [],
  cue: null,
  errors: [],
  canvas: twin.renderer.domElement,
  twin,
  client,
  sceneGraph: () => twin.sceneGraph(),
};
window.ahead = state;

function hud() {
  $('conn').textContent = state.connection;
  $('conn').className = state.connected ? 'ok' : 'bad';
  $('session').textContent = state.sessionId || (state.welcome ? '(none yet)' : '-');
  const i = state.intents;
  $('intent').textContent = i.top1 ? `${i.top1} ${(100 * i.prob).toFixed(0)}% (${i.phase})` : i.count ? `not ready (${i.phase})` : '-';
  const c = state.controller[state.controller.length - 1];
  $('controller').textContent = c ? `${c.phase}/${c.state}${c.target_id ? ` ${c.target_id}` : ''}` : '-';
  const r = state.robot;
  $('robot').textContent = r.updates ? `${r.state ?? '?'}${r.holdingId ? ` holding ${r.holdingId}` : ''}, gripper ${(1000 * (r.gripper?.width_m ?? 0)).toFixed(0)} mm` : '-';
  const e = state.errors[state.errors.length - 1];
  $('error').textContent = e ? `${e.code}: ${e.message}` : '';
}

client.on('state', (s) => {
  state.connection = s;
  state.connected = s === 'session';
  if (s !== 'session') state.sessionId = null;
  hud();
});
client.on('welcome', (m) => {
  state.welcome = m;
  state.sessionId = m.session_id;
  hud();
});
client.on('scene', (m) => {
  state.scene = { objects: m.objects.length, slots: m.slots.length };
  twin.setScene(m);
});
client.on('intent', (m) => {
  const i = state.intents;
  i.count += 1;
  i.phase = m.phase;
  i.ready = m.ready;
  i.top1 = m.top1;
  i.prob = m.top1 == null ? null : m.probs[m.candidates.indexOf(m.top1)];
  twin.setIntent(m);
});
client.on('controller', (m) => {
  state.controller.push({ t: m.t, phase: m.phase, state: m.state, previous: m.previous, target_id: m.target_id, candidates: m.candidates, reason: m.reason });
  twin.setController(m);
  const li = document.createElement('li');
  li.className = m.state;
  li.textContent = `${m.t.toFixed(2)}  ${m.phase}: ${m.previous ?? 'idle'} \u2192 ${m.state}${m.target_id ? ` ${m.target_id}` : m.candidates ? ` {${m.candidates.join(', ')}}` : ''}  ${m.reason}`;
  const list = $('timeline');
  list.prepend(li);
  while (list.children.length > 60) list.lastChild.remove();
  hud();
});
client.on('robot', (m) => {
  const r = state.robot;
  r.joints = m.joints;
  r.updates += 1;
  r.state = m.state ?? null;
  r.tcp = m.tcp;
  r.gripper = m.gripper;
  r.holdingId = m.holding_id ?? null;
  r.firstJoints ??= m.joints;
  twin.setRobot(m);
  // the base pose recovered from each message (kinematics.js): constant when the twin agrees with the arm
  const b = twin.basePose;
  r.basePosition = [b[0][3], b[1][3], b[2][3]];
  r.baseMin = r.baseMin ? r.baseMin.map((v, k) => Math.min(v, r.basePosition[k])) : [...r.basePosition];
  r.baseMax = r.baseMax ? r.baseMax.map((v, k) => Math.max(v, r.basePosition[k])) : [...r.basePosition];
});
client.on('cue', (m) => {
  state.cue = m;
});
client.on('error', (m) => {
  state.errors.push(m);
  hud();
});

// The HUD text at a few Hz, not per message (intents and robot states come at 60 Hz).
setInterval(hud, 250);
hud();
client.connect();
