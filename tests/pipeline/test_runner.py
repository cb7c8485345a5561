"""The session pipeline: stage order, the session state's one owner, explicit session and scene calls,
and a failing stage that holds the arm and ends the session instead of vanishing into a log line.

Real stages, the real Nearest model and headset interface; the arm is a recording ``RobotPlugin``
(the contract, not our code) and the sink collects what the service would send.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
import pytest
from ahead_plugins.intent.nearest import NearestConfig, NearestIntent
from ahead_plugins.interface.headset import HeadsetConfig, HeadsetInterface
from ahead_plugins.interface.ui import UiConfig, UiInterface

from ahead.control.controller import Transition
from ahead.control.policy import PhaseThresholds, ThresholdsConfig
from ahead.control.robot_scene import RobotScene
from ahead.core.frames import Calibration
from ahead.core.intent import Phase, Prediction
from ahead.core.scene import Scene
from ahead.core.transform import Features
from ahead.errors import PluginError
from ahead.motion.arm import ArmState
from ahead.motion.goals import Goal, HoldGoal, HoverGoal
from ahead.pipeline import EventIn, FrameIn, Pipeline, SelectIn, SessionState, StageFailed
from ahead.pipeline.stages import ArmStage, ControlStage, IntentStage, ResampleStage, TransformStage
from ahead.plugins import Interface, PluginConfig, RobotPlugin
from ahead.protocol.convert import frame_to_sample
from ahead.protocol.messages import Cue, Error, Event, Frame, Select
from ahead.synth.scripted import scripted_trials

SCENE = Scene(
    objects=(
        Scene.cuboid("a", (0.0, 0.03, -0.45), (0.05, 0.06, 0.05)),
        Scene.cuboid("b", (0.25, 0.03, -0.45), (0.05, 0.06, 0.05)),
    ),
    slots=(Scene.sphere("s1", (-0.3, 0.1, -0.4), 0.1), Scene.sphere("s2", (0.3, 0.1, -0.3), 0.1)),
)
OTHER = Scene(objects=(Scene.cuboid("c", (0.1, 0.03, -0.5), (0.05, 0.06, 0.05)),), slots=SCENE.slots)
CAL = Calibration(np.array([0.6, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 0.0]))
THRESHOLDS = ThresholdsConfig(
    object=PhaseThresholds(d_top1=0.15, d_top3=0.3), slot=PhaseThresholds(d_top1=0.15, d_top3=0.3)
)


class ArmConfig(PluginConfig):
    type: Literal["recorder"] = "recorder"


class RecordingArm(RobotPlugin):
    """Takes goals and reports a fixed state, as the contract says; ``fail`` makes ``goal`` raise."""

    name = "recorder"
    Config = ArmConfig
    realtime = False

    def __init__(self) -> None:
        super().__init__(ArmConfig())
        self.goals: list[Goal] = []
        self.advanced: list[float] = []
        self.fail = False

    async def start(self, scene: RobotScene) -> None: ...
    async def stop(self) -> None: ...

    def goal(self, goal: Goal) -> None:
        if self.fail and not isinstance(goal, HoldGoal):
            raise RuntimeError("the arm's driver broke")
        self.goals.append(goal)

    def state(self) -> ArmState:
        return ArmState((0.0,) * 6, np.zeros(3), np.eye(3), 0.085, False, "idle", None)  # type: ignore[arg-type]

    def advance(self, t: float) -> None:
        self.advanced.append(t)


class Collected:
    """The sink: every output in order, as (kind, value)."""

    def __init__(self) -> None:
        self.out: list[tuple[str, Any]] = []
        self.fail_on: str | None = None

    async def _add(self, kind: str, value: Any) -> None:
        if kind == self.fail_on:
            raise OSError("the socket is gone")
        self.out.append((kind, value))

    async def send_prediction(self, p: Prediction, received_ns: int) -> None:
        await self._add("prediction", p)

    async def send_transition(self, tr: Transition) -> None:
        await self._add("transition", tr)

    async def send_arm(self, state: ArmState, t: float) -> None:
        await self._add("arm", t)

    async def send_scene(self, scene: Scene) -> None:
        await self._add("scene", scene)

    async def send_cue(self, cue: Cue) -> None:
        await self._add("cue", cue)

    async def send_error(self, error: Error) -> None:
        await self._add("error", error)

    def kinds(self) -> list[str]:
        return [k for k, _ in self.out]

    def predictions(self) -> list[Prediction]:
        return [v for k, v in self.out if k == "prediction"]


def pipeline(
    model: NearestIntent | None = None, robot: bool = True
) -> tuple[Pipeline, Collected, RecordingArm]:
    state = SessionState(SCENE, CAL)
    interface = HeadsetInterface(HeadsetConfig())
    arm = RecordingArm()
    sink = Collected()
    p = Pipeline(
        state,
        resample=ResampleStage(30, 0.5, 0.1),
        transform=TransformStage(),
        intent=IntentStage(model or NearestIntent(NearestConfig()), interface),
        control=ControlStage(state, interface, THRESHOLDS) if robot else None,
        arm=ArmStage(arm, 30.0) if robot else None,
        sink=sink,
    )
    return p, sink, arm


async def feed(p: Pipeline, messages: list[Frame | Event]) -> None:
    for m in messages:
        if isinstance(m, Frame):
            await p.frame(FrameIn(m, frame_to_sample(m), 0))
        else:
            await p.event(EventIn(m, 0))


def trial(obj: str = "a", slot: str = "s1") -> list[Frame | Event]:
    return list(scripted_trials(SCENE, [(obj, slot)]))


async def test_a_trial_flows_through_every_stage_in_order() -> None:
    p, sink, arm = pipeline()
    await p.start_session("s", mirror=False)
    await feed(p, trial())
    preds = sink.predictions()
    assert not preds[0].ready and preds[0].hold is not None  # the window warms up first
    ready = [x for x in preds if x.ready]
    assert ready and all(x.palm is not None and len(x.probs) == len(x.candidates) for x in ready)
    # objects until the grasp, slots until the release, objects again after it
    phases = [x.phase for x in preds]
    first_slot = phases.index(Phase.SLOT)
    assert all(ph is Phase.OBJECT for ph in phases[:first_slot])
    assert preds[-1].phase is Phase.OBJECT and p.state.holding is None
    states = [tr.state for k, tr in sink.out if k == "transition"]
    assert "grasp" in states and "place" in states
    # every goal reached the arm; the arm followed the frames' clock; states were published
    assert len(arm.goals) == sum(1 for k, tr in sink.out if k == "transition" and tr.goal is not None)
    assert arm.advanced == [x.t for x in preds]
    assert "arm" in sink.kinds() and not any(p.errors.values())


async def test_a_frame_sends_its_transitions_then_its_prediction_then_the_arm_state() -> None:
    p, sink, _ = pipeline()
    await p.start_session("s", mirror=False)
    await feed(p, trial())
    kinds = sink.kinds()
    for i, k in enumerate(kinds):
        if k == "transition" and sink.out[i][1].state in ("preview", "commit"):
            # a frame's transitions come before that frame's prediction (the same t)
            nxt = kinds.index("prediction", i)
            assert sink.out[nxt][1].t == sink.out[i][1].t
    first_arm = kinds.index("arm")
    assert kinds[first_arm - 1] == "prediction"  # the state goes out after the frame's prediction


async def test_without_a_robot_the_phase_still_follows_grasps_and_releases() -> None:
    p, sink, _ = pipeline(robot=False)
    await p.start_session("s", mirror=False)
    msgs = trial()
    grasp = next(i for i, m in enumerate(msgs) if isinstance(m, Event) and m.kind == "grasp")
    await feed(p, msgs[: grasp + 1])
    assert p.state.phase is Phase.SLOT and p.state.holding == "a"
    assert "transition" not in sink.kinds() and "arm" not in sink.kinds()


async def test_a_scene_change_is_explicit_and_resets_the_session_state() -> None:
    p, sink, _ = pipeline()
    await p.start_session("s", mirror=False)
    msgs = trial()
    grasp = next(i for i, m in enumerate(msgs) if isinstance(m, Event) and m.kind == "grasp")
    await feed(p, msgs[: grasp + 1])
    assert p.state.holding == "a"
    await p.change_scene(OTHER)
    assert sink.out[-1] == ("scene", OTHER)
    assert p.state.phase is Phase.OBJECT and p.state.holding is None
    assert p.state.robot_scene.scene is OTHER  # the robot's scene follows: one owner, no stale copy
    await feed(p, [m for m in msgs[grasp + 1 :] if isinstance(m, Frame)][:5])
    assert sink.predictions()[-1].candidates == ("c",)


async def test_ending_the_session_holds_the_arm_and_starts_over() -> None:
    p, sink, arm = pipeline()
    await p.start_session("s", mirror=False)
    msgs = trial()
    await feed(p, msgs[: len(msgs) // 3])
    await p.end_session()
    assert isinstance(arm.goals[-1], HoldGoal)
    assert sink.out[-1][0] == "transition" and sink.out[-1][1].reason == "session ended"
    assert p.state.session_id is None and p.state.phase is Phase.OBJECT


async def test_a_session_that_never_left_idle_ends_with_a_hold_at_its_last_frame() -> None:
    p, sink, _ = pipeline()
    await p.start_session("s", mirror=False)
    msgs = [m for m in trial() if isinstance(m, Frame)][:20]  # under a window: nothing happens
    await feed(p, msgs)
    assert not [v for k, v in sink.out if k == "transition"]
    await p.end_session()
    hold = sink.out[-1][1]
    assert hold.state == "hold" and hold.reason == "session ended"
    assert hold.t == pytest.approx(msgs[-1].t)  # not 0.0


class BrokenModel(NearestIntent):
    def predict(self, features: Features, phase: Phase) -> Any:
        raise PluginError("the model file went away")


@pytest.mark.parametrize(
    ("where", "stage"),
    [("model", "intent"), ("arm", "arm"), ("sink", "sink")],
)
async def test_a_failing_stage_is_counted_holds_the_arm_and_ends_the_session(where: str, stage: str) -> None:
    p, sink, arm = pipeline(model=BrokenModel(NearestConfig()) if where == "model" else None)
    if where == "arm":
        arm.fail = True
    if where == "sink":
        sink.fail_on = "transition"
    await p.start_session("s", mirror=False)
    with pytest.raises(StageFailed) as failed:
        await feed(p, trial())
    assert failed.value.stage == stage and p.errors[stage] == 1
    assert p.failures == [failed.value]
    assert isinstance(arm.goals[-1], HoldGoal)  # the arm holds at once
    await p.end_session()  # what the ingest does next: the session ends, the state starts over
    assert p.state.session_id is None


async def test_a_hover_goal_is_in_the_robot_frame() -> None:
    p, sink, arm = pipeline()
    await p.start_session("s", mirror=False)
    await feed(p, trial())
    hover = next(g for g in arm.goals if isinstance(g, HoverGoal))
    tr = next(tr for k, tr in sink.out if k == "transition" and tr.goal is hover)
    assert np.allclose(hover.point, CAL.point_to_robot(tr.target))


class OutcomeModel(NearestIntent):
    """Nearest, noting the operator and each phase's outcome with the session's phase at the call."""

    def __init__(self, state: SessionState | None = None, fail: bool = False) -> None:
        super().__init__(NearestConfig())
        self.state = state
        self.fail = fail
        self.calls: list[tuple[Any, ...]] = []

    def set_operator(self, operator: str | None) -> None:
        self.calls.append(("operator", operator))

    def outcome(self, phase: Phase, index: int | None) -> None:
        if self.fail:
            raise RuntimeError("the adapter broke")
        self.calls.append(("outcome", phase, index, self.state.phase if self.state else None))


def outcome_pipeline(interface: Interface | None = None, fail: bool = False) -> tuple[Pipeline, OutcomeModel]:
    state = SessionState(SCENE, CAL)
    model = OutcomeModel(state, fail)
    p = Pipeline(
        state,
        resample=ResampleStage(30, 0.5, 0.1),
        transform=TransformStage(),
        intent=IntentStage(model, interface or HeadsetInterface(HeadsetConfig())),
        sink=Collected(),
    )
    return p, model


async def test_the_operator_is_the_sessions_and_the_model_is_told_after_a_reset() -> None:
    p, model = outcome_pipeline()
    await p.start_session("s", mirror=False, operator="alice")
    assert p.state.operator == "alice" and model.calls == [("operator", "alice")]
    await p.change_scene(OTHER)  # the same operator goes on in the new scene
    assert p.state.operator == "alice" and model.calls[-1] == ("operator", "alice")
    await p.end_session()
    assert p.state.operator is None
    await p.start_session("t", mirror=False)
    assert p.state.operator is None and model.calls[-1] == ("operator", None)


async def test_each_phase_ends_with_its_true_target_before_the_session_moves_on() -> None:
    p, model = outcome_pipeline()
    await p.start_session("s", mirror=False, operator="alice")
    messages = trial("b", "s2")
    assert any(isinstance(m, Event) and m.kind == "slot_entry" and m.slot_id == "s2" for m in messages)
    await feed(p, messages)
    outcomes = [c for c in model.calls if c[0] == "outcome"]
    # b is object 1 and s2 slot 1 in scene order; the state was still in the phase that ended
    assert outcomes == [("outcome", Phase.OBJECT, 1, Phase.OBJECT), ("outcome", Phase.SLOT, 1, Phase.SLOT)]


async def test_a_release_without_a_known_slot_and_an_abandon_have_no_target() -> None:
    p, model = outcome_pipeline()
    await p.start_session("s", mirror=False)
    for m in (Event(t=1.0, kind="grasp", object_id="a"), Event(t=2.0, kind="release", object_id="a")):
        await p.event(EventIn(m, 0))
    await p.event(EventIn(Event(t=3.0, kind="grasp", object_id="b"), 0))
    await p.event(EventIn(Event(t=4.0, kind="trial_redo"), 0))  # abandons the carry
    assert [c[1:3] for c in model.calls if c[0] == "outcome"] == [
        (Phase.OBJECT, 0),
        (Phase.SLOT, None),
        (Phase.OBJECT, 1),
        (Phase.SLOT, None),
    ]
    assert p.state.phase is Phase.OBJECT


async def test_a_ui_execute_names_its_slot_over_the_last_slot_entered() -> None:
    p, model = outcome_pipeline(UiInterface(UiConfig()))
    await p.start_session("s", mirror=False)
    await p.select(SelectIn(Select(t=1.0, target="object", id="a"), 0))
    await p.select(SelectIn(Select(t=1.1, target="object", id="a", action="execute"), 0))
    await p.event(EventIn(Event(t=1.5, kind="slot_entry", slot_id="s1"), 0))
    await p.select(SelectIn(Select(t=2.0, target="slot", id="s2"), 0))
    await p.select(SelectIn(Select(t=2.1, target="slot", id="s2", action="execute"), 0))
    assert [c[1:3] for c in model.calls if c[0] == "outcome"] == [(Phase.OBJECT, 0), (Phase.SLOT, 1)]


async def test_a_failing_outcome_hook_is_the_intent_stages_failure() -> None:
    p, _ = outcome_pipeline(fail=True)
    await p.start_session("s", mirror=False, operator="alice")
    with pytest.raises(StageFailed) as failed:
        await p.event(EventIn(Event(t=1.0, kind="grasp", object_id="a"), 0))
    assert failed.value.stage == "intent" and p.errors["intent"] == 1
    assert p.state.phase is Phase.OBJECT  # the state did not move on past the failure
