// The immersive XR mode (a Quest's browser, or any WebXR runtime): the page becomes the controller.
//
// Each XR frame: the viewer pose and the operating hand's 25 joints (XRHand) in the 'local-floor'
// space -> the table's world (placement.js) -> a protocol `frame` (xrframe.js: the WebXR -> Unity
// mirror, the palm) sent to the service; the same joints drive the interaction rules (interaction.js),
// whose `event`s and `select`s go out with the frame's time. The twin (twin.js) draws the scene, the
// robot and the intents from what the service sends, under the placed world group.
//
// Before the table is placed, the world hangs in front of the viewer and nothing is sent: the operator
// pinches (palm down, either hand, each held PLACE_HOLD_S) the two corners of the real table's near
// edge (placement.js TablePlacer). The placement holds through reconnects within one XR session; it
// is dropped, and nothing is sent until the table is placed again, when the session ends (a new
// session's local-floor origin and heading need not match the old one) and when the reference space
// fires `reset` (the user recentred, e.g. a long press of the Meta button: every pose moved with it).
// In immersive-ar, where the browser grants them, two runtime services do better (anchor.js): the
// table's height comes from a detected table plane under the corners (Room Setup on a Quest) instead
// of the fingertips, and an anchor at the table holds the placement through a recenter, and into the
// next session where the runtime keeps it.
import { frameFromXR, MIDDLE_METACARPAL, MIDDLE_PROXIMAL, XR_JOINTS } from './xrframe.js';
import { placementFromViewer, tableFromPlanes, TablePlacer, TIP_RADIUS_M, toWorld, toWorldQuaternion, withHeight } from './placement.js';
import { LOST_AFTER_S, TableAnchor } from './anchor.js';
import { Interaction, DwellProgress, Grip, palmDown } from './interaction.js';
import { rotateVector, unityToXrPosition } from './frames.js';
import { Cues } from './sounds.js';
import { TextPanel, ExecuteButton, DwellBar } from './xrpanel.js';
import { loadLine } from './bind.js';

export const PLACE_HOLD_S = 0.5;
export const TARGET_HZ = 90;
const NO_HANDS_S = 2; // no tracked hand this long: say why (hand tracking off, or controllers in hand)
const INDEX_TIP_XR = 9; // WebXR index-finger-tip
const RED = '#f87171'; // a panel line in this colour is an alert: it also floats before the eyes
const AMBER = '#ffb000';
const PANEL_AT = [0, 0.42, 0.55]; // Unity: above the far side of the table, facing the operator
const BUTTON_AT = [0.32, 0.02, -0.4]; // Unity: the ui interface's execute button, near right corner
const REPLACE_AT = [-0.32, 0.02, -0.4]; // Unity: "place the table again", near left corner
export const REPLACE_HOLD_S = 1.5; // a fingertip held on it this long (a resting hand brushes it for less)

/** The session modes this browser offers, best first: passthrough AR, then VR. */
export async function xrModes(xr = navigator.xr) {
  if (!xr) return [];
  const modes = [];
  for (const mode of ['immersive-ar', 'immersive-vr']) {
    try {
      if (await xr.isSessionSupported(mode)) modes.push(mode);
    } catch {
      // a runtime that throws for a mode does not offer it
    }
  }
  return modes;
}

