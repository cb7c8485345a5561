"""The simulated within-subject study (IV-B): participants x the four interfaces, six objects into six
slots on the study layout, conditions in Latin-square order.

Each condition is one session against a fresh service with the ``sim`` robot on the headset clock, so
the study runs as fast as the machine allows. The simulated operator speaks the headset protocol over
a real WebSocket and behaves as a person watching the twin would: it starts a trial once the robot has
put the previous object down, and after grasping it holds still until the robot has the object too.

Measures, per trial and phase:

* **React** (the paper's definition): from the palm leaving a 0.1 m sphere around its start position to
  the robot's first motion toward the correct target. For the slot phase the start position is where
  the palm is when the transport can begin (the robot holds the object). "Motion toward the correct
  target" is read from the robot, not the controller: the TCP approaches the target's hover point at
  >= 0.05 m/s while the controller's goal is that target (a commit, or a preview whose neighbourhood
  holds it). The rule lives in ``ahead.report.reaction``, shared with ``ahead report``.
* **Wrong commits**: commits to anything but the trial's target, out of all commits.
* **Success**: the object rests inside its slot at the end; **completion**: from the first trial's
  start to the robot's last place.
"""

from __future__ import annotations

import asyncio
import logging
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, Final

import numpy as np
from pydantic import BaseModel

from ahead.client import HeadsetClient, Received
from ahead.config import AheadConfig
from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import FloatArray
from ahead.core.hand import PALM
from ahead.core.scene import Scene
from ahead.protocol.messages import Event, Frame, Select
from ahead.report.reaction import ROBOT_BUSY, hover_point, placed_at, react
from ahead.server import Service
from ahead.synth.operator import ONSET_RADIUS_M, Interface, SyntheticOperator, TrialMotion
from ahead.synth.participants import Participant
from ahead.synth.scenes import study_layout

log = logging.getLogger(__name__)

CONDITIONS: Final = ("ui", "dwell", "nearest", "ahead")
LABELS: Final = {"ui": "UI", "dwell": "Dwell", "nearest": "Nearest", "ahead": "AHEAD"}
MOTION: Final[dict[str, Interface]] = {"ui": "ui", "dwell": "dwell", "nearest": "natural", "ahead": "natural"}
# Each condition's interface; the UI and Dwell robots go only where the operator selects, so their
# intent model (shown to the client, never steering) is the cheap Nearest one.
INTERFACES: Final = {"ui": "ui", "dwell": "dwell", "nearest": "follow", "ahead": "headset"}
PAPER_REACT: Final = {"React_obj [s]": (3.7, 3.0, 1.5, 0.9), "React_slot [s]": (4.5, 2.3, 2.2, 0.8)}

WAIT_CHUNK_S: Final = 0.2  # the operator checks the twin this often while waiting
ROBOT_TIMEOUT_S: Final = 30.0  # headset time the operator waits for the robot before giving up
RATE_HZ: Final = 60.0


@dataclass
class TrialRecord:
    participant: str
    condition: str
    index: int
    object_id: str
    slot_id: str
    t_start: float
    onset_obj: float
    react_obj: float | None
    onset_slot: float | None
    react_slot: float | None
    commits_obj: list[str] = field(default_factory=list)
    commits_slot: list[str] = field(default_factory=list)
    wait_grasp_s: float = 0.0  # the operator held still this long for the robot to grasp
    grasped: bool = False  # the robot got hold of the object
    released_at: float = 0.0  # headset time of the operator's release
    placed_at: float | None = None  # headset time the robot finished placing
    success: bool = False


@dataclass
class ConditionRecord:
    participant: str
    condition: str
    position: int  # 0-based place in this participant's Latin-square order
    trials: list[TrialRecord]
    completion_s: float | None
    frames: int

    @property
    def success(self) -> bool:
        return all(t.success for t in self.trials)

    def to_json(self) -> dict[str, Any]:
        return {**asdict(self), "success": self.success}


