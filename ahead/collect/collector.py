"""The data-collection protocol as a state machine (paper III-B.2, Fig. 2).

::

    IDLE --trial_start--> RECORDING --release--> CONFIRM --trial_advance--> IDLE (next trial) ... DONE
      ^                       |                     |
      +------trial_redo-------+------trial_redo-----+   (same trial again; the recording is discarded)

Each scene is used for ``trials_per_scene`` trials; the cued object and slot are drawn uniformly
without replacement within a scene. Illegal moves raise ``CollectError`` with what is expected.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from ahead.core.scene import Scene
from ahead.errors import AheadError
from ahead.protocol.messages import Cue, Event, Frame, Select


class CollectError(AheadError, ValueError):
    """An event that the collection protocol does not allow in its current state."""


class CollectState(StrEnum):
    IDLE = "idle"
    RECORDING = "recording"
    CONFIRM = "confirm"
    DONE = "done"


@dataclass
class Take:
    """One recording of the current trial: what the headset sent from the start signal on."""

    scene_index: int
    trial_index: int
    object_id: str
    slot_id: str
    t_start: float
    messages: list[Frame | Event | Select] = field(default_factory=list)


@dataclass(frozen=True)
class Finished:
    """A take that ended with its release: to be written as an episode."""

    take: Take


@dataclass(frozen=True)
class Discarded:
    """A take that the operator asked to redo: its episode, if written, must go."""

    take: Take


@dataclass(frozen=True)
class SceneStarted:
    scene_index: int
    scene: Scene


Output = Cue | Finished | Discarded | SceneStarted


class Collector:
    def __init__(self, scenes: Sequence[Scene], trials_per_scene: int, seed: int = 0) -> None:
        if not scenes:
            raise ValueError("data collection needs at least one scene")
        if trials_per_scene < 1:
            raise ValueError("trials_per_scene must be at least 1")
        self.scenes = list(scenes)
        self.trials_per_scene = trials_per_scene
        self._rng = np.random.default_rng(seed)
        self.state = CollectState.IDLE
        self.scene_index = 0
        self.trial_index = 0
        self.done = 0
        self.take: Take | None = None
        self.last: Take | None = None  # the take awaiting confirmation
        self._targets = self._draw(0)

    @property
    def total(self) -> int:
        return sum(self._trials_in(s) for s in self.scenes)

    @property
    def scene(self) -> Scene:
        return self.scenes[self.scene_index]

    @property
    def target(self) -> tuple[str, str]:
        return self._targets[self.trial_index]

    def start(self) -> list[Output]:
        """What to send when a headset connects: the scene and the current cue."""
        return [SceneStarted(self.scene_index, self.scene), self.cue()]

    def cue(self) -> Cue:
        done = self.state is CollectState.DONE
        obj, slot = (None, None) if done else self.target
        text = {
            CollectState.IDLE: "pinch with the left hand, palm down, to start; then move the red object "
            "to the red slot",
            CollectState.RECORDING: "recording: grasp, carry and release",
            CollectState.CONFIRM: "left-hand pinch (palm down) to redo this trial, left-hand fist to go on",
            CollectState.DONE: "all trials recorded, thank you",
        }[self.state]
        return Cue(
            state=self.state.value,
            scene_index=self.scene_index,
            trial_index=self.trial_index,
            trials_done=self.done,
            trials_total=self.total,
            object_id=obj,
            slot_id=slot,
            message=text,
        )

    def on_message(self, message: Frame | Event | Select) -> list[Output]:
        if isinstance(message, Event) and message.kind.startswith("trial_"):
            return self._control(message)
        if self.state is CollectState.RECORDING and self.take is not None:
            self.take.messages.append(message)
            if isinstance(message, Event) and message.kind == "release":
                return self._released()
        return []

    # ------------------------------------------------------------------ transitions

    def _control(self, event: Event) -> list[Output]:
        kind = event.kind
        if kind == "trial_start":
            self._expect(CollectState.IDLE, kind)
            obj, slot = self.target
            self.take = Take(self.scene_index, self.trial_index, obj, slot, event.t)
            self.state = CollectState.RECORDING
            return [self.cue()]
        if kind == "trial_redo":
            self._expect((CollectState.RECORDING, CollectState.CONFIRM), kind)
            dropped = self.take if self.state is CollectState.RECORDING else self.last
            self.take = self.last = None
            self.state = CollectState.IDLE
            return [*([Discarded(dropped)] if dropped is not None else []), self.cue()]
        # trial_advance
        self._expect(CollectState.CONFIRM, kind)
        self.last = None
        self.done += 1
        out: list[Output] = []
        self.trial_index += 1
        if self.trial_index >= len(self._targets):
            self.trial_index = 0
            self.scene_index += 1
            if self.scene_index >= len(self.scenes):
                self.scene_index = len(self.scenes) - 1
                self.trial_index = len(self._targets) - 1
                self.state = CollectState.DONE
                return [self.cue()]
            self._targets = self._draw(self.scene_index)
            out.append(SceneStarted(self.scene_index, self.scene))
        self.state = CollectState.IDLE
        return [*out, self.cue()]

    def _released(self) -> list[Output]:
        assert self.take is not None
        self.last, self.take = self.take, None
        self.state = CollectState.CONFIRM
        return [Finished(self.last), self.cue()]

    def _expect(self, allowed: CollectState | tuple[CollectState, ...], kind: str) -> None:
        allowed = allowed if isinstance(allowed, tuple) else (allowed,)
        if self.state not in allowed:
            raise CollectError(
                f"{kind} is not allowed while {self.state.value}; expected in "
                f"{' or '.join(a.value for a in allowed)}"
            )

    def _trials_in(self, scene: Scene) -> int:
        return min(self.trials_per_scene, len(scene.objects), len(scene.slots))

    def _draw(self, index: int) -> list[tuple[str, str]]:
        scene = self.scenes[index]
        n = self._trials_in(scene)
        objs = self._rng.choice(len(scene.objects), size=n, replace=False)
        slots = self._rng.choice(len(scene.slots), size=n, replace=False)
        return [(scene.object_ids[int(o)], scene.slot_ids[int(s)]) for o, s in zip(objs, slots, strict=True)]
