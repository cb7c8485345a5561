"""Table II metrics on hand-built layouts and synthetic curves with known answers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ahead.eval.metrics import (
    Curve,
    accuracy_curve,
    correctness,
    crossing,
    first_streak,
    lead_and_flips,
    neighbourhood,
    phase_metrics,
    wilson,
)

# --- wilson -----------------------------------------------------------------------------------------


def test_wilson_known_values() -> None:
    assert wilson(8, 10) == pytest.approx((0.4902, 0.9433), abs=5e-4)
    assert wilson(0, 10) == pytest.approx((0.0, 0.2775), abs=5e-4)
    assert wilson(10, 10) == pytest.approx((0.7225, 1.0), abs=5e-4)
    assert wilson(815, 1000) == pytest.approx((0.790, 0.838), abs=1e-3)


def test_wilson_symmetry_and_edge_cases() -> None:
    lo, hi = wilson(2, 10)
    assert (1 - hi, 1 - lo) == pytest.approx(wilson(8, 10))
    assert wilson(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson(11, 10)


# --- neighbourhood / correctness --------------------------------------------------------------------


def _layout(xs: list[float], n_valid: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Centroids on the x axis; padding (past ``n_valid``) sits at the origin, on top of candidate 0."""
    c = np.zeros((1, 10, 3))
    c[0, : len(xs), 0] = xs
    mask = np.zeros((1, 10), dtype=bool)
    mask[0, : len(xs) if n_valid is None else n_valid] = True
    return c, mask


def test_neighbourhood_radius_excludes_far_third_neighbour() -> None:
    c, mask = _layout([0.0, 0.1, 0.4, 0.5])
    nb = neighbourhood(c, mask, np.array([0]))
    assert np.flatnonzero(nb[0]).tolist() == [0, 1]


def test_neighbourhood_keeps_only_k_nearest() -> None:
    c, mask = _layout([0.0, 0.25, 0.1, 0.2])
    nb = neighbourhood(c, mask, np.array([0]))
    assert np.flatnonzero(nb[0]).tolist() == [0, 2, 3]  # 0.25 m is within radius but 4th nearest


def test_neighbourhood_never_includes_padding() -> None:
    c, mask = _layout([0.0, 0.2])  # padded rows 2..9 coincide with the target's centroid
    nb = neighbourhood(c, mask, np.array([0]))
    assert np.flatnonzero(nb[0]).tolist() == [0, 1]


def test_neighbourhood_ties_by_index_and_target_always_in() -> None:
    c, mask = _layout([0.1, -0.1, 0.0, 0.1])  # target 2; candidates 0, 1, 3 all 0.1 m away
    nb = neighbourhood(c, mask, np.array([2]))
    assert np.flatnonzero(nb[0]).tolist() == [0, 1, 2]
    c, mask = _layout([0.0, 0.0, 0.0])  # candidate 0 and 1 coincide with target 2
    assert neighbourhood(c, mask, np.array([2]))[0, 2]
    c, mask = _layout([0.0, 5.0])
    assert np.flatnonzero(neighbourhood(c, mask, np.array([1]))[0]).tolist() == [1]


def test_correctness_neighbour_and_masking() -> None:
    c, mask = _layout([0.0, 0.1, 1.0])
    c, mask = np.repeat(c, 3, axis=0), np.repeat(mask, 3, axis=0)
    probs = np.full((3, 10), 0.0)
    probs[:, 5:] = 10.0  # padding is most "probable" and must never be picked
    probs[0, 0] = 0.9  # right
    probs[1, 1] = 0.9  # wrong, but a neighbour within 0.3 m
    probs[2, 2] = 0.9  # wrong and 1 m away
    top1, top3 = correctness(probs, mask, np.zeros(3, dtype=np.int64), c)
    assert top1.tolist() == [True, False, False]
    assert top3.tolist() == [True, True, False]


# --- curves and crossings ---------------------------------------------------------------------------

EDGES = np.round(np.arange(0.0, 1.0 + 1e-9, 0.1), 10)


def _curve(n: list[int], acc: list[float], smooth: int = 3) -> Curve:
    """A curve on EDGES whose bin i holds n[i] windows of which round(acc[i] * n[i]) are correct."""
    xs, ok = [], []
    for i, (ni, ai) in enumerate(zip(n, acc, strict=True)):
        ki = round(ai * ni)
        xs += [EDGES[i] + 0.05] * ni
        ok += [True] * ki + [False] * (ni - ki)
    return accuracy_curve(np.array(xs), np.array(ok, dtype=bool), EDGES, smooth)


