"""Render docs/protocol.md and docs/protocol.schema.json from the pydantic models.

The prose around the tables is here too, so that code and document change in one commit; a test
checks that the committed files match what this module writes.
"""

from __future__ import annotations

import json
import textwrap
from pathlib import Path
from typing import Any

from pydantic import BaseModel, TypeAdapter

from ahead.core import frames
from ahead.core.hand import EDGES21, JOINTS21, OPENXR_JOINTS
from ahead.protocol.messages import (
    MAX_ABS_POSITION_M,
    PROTOCOL_VERSION,
    ClientMessage,
    ControllerMsg,
    Cue,
    DwellSpec,
    Error,
    Event,
    Frame,
    Gripper,
    Hello,
    Intent,
    LoadMsg,
    OperatorMsg,
    PerceptionStatus,
    Pose,
    RobotMsg,
    SceneMsg,
    SceneObject,
    SceneSlot,
    Select,
    ServerMessage,
    Welcome,
    WindowSpec,
)
from ahead.protocol.session import CLOCK_REBASE_FRAMES

ERROR_CODES: dict[str, str] = {
    "bad_json": "the text is not JSON",
    "not_object": "the JSON is not an object",
    "missing_type": "the object has no `type`",
    "unknown_type": "`type` is not one of the client messages",
    "invalid_field": "a field is missing, misspelt, of the wrong type or out of range (NaN, inf, "
    f"|position| > {MAX_ABS_POSITION_M:g} m, not 26 joints, non-unit quaternion...)",
    "too_large": "the message is longer than `max_message_bytes` UTF-8 bytes (see `welcome`)",
    "binary_message": "a binary WebSocket message; send JSON as a text frame (the message is dropped)",
    "rate_limited": "more messages per second than `max_rate_hz` (see `welcome`)",
    "hello_required": "a message other than `hello` arrived before the hello",
    "duplicate_hello": "a second `hello` on the same connection",
    "unsupported_version": "**fatal** - the client's protocol major version is not the server's",
    "auth_failed": "**fatal** - the server needs an `auth_token` and this one is missing or wrong",
    "controller_busy": "**fatal** - another client already controls the robot; connect as `observer`",
    "observers_full": "**fatal** - the server's observer limit is reached",
    "observer_read_only": "an observer sent a frame, event or select",
    "hello_timeout": "**fatal** - no hello accepted within 10 s of connecting (`server.hello_timeout_s`), "
    "whatever else arrived meanwhile",
    "timestamp_backwards": "a `frame` (or `event`/`select`) is older than the previous one of its kind",
    "timestamp_jump": "a `frame`'s `t` is more than `server.max_clock_jump_s` (5 s) ahead of the previous "
    "frame; it is dropped and the session stays on its clock, unless "
    f"{CLOCK_REBASE_FRAMES} consecutive frames agree on the new clock (then the session follows it). "
    "An `event` or `select` that far ahead of the newest frame is dropped the same way",
    "unknown_object": "an `object_id` or `id` that the scene does not contain",
    "unknown_slot": "a `slot_id` or `id` that the scene does not contain",
    "internal_error": "**fatal** - a server stage failed on this session (a bug, logged with its "
    "traceback); the robot holds and the session ends; reconnect to start a new one",
    "invalid_event": "an event that contradicts the state (grasp while holding, release of another object, "
    "a trial_* event out of turn or outside data collection)",
}


