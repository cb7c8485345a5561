"""The controller: phase switch on grasp and release, goals in the robot frame, holds, illegal moves."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from ahead.config import PhaseThresholds, ThresholdsConfig
from ahead.control.controller import Controller, Transition
from ahead.control.robot_scene import RobotScene
from ahead.core.frames import Calibration
from ahead.core.geometry import quat_from_axis_angle
from ahead.core.scene import Scene
from ahead.errors import ControllerError
from ahead.motion.goals import GraspGoal, HoldGoal, HoverGoal, PlaceGoal
from ahead.pipeline.state import SessionState
from ahead.plugins import Interaction, Phase, Steering

SCENE = Scene(
    objects=(
        Scene.cuboid("a", (0.0, 0.04, 0.0), (0.05, 0.08, 0.05)),
        Scene.cuboid("b", (0.3, 0.03, 0.1), (0.04, 0.06, 0.06), quat_from_axis_angle((0, 1, 0), 0.5)),
    ),
    slots=(Scene.sphere("s1", (-0.6, 0.15, 0.2), 0.15), Scene.sphere("s2", (0.6, 0.15, 0.2), 0.15)),
)
# The robot across the table, facing the operator (as configs/default.yaml).
CAL = Calibration(np.array([0.8, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 0.0]))
THRESHOLDS = ThresholdsConfig(
    object=PhaseThresholds(d_top1=0.1, d_top3=0.2), slot=PhaseThresholds(d_top1=0.2, d_top3=0.3)
)


class Rig:
    """The controller over a session state, changed in the pipeline's order: the controller sees an
    interaction first, then the state applies it."""

    def __init__(self, steering: Steering) -> None:
        self.state = SessionState(SCENE, CAL)
        self.c = Controller(self.state, THRESHOLDS, {Phase.OBJECT: steering, Phase.SLOT: steering})

    def __getattr__(self, name: str) -> Any:
        return getattr(self.c, name)

    def on_interaction(self, item: Interaction, palm: np.ndarray | None) -> list[Transition]:
        out = self.c.on_interaction(item, palm)
        self.state.apply(item)
        return out

    def on_slot_entry(self, slot_id: str) -> None:
        self.state.enter_slot(slot_id)

    @property
    def holding(self) -> str | None:
        return self.state.holding

    def end_session(self, t: float) -> list[Transition]:
        out = self.c.end_session(t)
        self.state.end()
        return out


def controller(steering: Steering = Steering.GATED) -> Rig:
    return Rig(steering)


def test_robot_scene_maps_boxes_through_the_calibration() -> None:
    rs = RobotScene.build(SCENE, CAL)
    b, box = rs.object("b"), SCENE.objects[1]
    assert np.allclose(b.centre, CAL.point_to_robot(box.position)) and b.upright
    # the box's footprint corners in the robot frame, from (centre, size, yaw), equal the mapped corners
    c, s = math.cos(b.yaw), math.sin(b.yaw)
    local = np.array([[sx * b.size[0] / 2, sy * b.size[1] / 2] for sx in (-1, 1) for sy in (-1, 1)])
    ours = b.centre[:2] + local @ np.array([[c, s], [-s, c]])
    mapped = CAL.point_to_robot(box.corners())[:, :2]
    for p in ours:
        assert np.min(np.linalg.norm(mapped - p, axis=1)) < 1e-9
    assert np.allclose(rs.slot("s2").centre, CAL.point_to_robot(SCENE.slots[1].centre))


def test_commit_goal_hovers_over_the_target_in_robot_coordinates() -> None:
    c = controller()
    ids = SCENE.object_ids
    out = c.on_intent(0.0, ids, [0.9, 0.1], np.array([0.0, 0.1, 0.0]), None)
    assert [t.state for t in out] == ["commit"]
    goal = out[0].goal
    assert isinstance(goal, HoverGoal) and np.allclose(
        goal.point, CAL.point_to_robot(SCENE.objects[0].position)
    )
    assert goal.yaw == pytest.approx(RobotScene.build(SCENE, CAL).object("a").yaw)
    assert np.allclose(out[0].target, SCENE.objects[0].position)  # headset frame for the client


def test_grasp_takes_the_object_the_operator_grasped_then_slots_then_place() -> None:
    c = controller()
    c.on_intent(0.0, SCENE.object_ids, [0.9, 0.1], np.array([0.0, 0.1, 0.0]), None)  # commits to a
    [grasp] = c.on_interaction(Interaction("grasp", "b", 1.0), None)
    assert grasp.state == "grasp" and grasp.target_id == "b" and "committed to a" in grasp.reason
    assert isinstance(grasp.goal, GraspGoal) and grasp.goal.object_id == "b"
    assert c.phase is Phase.SLOT and c.policy.state.value == "idle"
    out = c.on_intent(1.5, SCENE.slot_ids, [0.1, 0.9], np.array([0.35, 0.15, 0.2]), None)  # 0.25 m
    assert [t.state for t in out] == ["preview"] and out[0].phase is Phase.SLOT
    c.on_slot_entry("s1")  # the object went into s1 after all
    [place] = c.on_interaction(Interaction("release", "b", 2.0), np.array([-0.6, 0.15, 0.2]))
    assert place.state == "place" and place.target_id == "s1" and "entering s1" in place.reason
    assert isinstance(place.goal, PlaceGoal) and np.allclose(
        place.goal.centre, CAL.point_to_robot((-0.6, 0.15, 0.2))
    )
    assert c.phase is Phase.OBJECT and c.holding is None


def test_release_without_slot_entry_uses_the_slot_around_the_palm() -> None:
    c = controller()
    c.on_interaction(Interaction("grasp", "a", 1.0), None)
    [place] = c.on_interaction(Interaction("release", "a", 2.0), np.array([0.62, 0.18, 0.25]))
    assert place.target_id == "s2" and "inside s2" in place.reason
    c.on_interaction(Interaction("grasp", "b", 3.0), None)
    [place] = c.on_interaction(Interaction("release", "b", 4.0, slot_id="s1"), None)  # the UI names it
    assert place.target_id == "s1"


def test_grasp_while_holding_and_release_while_empty_raise() -> None:
    c = controller()
    with pytest.raises(ControllerError, match="holding nothing"):
        c.on_interaction(Interaction("release", "a", 0.0), None)
    c.on_interaction(Interaction("grasp", "a", 1.0), None)
    with pytest.raises(ControllerError, match="while holding 'a'"):
        c.on_interaction(Interaction("grasp", "b", 2.0), None)


def test_tracking_loss_holds_and_the_goal_resumes() -> None:
    c = controller()
    assert c.on_hold(0.0, "untracked") == []  # idle: nothing to stop
    c.on_intent(0.1, SCENE.object_ids, [0.9, 0.1], np.array([0.0, 0.1, 0.0]), None)
    [hold] = c.on_hold(0.2, "hand tracking untracked")
    assert hold.state == "hold" and isinstance(hold.goal, HoldGoal)
    assert c.on_hold(0.3, "hand tracking untracked") == []  # once
    out = c.on_intent(0.4, SCENE.object_ids, [0.9, 0.1], np.array([0.0, 0.1, 0.0]), None)
    assert [(t.previous, t.state, t.reason) for t in out] == [("hold", "commit", "tracking back")]
    assert isinstance(out[0].goal, HoverGoal)


def test_session_end_holds_and_resets() -> None:
    c = controller()
    c.on_interaction(Interaction("grasp", "a", 1.0), None)
    [end] = c.end_session(2.0)
    assert end.state == "hold" and isinstance(end.goal, HoldGoal) and c.phase is Phase.OBJECT
