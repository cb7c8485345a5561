"""Resampler: analytic trajectories at uneven rates, exact on-grid copies, SLERP, holds and errors."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ahead.core.geometry import (
    FORWARD,
    FloatArray,
    quat_from_axis_angle,
    quat_multiply,
    rotate,
    slerp_quat,
    slerp_vec,
)
from ahead.core.resampler import Hold, HoldReason, Resampler, Sample, Window

T = 30
DT = 0.5 / 30
SPAN = (T - 1) * DT

_rng = np.random.default_rng(7)
J_BASE = _rng.normal(size=(26, 3))
J_VEL = _rng.normal(size=(26, 3))
J_AMP = 0.1 * _rng.normal(size=(26, 3))
H_BASE = np.array([0.1, 1.6, -0.2])
H_VEL = np.array([0.3, -0.1, 0.5])
AXIS = np.array([0.2, 1.0, -0.3]) / np.linalg.norm([0.2, 1.0, -0.3])
RATE = 1.3  # rad/s
Q0 = quat_from_axis_angle([1.0, 0.5, 0.0], 0.4)
OMEGA = 2 * np.pi * 1.5  # rad/s for the sinusoidal joints


def joints_linear(t: float | FloatArray) -> FloatArray:
    t = np.asarray(t, dtype=np.float64)[..., None, None]
    return J_BASE + J_VEL * t


def joints_sin(t: float | FloatArray) -> FloatArray:
    t = np.asarray(t, dtype=np.float64)[..., None, None]
    return J_BASE + J_AMP * np.sin(OMEGA * t)


def head_pos(t: float | FloatArray) -> FloatArray:
    t = np.asarray(t, dtype=np.float64)[..., None]
    return H_BASE + H_VEL * t


def head_rot(t: float | FloatArray, axis: FloatArray = AXIS, q0: FloatArray = Q0) -> FloatArray:
    """Constant angular velocity about a fixed world axis: q(t) = exp(RATE t axis) * q0."""
    ts = np.atleast_1d(np.asarray(t, dtype=np.float64))
    q = np.array([quat_multiply(quat_from_axis_angle(axis, RATE * x), q0) for x in ts])
    return q if np.ndim(t) else q[0]


def sample(
    t: float,
    joints: Callable[[float], FloatArray] = joints_linear,
    tracked: bool = True,
    axis: FloatArray = AXIS,
    q0: FloatArray = Q0,
) -> Sample:
    j = joints(t) if tracked else np.full((26, 3), np.nan)  # untracked joints must never be read
    return Sample(t, j, tracked, head_pos(t), head_rot(t, axis, q0))


def stream_times(
    hz: float, seconds: float, seed: int, jitter: float = 0.25, drop: float = 0.1
) -> list[float]:
    """Jittered timestamps at ``hz`` with isolated dropped frames (never two in a row)."""
    rng = np.random.default_rng(seed)
    times = []
    dropped_last = False
    for k in range(int(seconds * hz)):
        if not dropped_last and k > 2 and rng.random() < drop:
            dropped_last = True
            continue
        dropped_last = False
        times.append(10.0 + (k + rng.uniform(-jitter, jitter)) / hz)
    return times


def windows(r: Resampler, samples: Iterator[Sample] | list[Sample]) -> list[Window]:
    out = []
    for s in samples:
        res = r.push(s)
        if isinstance(res, Window):
            out.append(res)
    return out


def assert_uniform(w: Window, t_end: float) -> None:
    assert w.times.shape == (T,)
    assert w.frames == T
    assert w.t_end == t_end
    np.testing.assert_allclose(np.diff(w.times), DT, rtol=0, atol=1e-12)
    np.testing.assert_allclose(w.times, t_end - (T - 1 - np.arange(T)) * DT, rtol=0, atol=1e-12)


def same_rotation(a: FloatArray, b: FloatArray, atol: float) -> None:
    """q and -q are the same rotation."""
    dots = np.abs(np.sum(a * b, axis=-1))
    np.testing.assert_allclose(dots, 1.0, rtol=0, atol=atol)


# --- analytic trajectories -------------------------------------------------------------------------


@pytest.mark.parametrize("hz", [30, 60, 90, 120])
def test_linear_motion_and_constant_rate_rotation_are_reproduced_at_uneven_rates(hz: int) -> None:
    times = stream_times(hz, 3.0, seed=hz)
    r = Resampler()
    samples = []
    for t in times:
        samples.append(sample(t))
        if len(samples) % 7 == 0:
            samples.append(sample(t))  # a duplicated frame
    ws = windows(r, samples)
    assert len(ws) > 0.6 * len(times)
    for w in ws:
        assert_uniform(w, w.t_end)
        # Linear interpolation of linear motion is exact; SLERP of a constant-rate rotation is exact.
        np.testing.assert_allclose(w.joints, joints_linear(w.times), rtol=0, atol=1e-9)
        np.testing.assert_allclose(w.head_position, head_pos(w.times), rtol=0, atol=1e-9)
        same_rotation(w.head_rotation, head_rot(w.times), atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(w.head_forward, axis=-1), 1.0, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(w.head_rotation, axis=-1), 1.0, atol=1e-12)


@pytest.mark.parametrize("hz", [30, 60, 90, 120])
def test_sinusoidal_joints_stay_within_the_linear_interpolation_error_bound(hz: int) -> None:
    times = stream_times(hz, 2.0, seed=100 + hz)
    ws = windows(Resampler(), [sample(t, joints_sin) for t in times])
    assert ws
    h = np.max(np.diff(times))  # the longest interval interpolated over
    # |f - lerp f| <= h^2 / 8 max|f''| per coordinate; f'' = -A omega^2 sin.
    bound = h * h / 8 * np.abs(J_AMP) * OMEGA**2 + 1e-12
    for w in ws:
        err = np.abs(w.joints - joints_sin(w.times))
        assert np.all(err <= bound)
    # And not trivially: the error is a visible fraction of the bound somewhere.
    worst = max(float(np.max(np.abs(w.joints - joints_sin(w.times)) / bound)) for w in ws)
    assert worst > 0.05


def test_head_forward_follows_a_yaw_exactly() -> None:
    """Rotation about an axis perpendicular to FORWARD: the ray moves on a great circle at a constant rate."""
    yaw = np.array([0.0, 1.0, 0.0])
    q0 = np.array([0.0, 0.0, 0.0, 1.0])
    times = stream_times(45, 2.0, seed=3)
    ws = windows(Resampler(), [sample(t, axis=yaw, q0=q0) for t in times])
    assert ws
    for w in ws:
        expected = np.stack([np.sin(RATE * w.times), np.zeros(T), np.cos(RATE * w.times)], axis=-1)
        np.testing.assert_allclose(w.head_forward, expected, rtol=0, atol=1e-12)


def test_head_forward_is_slerped_not_taken_from_the_slerped_quaternion() -> None:
    """About a general axis the ray moves on a small circle; SLERP of the ray takes the great-circle
    chord between samples, close to but not exactly the forward of the interpolated rotation."""
    times = stream_times(30, 2.0, seed=4, jitter=0.0, drop=0.0)
    times = [t + 0.25 / 30 for t in times]  # off the 60 Hz grid, so queries fall between samples
    ws = windows(Resampler(), [sample(t) for t in times])
    w = ws[-1]
    from_quat = rotate(w.head_rotation, FORWARD)
    diff = np.max(np.abs(w.head_forward - from_quat))
    assert 1e-8 < diff < 1e-3


def test_matches_reference_slerp_and_lerp_on_random_rotations() -> None:
    """Against geometry.slerp_quat / slerp_vec and np.interp at the neighbours of each frame time."""
    rng = np.random.default_rng(11)
    times = np.cumsum(rng.uniform(0.004, 0.03, size=200)) + 5.0
    # A random walk of up to 0.2 rad a frame, each quaternion given with a random sign.
    quats = [quat_from_axis_angle(rng.normal(size=3), 1.0)]
    for _ in range(199):
        quats.append(quat_multiply(quat_from_axis_angle(rng.normal(size=3), rng.uniform(0, 0.2)), quats[-1]))
    quats = np.array(quats) * rng.choice([-1.0, 1.0], size=(200, 1))
    pos = rng.normal(size=(200, 3))
    joints = rng.normal(size=(200, 26, 3))
    r = Resampler()
    checked = 0
    for k in range(200):
        res = r.push(Sample(float(times[k]), joints[k], True, pos[k], quats[k]))
        if not isinstance(res, Window):
            continue
        checked += 1
        i = np.searchsorted(times[: k + 1], res.times, side="right") - 1
        i = np.minimum(i, k - 1)
        u = (res.times - times[i]) / (times[i + 1] - times[i])
        same_rotation(res.head_rotation, slerp_quat(quats[i], quats[i + 1], u), atol=1e-12)
        fwd = rotate(quats, FORWARD)
        np.testing.assert_allclose(res.head_forward, slerp_vec(fwd[i], fwd[i + 1], u), rtol=0, atol=1e-12)
        for c in range(3):
            np.testing.assert_allclose(
                res.head_position[:, c], np.interp(res.times, times, pos[:, c]), atol=1e-12
            )
        np.testing.assert_allclose(
            res.joints[:, 5, 1], np.interp(res.times, times, joints[:, 5, 1]), atol=1e-12
        )
        # Window quaternions are kept on one side: no sign flips between neighbours.
        assert np.all(np.sum(res.head_rotation[1:] * res.head_rotation[:-1], axis=-1) > 0)
    assert checked > 150


def test_exact_60hz_window_is_the_last_30_raw_frames() -> None:
    rng = np.random.default_rng(5)
    n = 75
    raw = [
        Sample(
            100.0 + k / 60,
            rng.normal(size=(26, 3)),
            True,
            rng.normal(size=3),
            quat_from_axis_angle(rng.normal(size=3), rng.uniform(0, 0.3)),
        )
        for k in range(n)
    ]
    r = Resampler()
    results = [r.push(s) for s in raw]
    assert all(isinstance(x, Hold) for x in results[: T - 1])
    for end in range(T - 1, n):
        w = results[end]
        assert isinstance(w, Window)
        last = raw[end - T + 1 : end + 1]
        np.testing.assert_array_equal(w.joints, np.stack([s.joints for s in last]))
        np.testing.assert_array_equal(w.head_position, np.stack([s.head_position for s in last]))
        same_rotation(w.head_rotation, np.stack([s.head_rotation for s in last]), atol=1e-14)
        fwd = rotate(np.stack([s.head_rotation for s in last]), FORWARD)
        np.testing.assert_allclose(w.head_forward, fwd, rtol=0, atol=1e-14)
        np.testing.assert_allclose(w.times, [s.t for s in last], rtol=0, atol=1e-9)


def test_60hz_on_a_nanosecond_clock_is_nearly_the_raw_frames() -> None:
    """A 60 Hz clock in whole nanoseconds drifts from k/60 by a third of a nanosecond per frame."""
    r = Resampler()
    ns = [k * 16_666_667 for k in range(40)]
    rng = np.random.default_rng(8)
    raw = [
        Sample(x * 1e-9, rng.normal(size=(26, 3)), True, np.zeros(3), np.array([0, 0, 0, 1.0])) for x in ns
    ]
    w = [r.push(s) for s in raw][-1]
    assert isinstance(w, Window)
    # Drift <= 40 * 0.33 ns, so u <= 1e-6 on frame-to-frame jumps of a few units here.
    np.testing.assert_allclose(w.joints, np.stack([s.joints for s in raw[-T:]]), rtol=0, atol=1e-5)


@settings(max_examples=40, deadline=None)
@given(
    hz=st.floats(30, 120),
    jitter=st.floats(0.0, 0.4),
    seed=st.integers(0, 2**16),
    t0=st.floats(-1e3, 1e5),
)
def test_property_linear_motion_is_exact_for_any_rate_and_jitter(
    hz: float, jitter: float, seed: int, t0: float
) -> None:
    times = [t0 + t for t in stream_times(hz, 1.0, seed, jitter=jitter, drop=0.15)]
    r = Resampler()
    ws = windows(r, [sample(t) for t in times])
    assert ws, "a second of data must give windows"
    w = ws[-1]
    assert w.t_end == times[-1]
    np.testing.assert_allclose(np.diff(w.times), DT, rtol=0, atol=1e-9)
    np.testing.assert_allclose(w.joints, joints_linear(w.times), rtol=0, atol=1e-7)
    same_rotation(w.head_rotation, head_rot(w.times), atol=1e-10)


BOUND = 8 * T + 2  # samples two apart are at least dt / 4 apart: at most 8 per dt, and the ends


def test_high_rate_input_is_decimated_and_stays_exact() -> None:
    r = Resampler()
    ws = windows(r, [sample(1.0 + k / 1000) for k in range(3000)])
    assert len(ws) == 3000 - 484  # from the first push whose window reaches back to t = 1.0 (k = 484)
    assert r.buffered <= BOUND  # 1000 Hz would keep 484 samples whole
    for w in ws[::50]:
        assert_uniform(w, w.t_end)
        np.testing.assert_allclose(w.joints, joints_linear(w.times), atol=1e-9)
        np.testing.assert_allclose(w.head_position, head_pos(w.times), atol=1e-9)
        same_rotation(w.head_rotation, head_rot(w.times), atol=1e-12)


def test_a_clock_that_barely_advances_keeps_the_buffer_bounded() -> None:
    """A microsecond per frame: 0.5 s of headset time is 500,000 frames, none of which may pile up."""
    r = Resampler()
    for k in range(40_000):
        r.push(sample(5.0 + k * 1e-6))
        assert r.buffered <= 2 + 2 * (k * 1e-6) / r.min_spacing  # two per dt / 4 of headset time
    res = r.last
    assert isinstance(res, Hold) and res.reason is HoldReason.WARMING_UP
    assert res.t == 5.0 + 39_999 * 1e-6  # the newest sample is always the one kept
    assert r.buffered <= 22  # 40 ms of headset time, where 40,000 frames were kept whole before


@pytest.mark.parametrize("hz", [500, 2000])
def test_dense_input_with_untracked_frames_stays_exact(hz: int) -> None:
    """Head and hand are decimated apart (untracked frames are head-only): each keeps its own times."""
    r = Resampler()
    times = [2.0 + k / hz for k in range(int(1.5 * hz))]
    ws = windows(r, [sample(t, tracked=k % 3 != 1) for k, t in enumerate(times)])
    assert ws and r.buffered <= BOUND
    for w in ws[:: max(1, len(ws) // 20)]:
        np.testing.assert_allclose(w.joints, joints_linear(w.times), atol=1e-9)
        np.testing.assert_allclose(w.head_position, head_pos(w.times), atol=1e-9)


@pytest.mark.parametrize("hz", [60, 90, 120, 200])
def test_real_headset_rates_are_never_decimated(hz: int) -> None:
    times = stream_times(hz, 2.0, seed=hz, jitter=0.4, drop=0.1)
    r = Resampler()
    windows(r, [sample(t) for t in times])
    live = [t for t in times if t >= times[-1] - SPAN - 1e-9]
    # Every sample of the window's span is kept, and the one just before it (the first frame's neighbour).
    assert r.buffered in (len(live), len(live) + 1)


def test_long_run_keeps_results_exact_after_the_buffer_wraps() -> None:
    r = Resampler()
    times = stream_times(120, 30.0, seed=9)
    ws = windows(r, [sample(t) for t in times])
    w = ws[-1]
    np.testing.assert_allclose(w.joints, joints_linear(w.times), rtol=0, atol=1e-8)
    np.testing.assert_allclose(w.head_position, head_pos(w.times), rtol=0, atol=1e-8)


def test_other_window_sizes() -> None:
    r = Resampler(frames=10, seconds=0.25)
    ws = windows(r, [sample(t) for t in stream_times(90, 1.0, seed=2)])
    w = ws[-1]
    assert w.joints.shape == (10, 26, 3)
    np.testing.assert_allclose(np.diff(w.times), 0.025, atol=1e-12)
    np.testing.assert_allclose(w.joints, joints_linear(w.times), atol=1e-9)


# --- holds --------------------------------------------------------------------------------------------


def test_warming_up_until_the_buffer_reaches_back_a_full_window() -> None:
    r = Resampler()
    first = r.push(sample(0.0))
    assert isinstance(first, Hold)
    assert first.reason is HoldReason.WARMING_UP
    assert first.t == 0.0
    assert first.detail == "0.00 s of 0.48 s buffered"
    t = 0.0
    while t + 0.011 < SPAN:
        t += 0.011
        res = r.push(sample(t))
        assert isinstance(res, Hold)
        assert res.reason is HoldReason.WARMING_UP
    res = r.push(sample(SPAN))  # the first window starts exactly at the first sample
    assert isinstance(res, Window)
    np.testing.assert_allclose(res.times[0], 0.0, atol=1e-12)


def test_gap_longer_than_the_limit_holds_until_it_leaves_the_window() -> None:
    r = Resampler()
    times = [k / 60 for k in range(40)]
    windows(r, [sample(t) for t in times])
    resume = times[-1] + 0.12
    res = r.push(sample(resume))
    assert isinstance(res, Hold)
    assert res.reason is HoldReason.GAP
    assert res.detail == "0.12 s without a tracked hand (limit 0.10 s)"
    t = resume
    while t + 1 / 60 < resume + SPAN - 1e-6:
        t += 1 / 60
        res = r.push(sample(t))
        assert isinstance(res, Hold), t - resume
        assert res.reason is HoldReason.GAP
    res = r.push(sample(resume + SPAN))  # window starts exactly at the end of the gap
    assert isinstance(res, Window)
    np.testing.assert_allclose(res.joints, joints_linear(res.times), atol=1e-9)


def test_gap_at_the_limit_is_interpolated_over() -> None:
    r = Resampler()
    times = [k / 60 for k in range(40)] + [39 / 60 + 0.1 + k / 60 for k in range(5)]
    results = [r.push(sample(t)) for t in times]
    assert all(isinstance(x, Window) for x in results[40:])


def test_a_short_untracked_run_is_interpolated_over_with_head_data_kept() -> None:
    r = Resampler()
    results = []
    for k in range(60):
        tracked = not 40 <= k < 45  # 5 untracked frames: 6/60 s between tracked samples
        results.append(r.push(sample(k / 60, tracked=tracked)))
    for k in range(40, 45):
        res = results[k]
        assert isinstance(res, Hold)
        assert res.reason is HoldReason.UNTRACKED
    last_untracked = results[44]
    assert isinstance(last_untracked, Hold)
    assert last_untracked.detail == "hand not tracked for 0.08 s"
    w = results[59]
    assert isinstance(w, Window)
    assert np.all(np.isfinite(w.joints))  # the NaN joints of untracked frames were never used
    np.testing.assert_allclose(w.joints, joints_linear(w.times), atol=1e-9)
    # The head is tracked through the hand's dropout: those frames' head data is used as is.
    np.testing.assert_array_equal(w.head_position[40 - 30 : 45 - 30], head_pos(np.arange(40, 45) / 60))


def test_untracked_run_longer_than_the_limit_is_a_gap_once_the_hand_returns() -> None:
    r = Resampler()
    for k in range(40):
        r.push(sample(k / 60))
    for k in range(40, 50):  # 10 untracked frames
        res = r.push(sample(k / 60, tracked=False))
        assert isinstance(res, Hold)
        assert res.reason is HoldReason.UNTRACKED
    res = r.push(sample(50 / 60))
    assert isinstance(res, Hold)
    assert res.reason is HoldReason.GAP
    assert res.detail == "0.18 s without a tracked hand (limit 0.10 s)"
    results = [r.push(sample(k / 60)) for k in range(51, 80)]
    assert all(isinstance(x, Hold) for x in results[:-1])  # windows that start before k = 50
    assert isinstance(results[-1], Window)  # k = 79: the window starts at k = 50, where the hand returned


def test_untracked_newest_sample_holds_even_when_the_window_would_be_fine() -> None:
    r = Resampler()
    for k in range(40):
        r.push(sample(k / 60))
    res = r.push(sample(40 / 60, tracked=False))
    assert isinstance(res, Hold)
    assert res.reason is HoldReason.UNTRACKED
    assert r.window is None
    assert r.last is res


def test_a_hand_that_appears_late_warms_up() -> None:
    r = Resampler()
    first = r.push(sample(0.0, tracked=False))
    assert isinstance(first, Hold)
    assert first.detail == "hand not tracked yet"
    for k in range(1, 40):
        r.push(sample(k / 60, tracked=False))
    res = r.push(sample(40 / 60))
    assert isinstance(res, Hold)
    assert res.reason is HoldReason.WARMING_UP
    assert res.detail == "hand tracked for 0.00 s of 0.48 s"
    results = [r.push(sample(k / 60)) for k in range(41, 70)]
    assert isinstance(results[-1], Window)
    assert all(isinstance(x, Hold) for x in results[:-1])


def test_hold_reasons_are_strings() -> None:
    assert [str(r) for r in HoldReason] == ["warming_up", "gap", "untracked"]
    assert HoldReason("gap") is HoldReason.GAP
    assert isinstance(HoldReason.GAP, str)


# --- timestamps, validation, reset ----------------------------------------------------------------


def test_backwards_timestamp_raises() -> None:
    r = Resampler()
    r.push(sample(1.0))
    r.push(sample(1.1))
    with pytest.raises(ValueError, match="older"):
        r.push(sample(1.05))


def test_duplicate_timestamp_returns_the_same_result_and_is_ignored() -> None:
    r = Resampler()
    for k in range(35):
        res = r.push(sample(k / 60))
    assert isinstance(res, Window)
    other = Sample(34 / 60, np.zeros((26, 3)), False, np.zeros(3), np.array([0, 0, 0, 1.0]))
    assert r.push(other) is res
    assert r.push(sample(34 / 60)) is res
    nxt = r.push(sample(35 / 60))
    assert isinstance(nxt, Window)
    np.testing.assert_allclose(nxt.joints, joints_linear(nxt.times), atol=1e-9)


def test_duplicate_of_a_hold_returns_that_hold() -> None:
    r = Resampler()
    h = r.push(sample(0.0))
    assert r.push(sample(0.0)) is h


def test_reset_forgets_everything() -> None:
    r = Resampler()
    windows(r, [sample(k / 60) for k in range(40)])
    assert r.window is not None
    r.reset()
    assert r.last is None
    assert r.window is None
    res = r.push(sample(0.0))  # an older time is fine after a reset
    assert isinstance(res, Hold)
    assert res.reason is HoldReason.WARMING_UP


def test_invalid_inputs_raise() -> None:
    with pytest.raises(ValueError):
        Resampler(frames=1)
    with pytest.raises(ValueError):
        Resampler(seconds=0)
    with pytest.raises(ValueError):
        Resampler(max_gap_s=-1)
    r = Resampler()
    with pytest.raises(ValueError, match="joints"):
        r.push(Sample(0.0, np.zeros((21, 3)), True, np.zeros(3), np.array([0, 0, 0, 1.0])))
    with pytest.raises(ValueError, match="head_rotation"):
        r.push(Sample(0.0, np.zeros((26, 3)), True, np.zeros(3), np.zeros(4)))
    with pytest.raises(ValueError, match="head_position"):
        r.push(Sample(0.0, np.zeros((26, 3)), True, np.zeros(2), np.array([0, 0, 0, 1.0])))
    with pytest.raises(ValueError, match="finite"):
        r.push(Sample(float("nan"), np.zeros((26, 3)), True, np.zeros(3), np.array([0, 0, 0, 1.0])))
    # A rejected sample leaves no trace: time 0 is still acceptable.
    assert isinstance(r.push(sample(0.0)), Hold)


def test_window_does_not_alias_the_buffer() -> None:
    r = Resampler()
    ws = windows(r, [sample(k / 60) for k in range(40)])
    before = ws[-1].joints.copy()
    windows(r, [sample(k / 60) for k in range(40, 400)])
    np.testing.assert_array_equal(ws[-1].joints, before)