def _examples() -> list[BaseModel]:
    head = Pose(position=(0.0, 0.45, -0.65), rotation=(0.0, 0.0, 0.0, 1.0))
    joints = [(0.12, 0.12, -0.42)] * 26
    return [
        Hello(protocol=PROTOCOL_VERSION, client="my-quest-app 0.3", tracking_hz=60, operator="alice"),
        Frame(t=1234.5678, joints=joints, head=head),
        Event(t=1235.9, kind="grasp", object_id="red_box"),
        Event(t=1237.2, kind="slot_entry", slot_id="slot_3"),
        Select(t=1236.0, target="object", id="red_box", action="select"),
        Welcome(
            protocol=PROTOCOL_VERSION,
            server="ahead 0.1.0",
            session_id="3f9c0a1b2c4d",
            role="controller",
            window=WindowSpec(frames=30, seconds=0.5),
            intent="nearest",
            robot=None,
            max_message_bytes=65536,
            max_rate_hz=400.0,
            interface="headset",
        ),
        SceneMsg(
            objects=[
                SceneObject(
                    id="red_box", position=(-0.3, 0.04, -0.1), rotation=(0, 0, 0, 1), size=(0.05, 0.08, 0.05)
                )
            ],
            slots=[SceneSlot(id="slot_3", centre=(0.0, 0.2, 0.375), radius=0.15)],
        ),
        SceneMsg(  # perception: the camera fails, so no object is tracked, and the clients are told why
            objects=[
                SceneObject(
                    id="red_box",
                    position=(-0.3, 0.04, -0.1),
                    rotation=(0, 0, 0, 1),
                    size=(0.05, 0.08, 0.05),
                    tracked=False,
                )
            ],
            slots=[SceneSlot(id="slot_3", centre=(0.0, 0.2, 0.375), radius=0.15)],
            perception=PerceptionStatus(
                ok=False,
                reason="frames are 640x480 but calib/camera.json is calibrated for 1280x720 (another "
                "aspect ratio): set the camera to 1280x720, or calibrate 640x480 with `ahead calibrate "
                "camera`",
                failures=3,
            ),
        ),
        Cue(
            state="idle",
            scene_index=3,
            trial_index=1,
            trials_done=16,
            trials_total=200,
            object_id="obj_4",
            slot_id="slot_2",
            message="pinch with the left hand to start, then move the red object to the red slot",
        ),
        Event(t=1240.0, kind="trial_start"),
        Intent(
            t=1234.5678,
            phase="object",
            ready=True,
            candidates=["red_box", "blue_box"],
            probs=[0.83, 0.17],
            top1="red_box",
            plugin="nearest",
        ),
        Intent(
            t=1234.0,
            phase="object",
            ready=False,
            hold_reason="warming_up",
            candidates=["red_box", "blue_box"],
            probs=[],
            top1=None,
            plugin="nearest",
        ),
        ControllerMsg(
            t=1235.1,
            phase="object",
            state="preview",
            previous="idle",
            target_id=None,
            target=(-0.25, 0.3, -0.05),
            candidates=["red_box", "blue_box"],
            reason="palm 0.12 m from red_box (d_top3 0.125 m)",
        ),
        RobotMsg(
            t=1235.25,
            joints=(0.0, -1.57, 1.57, -1.57, -1.57, 0.0),
            tcp=Pose(position=(-0.25, 0.3, -0.05), rotation=(1, 0, 0, 0)),
            gripper=Gripper(width_m=0.085, holding=False),
            state="hover",
            holding_id=None,
        ),
        LoadMsg(
            t=1236.4,
            overloaded=True,
            frames=96,
            shed=71,
            age_s=0.012,
            message="the service is overloaded: 71 of the last 96 frames shed (the newest is handled "
            "first). Check the Wi-Fi (5 GHz, near the router) and the server's CPU",
        ),
        Error(
            code="invalid_field",
            message="joints: List should have at least 26 items after validation, not 25",
            field="joints",
            seq=17,
        ),
    ]


def _type_str(prop: dict[str, Any], defs: dict[str, Any]) -> str:
    if "$ref" in prop:
        return f"[{prop['$ref'].split('/')[-1]}](#{prop['$ref'].split('/')[-1].lower()})"
    if "anyOf" in prop:
        return " or ".join(_type_str(p, defs) for p in prop["anyOf"])
    if "const" in prop:
        return f'`"{prop["const"]}"`'
    if "enum" in prop:
        return " \\| ".join(f'`"{v}"`' for v in prop["enum"])
    kind = prop.get("type", "any")
    if kind == "array":
        if "prefixItems" in prop:
            inner = ", ".join(_type_str(p, defs) for p in prop["prefixItems"])
            return f"[{inner}]"
        n = ""
        if prop.get("minItems") is not None and prop.get("minItems") == prop.get("maxItems"):
            n = f"{prop['minItems']} x "
        return f"array of {n}{_type_str(prop.get('items', {}), defs)}"
    bounds = []
    for key, sym in (
        ("minimum", ">="),
        ("exclusiveMinimum", ">"),
        ("maximum", "<="),
        ("exclusiveMaximum", "<"),
    ):
        if key in prop:
            bounds.append(f"{sym} {prop[key]:g}")
    if "pattern" in prop:
        bounds.append(f"matching `{prop['pattern']}`")
    if "maxLength" in prop:
        bounds.append(f"<= {prop['maxLength']} chars")
    return str(kind) + (f" ({', '.join(bounds)})" if bounds else "")