export class XrMode {
  /**
   * twin: the Twin; state: window.ahead; connect(role, options): a bound AheadClient in that role;
   * options: {hand: 'right' | 'left', mode: preferred session mode or null, scale: framebuffer scale}.
   */
  constructor({ twin, state, connect, hand = 'right', mode = null, scale = 1 }) {
    this.twin = twin;
    this.state = state;
    this.connect = connect;
    this.handedness = hand === 'left' ? 'left' : 'right';
    this.preferred = mode;
    this.scale = scale; // the XR framebuffer scale (an emulated headset renders on the CPU: draw less)
    this.session = null;
    this.client = null;
    this.placement = null; // this XR session's, until a recenter (without an anchor) or the operator drops it
    this.anchor = null; // the TableAnchor of this session (immersive-ar with 'anchors')
    this.notice = null; // an amber line on the panel: what the anchor or the planes did
    this.panel = new TextPanel();
    // alerts (red: a hold, a lost hand, a stalled link, an error) also float where the operator looks
    this.alert = new TextPanel({ width: 0.34, height: 0.05, px: 768 });
    this.alert.mesh.visible = false;
    this.alert.mesh.userData = { kind: 'alert' };
    this.button = new ExecuteButton();
    this.dwellBar = new DwellBar();
    this.replaceButton = new ExecuteButton(0.025, { color: 0xffb000, emissive: 0x3a2800, kind: 'replaceButton' });
    this.replaceSince = null;
    this.handsSeen = null; // when a hand was last tracked (the no-hands message)
    this.cues = new Cues();
    this.rate = { since: null, frames: 0, hz: null }; // frames sent per second, over 1 s
    this.latency = null; // s: the robot message's age when it arrived (its t is the headset clock)
    this.interaction = new Interaction({ handedness: this.handedness }); // replaced at each welcome
    this.dwell = null;
    this.placeGrips = { left: new Grip(), right: new Grip() };
    this.placer = new TablePlacer(PLACE_HOLD_S);
    this.last = null; // the previous frame's 26 protocol joints (held through tracking loss)
    this.lastT = -1;
    // what the tests and the HUD read (window.ahead.xr)
    this.status = { active: false, mode: null, placed: false, placements: 0, placementLog: [], placing: 'first', recentred: 0, anchorKept: 0, anchored: false, restored: false, xrFrames: 0, sent: { frames: 0, dropped: 0, untracked: 0, events: [], selects: [] }, lastFrame: null, lastJointsXr: null, recent: [], hands: 0 };
  }

  /** Enter the immersive session (call from a user gesture on a headset). */
  async start() {
    this.cues.start(); // inside the Enter XR gesture: audio may start
    const modes = await xrModes();
    if (!modes.length) throw new Error('this browser offers no immersive WebXR session');
    const mode = modes.includes(this.preferred) ? this.preferred : modes[0];
    // anchors and detected planes are room-scale AR services: asked for in passthrough only
    const ar = mode === 'immersive-ar' ? ['anchors', 'plane-detection'] : [];
    const session = await navigator.xr.requestSession(mode, {
      requiredFeatures: ['local-floor'],
      optionalFeatures: ['hand-tracking', ...ar],
    });
    this.session = session;
    this.status.active = true;
    this.status.mode = mode;
    const renderer = this.twin.renderer;
    renderer.xr.setReferenceSpaceType('local-floor');
    renderer.xr.setFramebufferScaleFactor(this.scale);
    await renderer.xr.setSession(session);
    this.anchor = new TableAnchor(session, (message) => {
      this.notice = message;
    });
    this.status.anchors = this.anchor.available;
    // A recenter moves the reference space's origin and heading: the placement no longer matches the
    // real table. An anchor in the room carries it over (read back in the next frames); without one,
    // asking again is safe whatever the runtime says in event.transform (often null).
    this.refSpace = renderer.xr.getReferenceSpace();
    this.refSpace?.addEventListener('reset', () => {
      this.status.recentred += 1;
      this.last = null;
      if (this.placement && this.anchor.recentred(performance.now() / 1000)) this.status.anchorKept += 1;
      else this.unplace('the headset was recentred');
    });
    this.anchor.restore().catch((err) => {
      this.notice = String(err);
    });
    this.twin.setPassthrough(mode === 'immersive-ar');
    const world = this.twin.world;
    world.add(this.panel.mesh, this.dwellBar.group, this.replaceButton.mesh);
    this.twin.scene.add(this.alert.mesh); // in the reference space, not the table's world: it follows the head
    this.panel.mesh.position.set(...unityToXrPosition(PANEL_AT));
    this.replaceButton.mesh.position.set(...unityToXrPosition(REPLACE_AT));
    // A Quest starts at 72 Hz; 90 is offered and brings a frame every 11 ms instead of 14 (else 72).
    const rates = session.supportedFrameRates ? Array.from(session.supportedFrameRates) : [];
    if (session.updateTargetFrameRate && rates.includes(TARGET_HZ)) {
      await session.updateTargetFrameRate(TARGET_HZ).catch((err) => this.state.errors.push({ code: 'frame_rate', message: String(err) }));
    }
    const rate = Number.isFinite(session.frameRate) && session.frameRate > 0 ? session.frameRate : 72;
    this.client = this.connect('controller', { trackingHz: Math.min(120, Math.max(30, rate)), handedness: this.handedness });
    this.client.on('welcome', (m) => this._welcome(m));
    this.client.on('controller', (m) => {
      if (m.state === 'commit' && m.previous !== 'commit') this.cues.play('commit');
    });
    // robot.t is the newest frame's t plus its time in the service: now - t is the round trip
    this.client.on('robot', (m) => {
      this.latency = performance.now() / 1000 - m.t;
    });
    this.client.on('scene', (m) => this.interaction.setScene(m));
    session.addEventListener('end', () => this._ended());
    // A lost WebGL context (memory pressure, a GPU reset) leaves the session drawing nothing and the
    // runtime's frames unusable: end it, so nothing more is sent (the arm holds) and the page says why.
    this._contextLost = () => {
      this.status.contextLost = true;
      this.state.errors.push({ code: 'context_lost', message: 'the graphics context was lost: enter XR again' });
      session.end().catch(() => null); // already ending
    };
    renderer.domElement.addEventListener('webglcontextlost', this._contextLost, { once: true });
    this.twin.onFrame = (time, frame) => frame && this._frame(time, frame);
  }

