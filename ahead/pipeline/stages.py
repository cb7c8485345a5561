"""The built-in stages: thin asyncio wrappers over the I/O-free core."""

from __future__ import annotations

import logging
import math
import time
from collections import deque
from collections.abc import Sequence

import numpy as np

from ahead.config import ThresholdsConfig
from ahead.control.controller import Controller, Transition
from ahead.control.policy import PolicyConfig
from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import FloatArray
from ahead.core.hand import PALM
from ahead.core.resampler import Hold, Resampler
from ahead.core.scene import Scene
from ahead.core.transform import HeadCentric
from ahead.pipeline.items import (
    EventIn,
    FeaturesReady,
    FrameIn,
    GoalOut,
    IntentOut,
    InteractionIn,
    SceneChanged,
    SelectIn,
    SessionEnded,
    SessionStarted,
    WindowHeld,
    WindowReady,
)
from ahead.pipeline.runner import Stage
from ahead.plugins import IntentPlugin, Phase, RobotPlugin
from ahead.protocol.messages import ControllerMsg, Intent

log = logging.getLogger(__name__)


class ResampleStage(Stage):
    """Frames -> fixed T-frame windows (III-A.1), or a hold while the window is not ready."""

    name = "resample"

    def __init__(self, frames: int, seconds: float, max_gap_s: float) -> None:
        self.resampler = Resampler(frames=frames, seconds=seconds, max_gap_s=max_gap_s)

    async def process(self, item: object) -> Sequence[object]:
        if isinstance(item, FrameIn):
            out = self.resampler.push(item.sample)
            if isinstance(out, Hold):
                return (WindowHeld(out, item.received_ns),)
            return (WindowReady(out, item.received_ns),)
        if isinstance(item, SessionStarted):
            self.resampler.reset()
        return (item,)


class TransformStage(Stage):
    """Windows -> head-centric features with the current scene (III-A.3)."""

    name = "transform"

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.transform = HeadCentric(mirror=False)

    async def process(self, item: object) -> Sequence[object]:
        if isinstance(item, WindowReady):
            features = self.transform(item.window, self.scene)
            return (FeaturesReady(features, item.window.joints[-1, PALM], item.received_ns),)
        if isinstance(item, SceneChanged):
            self.scene = item.scene
        elif isinstance(item, SessionStarted):
            self.transform = HeadCentric(mirror=item.mirror)
        return (item,)


class IntentStage(Stage):
    """Features -> an intent message from the configured plugin, for the current phase.

    The phase follows the interface's grasps and releases (``IntentPlugin.observe``: the headset's
    grasp events, or the UI's execute selections): objects until a grasp, slots until the release.
    """

    name = "intent"

    def __init__(self, plugin: IntentPlugin, scene: Scene) -> None:
        self.plugin = plugin
        self.scene = scene
        self.phase = Phase.OBJECT
        plugin.set_scene(scene)

    def candidates(self) -> tuple[str, ...]:
        return self.scene.object_ids if self.phase is Phase.OBJECT else self.scene.slot_ids

    async def process(self, item: object) -> Sequence[object]:
        if isinstance(item, FeaturesReady):
            probs = np.asarray(self.plugin.predict(item.features, self.phase), dtype=np.float64)
            ids = self.candidates()
            if probs.shape != (len(ids),):
                raise ValueError(
                    f"intent plugin {self.plugin.name!r} returned {probs.shape[0] if probs.ndim else 0} "
                    f"probabilities for {len(ids)} {self.phase.value} candidates"
                )
            values = probs.tolist()  # plain floats: cheaper than numpy for a handful of values
            if not all(math.isfinite(v) for v in values):
                raise ValueError(
                    f"intent plugin {self.plugin.name!r} returned non-finite probabilities {values}"
                )
            top1 = ids[values.index(max(values))] if ids else None  # the first maximum, as argmax
            # Built from values this stage checked above: skip re-validating them on the hot path.
            msg = Intent.model_construct(
                t=item.features.t,
                phase=self.phase.value,
                ready=True,
                candidates=list(ids),
                probs=[round(v, 6) for v in values],
                top1=top1,
                selected=self.plugin.selection(self.phase),
                plugin=self.plugin.name,
            )
            return (IntentOut(msg, item.palm, item.received_ns), item)
        if isinstance(item, WindowHeld):
            msg = Intent.model_construct(
                t=item.hold.t,
                phase=self.phase.value,
                ready=False,
                hold_reason=item.hold.reason.value,
                candidates=list(self.candidates()),
                probs=[],
                top1=None,
                selected=self.plugin.selection(self.phase),
                plugin=self.plugin.name,
            )
            return (IntentOut(msg, None, item.received_ns), item)
        if isinstance(item, EventIn | SelectIn):
            interaction = self.plugin.observe(item.event if isinstance(item, EventIn) else item.select)
            if interaction is not None:
                # A release, or a redo abandoning the held object, returns to objects.
                self.phase = Phase.SLOT if interaction.kind == "grasp" else Phase.OBJECT
                return (item, InteractionIn(interaction, item.received_ns))
        elif isinstance(item, SceneChanged):
            self.scene = item.scene
            self.plugin.set_scene(item.scene)
        elif isinstance(item, SessionStarted):
            self.phase = Phase.OBJECT
            self.plugin.reset()
        return (item,)


