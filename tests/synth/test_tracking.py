"""Tracking artefacts: the frame grid (rate, jitter, dropped and repeated frames, drop bursts), and the
hand signals (noise, repeats and dropouts that hold the last tracked joints, the rigid hand)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from ahead.core.geometry import quat_from_axis_angle
from ahead.core.hand import OPENXR_JOINTS, PALM
from ahead.synth.grip import RIGID_APERTURE
from ahead.synth.hand_model import aperture_range
from ahead.synth.participants import participant
from ahead.synth.tracking import (
    DROP_BURST_FRAMES,
    DROPOUT_S,
    DROPPED_FRAME_P,
    JITTER_SD_S,
    REPEATED_FRAME_P,
    frame_grid,
    hand_signals,
)

THUMB_TIP = OPENXR_JOINTS.index("thumb_tip")
INDEX_TIP = OPENXR_JOINTS.index("index_tip")


@pytest.mark.parametrize("rate", [20.0, 60.0, 120.0])
def test_frame_grid_rate_jitter_drops_and_repeats(rate: float) -> None:
    duration = 300.0
    rel, repeated = frame_grid(np.random.default_rng(1), rate, duration)
    n = int(np.ceil(duration * rate)) + 2
    period = 1.0 / rate
    assert rel[0] == 0.0 and rel[-1] >= duration - 2 * period
    gaps = np.diff(rel)
    assert gaps.min() > 0.3 * period  # strictly increasing, jitter is clipped
    assert 1 - rel.shape[0] / n == pytest.approx(DROPPED_FRAME_P, abs=0.003)
    single = gaps[gaps < 1.5 * period]
    assert np.std(single - period) == pytest.approx(np.sqrt(2) * JITTER_SD_S, rel=0.15)
    assert not repeated[0] and repeated.mean() == pytest.approx(REPEATED_FRAME_P, abs=0.003)


@pytest.mark.parametrize("bursts_per_s", [0.5, 2.0])
def test_drop_bursts_remove_frames_at_the_configured_rate(bursts_per_s: float) -> None:
    rate, duration = 60.0, 600.0
    n = int(np.ceil(duration * rate)) + 2
    lo, hi = DROP_BURST_FRAMES
    missing, long_gaps = [], []
    for seed in range(4):
        rel, _ = frame_grid(np.random.default_rng(seed), rate, duration, bursts_per_s)
        assert rel[0] == 0.0 and rel[-1] >= duration  # the last frame is kept: the grid covers it all
        missing.append(1 - rel.shape[0] / n)
        long_gaps.append(int(np.sum(np.diff(rel) > (lo + 0.5) / rate)))  # a burst leaves >= 3 periods
    # Burst starts are a Poisson process over the frames: a frame escapes them all with probability
    # exp(-starts per frame * mean burst length); the single drops come on top.
    covered = 1 - np.exp(-bursts_per_s / rate * 0.5 * (lo + hi))
    expected = 1 - (1 - DROPPED_FRAME_P) * (1 - covered)
    assert np.mean(missing) == pytest.approx(expected, rel=0.1)
    # Every burst leaves one long gap, unless it runs into another.
    assert 0.6 * bursts_per_s * duration <= np.mean(long_gaps) <= 1.1 * bursts_per_s * duration


def test_no_bursts_draws_nothing_extra() -> None:
    a = frame_grid(np.random.default_rng(3), 60.0, 5.0, 0.0)
    b = frame_grid(np.random.default_rng(3), 60.0, 5.0)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def _pose(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 1.0, n)
    palm = np.stack([0.1 * t, 0.2 + 0.05 * t, -0.3 + 0.4 * t], axis=-1)
    rot = quat_from_axis_angle([0.0, 1.0, 0.0], -0.4 + 0.3 * t)
    return palm, rot, np.linspace(0.04, 0.09, n), np.linspace(0.2, 0.6, n)


def test_noiseless_hand_signals_follow_the_pose_and_hold_repeats() -> None:
    p = replace(participant("p2"), tracking_noise_m=0.0, tremor_m=0.0, dropout_rate=0.0)
    n = 120
    rel = np.arange(n) / 60.0
    palm, rot, ap, curl = _pose(n)
    repeated = np.zeros(n, dtype=bool)
    repeated[[10, 11, 50]] = True
    joints, tracked = hand_signals(p, np.random.default_rng(4), 60.0, rel, palm, rot, ap, curl, [], repeated)
    assert tracked.all()
    source = np.arange(n)
    source[[10, 11]] = 9
    source[50] = 49
    np.testing.assert_allclose(joints[:, PALM], palm[source], atol=1e-12)  # no noise left on the palm
    lo, hi = aperture_range(p.hand_scale)
    aperture = np.linalg.norm(joints[:, THUMB_TIP] - joints[:, INDEX_TIP], axis=1)
    np.testing.assert_allclose(aperture, np.clip(ap, lo, hi)[source], atol=5e-4)  # curl noise remains
    np.testing.assert_array_equal(joints[[10, 11, 50]], joints[[9, 9, 49]])


def test_dropouts_hold_the_last_joints_and_spare_protected_frames() -> None:
    p = replace(participant("p4"), dropout_rate=3.0)
    n = 60 * 40
    rel = np.arange(n) / 60.0
    palm, rot, ap, curl = _pose(n)
    protect = [300, 900, 1500]
    joints, tracked = hand_signals(
        p, np.random.default_rng(5), 60.0, rel, palm, rot, ap, curl, protect, np.zeros(n, dtype=bool)
    )
    assert tracked[0] and tracked[protect].all() and not tracked.all()
    edges = np.flatnonzero(np.diff(tracked.astype(int)))
    for a, b in zip(edges[::2], edges[1::2], strict=False):  # each loss: a..b untracked
        span = rel[b + 1] - rel[a + 1]
        assert DROPOUT_S[0] - 0.04 <= span <= DROPOUT_S[1] + 0.04
        np.testing.assert_array_equal(
            joints[a + 1 : b + 1], np.broadcast_to(joints[a], joints[a + 1 : b + 1].shape)
        )


def test_a_rigid_hand_keeps_one_grip() -> None:
    p = replace(participant("p1"), tracking_noise_m=0.0, tremor_m=0.0, dropout_rate=0.0)
    n = 90
    rel = np.arange(n) / 60.0
    palm, rot, ap, curl = _pose(n)
    joints, _ = hand_signals(
        p,
        np.random.default_rng(6),
        60.0,
        rel,
        palm,
        rot,
        ap,
        curl,
        [],
        np.zeros(n, dtype=bool),
        rigid_hand=True,
    )
    aperture = np.linalg.norm(joints[:, THUMB_TIP] - joints[:, INDEX_TIP], axis=1)
    lo, hi = aperture_range(p.hand_scale)
    np.testing.assert_allclose(aperture, np.clip(RIGID_APERTURE * p.hand_scale, lo, hi), atol=5e-4)
    assert np.ptp(aperture) < 1e-9