  async stop() {
    if (this.session) await this.session.end();
  }

  /** Forget the table placement (why: shown to the operator); nothing is sent until it is placed again.
   *  `forget`: the operator asked, so the anchor's persistent handle goes too. */
  unplace(why, { forget = false } = {}) {
    this.anchor?.drop({ forget });
    this.status.anchored = false;
    this.status.restored = false;
    this.placement = null;
    this.replaceSince = null;
    this.status.placed = false;
    this.status.placement = null;
    this.placer.reset(why);
    this.last = null;
  }

  _ended() {
    this.twin.renderer.domElement.removeEventListener('webglcontextlost', this._contextLost);
    this.unplace('this is a new XR session');
    this.twin.onFrame = null;
    this.twin.setPlacement(null);
    this.twin.setPassthrough(false);
    this.twin.world.remove(this.panel.mesh, this.dwellBar.group, this.button.mesh, this.replaceButton.mesh);
    this.twin.scene.remove(this.alert.mesh);
    this.session = null;
    this.anchor = null;
    this.status.active = false;
    this.connect('observer', {});
  }

  _welcome(m) {
    const collect = m.mode === 'collect';
    this.interaction = new Interaction({ interfaceName: m.interface ?? null, collect, handedness: this.handedness });
    if (this.state.sceneMsg) this.interaction.setScene(this.state.sceneMsg);
    this.dwell = m.interface === 'dwell' && m.dwell ? new DwellProgress(m.dwell) : null;
    this.twin.world.remove(this.button.mesh);
    if (m.interface === 'ui') {
      this.button.mesh.position.set(...unityToXrPosition(BUTTON_AT));
      this.twin.world.add(this.button.mesh);
      this.interaction.executeButton = { position: BUTTON_AT, radius: this.button.radius };
    }
    this.last = null;
  }

  /** The operating hand's (and the other hand's) 25 joint positions in the reference space, or null,
   *  and each hand's fingertip radius (thumb and index tips; WebXR joint poses carry it). */
  _hands(frame, ref) {
    const out = { hand: null, other: null, count: 0, radius: {} };
    for (const source of this.session.inputSources) {
      if (!source.hand) continue;
      out.count += 1;
      const joints = [];
      const radii = [];
      let any = false;
      for (const space of source.hand.values()) {
        const pose = frame.getJointPose(space, ref);
        const p = pose ? [pose.transform.position.x, pose.transform.position.y, pose.transform.position.z] : null;
        any ||= p !== null;
        joints.push(p);
        radii.push(pose && Number.isFinite(pose.radius) ? pose.radius : null);
      }
      if (!any || joints.length !== XR_JOINTS) continue;
      const tips = [radii[4], radii[9]].filter((r) => r !== null && r > 0 && r < 0.03);
      out.radius[source.handedness] = tips.length ? tips.reduce((a, b) => a + b, 0) / tips.length : TIP_RADIUS_M;
      if (source.handedness === this.handedness) out.hand = joints;
      else out.other = joints;
    }
    return out;
  }