def test_accuracy_curve_counts_smoothing_and_edges() -> None:
    x = np.array([0.0, 0.05, 0.1, 0.15, 0.35, 1.0, 1.2, -0.1, np.nan])
    ok = np.array([1, 1, 0, 1, 1, 0, 1, 1, 1], dtype=bool)
    cv = accuracy_curve(x, ok, EDGES)
    assert cv.n.tolist() == [2, 2, 0, 1, 0, 0, 0, 0, 0, 1]  # 1.0 is in the closed last bin; rest dropped
    assert cv.k.tolist() == [2, 1, 0, 1, 0, 0, 0, 0, 0, 0]
    assert cv.acc[1] == 0.5 and np.isnan(cv.acc[2])
    assert cv.smoothed[0] == pytest.approx(3 / 4)  # bins 0-1 (truncated window)
    assert cv.smoothed[1] == pytest.approx(3 / 4)  # bins 0-2, empty bin 2 ignored
    assert cv.smoothed[3] == pytest.approx(1.0)  # bins 2-4, only bin 3 has data
    assert np.isnan(cv.smoothed[2])  # an empty bin has no accuracy of its own
    assert cv.centres[0] == pytest.approx(0.05)


def test_crossing_monotone() -> None:
    cv = _curve([100] * 10, [1, 1, 0.95, 0.9, 0.85, 0.8, 0.7, 0.5, 0.3, 0.2])
    cr = crossing(cv)
    assert cr is not None
    # bin 4 smoothed = (90+85+80)/300 = 0.85, bin 5 = (85+80+70)/300 = 0.78
    assert cr.value == pytest.approx(0.45)
    assert (cr.p_hat, cr.n, cr.k) == (pytest.approx(0.85), 100, 85)
    assert cr.ci == pytest.approx(wilson(85, 100))


def test_crossing_ignores_far_spike_beyond_a_dip() -> None:
    cv = _curve([100] * 10, [1, 0.9, 0.85, 0.5, 0.4, 0.3, 0.95, 0.95, 0.95, 0.3])
    assert cv.smoothed[7] >= 0.8
    cr = crossing(cv)
    assert cr is not None and cr.value == pytest.approx(0.15)


def test_crossing_none_when_nearest_bin_unreliable() -> None:
    cv = _curve([100] * 10, [0.5, 0.9, 0.95, 0.95, 0.95, 0.9, 0.9, 0.9, 0.9, 0.9])
    assert crossing(cv, threshold=0.8) is None
    assert crossing(_curve([0] * 10, [0] * 10)) is None


def test_crossing_respects_min_count() -> None:
    # bin 4 is sparse but perfect; bin 5 is empty; bin 6 is full and wrong
    cv = _curve([100, 100, 100, 100, 10, 0, 100, 100, 100, 100], [1, 1, 1, 1, 1, 0, 0, 0, 0, 0])
    far = crossing(cv, min_count=1)
    near = crossing(cv, min_count=20)
    assert far is not None and far.value == pytest.approx(0.45)
    assert near is not None and near.value == pytest.approx(0.35)
    # a sparse, wrong nearest bin is skipped rather than voiding the crossing
    cv = _curve([5, 100, 100, 100, 0, 0, 0, 0, 0, 0], [0, 1, 1, 1, 0, 0, 0, 0, 0, 0], smooth=1)
    assert crossing(cv, min_count=1) is None
    cr = crossing(cv, min_count=20)
    assert cr is not None and cr.value == pytest.approx(0.35)


# --- streaks, lead and flips ------------------------------------------------------------------------


def test_first_streak() -> None:
    assert first_streak(np.array([1, 1, 0, 1, 1, 1, 1, 1, 1, 0], dtype=bool)) == 3
    assert first_streak(np.array([1, 1, 1, 1, 1, 0, 1, 1, 1, 1, 1], dtype=bool)) is None
    assert first_streak(np.array([0, 1, 1, 1, 1, 1, 1], dtype=bool)) == 1
    assert first_streak(np.ones(5, dtype=bool)) is None
    assert first_streak(np.array([0, 1], dtype=bool), length=1) == 1


def test_lead_and_flips_hand_made() -> None:
    hz = 60.0
    # episode 7: streak starts at window 2, then one wrong window -> 2 flips over 8 frames
    a = np.array([0, 0, 1, 1, 1, 1, 1, 1, 0, 1, 1], dtype=bool)
    # episode 3: never six in a row -> lead 0 s / 0 m
    b = np.array([1, 0, 1, 0, 1, 1, 1, 1, 1, 0], dtype=bool)
    # episode 5: right from the first window, no flips
    c = np.ones(7, dtype=bool)
    ep, key, ok, tte, dist = [], [], [], [], []
    for e, corr, tte0, d0 in ((7, a, 1.0, 0.5), (3, b, 2.0, 0.9), (5, c, 0.5, 0.2)):
        i = np.arange(corr.size)
        ep.append(np.full(corr.size, e))
        key.append(100.0 * e + i / hz)
        ok.append(corr)
        tte.append(tte0 - i / hz)
        dist.append(d0 - 0.03 * i)
    arrays = [np.concatenate(v) for v in (ep, key, ok, tte, dist)]
    perm = np.random.default_rng(0).permutation(arrays[0].size)  # order must come from order_key
    ls = lead_and_flips(*(v[perm] for v in arrays))
    assert (ls.episodes, ls.with_streak) == (3, 2)
    # leads: ep 7 -> (1 - 2/60 s, 0.44 m), ep 3 -> (0, 0), ep 5 -> (0.5 s, 0.2 m)
    assert ls.lead_time_median == pytest.approx(0.5)
    assert ls.lead_distance_median == pytest.approx(0.2)
    assert ls.flip_rate == pytest.approx((2 / (8 / hz) + 0.0) / 2)


