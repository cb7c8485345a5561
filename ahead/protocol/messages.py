"""Headset protocol v1 messages.

Every message is one JSON object in one WebSocket text frame, with a ``type`` field that names it.
Units are SI: metres, seconds, radians. Positions and orientations are in the headset's world frame
(Unity: left-handed, x right, y up, z forward, the operator facing +z) unless a field says otherwise.
Quaternions are ``[x, y, z, w]``. The robot base frame is reached through the configured calibration
(see ``ahead.core.frames``).

Client messages forbid unknown fields, so a typo is an error rather than a silent default.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

from ahead.core.adapt import OPERATOR_NAME

# 1.1 added data collection: the cue message and the trial_* event kinds.
# 1.2 added robot control: intent.selected, controller.candidates, robot.state and robot.holding_id.
# 1.3 added welcome.interface and welcome.dwell (a headset app shows the UI buttons or dwell progress)
# and scene.objects[].tracked (perception).
# 1.4 added hello.operator (the intent model adapts to each operator, issue 22).
# 1.5 added the `operator` message (the operator's head and hand, to observers only, issue 23).
# 1.6 added scene.perception (the camera's state: a failure untracks every object and says why, issue 26).
# 1.7 added hello.realtime, welcome.shed_frames and the `load` message (frames that back up are shed,
# old ones hold the arm, and an overload is reported; issue 25).
PROTOCOL_VERSION = "1.7"
PROTOCOL_MAJOR = 1
PROTOCOL_MINOR = 7

# Bounds that no real headset produces: a value outside them is a bug on the client, not motion.
MAX_ABS_POSITION_M = 10.0
MAX_TIMESTAMP_S = 1e7  # ~116 days of headset uptime

Coordinate = Annotated[
    float,
    Field(ge=-MAX_ABS_POSITION_M, le=MAX_ABS_POSITION_M, allow_inf_nan=False),
]
Vec3 = Annotated[tuple[Coordinate, Coordinate, Coordinate], Field(description="[x, y, z] in metres")]
QuatComponent = Annotated[float, Field(ge=-1.1, le=1.1, allow_inf_nan=False)]
Timestamp = Annotated[
    float,
    Field(ge=0.0, le=MAX_TIMESTAMP_S, allow_inf_nan=False, description="headset clock, seconds"),
]
Identifier = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.:\-]+$")]


def _unit_quaternion(q: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    norm = math.sqrt(sum(c * c for c in q))
    if not 0.9 <= norm <= 1.1:
        raise ValueError(f"quaternion norm is {norm:.3f}; send a unit quaternion [x, y, z, w]")
    return (q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm)


Quaternion = Annotated[
    tuple[QuatComponent, QuatComponent, QuatComponent, QuatComponent],
    AfterValidator(_unit_quaternion),
    Field(description="unit quaternion [x, y, z, w]; norms within 10% of 1 are renormalised"),
]


class _Message(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _ClientMessage(_Message):
    seq: int | None = Field(
        default=None,
        ge=0,
        description="optional client sequence number, echoed in any error about this message",
    )


class Pose(_Message):
    position: Vec3
    rotation: Quaternion


# --------------------------------------------------------------------------- client -> server


class Hello(_ClientMessage):
    """First message of every connection. Nothing else is accepted before it."""

    type: Literal["hello"] = "hello"
    protocol: str = Field(
        pattern=r"^[0-9]{1,9}\.[0-9]{1,9}$",
        description='protocol version "MAJOR.MINOR" the client speaks; the server refuses another major',
        examples=["1.0"],
    )
    client: str = Field(min_length=1, max_length=64, description="client name and version, for logs")
    tracking_hz: float = Field(
        gt=0, le=1000, allow_inf_nan=False, description="nominal hand tracking rate of the client"
    )
    auth_token: str | None = Field(
        default=None, max_length=256, description="required when the server is configured with a token"
    )
    role: Literal["controller", "observer"] = Field(
        default="controller",
        description="one controller drives the robot; observers only receive (e.g. a second headset)",
    )
    handedness: Literal["right", "left"] = Field(
        default="right",
        description="the tracked hand; a left hand is mirrored into the right-hand convention",
    )
    operator: str | None = Field(
        default=None,
        pattern=OPERATOR_NAME.pattern,
        description="who is operating (a stable name per person, e.g. 'alice'): the intent model adapts "
        "to each operator and keeps what it learned for their next session; without it, it adapts within "
        "the session only. Letters, digits and `_ . -`, at most 64 characters (it names a file on the "
        "server); ignored for an observer (since 1.4)",
        examples=["alice"],
    )
    realtime: bool | None = Field(
        default=None,
        description="false: this client does not stream live (a replay of a recording, a simulation at "
        "its own pace): every frame is answered however late it is read, and no frame is judged by its "
        "age. Left out or true: a live headset, whose frames that back up are shed (only the newest is "
        "answered) and whose late frames hold the arm (see `load`); ignored for an observer (since 1.7)",
    )


class Frame(_ClientMessage):
    """One tracking sample of the hand and head, nominally 60 Hz (30-120 Hz accepted)."""

    type: Literal["frame"] = "frame"
    t: Timestamp
    joints: list[Vec3] = Field(
        min_length=26,
        max_length=26,
        description="the 26 OpenXR hand joints in XR_EXT_hand_tracking order (palm, wrist, thumb x4, "
        "index x5, middle x5, ring x5, little x5), world positions in metres",
    )
    tracked: bool = Field(default=True, description="false when the hand is not tracked this frame")
    joint_tracked: list[bool] | None = Field(
        default=None,
        min_length=26,
        max_length=26,
        description="optional per-joint tracked flags in the same order as `joints`",
    )
    head: Pose


class Event(_ClientMessage):
    """A discrete interaction event, as the headset's TouchHandGrab callbacks report it."""

    type: Literal["event"] = "event"
    t: Timestamp
    kind: Literal["grasp", "release", "slot_entry", "trial_start", "trial_redo", "trial_advance"] = Field(
        description="grasp/release/slot_entry from the interaction; trial_start (left-hand palm-down "
        "pinch), trial_redo (the same after a trial) and trial_advance (left-hand grasp) drive data "
        "collection and are only accepted by `ahead collect`"
    )
    object_id: Identifier | None = Field(
        default=None, description="the grasped or released object (required for grasp and release)"
    )
    slot_id: Identifier | None = Field(
        default=None, description="the slot the held object entered (required for slot_entry)"
    )