  _frame(time, frame) {
    const ref = this.twin.renderer.xr.getReferenceSpace();
    const pose = ref && frame.getViewerPose(ref);
    if (!pose) return; // the headset lost its own tracking: no frame to send
    this.status.xrFrames += 1;
    const p = pose.transform.position;
    const o = pose.transform.orientation;
    const viewer = { position: [p.x, p.y, p.z], orientation: [o.x, o.y, o.z, o.w] };
    const hands = this._hands(frame, ref);
    this.status.hands = hands.count;
    this.status.lastJointsXr = hands.hand;
    this.status.viewer = viewer;
    this.viewer = viewer;
    // the poses are predicted for the display time: that is the time they describe
    const t = (Number.isFinite(frame.predictedDisplayTime) ? frame.predictedDisplayTime : time) / 1000;
    this._noHands(t, hands);
    if (!this._anchored(t, frame, ref)) return;
    if (!this.placement) {
      this._place(t, viewer, hands, frame, ref);
      return;
    }
    const world = (joints) => joints && joints.map((q) => (q === null ? null : toWorld(this.placement, q)));
    const worldViewer = { position: toWorld(this.placement, viewer.position), orientation: toWorldQuaternion(this.placement, viewer.orientation) };
    const [hand, otherHand] = [world(hands.hand), world(hands.other)];
    if (this._replaceHeld(t, [hand, otherHand])) {
      this.unplace('you asked for it', { forget: true });
      return;
    }
    const msg = frameFromXR(t, hand, worldViewer, this.last);
    this.last = msg.joints;
    this.twin.setHand(msg);
    this.status.lastFrame = msg;
    if (this.client?.state !== 'session' || t <= this.lastT) {
      this._show();
      return;
    }
    this.lastT = t;
    if (this.client.send(msg)) {
      this.status.sent.frames += 1;
      const r = this.rate;
      r.since ??= t;
      r.frames += 1;
      if (t - r.since >= 1) {
        r.hz = r.frames / (t - r.since);
        r.since = t;
        r.frames = 0;
      }
    }
    this.status.sent.dropped = this.client.droppedFrames; // behind a stalled link (protocol.js)
    // the raw XR middle metacarpal and proximal of the last frames sent: the tests recompute the palm
    const raw = hands.hand;
    this.status.recent.push({ t, placement: this.status.placements, metacarpal: raw?.[MIDDLE_METACARPAL] ?? null, proximal: raw?.[MIDDLE_PROXIMAL] ?? null });
    if (this.status.recent.length > 600) this.status.recent.shift();
    if (!msg.tracked) this.status.sent.untracked += 1;
    const other = otherHand ? frameFromXR(t, otherHand, worldViewer) : null;
    const seen = { hand: msg.joint_tracked ?? null, other: other?.joint_tracked ?? null };
    const step = this.interaction.step(msg.tracked ? msg.joints : null, other?.tracked ? other.joints : null, this.state.cue, msg.head.position, seen);
    this.status.systemPinches = this.interaction.systemPinches;
    this.status.cues = this.cues.played;
    this.status.rateHz = this.rate.hz;
    this.status.latency = this.latency;
    for (const e of step.events) this._send({ type: 'event', t, ...e }, this.status.sent.events);
    for (const s of step.selects) this._send({ type: 'select', t, ...s }, this.status.sent.selects);
    if (step.carried) this.twin.moveObject(step.carried.id, step.carried.position);
    if (this.dwell) {
      const d = this.dwell.step(t, msg.tracked ? msg.joints : null, this.interaction.objects);
      const at = d.id ? unityToXrPosition(this.interaction.objects.get(d.id).position) : null;
      this.dwellBar.show(this.interaction.phase === 'object' ? at : null, d.progress);
    }
    this._show();
  }

  /** The anchor's say on the placement this frame: it follows the anchor while that is tracked, is
   *  restored from it (an earlier session's), and after a recenter waits up to LOST_AFTER_S for it.
   *  False: send nothing this frame. */
  _anchored(t, frame, ref) {
    const anchor = this.anchor;
    if (!anchor?.anchor) return true;
    const held = anchor.placement(frame, ref);
    if (held) {
      if (!this.placement) {
        this._placed(held, { restored: true });
        this.notice = 'the table was restored from the last session: touch the amber button if it is off';
      }
      this.placement = { ...this.placement, ...held };
      this.twin.setPlacement(this.placement);
      this.status.placement = this.placement;
      this.status.anchored = true;
      anchor.waitingSince = null;
      return true;
    }
    if (anchor.waitingSince === null) return true; // not seen this frame: the last placement holds
    if (t - anchor.waitingSince > LOST_AFTER_S) {
      this.unplace('the headset was recentred and the table anchor was not found');
      return true;
    }
    this.panel.show([['recentred: finding the table anchor...', AMBER]]);
    return false;
  }

