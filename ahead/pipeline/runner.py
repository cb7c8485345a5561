"""The session pipeline: typed stages called in order over one ``SessionState``, outputs to a sink.

    start_session / end_session     explicit calls; they change the session state
    stale               no frame for a while (the service's watchdog): the tracking hold
    change_scene / move_objects
    frame(FrameIn)      resample -> transform -> intent -> controller -> arm; sink: transitions,
                        then the prediction, then the arm's state when one is due (a frame too old
                        to steer by: the controller holds instead of stepping)
    event / select      the interface's grasp or release -> controller -> the intent model's
                        outcome (the phase's true target) -> session state

Everything for one input runs in the caller's task, under a lock that keeps inputs in order: a frame
goes from the socket reader through every stage and out of the socket in one turn of the event loop
(handing it to another task costs a turn per hop, tens of microseconds each, against a 1 ms budget).
The pipeline drops nothing it is given; what it is given is the ingest's choice: when a live
controller's frames back up, only the newest of them comes here (``ahead.server.backlog``; the others
are recorded as shed), and events and selects always come, in order. A frame too old to steer by
(``frame(item, hold=reason)``, ``ahead.server.load``) still gets its intent, but the controller holds
the arm instead of acting on it.

Input problems are refused at the edge (``ConnectionRules``), so a stage that raises is a bug: the
pipeline counts it under the stage's name (``errors``), logs it with its traceback, holds the arm and
raises ``StageFailed``; the ingest then ends the session with a fatal ``internal_error``.
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Awaitable, Callable, Sequence
from typing import ParamSpec, TypeVar

from ahead.control.controller import Transition
from ahead.core.intent import Interaction, Prediction
from ahead.core.resampler import Hold
from ahead.core.scene import Scene
from ahead.errors import AheadError
from ahead.pipeline.items import Collect, EventIn, FrameIn, SelectIn, Sink
from ahead.pipeline.stages import (
    ArmStage,
    ControlStage,
    IntentStage,
    ResampleStage,
    TransformStage,
    palm_of,
)
from ahead.pipeline.state import SessionState
from ahead.protocol.messages import Cue, Error, Event, Select

log = logging.getLogger(__name__)

P = ParamSpec("P")
R = TypeVar("R")


class StageFailed(AheadError):
    """A stage raised: a bug. The arm holds and the session must end."""

    def __init__(self, stage: str, cause: BaseException) -> None:
        super().__init__(f"stage {stage!r} failed: {type(cause).__name__}: {cause}")
        self.stage = stage
        self.cause = cause


class Pipeline:
    def __init__(
        self,
        state: SessionState,
        *,
        resample: ResampleStage,
        transform: TransformStage,
        intent: IntentStage,
        sink: Sink,
        control: ControlStage | None = None,
        arm: ArmStage | None = None,
        collect: Collect | None = None,
    ) -> None:
        if (control is None) != (arm is None):
            raise ValueError("the controller and the arm go together: give both or neither")
        self.state = state
        self.resample, self.transform, self.intent = resample, transform, intent
        self.control, self.arm, self.collect = control, arm, collect
        self.sink = sink
        self._lock = asyncio.Lock()
        names = ["collect", resample.name, transform.name, intent.name, "session", "sink"]
        names += [control.name, ArmStage.name] if control is not None else []
        self.errors: dict[str, int] = dict.fromkeys(names, 0)
        self.failures: list[StageFailed] = []  # the latest, for `inspect`-style reports and tests

    # ------------------------------------------------------------------ explicit calls

    async def start_session(self, session_id: str, mirror: bool, operator: str | None = None) -> None:
        """A controller connected; ``operator`` (``hello.operator``) names who operates, None: unknown."""
        async with self._lock:
            await self._guarded(self._start, session_id, mirror, operator)

    async def end_session(self) -> None:
        """The controller left: the arm holds, the state starts over. Runs to the end even when a
        stage fails on the way (the failure is counted and logged, the arm still holds)."""
        async with self._lock:
            try:
                if self.control is not None:
                    await self._transitions(self._call(self.control.name, self.control.end))
            except StageFailed as exc:
                self._failed(exc)
            finally:
                if self.arm is not None:
                    self._hold()
                self.state.end()

    async def stale(self, t: float, reason: str) -> None:
        """The controller's frames stopped (``t``: now, headset time): the arm holds as for a tracking
        loss; the next ready frame resumes it."""
        async with self._lock:
            await self._guarded(self._stale, t, reason)

    async def change_scene(self, scene: Scene) -> None:
        async with self._lock:
            await self._guarded(self._scene, scene)

    async def move_objects(self, scene: Scene) -> None:
        """Tracked objects moved (perception): the same ids at new poses, the session and the
        controller's latch go on; the scene goes out to the clients."""
        async with self._lock:
            await self._guarded(self._moved, scene)

    # ------------------------------------------------------------------ client inputs

    async def frame(self, item: FrameIn, hold: str | None = None) -> None:
        """One frame; ``hold``: it is too old to steer by (why): the intent is computed and sent, the
        controller holds the arm (as for a tracking loss) instead of stepping, until a fresh frame."""
        robot = self.arm.robot if self.arm is not None else None
        async with self._lock:
            if robot is not None:
                robot.frame_path(True)
            try:
                await self._guarded(self._frame, item, hold)
            finally:
                if robot is not None:
                    robot.frame_path(False)

    async def event(self, item: EventIn) -> None:
        async with self._lock:
            await self._guarded(self._message, item.event)

    async def select(self, item: SelectIn) -> None:
        async with self._lock:
            await self._guarded(self._message, item.select)

    async def drain(self) -> None:
        """Wait until the inputs submitted so far have been handled."""
        async with self._lock:
            pass

    # ------------------------------------------------------------------ the steps

    async def _start(self, session_id: str, mirror: bool, operator: str | None) -> None:
        self.state.start(session_id, mirror, operator)
        self.resample.reset()
        self._call(self.intent.name, self.intent.start, self.state)
        if self.control is not None and self.arm is not None:
            self.control.restart()
            self._call(self.arm.name, self.arm.start)
        if self.collect is not None:
            await self._collected(self._call("collect", self.collect.start))

    async def _stale(self, t: float, reason: str) -> None:
        if self.control is not None:
            await self._transitions(self._call(self.control.name, self.control.stale, t, reason))

    async def _scene(self, scene: Scene) -> None:
        self.state.set_scene(scene)
        self._call(self.intent.name, self.intent.start, self.state)
        if self.control is not None:
            self.control.restart()
        await self._sink(self.sink.send_scene, scene)

    async def _moved(self, scene: Scene) -> None:
        self._call("session", self.state.move_objects, scene)
        self._call(self.intent.name, self.intent.model.set_scene, scene)
        await self._sink(self.sink.send_scene, scene)

    async def _frame(self, item: FrameIn, hold: str | None = None) -> None:
        collected = self._call("collect", self.collect.message, item.frame) if self.collect else []
        state = self.state
        window = self._call(self.resample.name, self.resample, item.sample)
        if isinstance(window, Hold):
            p = self._call(self.intent.name, self.intent.held, window, state)
        else:
            features = self._call(self.transform.name, self.transform, window, state)
            p = self._call(self.intent.name, self.intent.predict, features, palm_of(window), state)
        await self._prediction(p, item.received_ns, hold)
        await self._collected(collected)

    async def _prediction(self, p: Prediction, received_ns: int, hold: str | None = None) -> None:
        arm_state = None
        if self.control is not None and self.arm is not None:
            if hold is None:
                transitions = self._call(self.control.name, self.control.prediction, p)
            else:
                transitions = self._call(self.control.name, self.control.stale, p.t, hold)
            await self._transitions(transitions)
            arm_state = self._call(self.arm.name, self.arm.frame, p.t, received_ns)
        await self._sink(self.sink.send_prediction, p, received_ns)
        if arm_state is not None and self.arm is not None:
            await self._sink(self.sink.send_arm, arm_state, self.arm.headset_time())

    async def _message(self, message: Event | Select) -> None:
        collected = self._call("collect", self.collect.message, message) if self.collect else []
        state = self.state
        if isinstance(message, Event) and message.kind == "slot_entry" and message.slot_id is not None:
            state.enter_slot(message.slot_id)
        interaction = self._call(self.intent.name, self.intent.observe, message, state)
        if interaction is not None:
            await self._interaction(interaction)
        await self._collected(collected)

    async def _interaction(self, interaction: Interaction) -> None:
        # The controller and the intent model (the phase's outcome) see the interaction before the
        # session state applies it (they read what was held and which slot was entered), then the
        # state moves to the next phase.
        transitions: list[Transition] = []
        if self.control is not None:
            transitions = self._call(self.control.name, self.control.interaction, interaction)
        self._call(self.intent.name, self.intent.outcome, interaction, self.state)
        self._call("session", self.state.apply, interaction)
        await self._transitions(transitions)

    async def _transitions(self, transitions: Sequence[Transition]) -> None:
        """Goals first: the arm gets its new target before anything is sent to the clients."""
        if self.arm is not None:
            for tr in transitions:
                if tr.goal is not None:
                    self._call(self.arm.name, self.arm.goal, tr.goal)
        for tr in transitions:
            log.info(
                "controller %s: %s -> %s%s (%s)",
                tr.phase.value,
                tr.previous,
                tr.state,
                f" {tr.target_id}" if tr.target_id else "",
                tr.reason,
            )
            await self._sink(self.sink.send_transition, tr)

    async def _collected(self, outputs: Sequence[Cue | Scene | Error]) -> None:
        for out in outputs:
            if isinstance(out, Scene):
                await self._scene(out)
            elif isinstance(out, Cue):
                await self._sink(self.sink.send_cue, out)
            else:
                await self._sink(self.sink.send_error, out)

    # ------------------------------------------------------------------ failures

    def _call(self, stage: str, fn: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
        try:
            return fn(*args, **kwargs)
        except StageFailed:
            raise
        except Exception as exc:
            raise StageFailed(stage, exc) from exc

    async def _sink(self, fn: Callable[P, Awaitable[None]], *args: P.args, **kwargs: P.kwargs) -> None:
        try:
            await fn(*args, **kwargs)
        except Exception as exc:
            raise StageFailed("sink", exc) from exc

    async def _guarded(self, fn: Callable[P, Awaitable[None]], *args: P.args, **kwargs: P.kwargs) -> None:
        try:
            await fn(*args, **kwargs)
        except StageFailed as exc:
            self._failed(exc)
            if self.arm is not None:
                self._hold()
            raise

    def _failed(self, exc: StageFailed) -> None:
        self.errors[exc.stage] = self.errors.get(exc.stage, 0) + 1
        self.failures = [*self.failures[-99:], exc]
        log.error("%s; the arm holds and the session ends", exc, exc_info=exc.cause)

    def _hold(self) -> None:
        assert self.arm is not None
        try:
            self.arm.hold()
        except Exception:  # the arm's own failure: logged with its traceback, counted, never hidden
            self.errors[ArmStage.name] += 1
            log.exception("the arm refused to hold")