class Select(_ClientMessage):
    """An explicit UI selection (the UI baseline of the user study)."""

    type: Literal["select"] = "select"
    t: Timestamp
    target: Literal["object", "slot"]
    id: Identifier
    action: Literal["select", "execute"] = Field(
        default="select", description="select a target, or execute (grasp/release) the selected one"
    )


ClientMessage = Annotated[Hello | Frame | Event | Select, Field(discriminator="type")]
CLIENT_TYPES = ("hello", "frame", "event", "select")


# --------------------------------------------------------------------------- server -> client


class WindowSpec(_Message):
    frames: int = Field(description="T, frames per model window")
    seconds: float = Field(description="time the window spans")


class DwellSpec(_Message):
    """The dwell interface's rule, so that a headset app can draw the dwell's progress."""

    dwell_s: float = Field(description="how long the palm stays near an object to select it, s")
    radius: float = Field(description="palm to object centre that counts as near, m")


class Welcome(_Message):
    """Reply to an accepted hello."""

    type: Literal["welcome"] = "welcome"
    protocol: str = Field(description="the server's protocol version; same major as the client's")
    server: str
    session_id: str
    role: Literal["controller", "observer"]
    window: WindowSpec
    intent: str = Field(description="the intent plugin serving this session")
    robot: str | None = Field(description="the robot plugin, or null when the server runs without a robot")
    max_message_bytes: int
    max_rate_hz: float = Field(description="sustained message rate above which messages are dropped")
    mode: Literal["serve", "collect"] = Field(
        default="serve", description="collect: the server cues trials with `cue` messages (since 1.1)"
    )
    interface: str | None = Field(
        default=None,
        description="how the operator steers the robot: headset (predicted intent), ui (`select` buttons), "
        "dwell (the palm dwells near an object), follow; null without a robot (since 1.3)",
    )
    dwell: DwellSpec | None = Field(
        default=None, description="the dwell rule, with the dwell interface (since 1.3)"
    )
    shed_frames: bool = Field(
        default=False,
        description="true: frames that back up (a stall, a burst after a Wi-Fi drop) are shed, only the "
        "newest of them is answered; false: every frame is answered (`hello.realtime: false`, or "
        "`server.shed_frames: false`) (since 1.7)",
    )


