"""The motion primitives driven against a perfect arm and a fake gripper, tick by tick."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pytest

from ahead.core.geometry import FloatArray
from ahead.errors import RobotError
from ahead.motion import ur10e
from ahead.motion.executor import GripperState, MotionConfig, MotionExecutor, Setpoint
from ahead.motion.goals import GraspGoal, HoldGoal, HoverGoal, PlaceGoal
from ahead.motion.kinematics import UR10eKinematics

CFG = MotionConfig()
DT = CFG.dt
FRONT_HOME_Q = ur10e.HOME_Q  # tool down over the table (+x)
SPEED = np.array(ur10e.JOINT_SPEED_LIMITS)
LIN = CFG.limits
BOX = GraspGoal("box", centre=np.array([0.7, 0.1, 0.03]), size=np.array([0.05, 0.04, 0.06]), yaw=0.2)
SLOT = PlaceGoal("slot", centre=np.array([0.4, 0.5, 0.15]), radius=0.15)
TOL = 1 + 1e-6


@pytest.fixture(scope="module")
def kin() -> UR10eKinematics:
    return UR10eKinematics()


@dataclass
class FakeGripper:
    """A 2F-85 that takes 0.3 s for any move and stops on a box found between its fingers."""

    boxes: dict[str, GraspGoal]
    width: float = CFG.gripper_open_m
    holding: bool = False
    _goal: float = CFG.gripper_open_m
    _rate: float = 0.0

    def step(self, command: float, tcp: FloatArray) -> GripperState:
        if command != self._goal:
            self._goal = command
            self._rate = abs(command - self.width) / 0.3
        stop_at = self._goal
        if self._goal < self.width:  # closing: meet whatever box is between the pads
            for box in self.boxes.values():
                c, s = box.centre, box.size
                inside = np.linalg.norm(tcp[:2] - c[:2]) < 0.01 and c[2] - s[2] / 2 < tcp[2] < c[2] + s[2] / 2
                if inside:
                    stop_at = max(stop_at, float(min(s[0], s[1])))
        else:
            self.holding = False
        moving = abs(self.width - stop_at) > 1e-12
        self.width += float(np.clip(stop_at - self.width, -self._rate * DT, self._rate * DT))
        self.holding = self.holding or (stop_at > self._goal and abs(self.width - stop_at) < 1e-12)
        return GripperState(width_m=self.width, holding=self.holding, moving=moving)


@dataclass
class Rig:
    """A perfect arm (it reaches every set-point) that checks the joint and Cartesian limits each tick."""

    ex: MotionExecutor
    gripper: FakeGripper
    log: list[Setpoint] = field(default_factory=list)
    state: GripperState = field(default_factory=lambda: GripperState(CFG.gripper_open_m, False, False))
    seconds: float = 0.0

    def tick(self) -> Setpoint:
        q_prev = self.log[-1].q if self.log else self.ex.q
        t0 = time.perf_counter()
        sp = self.ex.tick(q_prev, self.state)
        self.seconds += time.perf_counter() - t0
        assert np.all(np.abs(sp.q - q_prev) <= SPEED * DT * TOL), (sp.q - q_prev) / DT
        self.log.append(sp)
        self.state = self.gripper.step(sp.gripper_width_m, sp.tcp)
        return sp

    def run(self, until: Callable[[], bool] | None = None, limit: int = 6000) -> None:
        for _ in range(limit):
            self.tick()
            if (until or (lambda: not self.ex.busy))():
                return
        raise AssertionError(f"still {self.ex.phase} after {limit} ticks")

    def cartesian_limits_held(self, start: int = 0, end: int | None = None, stop: bool = False) -> None:
        """Finite differences of the TCP and yaw set-points stay within the per-axis limits (a hold's
        braking: within the stop limits)."""
        pose = np.array([[*sp.tcp, sp.yaw] for sp in self.log[start:end]])
        top = {1: (LIN.velocity, LIN.yaw_velocity), 2: (LIN.acceleration, LIN.yaw_acceleration)}
        top[3] = (LIN.jerk, LIN.yaw_jerk)
        if stop:
            top[2] = (LIN.stop_acceleration, LIN.stop_yaw_acceleration)
            top[3] = (LIN.stop_jerk, LIN.stop_yaw_jerk)
        for order, (lin, ang) in top.items():
            deriv = np.abs(np.diff(pose, n=order, axis=0)) / DT**order
            assert deriv[:, :3].max() <= lin * TOL + 1e-9, (order, deriv[:, :3].max())
            assert deriv[:, 3].max() <= ang * TOL + 1e-9, (order, deriv[:, 3].max())

    def phases(self, start: int = 0) -> list[str]:
        out: list[str] = []
        for sp in self.log[start:]:
            if not out or out[-1] != sp.phase:
                out.append(sp.phase)
        return out

    def runs(self, phase: str, start: int = 0) -> list[list[Setpoint]]:
        """The stretches of consecutive ticks spent in ``phase``."""
        out: list[list[Setpoint]] = []
        prev = ""
        for sp in self.log[start:]:
            if sp.phase == phase:
                if prev != phase:
                    out.append([])
                out[-1].append(sp)
            prev = sp.phase
        return out


def make_rig(kin: UR10eKinematics, q0: FloatArray = FRONT_HOME_Q, **boxes: GraspGoal) -> Rig:
    return Rig(MotionExecutor(CFG, kin, q0), FakeGripper(dict(boxes)))


def same_yaw(a: float, b: float) -> bool:
    return abs(math.remainder(a - b, math.pi)) < 1e-6


def test_hover_redirect_grasp_and_place(kin: UR10eKinematics) -> None:
    rig = make_rig(kin, box=BOX)
    ex = rig.ex
    ex.goal(HoverGoal(np.array([0.6, -0.3, 0.05])))
    rig.run(lambda: ex.time >= 0.4)
    assert rig.log[-1].moving
    ex.goal(HoverGoal(np.array([0.75, 0.2, 0.08]), yaw=0.3))  # redirected mid-motion
    rig.run()
    np.testing.assert_allclose(rig.log[-1].tcp, [0.75, 0.2, 0.08 + CFG.h_clear], atol=1e-9)
    np.testing.assert_allclose(kin.fk(rig.log[-1].q)[0], [0.75, 0.2, 0.38], atol=1e-5)
    assert same_yaw(rig.log[-1].yaw, 0.3)
    assert ex.stats["clamped"] == 0

    ex.goal(HoverGoal(np.array([1.4, 0.0, 0.05])))  # outside the workspace: clamped and reported
    rig.run()
    assert ex.stats["clamped"] == 1
    assert ex.last_clamp is not None and "radius 1.400 > 1.150" in ex.last_clamp
    np.testing.assert_allclose(rig.log[-1].tcp, [1.15, 0.0, 0.35], atol=1e-9)

    start = len(rig.log)
    ex.goal(BOX)
    ex.goal(SLOT)  # queued behind the grasp
    ex.goal(HoverGoal(np.array([0.6, 0.0, 0.05])))  # remembered until the place is done
    assert ex.busy
    rig.run()
    assert rig.phases(start) == [
        "hover",
        "descend",
        "close",
        "lift",
        "hover",
        "descend",
        "open",
        "retreat",
        "hover",
    ]

    grasp_yaw = BOX.yaw + math.pi / 2  # the box is narrower along its y: the fingers close across y
    hover_z, grasp_z = 0.03 + CFG.h_clear, 0.06 - 0.03  # pads half the height (capped at 3 cm) below the top
    descents = rig.runs("descend", start)
    for descent, xy in zip(descents, (BOX.centre[:2], SLOT.centre[:2]), strict=True):
        for sp in descent:  # vertical, with the grasp yaw
            np.testing.assert_allclose(sp.tcp[:2], xy, atol=1e-9)
            assert same_yaw(sp.yaw, grasp_yaw)
        z = np.array([sp.tcp[2] for sp in descent])
        assert np.all(np.diff(z) <= 1e-12)
        assert np.max(-np.diff(z)) / DT <= CFG.approach_speed * TOL
    assert descents[0][0].tcp[2] == pytest.approx(hover_z, abs=1e-3)  # from the hover height
    [close] = rig.runs("close", start)
    np.testing.assert_allclose(close[0].tcp, [0.7, 0.1, grasp_z], atol=1e-9)
    assert close[0].gripper_width_m == 0.0
    assert (
        len(close) * DT >= 0.3 * 0.045 / 0.085 + CFG.settle_s - 2 * DT
    )  # waited for the gripper, then settled
    [lift] = rig.runs("lift", start)
    np.testing.assert_allclose(lift[-1].tcp, [0.7, 0.1, hover_z], atol=1e-9)

    release_z = CFG.release_drop_m + grasp_z  # the box bottom ends release_drop above the table
    [opening] = rig.runs("open", start)
    np.testing.assert_allclose(opening[0].tcp, [0.4, 0.5, release_z], atol=1e-9)
    assert same_yaw(opening[0].yaw, grasp_yaw)
    [retreat] = rig.runs("retreat", start)
    np.testing.assert_allclose(retreat[-1].tcp, [0.4, 0.5, 0.15 + CFG.h_clear], atol=1e-9)
    np.testing.assert_allclose(rig.log[-1].tcp, [0.6, 0.0, 0.35], atol=1e-9)

    events = ex.events()
    assert [(kind, ident) for _, kind, ident in events] == [("grasped", "box"), ("placed", "slot")]
    assert events[0][0] < events[1][0] <= ex.time
    assert ex.events() == []
    assert ex.holding_id is None
    assert ex.stats["speed_clamped"] == 0 and ex.stats["ik_failed"] == 0 and ex.stats["gripper_timeout"] == 0
    rig.cartesian_limits_held()
    print(f"mean tick {rig.seconds / len(rig.log) * 1e3:.3f} ms over {len(rig.log)} ticks")


def test_holding_id_while_carrying(kin: UR10eKinematics) -> None:
    rig = make_rig(kin, box=BOX)
    rig.ex.goal(BOX)
    rig.run(lambda: rig.ex.phase == "lift")
    assert rig.ex.holding_id == "box"
    rig.ex.goal(BOX)  # a second grasp while holding: refused, the held box is not dropped
    rig.run()
    assert [e[1:] for e in rig.ex.events()] == [("grasped", "box"), ("grasp_failed", "box")]
    assert rig.ex.holding_id == "box" and rig.log[-1].gripper_width_m == 0.0


def test_missed_grasp_fails_and_the_place_is_skipped(kin: UR10eKinematics) -> None:
    rig = make_rig(kin)  # no box on the table
    rig.ex.goal(BOX)
    rig.ex.goal(SLOT)
    rig.run()
    assert [e[1:] for e in rig.ex.events()] == [("grasp_failed", "box"), ("place_failed", "slot")]
    assert rig.ex.holding_id is None
    assert "open" not in rig.phases()


def test_box_too_wide_for_the_gripper(kin: UR10eKinematics) -> None:
    ex = MotionExecutor(CFG, kin, FRONT_HOME_Q)
    wide = GraspGoal("crate", centre=np.array([0.7, 0.0, 0.05]), size=np.array([0.12, 0.09, 0.1]), yaw=0.0)
    with pytest.raises(RobotError, match="90 mm across its narrower side"):
        ex.goal(wide)
    assert not ex.busy


def test_hold_brakes_and_drops_the_pending_hover(kin: UR10eKinematics) -> None:
    rig = make_rig(kin)
    rig.ex.goal(HoverGoal(np.array([0.9, -0.4, 0.05])))
    rig.run(lambda: rig.ex.time >= 0.5)
    rig.ex.goal(HoldGoal())
    stopped_at = len(rig.log)
    rig.run()
    assert rig.log[-1].phase == "hold"
    assert np.linalg.norm(rig.log[-1].tcp - [0.9, -0.4, 0.35]) > 0.05  # stopped on the way
    assert (len(rig.log) - stopped_at) * DT < 0.15  # braked at the stop limits
    rig.cartesian_limits_held(end=stopped_at)
    rig.cartesian_limits_held(start=stopped_at - 3, stop=True)


def test_hold_aborts_an_approach_but_not_a_descent(kin: UR10eKinematics) -> None:
    rig = make_rig(kin, box=BOX)
    rig.ex.goal(BOX)
    rig.run(lambda: rig.ex.time >= 0.3)
    rig.ex.goal(HoldGoal())
    rig.run()
    assert [e[1:] for e in rig.ex.events()] == [("aborted", "box")]
    assert "descend" not in rig.phases()

    rig.ex.goal(BOX)
    rig.ex.goal(SLOT)
    rig.run(lambda: rig.ex.phase == "descend")
    rig.ex.goal(HoldGoal())  # the grasp finishes (up to its lift); the queued place is dropped
    rig.ex.goal(HoldGoal())
    rig.run()
    assert [e[1:] for e in rig.ex.events()] == [("grasped", "box")]
    assert rig.log[-1].phase == "hold"
    assert rig.log[-1].tcp[2] == pytest.approx(0.03 + CFG.h_clear)
    rig.cartesian_limits_held(stop=True)  # the aborted approach braked under the stop limits


def test_a_pause_keeps_the_grasp_and_place_but_drops_the_hover(kin: UR10eKinematics) -> None:
    """Tracking lost for a moment (HoldGoal(abort=False)): what the operator did is still carried out."""
    rig = make_rig(kin, box=BOX)
    rig.ex.goal(BOX)
    rig.ex.goal(SLOT)
    rig.ex.goal(HoverGoal(np.array([0.9, -0.4, 0.05])))  # remembered for after the sequences...
    rig.run(lambda: rig.ex.time >= 0.3)
    rig.ex.goal(HoldGoal(abort=False))  # ...and dropped by the pause
    rig.run()
    assert [e[1:] for e in rig.ex.events()] == [("grasped", "box"), ("placed", "slot")]
    assert rig.log[-1].phase == "hold" and np.linalg.norm(rig.log[-1].tcp[:2] - [0.9, -0.4]) > 0.1
    rig.cartesian_limits_held()
    rig.ex.goal(HoverGoal(np.array([0.9, -0.4, 0.05])))
    t0 = rig.ex.time
    rig.run(lambda: rig.ex.time >= t0 + 0.3)
    rig.ex.goal(HoldGoal(abort=False))  # nothing queued: a pause is a plain hold
    rig.run()
    assert rig.log[-1].phase == "hold"
    assert np.linalg.norm(rig.log[-1].tcp - [0.9, -0.4, 0.35]) > 0.05  # stopped on the way


def test_gripper_that_never_moves_times_out(kin: UR10eKinematics) -> None:
    rig = make_rig(kin, box=BOX)
    rig.gripper.step = lambda command, tcp: GripperState(CFG.gripper_open_m, False, False)  # type: ignore[method-assign]
    rig.ex.goal(BOX)
    rig.run()
    assert rig.ex.stats["gripper_timeout"] == 1
    assert len(rig.runs("close")[0]) * DT == pytest.approx(
        CFG.gripper_close_timeout_s + CFG.settle_s, abs=2 * DT
    )
    assert [e[1] for e in rig.ex.events()] == ["grasp_failed"]


def _close_under_lag(kin: UR10eKinematics, config: MotionConfig, tau: float = 0.1) -> tuple[float, float]:
    """Grasp with an arm that trails its set-points (first-order lag, like a servo filter): the TCP
    distance between measured and commanded arm, and the joint error, when the gripper is told to close."""
    ex = MotionExecutor(config, kin, FRONT_HOME_Q)
    gripper = FakeGripper({"box": BOX})
    state = GripperState(CFG.gripper_open_m, False, False)
    qm = ex.q
    ex.goal(BOX)
    for _ in range(6000):
        sp = ex.tick(qm, state)
        if sp.gripper_width_m < config.gripper_open_m:
            tcp_gap = float(np.linalg.norm(kin.fk(qm)[0] - kin.fk(sp.q)[0]))
            return tcp_gap, float(np.max(np.abs(qm - sp.q)))
        qm = qm + (sp.q - qm) * (DT / tau)
        state = gripper.step(sp.gripper_width_m, sp.tcp)
    raise AssertionError("the gripper never closed")


def test_the_gripper_waits_for_a_lagging_arm_to_arrive(kin: UR10eKinematics) -> None:
    # tau 0.2 s: servoj's longest lookahead
    tcp_gap, joint_gap = _close_under_lag(kin, CFG, tau=0.2)
    assert joint_gap < CFG.arrive_tol_rad and tcp_gap < 0.004, (tcp_gap, joint_gap)
    # without the wait (a tolerance that always passes) the fingers closed 2.3 cm short of the box
    tcp_gap, _ = _close_under_lag(kin, CFG.model_copy(update={"arrive_tol_rad": 10.0}), tau=0.2)
    assert tcp_gap > 0.015, tcp_gap


def test_an_arm_that_never_arrives_is_given_up_on(kin: UR10eKinematics) -> None:
    ex = MotionExecutor(CFG, kin, FRONT_HOME_Q)
    ex.goal(BOX)
    state = GripperState(CFG.gripper_open_m, False, False)
    stuck = ex.q + 0.05  # the arm reports a pose it never leaves
    ticks = 0
    while ex.tick(stuck, state).gripper_width_m >= CFG.gripper_open_m:
        ticks += 1
        assert ticks < 5000
    assert ex.stats["arrive_timeout"] == 1


BACK_HOME_Q = np.array([0.0, -1.9, 1.9, -math.pi / 2, -math.pi / 2, 0.0])  # HOME_Q half a turn round


def test_from_behind_the_base_the_arm_goes_round_it(kin: UR10eKinematics) -> None:
    """With the tool behind the base (-x), the move to the table in front is routed round the base."""
    rig = make_rig(kin, q0=BACK_HOME_Q)
    assert rig.ex.q[0] == 0.0 and kin.fk(BACK_HOME_Q)[0][0] < 0
    rig.ex.goal(HoverGoal(np.array([0.6, 0.0, 0.05])))
    rig.run()
    assert rig.ex.stats["ik_failed"] == 0
    assert min(math.hypot(sp.tcp[0], sp.tcp[1]) for sp in rig.log) >= CFG.workspace.min_radius
    np.testing.assert_allclose(kin.fk(rig.log[-1].q)[0], [0.6, 0.0, 0.35], atol=1e-5)
    rig.cartesian_limits_held()


def test_joint_speed_limit_near_the_base(kin: UR10eKinematics) -> None:
    """Near the base axis a fast Cartesian move needs more than the joints can give: they lag, not jump."""
    rig = make_rig(kin)
    rig.ex.goal(HoverGoal(np.array([0.26, -0.5, 0.0])))
    rig.run()
    rig.ex.goal(HoverGoal(np.array([0.26, 0.5, 0.0]), yaw=0.0))
    rig.run()
    assert rig.ex.stats["speed_clamped"] > 0
    assert rig.ex.stats["ik_failed"] == 0
    np.testing.assert_allclose(kin.fk(rig.log[-1].q)[0], [0.26, 0.5, 0.3], atol=1e-5)


def test_start_pose_must_point_the_tool_down(kin: UR10eKinematics) -> None:
    tilted = FRONT_HOME_Q.copy()
    tilted[4] += 0.3
    with pytest.raises(RobotError, match="tool-down pose"):
        MotionExecutor(CFG, kin, tilted)


def test_config_is_strict() -> None:
    with pytest.raises(ValueError, match="extra"):
        MotionConfig.model_validate({"h_clr": 0.2})
    with pytest.raises(ValueError, match="approach_speed"):
        MotionConfig(approach_speed=0.6)
    assert MotionConfig.model_validate({"limits": {"velocity": 0.3}}).limits.velocity == 0.3
