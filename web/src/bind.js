// The page's state (window.ahead) and the handlers that feed it and the twin from a message source:
// the live AheadClient (observer or XR controller) or a recording played back (replay.js). A source is
// anything with on(type, fn) that emits protocol messages by type ('frame' only from a replay).
import { VERSION } from './protocol.js';

export function makeState(twin) {
  return {
    version: VERSION,
    mode: 'observer', // observer | xr | replay
    connected: false,
    connection: 'idle',
    sessionId: null,
    welcome: null,
    scene: { objects: 0, slots: 0 },
    robot: { joints: null, firstJoints: null, updates: 0, basePosition: null, baseMin: null, baseMax: null, state: null, tcp: null, gripper: null, holdingId: null },
    intents: { count: 0, phase: null, top1: null, prob: null, ready: false, last: null },
    controller: [],
    cue: null,
    errors: [],
    perception: null,
    load: null, // the latest `load` message (protocol 1.7): overloaded or recovered, and why
    canvas: twin.renderer.domElement,
    twin,
    sceneGraph: () => twin.sceneGraph(),
  };
}

/** Reset what a source fills in (a replay seeking backwards starts over). */
export function resetState(state) {
  const fresh = makeState(state.twin);
  for (const k of ['scene', 'robot', 'intents', 'controller', 'cue', 'errors', 'perception', 'load']) state[k] = fresh[k];
}

/**
 * Feed `state` and `twin` from `source`. `ui.transition(m)` is called for each controller message
 * and `ui.intent(m)` for each intent (the timelines), `ui.changed()` when the HUD should refresh soon.
 */
export function bind(source, state, twin, ui = {}) {
  const changed = () => ui.changed?.();
  source.on('welcome', (m) => {
    state.welcome = m;
    state.sessionId = m.session_id;
    changed();
  });
  source.on('scene', (m) => {
    state.scene = { objects: m.objects.length, slots: m.slots.length };
    // perception (protocol 1.6): the camera's state; a failure untracks every object and says why
    state.perception = m.perception ?? null;
    state.sceneMsg = m;
    twin.setScene(m);
  });
  source.on('intent', (m) => {
    const i = state.intents;
    i.count += 1;
    i.phase = m.phase;
    i.ready = m.ready;
    i.top1 = m.top1;
    i.prob = m.top1 == null ? null : m.probs[m.candidates.indexOf(m.top1)];
    i.last = m;
    twin.setIntent(m);
    ui.intent?.(m);
  });
  source.on('controller', (m) => {
    state.controller.push({ t: m.t, phase: m.phase, state: m.state, previous: m.previous, target_id: m.target_id, candidates: m.candidates, reason: m.reason });
    twin.setController(m);
    ui.transition?.(m);
    changed();
  });
  source.on('robot', (m) => {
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
  source.on('frame', (m) => twin.setOperator(m)); // a replay's frames
  // a live observer: the operator's head and hand, decimated by the service (protocol 1.5)
  source.on('operator', (m) => {
    state.operator = { t: m.t, tracked: m.tracked, handedness: m.handedness, count: (state.operator?.count ?? 0) + 1 };
    twin.setOperator(m);
  });
  source.on('cue', (m) => {
    state.cue = m;
    twin.setCue(m);
    changed();
  });
  // the service is overloaded (frames shed or late: the robot may hold), or has recovered (protocol 1.7)
  source.on('load', (m) => {
    state.load = { t: m.t, overloaded: m.overloaded, message: m.message, shed: m.shed, late: m.late ?? 0, frames: m.frames, age_s: m.age_s };
    changed();
  });
  source.on('error', (m) => {
    state.errors.push(m);
    changed();
  });
}

/** One line of the controller timeline. */
export function transitionText(m) {
  const what = m.target_id ? ` ${m.target_id}` : m.candidates ? ` {${m.candidates.join(', ')}}` : '';
  return `${m.t.toFixed(2)}  ${m.phase}: ${m.previous ?? 'idle'} \u2192 ${m.state}${what}  ${m.reason}`;
}

/** The XR panel's line for an overloaded service (a `load` message, protocol 1.7): its message is long. */
export function loadLine(load) {
  const holds = load.late > 0 ? ': frames late, the robot holds' : '';
  return `the server is overloaded${holds} (${load.shed} of ${load.frames} frames shed)`;
}