class TwinOperator:
    """A simulated participant that watches the twin: trials over a real WebSocket, pausing on the robot.

    It is a plain protocol client. What it knows of the robot comes from ``robot`` messages: it holds
    a grasped object still until ``robot.holding_id`` names it, and starts the next trial once the
    robot has let go and finished its place.
    """

    # Robot states of a grasp or place sequence in progress (RobotMsg.state).
    BUSY: Final = ROBOT_BUSY

    def __init__(self, url: str, person: Participant, interface: Interface, *, seed: int, speed: float = 0.0):
        self.person = person
        self.interface: Interface = interface
        self.speed = speed
        self.operator = SyntheticOperator(person, rate_hz=RATE_HZ, seed=seed)
        self.client = HeadsetClient(url, client=f"ahead twin operator ({person.id})", tracking_hz=RATE_HZ)
        self.t = 1000.0
        self.frames = 0
        self._last_frame: Frame | None = None
        self._palm: FloatArray | None = None

    async def run(self, scene: Scene, pairs: Sequence[tuple[str, str]], condition: str) -> list[TrialRecord]:
        """Perform the trials; returns them with the robot's timings (``measure`` adds the rest)."""
        records: list[TrialRecord] = []
        async with self.client:
            await self._stream(self.operator.rest(self.t, 0.8).messages())
            for k, (obj, slot) in enumerate(pairs):
                if records:
                    await self._wait_for_place(records[-1])
                records.append(await self._trial(scene, k, obj, slot, condition))
            await self._wait_for_place(records[-1])
            await self._stream(self.operator.rest(self.t, 0.3).messages())
        return records

    # ------------------------------------------------------------------ what the twin shows

    def _robot_since(self, t: float) -> list[dict[str, Any]]:
        return [m for m in self.client.received.robot if m["t"] >= t]

    def _grasped(self, since: float, object_id: str) -> bool:
        return any(m["holding_id"] == object_id for m in self._robot_since(since))

    def _placed_at(self, since: float) -> float | None:
        """When the robot, having let go after ``since``, finished its place sequence."""
        return placed_at(self.client.received.robot, since)

    # ------------------------------------------------------------------ trials

    async def _wait_for_place(self, r: TrialRecord) -> None:
        """A person waits for the robot to put the object down before the next trial."""
        await self._stream(self.operator.rest(self.t, 0.4).messages())  # the hand goes back to rest
        await self._wait(lambda: self._placed_at(r.released_at) is not None)
        r.placed_at = self._placed_at(r.released_at)

    async def _trial(self, scene: Scene, k: int, obj: str, slot: str, condition: str) -> TrialRecord:
        idle = self.operator.rest(self.t, 0.3)
        await self._stream(idle.messages())
        t0 = self.t
        motion = self.operator.trial(
            scene, obj, slot, t0=t0, start_palm=idle.end_palm, interface=self.interface
        )
        before, after, t_grab = _split_at_grasp(motion)
        record = TrialRecord(self.person.id, condition, k, obj, slot, t0, motion.t_onset, None, None, None)
        await self._stream(before)
        # Hold the object still until the twin shows the robot has it.
        waited_from = self.t
        await self._wait(lambda: self._grasped(t_grab, obj))
        record.wait_grasp_s = self.t - waited_from
        record.grasped = self._grasped(t_grab, obj)
        shift = self.t - t_grab
        shifted = [_shifted(m, shift) for m in after]
        # The transport can start now: the slot-phase onset is the palm leaving 0.1 m around here.
        record.onset_slot = _onset(shifted, self._palm)
        record.released_at = float(shifted[-1].t)  # type: ignore[attr-defined]
        await self._stream(shifted)
        return record

    async def _wait(self, done: Any) -> None:
        """Hold still (the last frame repeated, re-timed) until ``done()`` or the timeout."""
        deadline = self.t + ROBOT_TIMEOUT_S
        while not done():
            if self.t > deadline:
                log.warning("%s: the robot did not finish within %.0f s", self.person.id, ROBOT_TIMEOUT_S)
                return
            await self._stream(self._hold_frames(WAIT_CHUNK_S))

    def _hold_frames(self, seconds: float) -> list[Frame]:
        assert self._last_frame is not None
        n = max(1, round(seconds * RATE_HZ))
        t = self.t
        return [self._last_frame.model_copy(update={"t": t + k / RATE_HZ}) for k in range(n)]

    async def _stream(self, messages: Sequence[BaseModel]) -> None:
        if not messages:
            return
        await self.client.stream(((float(m.t), m) for m in messages), speed=self.speed)  # type: ignore[attr-defined]
        frames = [m for m in messages if isinstance(m, Frame)]
        self.frames += len(frames)
        if frames:
            self._last_frame = frames[-1]
            self._palm = np.array(frames[-1].joints[PALM])
        last = float(messages[-1].t)  # type: ignore[attr-defined]
        self.t = last + 1.0 / RATE_HZ
        # Every frame is answered with an intent, and the robot reports on the frames it has seen.
        await self.client.wait_for_intents(self.frames, timeout=60.0)
        await self.client.wait_until(lambda r: bool(r.robot) and r.robot[-1]["t"] >= last - 0.1, timeout=10.0)


def _split_at_grasp(motion: TrialMotion) -> tuple[list[BaseModel], list[BaseModel], float]:
    """The trial's messages up to and including the grasp (or the UI's object execute), the rest, and
    the grasp time."""
    messages: list[BaseModel] = list(motion.messages())
    for k, m in enumerate(messages):
        if (isinstance(m, Event) and m.kind == "grasp") or (
            isinstance(m, Select) and m.target == "object" and m.action == "execute"
        ):
            return messages[: k + 1], messages[k + 1 :], float(m.t)
    raise ValueError(f"trial {motion.object_id} -> {motion.slot_id} has no grasp")


