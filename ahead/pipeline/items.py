"""What enters the pipeline at the edge (ingest) and what leaves it for the sink.

Inputs are the validated client messages with their arrival time; ``received_ns`` is the
``time.perf_counter_ns()`` at which the message arrived, so the sink can measure frame-to-output
latency. Outputs are domain values (``Prediction``, ``Transition``, ``ArmState``, ``Scene``); only the
sink, at the other edge, turns them into protocol messages.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from ahead.control.controller import Transition
from ahead.core.intent import Prediction
from ahead.core.resampler import Sample
from ahead.core.scene import Scene
from ahead.motion.arm import ArmState
from ahead.protocol.messages import Cue, Error, Event, Frame, Select


@dataclass(frozen=True, slots=True)
class FrameIn:
    frame: Frame  # as received (validated)
    sample: Sample  # the same frame as the core's numpy sample
    received_ns: int
    shed: int = 0  # older frames of its backlog that the ingest shed for this one (ahead.server.backlog)


@dataclass(frozen=True, slots=True)
class EventIn:
    event: Event
    received_ns: int


@dataclass(frozen=True, slots=True)
class SelectIn:
    select: Select
    received_ns: int


class Sink(Protocol):
    """Where the pipeline's outputs go (the service: the controller's socket, observers, recording)."""

    async def send_prediction(self, p: Prediction, received_ns: int) -> None: ...
    async def send_transition(self, tr: Transition) -> None: ...
    async def send_arm(self, state: ArmState, t: float) -> None:
        """``t``: the headset time the state was measured at."""

    async def send_scene(self, scene: Scene) -> None: ...
    async def send_cue(self, cue: Cue) -> None: ...
    async def send_error(self, error: Error) -> None: ...


class Collect(Protocol):
    """A data-collection stage ahead of everything (``ahead.collect.stage``): it sees every client
    message and answers with cues, scene changes and errors."""

    @property
    def scene(self) -> Scene:
        """The scene the collection starts with."""
        ...

    def start(self) -> list[Cue | Scene]: ...
    def message(self, message: Frame | Event | Select) -> list[Cue | Scene | Error]: ...
