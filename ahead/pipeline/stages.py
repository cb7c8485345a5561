"""The stages, each a typed call over the session state: thin wrappers over the I/O-free core.

    sample --ResampleStage--> Window | Hold --TransformStage--> Features --IntentStage--> Prediction
    Prediction, Interaction --ControlStage--> [Transition] (goals) --ArmStage--> the arm; ArmState out

Every stage reads the session (``SessionState``) and keeps no copy of it; none changes it (the
pipeline does, in one place). None blocks: the arm's own I/O runs in its driver (a thread for the
UR10e's servo loop), and ``goal`` / ``state`` only exchange values.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ahead.control.controller import Controller, Transition
from ahead.control.policy import PolicyConfig, ThresholdsConfig
from ahead.core.geometry import FloatArray
from ahead.core.hand import PALM
from ahead.core.intent import Interaction, Phase, Prediction
from ahead.core.resampler import Hold, Resampler, Sample, Window
from ahead.core.transform import Features, HeadCentric
from ahead.motion.arm import ArmState
from ahead.motion.goals import Goal, HoldGoal
from ahead.pipeline.recent import Recent
from ahead.pipeline.state import SessionState
from ahead.plugins import IntentModel, Interface, RobotPlugin
from ahead.protocol.messages import Event, Select


class ResampleStage:
    """Samples -> fixed T-frame windows (III-A.1), or a hold while the window is not ready."""

    name = "resample"

    def __init__(self, frames: int, seconds: float, max_gap_s: float) -> None:
        self.resampler = Resampler(frames=frames, seconds=seconds, max_gap_s=max_gap_s)

    def reset(self) -> None:
        self.resampler.reset()

    def __call__(self, sample: Sample) -> Window | Hold:
        return self.resampler.push(sample)


class TransformStage:
    """Windows -> head-centric features over the session's scene (III-A.3), mirrored for left hands."""

    name = "transform"

    def __init__(self) -> None:
        self._transforms = {False: HeadCentric(mirror=False), True: HeadCentric(mirror=True)}

    def __call__(self, window: Window, state: SessionState) -> Features:
        return self._transforms[state.mirror](window, state.scene)


class IntentStage:
    """Features -> a ``Prediction`` of the session's phase (the model), with the interface's
    selection; events and selections -> the grasp or release the interface makes of them."""

    name = "intent"

    def __init__(self, model: IntentModel, interface: Interface) -> None:
        self.model = model
        self.interface = interface

    def start(self, state: SessionState) -> None:
        """A new session, or a new scene: the model and the interface start afresh, and the model is
        told who operates (the same operator again after a scene change)."""
        self.model.set_scene(state.scene)
        self.model.reset()
        self.model.set_operator(state.operator)
        self.interface.reset()

    def outcome(self, interaction: Interaction, state: SessionState) -> None:
        """An interaction ends the session's phase (``state`` not yet moved on): tell the model which
        candidate was the phase's true target. A grasp names the object; a release the slot it names
        (the UI's execute), else the slot the held object last entered, else none; an abandon none."""
        if interaction.kind == "grasp":
            phase, target = Phase.OBJECT, interaction.id
        elif interaction.kind == "release":
            phase, target = Phase.SLOT, interaction.slot_id or state.slot_entry
        else:
            phase, target = state.phase, None
        ids = state.scene.object_ids if phase is Phase.OBJECT else state.scene.slot_ids
        self.model.outcome(phase, ids.index(target) if target is not None and target in ids else None)

    def predict(self, features: Features, palm: FloatArray, state: SessionState) -> Prediction:
        """``palm``: the window's newest palm in the headset world frame (the controller gates on it)."""
        phase, ids = state.phase, state.candidates()
        self.interface.frame(features, state, ids)
        probs = np.asarray(self.model.predict(features, phase), dtype=np.float64)
        if probs.shape != (len(ids),):
            raise ValueError(
                f"intent model {self.model.name!r} returned {probs.shape[0] if probs.ndim else 0} "
                f"probabilities for {len(ids)} {phase.value} candidates"
            )
        values = probs.tolist()  # plain floats: cheaper than numpy for a handful of values
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"intent model {self.model.name!r} returned non-finite probabilities {values}")
        return Prediction(
            t=features.t,
            phase=phase,
            candidates=ids,
            probs=tuple(values),
            palm=palm,
            selected=self.interface.selection(state),
            model=self.model.name,
        )

    def held(self, hold: Hold, state: SessionState) -> Prediction:
        return Prediction(
            t=hold.t,
            phase=state.phase,
            candidates=state.candidates(),
            probs=(),
            palm=None,
            selected=self.interface.selection(state),
            model=self.model.name,
            hold=hold.reason,
        )

    def observe(self, message: Event | Select, state: SessionState) -> Interaction | None:
        return self.interface.observe(message, state)


