"""The built-in stages: thin asyncio wrappers over the I/O-free core."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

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

_ZERO_ONE = frozenset((0.0, 1.0))  # values that round(6) leaves as they are (-0.0 included)


def _round6(values: list[float]) -> list[float] | None:
    """``np.round(values, 6)`` for finite values, in plain floats (None if any is not finite).

    numpy rounds as ``rint(v * 1e6) / 1e6``; Python's ``round`` is the same half-to-even rint, and
    the sign is restored so that a tiny negative value still rounds to -0.0.
    """
    try:
        return [math.copysign(round(abs(v) * 1e6) / 1e6, v) for v in values]
    except (OverflowError, ValueError):
        return None


def _intent_constructor() -> Callable[..., Intent]:
    """``Intent.model_construct`` for the hot path, without its generic per-field loop.

    The result is what ``model_construct(**values)`` builds when ``values`` holds every required field:
    the fields in declaration order with defaults filled in, the given names as the fields set, no
    extra and no private values. Should ``Intent`` grow anything that needs the generic path (aliases,
    default factories, private attributes, a post-init hook), that path is used instead.
    """
    fields = Intent.model_fields
    if (
        Intent.__pydantic_post_init__
        or Intent.__private_attributes__
        or Intent.__pydantic_root_model__
        or Intent.model_config.get("extra") == "allow"
        or any(f.alias or f.validation_alias or f.default_factory for f in fields.values())
    ):
        return Intent.model_construct
    template = {name: None if f.is_required() else f.default for name, f in fields.items()}
    new = object.__new__
    setattr_ = object.__setattr__

    def construct(**values: object) -> Intent:
        m = new(Intent)
        d = template.copy()
        d.update(values)
        setattr_(m, "__dict__", d)
        setattr_(m, "__pydantic_fields_set__", set(values))
        setattr_(m, "__pydantic_extra__", None)
        setattr_(m, "__pydantic_private__", None)
        return m

    return construct


_construct_intent = _intent_constructor()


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
        self._ids_of: Scene | None = None  # the scene whose ids _ids holds
        self._ids: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())

    def candidates(self) -> tuple[str, ...]:
        scene = self.scene
        if scene is not self._ids_of:  # scenes are immutable: their ids are computed once
            self._ids = (scene.object_ids, scene.slot_ids)
            self._ids_of = scene
        return self._ids[0] if self.phase is Phase.OBJECT else self._ids[1]

    async def process(self, item: object) -> Sequence[object]:
        if isinstance(item, FeaturesReady):
            probs = np.asarray(self.plugin.predict(item.features, self.phase), dtype=np.float64)
            ids = self.candidates()
            if probs.shape != (len(ids),):
                raise ValueError(
                    f"intent plugin {self.plugin.name!r} returned {probs.shape[0] if probs.ndim else 0} "
                    f"probabilities for {len(ids)} {self.phase.value} candidates"
                )
            # The message carries probs.round(6).tolist() and the id at np.argmax(probs), computed on
            # plain floats where that gives the same values: always for finite probabilities.
            values = probs.tolist()
            rounded = values if _ZERO_ONE.issuperset(values) else _round6(values)  # one-hot: as is
            if rounded is None:  # a NaN or an infinity: numpy's rounding and argmax say what to send
                rounded = probs.round(6).tolist()
                top1 = ids[int(np.argmax(probs))] if ids else None
            else:
                top1 = ids[values.index(max(values))] if ids else None  # the first maximum, as argmax
            # Built from values this stage checked above: skip re-validating them on the hot path.
            msg = _construct_intent(
                t=item.features.t,
                phase=self.phase.value,
                ready=True,
                candidates=list(ids),
                probs=rounded,
                top1=top1,
                plugin=self.plugin.name,
            )
            return (IntentOut(msg, item.received_ns), item)
        if isinstance(item, WindowHeld):
            msg = _construct_intent(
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