  /** Detected planes in the reference space (WebXR plane-detection), for tableFromPlanes. */
  _planes(frame, ref) {
    const out = [];
    for (const plane of frame.detectedPlanes ?? []) {
      const pose = frame.getPose(plane.planeSpace, ref);
      if (!pose) continue;
      const p = pose.transform.position;
      const o = pose.transform.orientation;
      out.push({ position: [p.x, p.y, p.z], orientation: [o.x, o.y, o.z, o.w], polygon: plane.polygon.map((v) => [v.x, v.y, v.z]), label: plane.semanticLabel ?? null });
    }
    return out;
  }

  /** A new placement: shown, counted, logged. */
  _placed(placement, record) {
    this.placement = placement;
    this.twin.setPlacement(placement);
    this.status.placed = true;
    this.status.placements += 1;
    this.status.placement = placement;
    this.status.restored = Boolean(record.restored);
    this.status.placementLog.push({ ...placement, ...record });
    // the placing pinch must open before it can grasp anything
    this.interaction.grip.pinch = true;
    this.placer.reason = null;
  }

  /** Why no hand is tracked, once it has lasted NO_HANDS_S: controllers in use, or hand tracking off. */
  _noHands(t, hands) {
    if (hands.hand || hands.other) {
      this.handsSeen = t;
      this.status.noHands = null;
      return;
    }
    this.handsSeen ??= t;
    if (t - this.handsSeen < NO_HANDS_S) return;
    const controllers = Array.from(this.session.inputSources).filter((s) => !s.hand && s.gripSpace).length;
    this.status.noHands = controllers
      ? 'controllers in use: put them down and show your hands (AHEAD reads hands, not controllers)'
      : 'no hands: turn on hand tracking (Settings > Movement tracking > Hand and body tracking)';
  }

  /** An index fingertip (either hand, twin world frame) held on the re-place button REPLACE_HOLD_S. */
  _replaceHeld(t, hands) {
    const at = unityToXrPosition(REPLACE_AT);
    const r = this.replaceButton.radius + 0.015;
    const touching = hands.some((h) => h?.[INDEX_TIP_XR] && Math.hypot(...[0, 1, 2].map((k) => h[INDEX_TIP_XR][k] - at[k])) < r);
    if (!touching) {
      this.replaceSince = null;
      return false;
    }
    this.replaceSince ??= t;
    return t - this.replaceSince >= REPLACE_HOLD_S;
  }

  _send(msg, log) {
    if (!this.client.send(msg)) return;
    log.push(msg);
    if (msg.type === 'event' && (msg.kind === 'grasp' || msg.kind === 'release')) this.cues.play(msg.kind);
    if (msg.type === 'select' && msg.action === 'execute') this.cues.play(msg.target === 'object' ? 'grasp' : 'release');
  }

  /** Table placement: the world follows the viewer until two held pinches mark the near edge. */
  _place(t, viewer, hands, frame, ref) {
    this.twin.setPlacement(placementFromViewer(viewer));
    // either hand may place; the grip rules read protocol joints, and for a pinch only distances matter
    let pinch = null;
    for (const [side, raw] of [[this.handedness, hands.hand], [this.interaction.otherHandedness, hands.other]]) {
      const grip = this.placeGrips[side];
      const f = raw && raw[4] && raw[9] ? frameFromXR(t, raw, viewer) : null;
      const joints = f?.tracked ? f.joints : null;
      grip.update(joints, f?.joint_tracked ?? null);
      // palm down, on the table: a pinch with the palm up or facing the headset is the system's
      if (!pinch && grip.pinch && joints && palmDown(joints, side)) pinch = { raw, radius: hands.radius?.[side] };
    }
    const point = pinch ? [0, 1, 2].map((k) => (pinch.raw[4][k] + pinch.raw[9][k]) / 2) : null; // thumb and index tips
    const step = this.placer.step({ t, pinch: Boolean(pinch), point, radius: pinch?.radius ?? TIP_RADIUS_M, viewer });
    this.status.placing = step.stage;
    if (step.placement) {
      const [a, b] = step.corners.map((c) => c.point);
      const planes = this._planes(frame, ref);
      this.status.planesSeen = planes.length;
      const table = tableFromPlanes(a, b, planes);
      const placement = table ? withHeight(step.placement, table.height) : step.placement;
      this._placed(placement, { corners: step.corners, height: table ? `plane${table.label ? ` (${table.label})` : ''}` : 'fingertips' });
      this.notice = table ? 'table height from the detected table surface' : null;
      this.anchor?.create(frame, ref, placement);
      return;
    }
    const lines = [['Place the table', AMBER]];
    if (this.placer.reason) lines.push([`Again: ${this.placer.reason}.`, AMBER]);
    if (this.placer.error) lines.push([this.placer.error, RED]);
    lines.push([step.message]);
    const seen = hands.hand || hands.other;
    lines.push([seen ? (step.holding ? 'Hold...' : 'Hand tracked.') : this.status.noHands ?? 'Show your hand to the headset.', seen ? '#4ade80' : RED]);
    this.panel.show(lines);
    this._alert(lines);
  }

