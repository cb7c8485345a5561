"""The controller (III-D): phase policies, the grasp and the place, and the robot goals they ask for.

Objects are predicted until the operator grasps; the robot then grasps the object the operator
grasped (whatever it previewed), and slots are predicted until the release, when the robot places
into the slot the held object was released in. Hence a wrong prediction costs time, never the task.

::

    object phase:  idle <-> preview -> commit  --grasp-->  slot phase: idle <-> preview -> commit
         ^                                                                        |
         +-------------------------------- place <--------------release----------+

``hold`` stops the arm where it is while tracking is lost (the state is kept and resumed afterwards).
Every transition carries its reason and comes out as a ``Transition`` (headset-frame target for the
client, robot-frame goal for the arm).

The session's phase, held object, slot entry and scene are not the controller's: it reads them from
the session state (``ControlView``; the pipeline's ``SessionState``), which the pipeline changes after
the controller has seen the interaction. The controller owns only its phase policy and the tracking
hold.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np

from ahead.control.policy import Decision, PhasePolicy, PhaseThresholds, PolicyConfig, State, ThresholdsConfig
from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import FloatArray
from ahead.core.intent import Interaction, Phase, Prediction, SessionView, Steering
from ahead.core.resampler import HoldReason
from ahead.errors import ControllerError
from ahead.motion.goals import Goal, GraspGoal, HoldGoal, HoverGoal, PlaceGoal

ControllerState = Literal["idle", "preview", "commit", "grasp", "place", "hold"]


@dataclass(frozen=True, slots=True)
class Transition:
    t: float
    phase: Phase
    previous: str
    state: ControllerState
    target_id: str | None
    target: FloatArray | None  # (3,) headset world frame
    candidates: tuple[str, ...] | None
    reason: str
    goal: Goal | None  # robot base frame; None: nothing new for the arm


class ControlView(SessionView, Protocol):
    """What the controller reads of the session (``ahead.pipeline.state.SessionState``)."""

    @property
    def robot_scene(self) -> RobotScene: ...


@dataclass
class Controller:
    session: ControlView
    thresholds: ThresholdsConfig
    steering: dict[Phase, Steering]
    config: PolicyConfig = field(default_factory=PolicyConfig)

    def __post_init__(self) -> None:
        self.held = False  # tracking lost: the arm is holding
        self.policy = self._policy(self.session.phase)
        # The latest, for inspection (the recording keeps them all): a Transition with its goal is about
        # 0.5 KB, and 10,000 of them (about an hour of pick-and-place) grew the service by 5 MB.
        self.transitions: deque[Transition] = deque(maxlen=500)

    @property
    def phase(self) -> Phase:
        return self.session.phase

    @property
    def scene(self) -> RobotScene:
        return self.session.robot_scene

    # ------------------------------------------------------------------ inputs

    def on_prediction(self, p: Prediction) -> list[Transition]:
        """One frame's prediction: a ready one steps the phase policy, a held one may pause the arm."""
        if p.phase is not self.phase:
            raise ControllerError(f"a {p.phase} prediction in the {self.phase} phase")
        if p.hold is not None:  # no window: a lost hand pauses the arm, a warming-up window does not
            return (
                [] if p.hold is HoldReason.WARMING_UP else self.on_hold(p.t, f"hand tracking {p.hold.value}")
            )
        assert p.palm is not None
        return self.on_intent(p.t, p.candidates, p.probs, p.palm, p.selected)

    def on_intent(
        self,
        t: float,
        ids: tuple[str, ...],
        probs: tuple[float, ...] | list[float],
        palm: FloatArray,
        selected: str | None,
    ) -> list[Transition]:
        """A ready intent of the current phase, with the palm (world) of its frame."""
        out = []
        if self.held:
            self.held = False
            out.append(self._resume(t))
        decision = self.policy.step(t, ids, probs, palm, selected)
        if decision is not None:
            out.append(self._from_decision(decision))
        return self._log(out)

    def on_hold(self, t: float, reason: str) -> list[Transition]:
        """Tracking lost or gapped: stop a hover in progress (a grasp or place runs to its end)."""
        if self.held or self.policy.state is State.IDLE:
            return []
        self.held = True
        pause = HoldGoal(abort=False)
        return self._log(
            [Transition(t, self.phase, self.policy.state.value, "hold", None, None, None, reason, pause)]
        )

    def on_interaction(self, item: Interaction, palm: FloatArray | None) -> list[Transition]:
        """A grasp or release, seen before the session state applies it (the pipeline's order)."""
        if item.kind == "grasp":
            return self._log([self._grasp(item)])
        if item.kind == "release":
            return self._log([self._place(item, palm)])
        # abandon (a redone data-collection trial): forget everything, stop the arm.
        previous = self.policy.state.value
        self.held = False
        self.policy = self._policy(Phase.OBJECT)
        return self._log(
            [
                Transition(
                    item.t, Phase.OBJECT, previous, "idle", None, None, None, "trial abandoned", HoldGoal()
                )
            ]
        )

    def end_session(self, t: float) -> list[Transition]:
        """The operator went away: hold the arm and start over at the next session."""
        previous = self.policy.state.value
        self.held = False
        self.policy = self._policy(Phase.OBJECT)
        return self._log(
            [Transition(t, Phase.OBJECT, previous, "hold", None, None, None, "session ended", HoldGoal())]
        )

    # ------------------------------------------------------------------ transitions

    def _grasp(self, item: Interaction) -> Transition:
        holding = self.session.holding
        if self.phase is not Phase.OBJECT or holding is not None:
            raise ControllerError(f"grasp of {item.id!r} while holding {holding!r}")
        if item.id is None:
            raise ControllerError("grasp without an object id")
        obj = self.scene.object(item.id)
        previous = self.policy.state.value
        was = self.policy.target_id
        reason = f"operator grasped {item.id}" + (
            f" (robot had committed to {was})" if was not in (None, item.id) and previous == "commit" else ""
        )
        self.held = False
        self.policy = self._policy(Phase.SLOT)
        centroid = self.scene.scene.objects[self.scene.scene.object_ids.index(item.id)].position
        goal = GraspGoal(item.id, obj.centre, obj.size, obj.yaw)
        return Transition(item.t, Phase.OBJECT, previous, "grasp", item.id, centroid, None, reason, goal)

    def _place(self, item: Interaction, palm: FloatArray | None) -> Transition:
        if self.phase is not Phase.SLOT or self.session.holding is None:
            raise ControllerError(f"release of {item.id!r} while holding nothing")
        slot_id, why = self._release_slot(item, palm)
        previous = self.policy.state.value
        slot = self.scene.slot(slot_id)
        world = self.scene.scene.slots[self.scene.scene.slot_ids.index(slot_id)].centre
        self.held = False
        self.policy = self._policy(Phase.OBJECT)
        goal = PlaceGoal(slot_id, slot.centre, slot.radius)
        return Transition(item.t, Phase.SLOT, previous, "place", slot_id, world, None, why, goal)

    def _release_slot(self, item: Interaction, palm: FloatArray | None) -> tuple[str, str]:
        """Where the operator put the object: the UI's slot, the slot it entered, the slot around
        the palm, the committed slot, or the slot nearest the palm, in that order."""
        if item.slot_id is not None:
            return item.slot_id, f"operator released into {item.slot_id}"
        entered = self.session.slot_entry
        if entered is not None:
            return entered, f"released after entering {entered}"
        slots = self.scene.scene.slots
        if palm is not None and slots:
            d = [float(np.linalg.norm(np.asarray(palm) - s.centre)) for s in slots]
            inside = [s.id for s, di in zip(slots, d, strict=True) if di <= s.radius]
            if inside:
                return inside[0], f"released with the palm inside {inside[0]}"
        if self.policy.state is State.COMMIT and self.policy.target_id is not None:
            return self.policy.target_id, f"released; committed to {self.policy.target_id}"
        if palm is not None and slots:
            k = int(np.argmin([float(np.linalg.norm(np.asarray(palm) - s.centre)) for s in slots]))
            return slots[k].id, f"released nearest {slots[k].id}"
        raise ControllerError("release with no slot in the scene")

    def _from_decision(self, d: Decision) -> Transition:
        goal: Goal | None = None
        if d.point is not None:
            point = self.scene.calibration.point_to_robot(d.point)
            yaw = None
            if d.state is State.COMMIT and self.phase is Phase.OBJECT and d.target_id is not None:
                yaw = self.scene.object(d.target_id).yaw  # pre-align the fingers with the box
            goal = HoverGoal(point, yaw)
        candidates = d.candidates if d.state is State.PREVIEW else None
        return Transition(
            d.t,
            self.phase,
            d.previous.value,
            d.state.value,
            d.target_id if d.state is State.COMMIT else None,
            d.point,
            candidates,
            d.reason,
            goal,
        )

    def _resume(self, t: float) -> Transition:
        p = self.policy
        point = p.history[-1].point if p.history else None
        goal = HoverGoal(self.scene.calibration.point_to_robot(point)) if point is not None else None
        return Transition(
            t,
            self.phase,
            "hold",
            p.state.value,
            p.target_id if p.state is State.COMMIT else None,
            point,
            p.candidates if p.state is State.PREVIEW else None,
            "tracking back",
            goal,
        )

    def _policy(self, phase: Phase) -> PhasePolicy:
        limits: PhaseThresholds = getattr(self.thresholds, phase.value)
        if phase is Phase.OBJECT:
            centroids = {o.id: o.position for o in self.scene.scene.objects}
        else:
            centroids = {s.id: s.centre for s in self.scene.scene.slots}
        return PhasePolicy(centroids, limits.d_top1, limits.d_top3, self.steering[phase], self.config)

    def _log(self, out: list[Transition]) -> list[Transition]:
        self.transitions.extend(out)
        return out