class ControlStage:
    """Predictions and interactions -> controller transitions, each with the goal for the arm."""

    name = "controller"

    def __init__(
        self,
        state: SessionState,
        interface: Interface,
        thresholds: ThresholdsConfig,
        config: PolicyConfig | None = None,
    ) -> None:
        self.state = state
        self.steering = {phase: interface.steering(phase) for phase in Phase}
        self.thresholds = thresholds
        self.config = config or PolicyConfig()
        self.palm: FloatArray | None = None  # the newest world palm (a release without one is placed by it)
        self.restart()

    def restart(self) -> None:
        """A new session or scene: a fresh controller over the session's state."""
        self.controller = Controller(self.state, self.thresholds, self.steering, self.config)
        self.palm = None
        self.t = 0.0  # the newest frame's headset time

    def prediction(self, p: Prediction) -> list[Transition]:
        if p.palm is not None:
            self.palm = p.palm
        self.t = max(self.t, p.t)
        return self.controller.on_prediction(p)

    def interaction(self, interaction: Interaction) -> list[Transition]:
        return self.controller.on_interaction(interaction, self.palm)

    def stale(self, t: float, reason: str) -> list[Transition]:
        """No frame for a while (the service's watchdog), or a frame too old to steer by (the service's
        load rule): the tracking hold, once per stall."""
        return self.controller.on_hold(t, reason)

    def end(self) -> list[Transition]:
        """The session's last hold, at the headset time of its newest frame or transition (0.0 only for
        a session without any frame: no headset time is known)."""
        last = self.controller.transitions
        return self.controller.end_session(max(last[-1].t if last else 0.0, self.t))


class ArmStage:
    """Goals -> the arm; the arm's state out at ``state_hz`` of headset time.

    ``latencies_ns`` holds, per frame, the time from its arrival to the arm having that frame's goals
    (the per-frame path of the benchmarks, "frame to robot target").
    """

    name = "arm"

    def __init__(self, robot: RobotPlugin, state_hz: float) -> None:
        self.robot = robot
        self.period = 1.0 / state_hz
        self.latencies_ns = Recent(100_000)
        self._next_state = 0.0
        self._last_frame: tuple[float, float] | None = None  # (headset t, perf_counter at arrival)

    def start(self) -> None:
        self._next_state, self._last_frame = 0.0, None
        self.robot.new_session()

    def goal(self, goal: Goal) -> None:
        self.robot.goal(goal)

    def hold(self) -> None:
        """Stop the arm and drop what is queued (the session ended, or a stage failed)."""
        self.robot.goal(HoldGoal())

    def frame(self, t: float, received_ns: int) -> ArmState | None:
        """A frame at headset time ``t`` went through: the state, when one is due."""
        self._last_frame = (t, time.perf_counter())
        self.robot.advance(t)
        self.latencies_ns.append(time.perf_counter_ns() - received_ns)
        if t < self._next_state:
            return None
        state = self.robot.state()
        if state is None:
            return None
        self._next_state = max(self._next_state + self.period, t)
        return state

    def headset_time(self) -> float:
        """Now on the client's clock: the newest frame's time, plus the wall time since it arrived
        for an arm on the wall clock."""
        if self._last_frame is None:
            return 0.0
        t, at = self._last_frame
        return t + (time.perf_counter() - at) if self.robot.realtime else t


def palm_of(window: Window) -> FloatArray:
    """The newest palm of a window, headset world frame."""
    palm: FloatArray = window.joints[-1, PALM]
    return palm