class SceneObject(_Message):
    id: Identifier
    position: Vec3 = Field(description="box centre")
    rotation: Quaternion
    size: tuple[float, float, float] = Field(description="box extents along its own x, y, z, metres")
    tracked: bool | None = Field(
        default=None,
        description="with perception: false while the camera has lost the object (it stays at its last "
        "pose) or has never seen it; null without perception (since 1.3)",
    )


class SceneSlot(_Message):
    id: Identifier
    centre: Vec3
    radius: float = Field(gt=0)


class PerceptionStatus(_Message):
    """How the camera tracking of the objects goes (since 1.6)."""

    ok: bool = Field(
        description="false while the camera or the tracking fails: every object is then untracked "
        "(`tracked: false`, kept at its last pose) until a good frame"
    )
    reason: str | None = Field(
        default=None, description="when not ok: what failed and what to check, e.g. the frame sizes"
    )
    failures: int = Field(
        default=0, ge=0, description="camera or tracking failures since the service started"
    )


class SceneMsg(_Message):
    """The objects (cuboids) and slots (spheres), sent after welcome and whenever they change.
    Observers of a service with a simulated arm (`--robot sim`) also get it up to 10 times a second
    while the arm moves boxes, with the simulator's box positions (since 1.5); the controller's scene
    is the operator's world and never follows the arm."""

    type: Literal["scene"] = "scene"
    objects: list[SceneObject] = Field(max_length=10)
    slots: list[SceneSlot] = Field(max_length=10)
    perception: PerceptionStatus | None = Field(
        default=None,
        description="with perception: the camera's state, sent again whenever it changes (a failure, "
        "a recovery); null without perception (since 1.6)",
    )


class Cue(_Message):
    """Data collection (``ahead collect``, since 1.1): the trial to perform and the collection state.

    Show the target object (e.g. a red sphere above it) and the target slot (a red highlight).
    ``idle``: waiting for ``trial_start``; ``recording``: the trial is being recorded until the
    release; ``confirm``: recorded, waiting for ``trial_redo`` or ``trial_advance``; ``done``: finished.
    """

    type: Literal["cue"] = "cue"
    state: Literal["idle", "recording", "confirm", "done"]
    scene_index: int
    trial_index: int = Field(description="trial within the current scene")
    trials_done: int
    trials_total: int
    object_id: str | None
    slot_id: str | None
    message: str = Field(description="an instruction to show the operator")


class Intent(_Message):
    """The current prediction, sent for every frame once the client is in a session."""

    type: Literal["intent"] = "intent"
    t: float = Field(description="headset time of the frame this prediction is for")
    phase: Literal["object", "slot"] = Field(description="object before a grasp event, slot until release")
    ready: bool = Field(description="false while the window is not ready; then probabilities are empty")
    hold_reason: str | None = Field(default=None, description="why not ready: warming_up, gap, untracked")
    candidates: list[str] = Field(description="candidate ids, in scene order")
    probs: list[float] = Field(description="probability of each candidate, summing to 1")
    top1: str | None = Field(description="the most probable candidate")
    selected: str | None = Field(
        default=None,
        description="the candidate the interface has selected explicitly (the ui and dwell interfaces, "
        "and slot entry for follow): the robot commits to it; null for the headset interface (since 1.2)",
    )
    plugin: str