def _shifted(m: BaseModel, shift: float) -> BaseModel:
    return m.model_copy(update={"t": float(m.t) + shift})  # type: ignore[attr-defined]


def _onset(messages: Sequence[BaseModel], start: FloatArray | None) -> float | None:
    if start is None:
        return None
    for m in messages:
        if (
            isinstance(m, Frame)
            and m.tracked
            and float(np.linalg.norm(np.array(m.joints[PALM]) - start)) > ONSET_RADIUS_M
        ):
            return float(m.t)
    return None


# --------------------------------------------------------------------------------------- measures


def measure(r: TrialRecord, received: Received, scene: RobotScene, h_clear: float) -> None:
    """Fill in the reaction times and commits of one trial from what the client received."""
    end = r.placed_at if r.placed_at is not None else math.inf
    transitions = [c for c in received.controller if r.t_start <= c["t"] <= end]
    grasp_t = next((c["t"] for c in transitions if c["state"] == "grasp"), end)
    obj_phase = [c for c in transitions if c["phase"] == "object" and c["t"] <= grasp_t]
    slot_phase = [c for c in transitions if c["phase"] == "slot" and c["t"] >= grasp_t]
    # A commit resumed after a tracking hold is the same commit, not a new one.
    r.commits_obj = [c["target_id"] for c in obj_phase if c["state"] == "commit" and c["previous"] != "hold"]
    r.commits_slot = [
        c["target_id"] for c in slot_phase if c["state"] == "commit" and c["previous"] != "hold"
    ]
    robot = [m for m in received.robot if r.t_start <= m["t"] <= end]
    cal = scene.calibration
    obj = scene.object(r.object_id)
    slot = scene.slot(r.slot_id)
    obj_hover, slot_hover = hover_point(obj.centre, h_clear), hover_point(slot.centre, h_clear)
    r.react_obj = react(robot, obj_phase, r.object_id, obj_hover, r.onset_obj, cal)
    if r.onset_slot is not None:
        r.react_slot = react(robot, slot_phase, r.slot_id, slot_hover, r.onset_slot, cal)


# --------------------------------------------------------------------------------------- running


def condition_of(config: AheadConfig) -> str:
    """The study condition a service config amounts to (its interface; AHEAD for the headset's)."""
    interface = config.interface.get("type", "headset")
    return next((c for c, i in INTERFACES.items() if i == interface), "ahead")


def study_config(base: AheadConfig, condition: str) -> AheadConfig:
    """The service for one condition: its interface, the simulator on the headset clock, no pacing."""
    if condition == "ahead":
        intent = dict(base.intent)
        if intent.get("type") == "ahead":
            # One onnxruntime thread: participants run in parallel processes, one per core.
            intent["threads"] = 1
    else:
        intent = {"type": "nearest"}
    robot = dict(base.robot or {"type": "sim"})
    robot.update({"type": "sim", "clock": "headset", "state_hz": RATE_HZ})
    return base.model_copy(
        update={
            "intent": intent,
            "interface": {"type": INTERFACES[condition]},
            "robot": robot,
            "server": base.server.model_copy(update={"port": 0, "max_rate_hz": 100_000.0}),
            "recording": base.recording.model_copy(update={"enabled": False}),
        }
    )


async def run_condition(
    base: AheadConfig, person: Participant, condition: str, *, trials: int = 6, seed: int = 0
) -> ConditionRecord:
    scene = study_layout()
    pairs = [(scene.object_ids[i], scene.slot_ids[i]) for i in range(min(trials, len(scene.objects)))]
    async with Service(study_config(base, condition), scene=scene) as service:
        op = TwinOperator(service.url, person, MOTION[condition], seed=seed)
        records = await op.run(scene, pairs, condition)
        finish(records, service, op.client.received)
    done = [r.placed_at for r in records if r.placed_at is not None]
    completion = max(done) - records[0].t_start if len(done) == len(records) else None
    return ConditionRecord(person.id, condition, 0, records, completion, op.frames)


def finish(records: Sequence[TrialRecord], service: Service, received: Received) -> None:
    """Success from the simulator's physics; reaction times and commits from the messages."""
    robot = service.robot
    if robot is None or robot.name != "sim":
        raise ValueError("the study needs the sim robot")
    world = robot.world  # type: ignore[attr-defined]
    h_clear = float(robot.cfg.motion.h_clear)  # type: ignore[attr-defined]
    for r in records:
        r.success = bool(world.object_in_slot(r.object_id, r.slot_id))
        measure(r, received, service.robot_scene, h_clear)


def run_participant(
    base: AheadConfig, person: Participant, order: Sequence[str], *, trials: int, seed: int
) -> list[ConditionRecord]:
    out = []
    for position, condition in enumerate(order):
        record = asyncio.run(run_condition(base, person, condition, trials=trials, seed=seed + position))
        record.position = position
        out.append(record)
    return out
