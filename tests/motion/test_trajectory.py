"""The Cartesian trajectory keeps its limits through redirections, moves straight from rest and stops."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ahead.core.geometry import FloatArray
from ahead.motion.trajectory import CartesianLimits, CartesianTrajectory, nearest_yaw

DT = 1.0 / 125.0
LIMITS = CartesianLimits()
V_MAX = np.array([LIMITS.velocity] * 3 + [LIMITS.yaw_velocity])
A_MAX = np.array([LIMITS.acceleration] * 3 + [LIMITS.yaw_acceleration])
J_MAX = np.array([LIMITS.jerk] * 3 + [LIMITS.yaw_jerk])
A_STOP = np.array([LIMITS.stop_acceleration] * 3 + [LIMITS.stop_yaw_acceleration])
J_STOP = np.array([LIMITS.stop_jerk] * 3 + [LIMITS.stop_yaw_jerk])
TOL = 1 + 1e-6


class Checker:
    """Steps a trajectory and checks every sample against the per-axis limits."""

    def __init__(self, traj: CartesianTrajectory) -> None:
        self.traj = traj
        self.acc = traj.acceleration
        self.pos = traj.position
        self.steps = 0

    def step(self, v_max: FloatArray = V_MAX) -> FloatArray:
        braking = self.traj.braking  # a stop brakes under the stop limits
        pos = self.traj.step()
        vel, acc = self.traj.velocity, self.traj.acceleration
        a_max, j_max = (A_STOP, J_STOP) if braking else (A_MAX, J_MAX)
        assert np.all(np.abs(vel) <= v_max * TOL), vel
        assert np.all(np.abs(acc) <= a_max * TOL), acc
        assert np.all(np.abs(self.traj.jerk) <= j_max * TOL)
        assert np.all(np.abs(acc - self.acc) / DT <= j_max * TOL)  # the jerk the samples show
        assert np.all(np.abs(pos - self.pos) / DT <= V_MAX * TOL)
        self.acc, self.pos = acc, pos
        self.steps += 1
        return pos

    def run_to_rest(self, limit: int = 5000) -> None:
        for _ in range(limit):
            if self.traj.at_target:
                return
            self.step()
        raise AssertionError("did not come to rest")


def random_pose(rng: np.random.Generator) -> FloatArray:
    pose: FloatArray = np.r_[rng.uniform([-0.8, -0.8, 0.0], [0.8, 0.8, 1.0]), rng.uniform(-3.0, 3.0)]
    return pose


def test_limits_hold_through_random_redirections_and_stops() -> None:
    rng = np.random.default_rng(7)
    traj = CartesianTrajectory(DT, LIMITS)
    traj.reset([0.5, 0.0, 0.3, 0.0])
    check = Checker(traj)
    for _ in range(150):
        slow = rng.random() < 0.2
        traj.set_target(random_pose(rng), max_velocity=0.15 if slow else None)
        for _ in range(int(rng.integers(1, 60))):  # redirect mid-motion, often before arriving
            check.step()
        if rng.random() < 0.1:
            traj.stop()
            check.run_to_rest()
            np.testing.assert_array_equal(traj.velocity, 0.0)
    traj.set_target(random_pose(rng))
    check.run_to_rest()
    np.testing.assert_allclose(traj.position, traj.target, atol=1e-12)


def test_lowered_velocity_limit_is_respected_from_rest() -> None:
    traj = CartesianTrajectory(DT, LIMITS)
    traj.reset([0.6, 0.0, 0.4, 0.0])
    traj.set_target([0.6, 0.0, 0.05, 0.0], max_velocity=0.15)
    check = Checker(traj)
    v_max = np.array([0.15] * 3 + [LIMITS.yaw_velocity])
    peak = 0.0
    while not traj.at_target:
        check.step(v_max)
        peak = max(peak, abs(float(traj.velocity[2])))
    assert peak == pytest.approx(0.15)  # cruises at the lowered limit


def test_motion_from_rest_is_a_straight_line() -> None:
    rng = np.random.default_rng(3)
    traj = CartesianTrajectory(DT, LIMITS)
    for _ in range(20):
        start, goal = random_pose(rng), random_pose(rng)
        traj.reset(start)
        traj.set_target(goal)
        d = goal[:3] - start[:3]
        worst = 0.0
        while not traj.at_target:
            p = traj.step()[:3] - start[:3]
            worst = max(worst, float(np.linalg.norm(p - (p @ d) / (d @ d) * d)))
        assert worst < 1e-6
        np.testing.assert_allclose(traj.position[:3], goal[:3], atol=1e-12)


def test_stop_brakes_to_rest_without_coming_back() -> None:
    traj = CartesianTrajectory(DT, LIMITS)
    traj.reset([0.3, -0.4, 0.2, 0.0])
    traj.set_target([0.9, 0.4, 0.5, 1.0])
    check = Checker(traj)
    for _ in range(60):
        check.step()
    direction = traj.velocity[:3] / np.linalg.norm(traj.velocity[:3])
    traj.stop()
    last = traj.position[:3] @ direction
    while not traj.at_target:
        now = check.step()[:3] @ direction
        assert now >= last - 1e-12  # braking along the path, no overshoot and return
        last = now
    np.testing.assert_array_equal(traj.velocity, 0.0)
    assert check.steps < 60 + 0.7 / DT
    held = traj.position
    for _ in range(10):
        np.testing.assert_array_equal(traj.step(), held)


def test_stop_at_rest_is_a_no_op() -> None:
    traj = CartesianTrajectory(DT, LIMITS)
    traj.reset([0.5, 0.0, 0.3, 0.2])
    traj.stop()
    assert traj.at_target
    np.testing.assert_array_equal(traj.step(), [0.5, 0.0, 0.3, 0.2])


def test_yaw_target_is_taken_modulo_a_half_turn() -> None:
    assert nearest_yaw(math.pi - 0.1, 0.0) == pytest.approx(-0.1)
    assert nearest_yaw(0.3, 2 * math.pi) == pytest.approx(0.3 + 2 * math.pi)
    assert nearest_yaw(-1.2, 1.0) == pytest.approx(-1.2 + math.pi)
    traj = CartesianTrajectory(DT, LIMITS)
    traj.reset([0.5, 0.0, 0.3, 0.0])
    traj.set_target([0.5, 0.0, 0.3, math.pi - 0.2])
    assert traj.target[3] == pytest.approx(-0.2)
    while not traj.at_target:
        traj.step()
    assert traj.position[3] == pytest.approx(-0.2)


def test_limits_must_be_positive() -> None:
    with pytest.raises(ValueError, match="jerk"):
        CartesianLimits(jerk=0.0)


def test_a_target_during_a_brake_waits_for_rest_and_never_runs_away() -> None:
    """A hold brakes at the stop limits; a hover that resumes mid-brake (a tracking dropout of a few
    frames) used to be planned from -6 m/s^2 under the move's 1.5 m/s^2: the set-point then ran
    1.3 m away from the target at three times the speed limit before it turned back."""
    rng = np.random.default_rng(11)
    for trial in range(40):
        traj = CartesianTrajectory(DT, LIMITS)
        start, goal = random_pose(rng), random_pose(rng)
        traj.reset(start)
        traj.set_target(goal)
        check = Checker(traj)
        for _ in range(int(rng.integers(5, 60))):
            check.step()
        traj.stop()
        for _ in range(int(rng.integers(1, 4))):  # the resume comes while the brake is under way
            check.step()
        braking_from = traj.position[:3].copy()
        target = random_pose(rng) if trial % 2 else goal  # the same hover again, or another
        traj.set_target(target)
        np.testing.assert_allclose(traj.target[:3], target[:3])
        assert not traj.at_target
        d0 = float(np.linalg.norm(target[:3] - braking_from))
        while not traj.at_target:
            check.step()
            # never farther from the target than the brake's own few centimetres
            assert float(np.linalg.norm(target[:3] - traj.position[:3])) <= d0 + 0.05
        np.testing.assert_allclose(traj.position[:3], target[:3], atol=1e-9)


def test_a_stop_cancels_a_target_waiting_for_the_brake() -> None:
    traj = CartesianTrajectory(DT, LIMITS)
    traj.reset([0.3, -0.4, 0.2, 0.0])
    traj.set_target([0.9, 0.4, 0.5, 1.0])
    for _ in range(60):
        traj.step()
    traj.stop()
    traj.step()
    traj.set_target([0.3, -0.4, 0.2, 0.0])
    traj.stop()
    while not traj.at_target:
        traj.step()
    for _ in range(10):  # at rest where the brake ended: the cancelled target never starts
        held = traj.position
        np.testing.assert_array_equal(traj.step(), held)
