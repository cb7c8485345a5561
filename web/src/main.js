// Page wiring: picks the mode (live observer, XR controller, recording replay), the HUD and the
// controller timeline; window.ahead holds the page's state for tests.
import { AheadClient, defaultUrl, fragmentParams } from './protocol.js';
import { Twin } from './twin.js';
import { bind, makeState, transitionText } from './bind.js';

const $ = (id) => document.getElementById(id);
const params = fragmentParams(location.hash);
const twin = new Twin($('view'));
const state = makeState(twin);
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

const ui = {
  changed: hud,
  transition(m) {
    const li = document.createElement('li');
    li.className = m.state;
    li.textContent = transitionText(m);
    const list = $('timeline');
    list.prepend(li);
    while (list.children.length > 60) list.lastChild.remove();
  },
  clear() {
    $('timeline').replaceChildren();
  },
};

/** A live client in `role`, bound to the page. */
function live(role) {
  const client = new AheadClient({ url: params.ws || defaultUrl(location), token: params.token, role });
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

// The HUD text at a few Hz, not per message (intents and robot states come at 60 Hz).
setInterval(hud, 250);
hud();
live('observer');
