"""The built-in stages: thin asyncio wrappers over the I/O-free core."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ahead.core.resampler import Hold, Resampler
from ahead.core.scene import Scene
from ahead.core.transform import HeadCentric
from ahead.pipeline.items import (
    EventIn,
    FeaturesReady,
    FrameIn,
    IntentOut,
    SceneChanged,
    SessionStarted,
    WindowHeld,
    WindowReady,
)
from ahead.pipeline.runner import Stage
from ahead.plugins import IntentPlugin, Phase, RobotPlugin
from ahead.protocol.messages import Intent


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
            return (FeaturesReady(self.transform(item.window, self.scene), item.received_ns),)
        if isinstance(item, SceneChanged):
            self.scene = item.scene
        elif isinstance(item, SessionStarted):
            self.transform = HeadCentric(mirror=item.mirror)
        return (item,)


class IntentStage(Stage):
    """Features -> an intent message from the configured plugin, for the current phase.

    The phase follows the headset's events: objects until a grasp, slots until the release.
    """

    name = "intent"

    def __init__(self, plugin: IntentPlugin, scene: Scene) -> None:
        self.plugin = plugin
        self.scene = scene
        self.phase = Phase.OBJECT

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
                plugin=self.plugin.name,
            )
            return (IntentOut(msg, item.received_ns), item)
        if isinstance(item, WindowHeld):
            msg = Intent.model_construct(
                t=item.hold.t,
                phase=self.phase.value,
                ready=False,
                hold_reason=item.hold.reason.value,
                candidates=list(self.candidates()),
                probs=[],
                top1=None,
                plugin=self.plugin.name,
            )
            return (IntentOut(msg, item.received_ns), item)
        if isinstance(item, EventIn):
            if item.event.kind == "grasp":
                self.phase = Phase.SLOT
            elif item.event.kind in ("release", "trial_redo"):  # a redo abandons the held object too
                self.phase = Phase.OBJECT
        elif isinstance(item, SceneChanged):
            self.scene = item.scene
        elif isinstance(item, SessionStarted):
            self.phase = Phase.OBJECT
            self.plugin.reset()
        return (item,)


class RobotStage(Stage):
    """Hands every item to the robot plugin and passes on what the robot publishes."""

    name = "robot"

    def __init__(self, robot: RobotPlugin) -> None:
        self.robot = robot

    async def process(self, item: object) -> Sequence[object]:
        return (item, *await self.robot.handle(item))