class ControllerMsg(_Message):
    """A transition of the preview/commit controller (emitted only when a robot plugin is configured).

    Per phase the states are ``idle`` (no robot motion asked), ``preview`` (hover above the centroid of
    the candidates in ``candidates``), ``commit`` (hover above ``target_id``), then ``grasp`` (object
    phase) or ``place`` (slot phase) once the operator grasps or releases. ``hold`` stops the robot
    where it is (tracking lost, operator gone). Show the target: the paper colours a selected object
    or slot green.
    """

    type: Literal["controller"] = "controller"
    t: float = Field(description="headset time of the frame or event that caused the transition")
    phase: Literal["object", "slot"]
    state: Literal["idle", "preview", "commit", "grasp", "place", "hold"]
    previous: str = Field(default="idle", description="the state before this transition")
    target_id: str | None = Field(description="the committed, grasped or placed candidate")
    target: Vec3 | None = Field(description="Cartesian goal in the headset world frame")
    candidates: list[str] | None = Field(
        default=None, description="preview: the local ambiguity set N(i1) whose centroid is the goal"
    )
    reason: str


class Gripper(_Message):
    width_m: float = Field(description="finger opening, 0 to 0.085 m for a Robotiq 2F-85")
    holding: bool


class RobotMsg(_Message):
    """Robot state for the digital twin (emitted only when a robot plugin is configured)."""

    type: Literal["robot"] = "robot"
    t: float = Field(
        description="headset clock, seconds: the latest frame's t plus the time since it arrived, so it "
        "compares with the client's own frame times"
    )
    joints: tuple[float, float, float, float, float, float] = Field(description="joint angles, radians")
    tcp: Pose = Field(description="tool centre point in the headset world frame")
    gripper: Gripper
    state: str = Field(
        default="idle",
        description="what the arm is doing: idle, hover, descend, close, open, lift, retreat or hold; a real "
        "arm also reports protective_stop and disconnected, when it holds until cleared (since 1.2)",
    )
    holding_id: str | None = Field(default=None, description="the object in the gripper (since 1.2)")


class OperatorMsg(_Message):
    """The operator's head and hand, for observers' twins only (since 1.5): the controller's accepted
    frames as it sent them (its hand, left or right), at most `server.operator_hz` of them a second."""

    type: Literal["operator"] = "operator"
    t: Timestamp
    joints: list[Vec3] = Field(min_length=26, max_length=26, description="the frame's 26 joints, as sent")
    tracked: bool = Field(description="the frame's `tracked`")
    head: Pose = Field(description="the frame's head pose")
    handedness: Literal["left", "right"] = Field(description="the controller's `hello.handedness`")


class LoadMsg(_Message):
    """The service is overloaded, or has recovered (since 1.7); to the controller and the observers.

    Overloaded: over the last `server.overload_window_s` (1 s) of frames, at least
    `server.overload_shed_share` (25 %) of them were shed, or a frame was older than
    `controller.hold_after_s` when it was handled (the arm then holds until a fresh frame). Recovered:
    once the window holds no late frame and under half that share of shed ones. Show `message` to the
    operator while overloaded."""

    type: Literal["load"] = "load"
    t: float = Field(description="headset time of the newest frame handled")
    overloaded: bool = Field(description="true: overloaded from now on; false: recovered")
    frames: int = Field(ge=0, description="frames received over the window")
    shed: int = Field(ge=0, description="of those, frames shed (a newer frame had arrived before them)")
    late: int = Field(
        default=0,
        ge=0,
        description="of those, frames handled older than `controller.hold_after_s`: the arm held for them",
    )
    age_s: float = Field(
        ge=0,
        description="the newest frame's age when it was handled, seconds: its arrival lag above the "
        "session's least, plus its time in the service",
    )
    message: str = Field(description="what happened, to show the operator")


class Error(_Message):
    """A refused message. Unless ``fatal``, the message is dropped and the connection stays open."""

    type: Literal["error"] = "error"
    code: str = Field(description="stable machine-readable code, see the table in the protocol document")
    message: str = Field(description="what was wrong and how to fix it")
    field: str = Field(description='dotted path of the offending field, "$" for the whole message')
    seq: int | None = Field(default=None, description="the seq of the refused message, if it had one")
    fatal: bool = Field(default=False, description="true when the server closes the connection after this")


ServerMessage = Annotated[
    Welcome | SceneMsg | Cue | Intent | ControllerMsg | RobotMsg | OperatorMsg | LoadMsg | Error,
    Field(discriminator="type"),
]