def _table(model: type[BaseModel]) -> str:
    schema = model.model_json_schema(mode="serialization")
    defs = schema.get("$defs", {})
    required = set(model.model_json_schema(mode="validation").get("required", []))
    rows = ["| field | type | required | description |", "|---|---|---|---|"]
    for name, prop in schema["properties"].items():
        info = model.model_fields[name]
        desc = info.description or ""
        if not info.is_required() and info.default is not None and name != "type":
            desc += f" (default `{json.dumps(info.default)}`)"
        req = "yes" if name in required or name == "type" else "no"
        rows.append(f"| `{name}` | {_type_str(prop, defs)} | {req} | {desc.strip()} |")
    return "\n".join(rows)


def _section(model: type[BaseModel], examples: list[BaseModel], title: str | None = None) -> str:
    name = title or model.__name__
    parts = [f"### {name}", "", (model.__doc__ or "").strip(), "", _table(model), ""]
    for ex in (e for e in examples if type(e) is model):
        parts += [
            "```json",
            ex.model_dump_json(exclude_none=isinstance(ex, (Hello, Frame, Event, Select))),
            "```",
            "",
        ]
    return "\n".join(parts)


def render_markdown() -> str:
    ex = _examples()
    joint_rows = "\n".join(
        f"| {i} | `{n}` | {JOINTS21.index(i) if i in JOINTS21 else 'dropped'} |"
        for i, n in enumerate(OPENXR_JOINTS)
    )
    edges = ", ".join(f"{a}-{b}" for a, b in EDGES21)
    error_rows = "\n".join(f"| `{c}` | {d} |" for c, d in ERROR_CODES.items())
    return f"""<!-- Generated by `ahead protocol-docs` from ahead/protocol/messages.py; do not edit. -->
# AHEAD headset protocol {PROTOCOL_VERSION}

This document is enough to write a client (a Unity app on a Quest 3, a WebXR page, a simulator) for the
AHEAD server. The JSON Schema of every message is in [protocol.schema.json](protocol.schema.json).

## Transport

- One WebSocket connection per client: `ws://HOST:8765` by default, `wss://` when the server has a TLS
  certificate (a Quest's browser needs `wss://` for WebXR). The server binds 127.0.0.1 unless configured.
- Every message is a UTF-8 JSON object in one text frame, with a `type` field naming it. A binary
  frame is answered with a `binary_message` error and dropped. `max_message_bytes` counts UTF-8 bytes.
- Until its `hello` is accepted a connection is *pending*. The server keeps at most
  `server.max_pending` (64) pending connections in all and `server.max_pending_per_address` (16) from
  one address. A new connection is never refused for them: over the per-address cap it evicts the
  oldest pending connection from its own address, over the total cap the oldest one of the address
  with the most; the evicted connection is closed with WebSocket code 1013 (try again later). So
  connections that never send `hello` cannot lock a headset out: its connection gets in at once, as
  long as it sends `hello` as soon as it is open. An address that keeps opening connections only
  evicts its own: to push out a headset's connection before its hello, it would have to open 16 more
  from the headset's own address within that round trip (milliseconds), every time. A pending
  connection is closed `server.hello_timeout_s` (10 s) after it opened, whatever it sent meanwhile.
- A message may come in fragments (continuation frames), but once its first frame is in, the rest
  must follow within `server.fragment_timeout_s` (5 s; checked four times per timeout), in at most
  4096 frames, or the server closes the connection with code 1008 (1009 for too many frames); a
  controller's session then ends as on a disconnect. Silence between messages is never timed: an
  observer may send nothing for hours.
- A pending connection or an observer that sends something refused waits before its next message is
  read: 0.05 s after the first refusal, doubling up to 1 s. The controller's messages are never
  delayed: a flood on other connections does not slow its frames. While such a connection waits, the
  server stops reading its socket once more than 16 of its messages are queued, and its keepalive
  pongs then wait behind them: an observer that keeps sending refused messages faster than about one
  a second is closed by the keepalive, with code 1011 "keepalive ping timeout", 20 to 40 s after it
  began (a ping every 20 s, 20 s to answer). This is intended: an observer only receives. One that
  sent a few refused messages (16 or fewer at a time) is only slowed, and stays connected.
- The server never waits for a client to read. A message to a connection that still holds more than
  `server.max_send_buffer_bytes` (256 KiB) that the kernel has not taken (the socket's own buffer
  comes on top) is dropped, not queued, and counted (the service's `sends_dropped` for the
  controller, `observer_sends_dropped` for the others). The pipeline and the robot go on as if it had
  been sent: a headset that stops reading slows neither its own frames nor the arm nor the staleness
  hold. A client that falls that far behind misses messages: `intent` and `robot` come again with
  the next frame or period, but a `controller` transition may be lost (the next `robot` message's
  `state` tells what the arm does).
- Per-message compression is off (it costs latency on every frame).

## Session flow

1. The client connects and sends `hello` within 10 s. Nothing else is accepted before it, and nothing
   else extends that deadline.
2. The server answers `welcome` (protocol version, session id, role, window, limits) and `scene`.
3. A **controller** streams `frame` messages at its tracking rate (30-120 Hz; 60 Hz nominal) and sends
   `event` (grasp, release, slot_entry) and `select` messages as they happen. For every frame the server
   handles it sends one `intent`; when frames back up, only the newest is handled (see "Load" below).
   With a robot configured, `controller` and `robot` messages follow as they occur.
   The `intent`'s `t` is the answered frame's, so a client sees a stalled link (or a busy server) in
   it whatever its socket buffers hold: the browser client writes only a probe frame every 0.25 s
   while its newest frame is over 0.5 s ahead of the newest answer (docs/client.md "A stalled link").
4. An **observer** (a second headset, a dashboard) receives everything the controller receives and may
   not send frames, events or selections. There is at most one controller per server.
5. Either side closes the connection to end the session. The server records every controller session.

## Versions

`hello.protocol` is `"MAJOR.MINOR"`. The server speaks `{PROTOCOL_VERSION}`. A different major version is
refused with a fatal `unsupported_version` error. A newer minor version of the same major is accepted;
minor versions only add optional fields and new server messages (1.5: `operator`, to observers only;
1.6: `scene.perception`, the camera's state; 1.7: `hello.realtime`, `welcome.shed_frames` and `load`),
and the server's `welcome.protocol` tells which it speaks. A client ignores a message type it does not
know.

## Load: fresh frames first

A live controller (one whose hello leaves `realtime` out) is served its newest hand first:

- **Shedding.** When frames back up in the connection (a stalled server, a slow stage, a burst after a
  Wi-Fi drop), the server reads everything already queued and runs the pipeline on the newest frame
  only. A frame is *shed* when another frame arrived behind it before the server got to it, with no
  `event` or `select` between them. Events and selects are never shed and keep their order with the
  frames: the newest frame before an event is handled before the event. A shed frame gets no
  `intent`; it is still recorded as received, marked as shed (docs/data.md). So after a stall of any
  length the next answer is for a fresh hand, not for the first of the queued ones (after a backlog
  longer than `window.max_gap_s`, 0.3 s, that answer is not ready, `hold_reason: "gap"`, until the
  window has refilled: shed frames reach no stage of the model). Shedding is by
  arrival, not by headset time: a replay, which must give the same intents at any speed, sends
  `hello.realtime: false` (then every frame is answered) and leaves out the frames the recorded session
  shed (`ahead replay` does). `server.shed_frames: false` turns shedding off for every session;
  `welcome.shed_frames` says whether this session sheds. A backlog arrives at once, but the rate limit
  lets a connection send `max_rate_hz` x `server.rate_burst_s` (400 x 5 = 2000) messages in a burst,
  so the frames of a stall or a Wi-Fi drop of up to 20 s at 90 Hz are shed, not refused as
  `rate_limited`.
- **Late frames hold the arm.** A frame's age is estimated from its arrival: its lag (the server's clock
  at arrival minus the frame's `t`) above the least lag of the session so far (the clock offset and
  the fastest trip; it may creep up by 100 ppm for clock drift), plus the time since it arrived. A
  frame older than `controller.hold_after_s` (0.1 s) when it is handled still gets its `intent`, but
  the robot holds (a `controller` `hold` whose reason says how late) until a fresh frame resumes it.
  The server never compares the clocks themselves, only lag with lag. With `hello.realtime: false`
  no frame is judged by its age.
- **Overload.** The session is *overloaded* while, over the last `server.overload_window_s` (1 s) of
  frames, at least `server.overload_shed_share` (25 %) of at least 10 frames were shed, or a frame was
  late as above. The controller and the observers then get a `load` message with `overloaded: true`
  and a `message` to show the operator; once the window holds no late frame and under half that share
  of shed ones, a `load` with `overloaded: false` says it recovered.

## Units and frames

- SI units: metres, seconds, radians. Quaternions are `[x, y, z, w]` and must be unit length (norms
  within 10% of 1 are renormalised; others are refused).
- Time `t` is the headset's own monotonic clock in seconds (e.g. Unity's `Time.realtimeSinceStartupAsDouble`).
  The server never compares it with its own clock, only frame with frame: it must not go backwards,
  and a frame more than 5 s (`server.max_clock_jump_s`) ahead of the previous one is refused
  (`timestamp_jump`) until {CLOCK_REBASE_FRAMES} consecutive frames confirm the new clock. Events and
  selects are stamped on the same clock: one more than 5 s ahead of the newest frame is refused too.
- Positions and orientations are in the **headset world frame**, Unity's convention: left-handed,
  x right, y up, z forward, metres; the operator stands at the near edge of the table facing +z, the
  table top is y = 0. Head-forward is the head rotation applied to +z.
- The robot base frame is right-handed with z up. Robot plugins map world to base with the configured
  calibration (`calibration.translation`, `calibration.rotation` in the server config), and the
  `robot` and `controller` messages come back in the headset world frame:

{_rst_to_md(frames.__doc__ or "")}

## Hand joints

`frame.joints` holds the 26 OpenXR (`XR_EXT_hand_tracking`) joints of the right hand, in this order
(Meta's `XRHand_*` / `OVRSkeleton` use the same). WebXR's 25 joints are this order without the palm:
WebXR index i is OpenXR index i+1, and the palm is sent by its OpenXR definition, the centre of the
middle finger's metacarpal: the midpoint of WebXR's `middle-finger-metacarpal` and
`middle-finger-phalanx-proximal` joints (the models were trained on that palm; the wrist-knuckle
midpoint is 1-2 cm off, toward the wrist). The intent model uses the 21 joints without metacarpals
(third column), with the graph edges (model indices) {edges}. A left-handed operator sends its left
hand with `hello.handedness = "left"`; the server mirrors it into the right-hand convention.

| OpenXR index | joint | model index |
|---|---|---|
{joint_rows}

## Client to server

{_section(Hello, ex)}
{_section(Frame, ex)}
{_section(Pose, ex)}
{_section(Event, ex)}
`grasp` and `release` carry the `object_id` that the grasp callback (Meta's TouchHandGrab) reports;
the id is the scene's object id. `slot_entry` fires when the held object enters a slot's sphere.
After `grasp`, intents switch from objects to slots; after `release`, back to objects.

{_section(Select, ex)}
`select` drives the UI interface (`interface: {{type: ui}}`, the paper's UI baseline): `select` picks the
target the robot goes to, `execute` on the selected object grasps it (as a `grasp` event would) and
`execute` on the selected slot places it (as a `release` would). Other interfaces ignore selections.

## Server to client

{_section(Welcome, ex)}
{_section(WindowSpec, ex)}
{_section(DwellSpec, ex)}
{_section(SceneMsg, ex, "Scene")}
{_section(SceneObject, ex)}
{_section(SceneSlot, ex)}
{_section(PerceptionStatus, ex)}
{_section(Cue, ex)}
{_section(Intent, ex)}
{_section(ControllerMsg, ex, "Controller")}
{_section(RobotMsg, ex, "Robot")}
{_section(Gripper, ex)}
{_section(OperatorMsg, ex, "Operator")}
{_section(LoadMsg, ex, "Load")}
{_section(Error, ex)}
## Data collection (`ahead collect`)

A server started with `ahead collect` records a dataset (paper III-B.2) instead of driving a robot.
Its `welcome` has `mode: "collect"`, and after the `scene` it sends a `cue`. A headset app for it:

1. shows the cued target object (a red sphere above it; other objects grey spheres) and the cued slot
   (red; other slots cyan), and the cue's `message`;
2. on a left-hand pinch with the palm down while `idle`, sends `event` `trial_start` (the cue turns
   `recording`: turn the target sphere green). Never on a pinch with the palm facing the headset: on a
   Quest that is the system's gesture (the left hand's leaves the immersive session, the right hand's
   opens the menu), so the app would act on it as the headset does;
3. streams frames as always, and the right hand's `grasp`, `slot_entry` (turn the slot green) and
   `release` events; the `release` ends the recording and the cue turns `confirm` (orange);
4. on a left-hand palm-down pinch while `confirm`, sends `trial_redo` (the same trial again); on a
   left-hand grasp (a fist), `trial_advance` (the next trial; a new `scene` message arrives when the
   scene changes);
5. stops when the cue is `done`.

A `trial_redo` while `recording` abandons the take. `trial_*` events sent to a server that is not
collecting are refused with `invalid_event`.

## Errors

A message that breaks the protocol is answered with an `error` and dropped; the connection stays open
unless the error is fatal, in which case the server closes it with WebSocket code 1008 and the error
code as the reason. `field` is a dotted path into the refused message (`joints.25.1` is the y of the
26th joint; `$` is the whole message), and `seq` echoes the refused message's `seq`, if it had one.

| code | meaning |
|---|---|
{error_rows}
"""