def test_lead_and_flips_zero_duration_excluded_from_flip_rate() -> None:
    ls = lead_and_flips(
        np.array([0, 0, 1, 1]),
        np.array([0.0, 1.0, 0.0, 1.0]),
        np.array([False, True, True, False]),
        np.array([1.0, 0.5, 2.0, 1.0]),
        np.array([0.4, 0.2, 0.8, 0.6]),
        length=1,
    )
    # ep 0: streak at its last window (no duration after it); ep 1: one flip over 1 s
    assert ls.flip_rate == pytest.approx(1.0)
    assert ls.lead_time_median == pytest.approx(1.25)


# --- end to end -------------------------------------------------------------------------------------


def _approach(n_episodes: int = 40, frames: int = 120) -> dict[str, np.ndarray]:
    """Straight approaches at 0.6 m/s ending at the target. The "model" is right when d < 0.3 m,
    picks the target's 0.1 m neighbour when 0.3 <= d < 0.6 and a 1 m distractor beyond that.
    Episodes start at staggered sub-stride offsets so the stride-5 samples do not sit on bin edges."""
    i = np.tile(np.arange(frames), n_episodes)
    episode = np.repeat(np.arange(n_episodes), frames)
    t_end = episode * 10.0 + i / 60.0
    tte = 2.0 - i / 60.0 - (episode % 10) / 120.0  # offsets 0 .. 0.075 s, within one 1/12 s stride
    dist = 0.6 * tte
    w = i.size
    target = episode % 3
    others = np.stack([(target + 1) % 3, (target + 2) % 3], axis=1)  # neighbour, distractor
    rows = np.arange(w)
    centroids = np.zeros((w, 10, 3))
    centroids[rows, others[:, 0], 0] = 0.1
    centroids[rows, others[:, 1], 0] = 1.0
    mask = np.zeros((w, 10), dtype=bool)
    mask[:, :3] = True
    pred = np.where(dist < 0.3, target, np.where(dist < 0.6, others[:, 0], others[:, 1]))
    probs = np.full((w, 10), 0.01)
    probs[:, 3:] = 0.99  # padding
    probs[rows, pred] = 0.9
    return {
        "probs": probs,
        "mask": mask,
        "target": target,
        "centroids": centroids,
        "distance": dist,
        "time_to_event": tte,
        "episode": episode,
        "t_end": t_end,
        "stride5": i % 5 == 0,
    }


def test_phase_metrics_end_to_end() -> None:
    d = _approach()
    stride5 = d.pop("stride5")
    pm = phase_metrics(**d, eval_rows=stride5)
    assert pm.n_windows == 40 * 24
    near = d["distance"][stride5]
    assert pm.top1 == pytest.approx(np.mean(near < 0.3))
    assert pm.top3 == pytest.approx(np.mean(near < 0.6))
    assert pm.t1_cross_dist is not None and 0.2 <= pm.t1_cross_dist.value <= 0.3
    assert pm.t3_cross_dist is not None and 0.5 <= pm.t3_cross_dist.value <= 0.6
    assert pm.t1_cross_time is not None and 0.3 <= pm.t1_cross_time.value <= 0.5
    assert pm.t3_cross_time is not None and 0.8 <= pm.t3_cross_time.value <= 1.0
    assert pm.t1_cross_dist.p_hat == 1.0 and pm.t1_cross_dist.ci[1] == pytest.approx(1.0)
    # stride 1: each streak starts at the episode's first frame under 0.3 m, i.e. within a frame of 0.5 s
    assert 0.5 - 1 / 60 < pm.lead.lead_time_median < 0.5
    assert pm.lead.lead_distance_median == pytest.approx(0.6 * pm.lead.lead_time_median)
    assert pm.lead.flip_rate == 0.0
    assert (pm.lead.episodes, pm.lead.with_streak) == (40, 40)
    summary = json.loads(json.dumps(pm.to_dict(), allow_nan=False))
    assert summary["t1_cross_dist"]["value"] == pytest.approx(pm.t1_cross_dist.value)
    assert len(summary["curves"]["top1_vs_distance"]["n"]) == 30


def test_phase_metrics_eval_rows_select_accuracy_but_not_lead() -> None:
    d = _approach(n_episodes=6)
    d.pop("stride5")
    close = d["distance"] < 0.3
    pm = phase_metrics(**d, eval_rows=close)
    assert pm.top1 == 1.0 and pm.n_windows == int(close.sum())
    assert pm.lead.with_streak == 6 and 0.5 - 1 / 60 < pm.lead.lead_time_median < 0.5
    with pytest.raises(ValueError):
        phase_metrics(**d, eval_rows=close[:-1])