class RobotStage(Stage):
    """Hands every item to the robot plugin and passes on what the robot publishes.

    ``latencies_ns`` holds, per frame, the time from its arrival to the robot having its outcome: the
    controller emits a frame's goal before its intent, so when the intent has been handled here the
    robot has its target (the per-frame path of the benchmarks, "frame to robot target").
    """

    name = "robot"

    def __init__(self, robot: RobotPlugin) -> None:
        self.robot = robot
        self.latencies_ns: deque[int] = deque(maxlen=100_000)

    async def process(self, item: object) -> Sequence[object]:
        published = await self.robot.handle(item)
        if isinstance(item, IntentOut):
            self.latencies_ns.append(time.perf_counter_ns() - item.received_ns)
        return (item, *published)


class ControllerStage(Stage):
    """Intents, grasps and releases -> controller transitions (published) and goals for the arm."""

    name = "controller"

    def __init__(
        self,
        scene: RobotScene,
        plugin: IntentPlugin,
        thresholds: ThresholdsConfig,
        config: PolicyConfig | None = None,
    ) -> None:
        self.scene = scene
        self.plugin = plugin
        self.thresholds = thresholds
        self.config = config or PolicyConfig()
        self.controller = self._new()
        self._palm: FloatArray | None = None

    def _new(self) -> Controller:
        steering = {phase: self.plugin.steering(phase) for phase in Phase}
        return Controller(self.scene, self.thresholds, steering, self.config)

    async def process(self, item: object) -> Sequence[object]:
        if isinstance(item, IntentOut):
            m = item.message
            if m.phase != self.controller.phase.value:
                # Only after a grasp or release the controller refused (logged there): skip, don't guess.
                out = []
            elif m.ready:
                assert item.palm is not None
                self._palm = item.palm
                out = self.controller.on_intent(m.t, tuple(m.candidates), m.probs, item.palm, m.selected)
            elif m.hold_reason in ("gap", "untracked"):
                out = self.controller.on_hold(m.t, f"hand tracking {m.hold_reason}")
            else:
                out = []
        elif isinstance(item, InteractionIn):
            out = self.controller.on_interaction(item.interaction, self._palm)
        elif isinstance(item, EventIn):
            if item.event.kind == "slot_entry" and item.event.slot_id is not None:
                self.controller.on_slot_entry(item.event.slot_id)
            return (item,)
        elif isinstance(item, SessionStarted):
            self.controller, self._palm = self._new(), None
            return (item,)
        elif isinstance(item, SessionEnded):
            out = self.controller.end_session(
                self.controller.transitions[-1].t if self.controller.transitions else 0.0
            )
        elif isinstance(item, SceneChanged):
            self.scene = RobotScene.build(item.scene, self.scene.calibration)
            self.controller = self._new()
            return (item,)
        else:
            return (item,)
        if not out:
            return (item,)
        for tr in out:
            log.info(
                "controller %s: %s -> %s%s (%s)",
                tr.phase.value,
                tr.previous,
                tr.state,
                f" {tr.target_id}" if tr.target_id else "",
                tr.reason,
            )
        received = getattr(item, "received_ns", 0)
        # Goals first: the arm gets its new target before anything is sent to the clients.
        goals: list[object] = [GoalOut(tr.goal, tr.t, received) for tr in out if tr.goal is not None]
        return [*goals, *(_controller_msg(tr) for tr in out), item]


def _controller_msg(tr: Transition) -> ControllerMsg:
    target = None if tr.target is None else (float(tr.target[0]), float(tr.target[1]), float(tr.target[2]))
    return ControllerMsg.model_construct(
        t=tr.t,
        phase=tr.phase.value,
        state=tr.state,
        previous=tr.previous,
        target_id=tr.target_id,
        target=target,
        candidates=None if tr.candidates is None else list(tr.candidates),
        reason=tr.reason,
    )