def _rst_to_md(text: str) -> str:
    """The module docstring of ahead.core.frames, minus its title line, as markdown."""
    body = textwrap.dedent("\n".join(text.strip("\n").splitlines()[1:])).strip("\n")
    return body.replace("::\n", ":\n").replace("``", "`")


def render_schema() -> str:
    client = TypeAdapter(ClientMessage).json_schema(mode="validation")
    server = TypeAdapter(ServerMessage).json_schema(mode="serialization")
    defs = {**client.pop("$defs", {}), **server.pop("$defs", {})}
    schema = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": f"AHEAD headset protocol {PROTOCOL_VERSION}",
        "description": "Each WebSocket text frame is one message: a client message (to the server) or a "
        "server message (to the client). See protocol.md.",
        "$defs": {**defs, "ClientMessage": client, "ServerMessage": server},
        "oneOf": [{"$ref": "#/$defs/ClientMessage"}, {"$ref": "#/$defs/ServerMessage"}],
    }
    return json.dumps(schema, indent=2, sort_keys=False) + "\n"


def write_docs(out: Path, *, check: bool = False) -> int:
    files = {out / "protocol.md": render_markdown(), out / "protocol.schema.json": render_schema()}
    stale = [p for p, text in files.items() if not p.exists() or p.read_text() != text]
    if check:
        for p in stale:
            print(f"{p} is out of date: run `ahead protocol-docs`")
        return 1 if stale else 0
    out.mkdir(parents=True, exist_ok=True)
    for p, text in files.items():
        p.write_text(text)
        print(f"wrote {p}")
    return 0