  _show() {
    const s = this.state;
    const lines = [];
    const conn = this.client?.state ?? 'idle';
    if (this.client?.finalReason) lines.push([this.client.finalReason.slice(0, 90), RED]);
    this.status.buffered = this.client?.ws?.bufferedAmount ?? 0;
    if (this.client?.stalled) lines.push(['the link is stalled: frames are dropped, the robot holds', RED]);
    if (s.load?.overloaded) lines.push([loadLine(s.load), RED]);
    lines.push([conn === 'session' ? `AHEAD: connected (${s.welcome?.interface ?? 'no robot'})` : `AHEAD: ${conn}`, conn === 'session' ? '#4ade80' : RED]);
    if (s.cue) lines.push([`${s.cue.state}: ${s.cue.message}`, { idle: RED, recording: '#4ade80', confirm: AMBER }[s.cue.state]]);
    const i = s.intents;
    if (i.top1) lines.push([`predicted ${i.phase}: ${i.top1} ${(100 * i.prob).toFixed(0)}%`, '#9bd4ff']);
    const c = s.controller[s.controller.length - 1];
    if (c) lines.push([`robot: ${c.phase} ${c.state}${c.target_id ? ` ${c.target_id}` : ''}${c.state === 'hold' ? ` (${c.reason})` : ''}`.slice(0, 90), c.state === 'hold' ? AMBER : undefined]);
    const link = [];
    if (this.rate.hz) link.push(`${this.rate.hz.toFixed(0)} Hz`);
    if (this.latency !== null && this.latency > -1 && this.latency < 10) link.push(`robot ${(1000 * this.latency).toFixed(0)} ms`);
    if (this.status.sent.dropped) link.push(`${this.status.sent.dropped} frames dropped`);
    if (link.length) lines.push([link.join(', '), '#9aa3b2']);
    if (this.status.noHands) lines.push([this.status.noHands, RED]);
    else if (this.last && this.status.lastFrame && !this.status.lastFrame.tracked) lines.push(['hand not tracked: the robot holds', RED]);
    if (this.interaction.interfaceName === 'ui') {
      const sel = this.interaction.selected;
      lines.push([`touch ${this.interaction.uiHeld ? 'a slot' : 'an object'}, then the blue button` + (sel.object || sel.slot ? ` (selected ${sel.object || sel.slot})` : '')]);
    }
    const e = s.errors[s.errors.length - 1];
    if (e) lines.push([`${e.code}: ${e.message}`.slice(0, 90), RED]);
    if (this.notice) lines.push([this.notice.slice(0, 90), AMBER]);
    if (this.replaceSince !== null) lines.push(['keep touching the amber button to place the table again', AMBER]);
    this.panel.show(lines);
    this._alert(lines);
  }

  /** The most urgent red line of the panel, 0.55 m ahead of the eyes and a little below the gaze. */
  _alert(lines) {
    const red = lines.find(([, colour]) => colour === RED);
    this.status.alert = red ? red[0] : null;
    this.alert.mesh.visible = Boolean(red) && Boolean(this.viewer);
    if (!red || !this.viewer) return;
    this.alert.show([red]);
    const { position, orientation } = this.viewer;
    const ahead = rotateVector(orientation, [0, -0.12, -0.55]);
    this.alert.mesh.position.set(...[0, 1, 2].map((k) => position[k] + ahead[k]));
    this.alert.mesh.quaternion.set(...orientation);
  }
}
