// Page wiring: picks the mode (live observer, XR controller, recording replay), the HUD and the
// controller timeline; window.ahead holds the page's state for tests.
import { AheadClient, defaultUrl, fragmentParams } from './protocol.js';
import { Twin } from './twin.js';
import { bind, makeState, transitionText } from './bind.js';
import { Replay, rewind, transport } from './replay.js';
import { XrMode, xrModes } from './xr.js';
import { IntentChart } from './chart.js';

const $ = (id) => document.getElementById(id);
const params = fragmentParams(location.hash);
const twin = new Twin($('view'));
const state = makeState(twin);
window.ahead = state;

function hud() {
  $('conn').textContent = state.connection;
  $('conn').className = state.connected ? 'ok' : 'bad';
  // an observer's welcome has no session id of its own: it watches whichever controller is connected
  const w = state.welcome;
  $('session').textContent = state.sessionId || (w ? (w.role === 'observer' ? 'observing' : '(none yet)') : '-');
  const i = state.intents;
  $('intent').textContent = i.top1 ? `${i.top1} ${(100 * i.prob).toFixed(0)}% (${i.phase})` : i.count ? `not ready (${i.phase})` : '-';
  const c = state.controller[state.controller.length - 1];
  $('controller').textContent = c ? `${c.phase}/${c.state}${c.target_id ? ` ${c.target_id}` : ''}` : '-';
  const r = state.robot;
  $('robot').textContent = r.updates ? `${r.state ?? '?'}${r.holdingId ? ` holding ${r.holdingId}` : ''}, gripper ${(1000 * (r.gripper?.width_m ?? 0)).toFixed(0)} mm` : '-';
  const o = state.operator;
  const hz = intentRate();
  $('operator').textContent = o ? `${o.tracked ? 'hand tracked' : 'hand lost: the robot holds'}${hz ? `, ${hz.toFixed(0)} frames/s` : ''}` : '-';
  $('operator').className = o && !o.tracked ? 'bad' : '';
  if (c?.state === 'hold') $('controller').textContent += ` (${c.reason})`;
  // no perception: '-'; a failing camera: why, and the objects are drawn faded (untracked)
  const p = state.perception;
  $('camera').textContent = p ? (p.ok ? `tracking${p.failures ? ` (${p.failures} failures so far)` : ''}` : `not tracking: ${p.reason}`) : '-';
  $('camera').className = p && !p.ok ? 'bad' : '';
  // the service's load (protocol 1.7): '-' until it first reports; overloaded says why, in red
  const l = state.load;
  $('load').textContent = l ? (l.overloaded ? l.message : 'ok (recovered)') : '-';
  $('load').className = l?.overloaded ? 'bad' : '';
  const e = state.errors[state.errors.length - 1];
  $('error').textContent = e ? `${e.code}: ${e.message}` : '';
}

// Frames per second as the observer sees them: one intent per accepted frame (over the last 2 s).
const intentTimes = [];
function intentRate() {
  const now = performance.now() / 1000;
  while (intentTimes.length && now - intentTimes[0] > 2) intentTimes.shift();
  return intentTimes.length > 1 ? intentTimes.length / 2 : null;
}

// The side panel: collapsible, and the view keeps the robot clear of it.
const PANEL_PX = 400;
function layout() {
  const collapsed = document.body.classList.contains('collapsed') || window.innerWidth <= 800;
  twin.setCover(collapsed ? 0 : PANEL_PX);
  $('collapse').innerHTML = document.body.classList.contains('collapsed') ? '&#9666;' : '&#9656;';
  $('collapse').title = document.body.classList.contains('collapsed') ? 'show the panel' : 'hide the panel';
}
$('collapse').onclick = () => {
  document.body.classList.toggle('collapsed');
  layout();
};
window.addEventListener('resize', layout);
for (const b of document.querySelectorAll('#views button')) b.onclick = () => twin.view(b.dataset.view);
layout();

const chart = new IntentChart($('chart'), (id) => {
  const item = twin.items.get(id);
  return item ? `#${item.colour.getHexString()}` : '#9aa3b2';
});
state.chart = chart;

const ui = {
  changed: hud,
  intent: (m) => {
    chart.push(m);
    intentTimes.push(performance.now() / 1000);
  },
  transition(m) {
    chart.mark(m);
    const li = document.createElement('li');
    li.className = m.state;
    li.textContent = transitionText(m);
    const list = $('timeline');
    list.prepend(li);
    while (list.children.length > 60) list.lastChild.remove();
  },
  clear() {
    $('timeline').replaceChildren();
    chart.reset();
  },
};

/** A live client in `role`, bound to the page (the previous one closed). */
function live(role, options = {}) {
  state.client?.close();
  const client = new AheadClient({ url: params.ws || defaultUrl(location), token: params.token, operator: params.operator, role, ...options });
  client.on('state', (s) => {
    state.connection = s;
    state.connected = s === 'session';
    if (s !== 'session') state.sessionId = null;
    hud();
  });
  bind(client, state, twin, ui);
  state.client = client;
  client.connect();
  return client;
}

/** A recording played back (`ahead view`, #replay=URL): a Replay source in place of the live client. */
function replay(url) {
  state.mode = 'replay';
  document.querySelector('#hud h1').textContent = 'AHEAD replay';
  const player = new Replay(url, { rewind: () => rewind(state, twin, ui) });
  player.on('state', (s) => {
    state.connection = `replay ${s}`;
    state.connected = s !== 'loading' && s !== 'failed';
    hud();
  });
  bind(player, state, twin, ui);
  transport(player);
  state.replay = player;
  player.load();
}

/** The XR mode: an "Enter XR" button where the browser offers an immersive session. */
async function offerXr() {
  const extra = new URLSearchParams(location.hash.replace(/^#/, ''));
  if (extra.get('emulate')) {
    // a development aid and the tests' emulated Quest 3 (Meta's iwer), loaded only when asked for
    const emulation = await import(new URL('./emulate.js', import.meta.url).href);
    state.xrDevice = emulation.install(extra.get('emulate'));
    state.emulation = emulation; // the tests' room: a detected table, a recenter that moves anchors too
  }
  const modes = await xrModes();
  state.xrModes = modes;
  if (!modes.length) {
    // a headset's browser on a LAN address over plain http has no navigator.xr at all
    if (!window.isSecureContext) $('hint').textContent = 'WebXR needs https: start the service with --tls auto and open the https URL it prints.';
    return;
  }
  const mode = { ar: 'immersive-ar', vr: 'immersive-vr' }[extra.get('xr')] ?? null;
  const scale = Math.min(1, Math.max(0.05, Number(extra.get('scale')) || 1));
  const xr = new XrMode({ twin, state, connect: live, hand: extra.get('hand') || 'right', mode, scale });
  state.xr = xr.status;
  const button = $('enter-xr');
  button.hidden = false;
  button.onclick = async () => {
    button.disabled = true;
    try {
      await xr.start();
      state.mode = 'xr';
    } catch (err) {
      state.errors.push({ code: 'xr_failed', message: String(err) });
      hud();
    } finally {
      button.disabled = false;
    }
  };
}

// The HUD text at a few Hz, not per message (intents and robot states come at 60 Hz).
setInterval(hud, 250);
hud();
if (params.replay) replay(params.replay);
else {
  live('observer');
  offerXr();
}
