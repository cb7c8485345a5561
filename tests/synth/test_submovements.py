"""Minimum-jerk sub-movements: profile, endpoints, bows, warps, and the reach and transport planners."""

from __future__ import annotations

import numpy as np
import pytest

from ahead.core.geometry import quat_from_axis_angle
from ahead.synth.participants import participant
from ahead.synth.submovements import (
    Move,
    eval_moves,
    eval_rotation,
    eval_steps,
    min_jerk,
    reach_moves,
    transport_moves,
    warp_for_peak,
)


def test_min_jerk_profile_endpoints_and_symmetry() -> None:
    u = np.linspace(-0.5, 1.5, 2001)
    s = min_jerk(u)
    assert s[u <= 0].max() == 0.0 and s[u >= 1].min() == 1.0
    assert min_jerk(np.array([0.5]))[0] == pytest.approx(0.5)
    inside = np.linspace(0.0, 1.0, 101)
    np.testing.assert_allclose(min_jerk(inside) + min_jerk(1 - inside), 1.0, atol=1e-12)


def test_a_sub_movement_ends_at_its_endpoint_at_rest() -> None:
    origin = np.array([0.1, 0.2, -0.3])
    delta = np.array([0.2, -0.05, 0.4])
    bow = np.array([0.0, 0.03, 0.0])
    move = Move(t0=0.5, duration=0.8, delta=delta, bow=bow, lift=0.02, warp=0.9)
    dt = 1e-4
    t = np.arange(0.0, 2.0, dt)
    palm = eval_moves(t, origin, [move])
    np.testing.assert_array_equal(palm[t <= move.t0], np.broadcast_to(origin, palm[t <= move.t0].shape))
    np.testing.assert_allclose(palm[t >= move.t1], np.broadcast_to(origin + delta, palm[t >= move.t1].shape))
    velocity = np.gradient(palm, dt, axis=0)
    for at in (move.t0, move.t1):  # zero velocity where it starts and ends
        i = int(np.searchsorted(t, at))
        assert np.linalg.norm(velocity[i]) < 1e-3
    assert np.linalg.norm(velocity[int(np.searchsorted(t, move.t0 + 0.5 * move.duration))]) > 0.5


def test_the_bow_is_the_paths_offset_at_mid_movement() -> None:
    move = Move(t0=0.0, duration=1.0, delta=np.array([0.0, 0.0, 0.3]), bow=np.array([0.02, 0.0, 0.0]))
    mid = eval_moves(np.array([0.5]), np.zeros(3), [move])[0]
    np.testing.assert_allclose(mid, [0.02, 0.0, 0.15], atol=1e-12)


@pytest.mark.parametrize("peak", [0.38, 0.45, 0.5])
def test_warp_puts_the_speed_peak_where_asked(peak: float) -> None:
    k = warp_for_peak(peak)
    u = np.linspace(0.0, 1.0, 20001)
    speed = np.diff(min_jerk(u**k))
    assert u[int(np.argmax(speed))] == pytest.approx(peak, abs=0.005)


def test_steps_and_rotations_reach_their_targets() -> None:
    t = np.linspace(0.0, 3.0, 301)
    steps = [(0.2, 0.5, np.array([1.0])), (1.0, 0.4, np.array([-0.25]))]
    out = eval_steps(t, np.array([2.0]), steps)[:, 0]
    assert out[0] == 2.0 and out[-1] == pytest.approx(2.75)
    q0 = np.array([0.0, 0.0, 0.0, 1.0])
    q1 = quat_from_axis_angle([0.0, 1.0, 0.0], 1.2)
    q = eval_rotation(t, q0, [(0.5, 1.0, q1)])
    np.testing.assert_allclose(q[0], q0, atol=1e-12)
    np.testing.assert_allclose(q[-1], q1, atol=1e-12)


def test_reaches_and_transports_end_at_their_goals() -> None:
    p = participant("p3")
    start = np.array([0.15, 0.2, -0.4])
    goal = np.array([-0.1, 0.1, 0.2])
    detour = np.array([0.05, 0.1, 0.25])
    for seed in range(40):
        rng = np.random.default_rng(seed)
        for via in (None, detour):
            moves, end, t_switch, corrections = reach_moves(p, rng, 0.4, start, goal, 0.05, via)
            reached = eval_moves(np.array([end + 0.01]), start, moves)[0]
            assert np.linalg.norm(reached - goal) < 0.01  # no correction: within the small aim error
            assert end == pytest.approx(max(m.t1 for m in moves))
            assert (t_switch > 0.4) == (via is not None)
            assert corrections in (0, 1) and len(moves) == 1 + corrections + (via is not None)
        moves, end, corrections = transport_moves(p, rng, 1.5, goal, start, 0.06, True)
        assert np.linalg.norm(eval_moves(np.array([end]), goal, moves)[0] - start) < 0.015
        assert len(moves) == 1 + corrections


def test_planners_are_deterministic_given_the_generator() -> None:
    p = participant("p1")
    a = reach_moves(p, np.random.default_rng(9), 0.3, np.zeros(3), np.ones(3) * 0.2, 0.05, None)
    b = reach_moves(p, np.random.default_rng(9), 0.3, np.zeros(3), np.ones(3) * 0.2, 0.05, None)
    assert a[1:] == b[1:]
    for m, n in zip(a[0], b[0], strict=True):
        np.testing.assert_array_equal(m.delta, n.delta)
