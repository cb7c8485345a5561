"""Intent-prediction metrics of Table II (paper IV-A), on plain arrays and free of I/O.

Everything here works on per-window arrays as built by :mod:`ahead.data.windows`: ``W`` windows over
up to 10 padded candidates (objects or slots), a ``mask`` marking the real ones, the ``target`` index,
and per-window scalars such as palm-to-target distance and time to the event (grasp or release).
Keeping this numpy-only lets the same code score the learned models and the *Nearest* heuristic.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.int64]

#: Default bins: 5 cm in distance up to 1.5 m, 0.1 s in time to event up to 3 s.
DIST_EDGES: FloatArray = np.arange(0.0, 1.5 + 1e-9, 0.05)
TIME_EDGES: FloatArray = np.arange(0.0, 3.0 + 1e-9, 0.1)
DIST_EDGES.setflags(write=False)
TIME_EDGES.setflags(write=False)
#: Coarse bins of the per-bin report (issue 22): palm-to-target distance (m) and time to event (s); the
#: last bin of each is open (``> 0.70 m``, ``> 1.6 s``). Bins are half-open ``[lo, hi)``.
DIST_BINS: FloatArray = np.array([0.0, 0.10, 0.20, 0.30, 0.45, 0.70, np.inf])
TIME_BINS: FloatArray = np.array([0.0, 0.3, 0.6, 0.9, 1.2, 1.6, np.inf])
DIST_BINS.setflags(write=False)
TIME_BINS.setflags(write=False)


def bin_labels(edges: npt.NDArray[np.floating[Any]], digits: int) -> list[str]:
    """``"0-0.10"``, ``"0.10-0.20"``, ..., ``">0.70"``: one label per bin of ``edges``."""

    def num(v: float) -> str:
        return "0" if v == 0 else f"{v:.{digits}f}"

    e = [float(v) for v in edges]
    return [f">{num(lo)}" if math.isinf(hi) else f"{num(lo)}-{num(hi)}" for lo, hi in itertools.pairwise(e)]


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval for ``k`` successes in ``n`` trials.

    Used for crossing-bin accuracies because, unlike the normal approximation, it stays inside [0, 1]
    and is sensible for proportions near 0 or 1 and for small bins. ``n == 0`` carries no information,
    so the interval is the whole of [0, 1].
    """
    if n < 0 or not 0 <= k <= max(n, 0):
        raise ValueError(f"need 0 <= k <= n, got k={k}, n={n}")
    if n == 0:
        return 0.0, 1.0
    p = k / n
    z2 = z * z
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def neighbourhood(
    centroids: npt.NDArray[np.floating[Any]],
    mask: BoolArray,
    target: npt.NDArray[np.integer[Any]],
    k: int = 3,
    radius: float = 0.3,
) -> BoolArray:
    """The gated local set ``Top3NN(target) ∩ {c : |c - c_target| <= radius}`` of each window.

    Ranking is over valid candidates only (padded rows never count towards the ``k``), by centroid
    distance to the target's centroid with the target itself ranked first and ties broken by index.
    The target is always in the set, so neighbour-aware Top-3 is never stricter than Top-1.
    """
    centroids = np.asarray(centroids, dtype=np.float64)
    mask = np.asarray(mask, dtype=bool)
    target = np.asarray(target, dtype=np.int64)
    if centroids.ndim != 3 or centroids.shape[:2] != mask.shape or target.shape != mask.shape[:1]:
        raise ValueError(
            f"shape mismatch: centroids {centroids.shape}, mask {mask.shape}, target {target.shape}"
        )
    rows = np.arange(mask.shape[0])
    dist = np.linalg.norm(centroids - centroids[rows, target][:, None, :], axis=-1)
    rank_key = np.where(mask, dist, np.inf)
    rank_key[rows, target] = -1.0  # the target ranks first even if another centroid coincides with it
    order = np.argsort(rank_key, axis=1, kind="stable")[:, :k]
    nearest = np.zeros_like(mask)
    np.put_along_axis(nearest, order, True, axis=1)
    out: BoolArray = nearest & mask & (dist <= radius)
    out[rows, target] = True
    return out


def correctness(
    probs: npt.NDArray[np.floating[Any]],
    mask: BoolArray,
    target: npt.NDArray[np.integer[Any]],
    centroids: npt.NDArray[np.floating[Any]],
) -> tuple[BoolArray, BoolArray]:
    """Per-window Top-1 and neighbour-aware Top-3 correctness of the arg-max prediction.

    The prediction is the arg-max over valid candidates only, so padding can never be predicted.
    "Top-3" here is the paper's neighbour-aware variant: the *Top-1* prediction counts as correct if
    it lies in :func:`neighbourhood` of the ground truth, which is what the preview controller needs.
    """
    probs = np.asarray(probs, dtype=np.float64)
    mask = np.asarray(mask, dtype=bool)
    target = np.asarray(target, dtype=np.int64)
    if probs.shape != mask.shape:
        raise ValueError(f"probs {probs.shape} and mask {mask.shape} differ")
    pred = np.argmax(np.where(mask, probs, -np.inf), axis=1)
    rows = np.arange(mask.shape[0])
    top1: BoolArray = pred == target
    top3: BoolArray = neighbourhood(centroids, mask, target)[rows, pred]
    return top1, top3


@dataclass(eq=False)
class Curve:
    """Binned accuracy against distance to target or time to event (``B`` bins)."""

    edges: FloatArray  # (B+1,)
    centres: FloatArray  # (B,)
    n: IntArray  # (B,) windows per bin
    k: IntArray  # (B,) correct windows per bin
    acc: FloatArray  # (B,) k / n, nan where n == 0
    smoothed: FloatArray  # (B,) count-weighted moving average, nan where n == 0

    def to_dict(self) -> dict[str, list[Any]]:
        return {
            "edges": _floats(self.edges),
            "centres": _floats(self.centres),
            "n": [int(v) for v in self.n],
            "k": [int(v) for v in self.k],
            "acc": _floats(self.acc),
            "smoothed": _floats(self.smoothed),
        }


def accuracy_curve(
    x: npt.NDArray[np.floating[Any]],
    correct: BoolArray,
    edges: npt.NDArray[np.floating[Any]],
    smooth: int = 3,
) -> Curve:
    """Bin ``correct`` by ``x`` and smooth over ``smooth`` neighbouring bins.

    Bins are half-open ``[e_i, e_{i+1})`` except the last, which is closed (as ``np.histogram``); values
    outside the edges or not finite are dropped. Smoothing pools counts (``sum k / sum n`` over the
    window), so sparse bins weigh less and empty bins are ignored rather than read as zero accuracy.
    """
    x = np.asarray(x, dtype=np.float64)
    correct = np.asarray(correct, dtype=bool)
    e = np.asarray(edges, dtype=np.float64).copy()
    if x.shape != correct.shape:
        raise ValueError(f"x {x.shape} and correct {correct.shape} differ")
    if e.ndim != 1 or e.size < 2 or np.any(np.diff(e) <= 0):
        raise ValueError("edges must be strictly increasing with at least two entries")
    if smooth < 1 or smooth % 2 == 0:
        raise ValueError(f"smooth must be a positive odd number of bins, got {smooth}")
    nbins = e.size - 1
    idx = np.searchsorted(e, x, side="right") - 1
    idx[x == e[-1]] = nbins - 1
    keep = np.isfinite(x) & (idx >= 0) & (idx < nbins)
    n = np.bincount(idx[keep], minlength=nbins).astype(np.int64)
    k = np.bincount(idx[keep], weights=correct[keep].astype(np.float64), minlength=nbins)
    k = np.rint(k).astype(np.int64)
    bins = np.arange(nbins)
    lo, hi = np.clip(bins - smooth // 2, 0, nbins), np.clip(bins + smooth // 2 + 1, 0, nbins)
    n_cum, k_cum = np.concatenate([[0], np.cumsum(n)]), np.concatenate([[0], np.cumsum(k)])
    n_win, k_win = n_cum[hi] - n_cum[lo], k_cum[hi] - k_cum[lo]  # window sums, truncated at the ends
    nonempty = n > 0
    acc = np.divide(k, n, out=np.full(nbins, np.nan), where=nonempty)
    smoothed = np.divide(k_win, n_win, out=np.full(nbins, np.nan), where=nonempty)
    centres = 0.5 * (e[:-1] + e[1:])
    return Curve(edges=e, centres=centres, n=n, k=k, acc=acc, smoothed=smoothed)


@dataclass
class Crossing:
    """The bin at which a curve's reliable region ends, with its raw accuracy and Wilson CI."""

    value: float  # bin centre (m or s)
    p_hat: float  # raw (unsmoothed) accuracy of that bin
    n: int
    k: int
    ci: tuple[float, float]  # Wilson 95% interval of p_hat

    def to_dict(self) -> dict[str, Any]:
        return {"value": self.value, "p_hat": self.p_hat, "n": self.n, "k": self.k, "ci": list(self.ci)}


def crossing(curve: Curve, threshold: float = 0.8, min_count: int = 20) -> Crossing | None:
    """How far from the target (in m or s) predictions are already reliable: T1/T3 Cross.

    ``x`` is a distance to the target or a time to the event, so small ``x`` is near the target. Bins
    are scanned from near to far, skipping those with fewer than ``min_count`` windows (too noisy to
    judge). The crossing is the *farthest* bin such that the smoothed accuracy is ``>= threshold`` in
    it and in every eligible nearer bin: the far end of the contiguous reliable region next to the
    target, i.e. where the smoothed curve, read along the approach, first exceeds the threshold and
    stays above it. A lucky far-away bin separated from that region by a dip does not count. If the
    nearest eligible bin is already below the threshold there is no reliable region: ``None``.
    """
    best: int | None = None
    for i in np.flatnonzero(curve.n >= min_count):
        if not curve.smoothed[i] >= threshold:
            break
        best = int(i)
    if best is None:
        return None
    n, k = int(curve.n[best]), int(curve.k[best])
    return Crossing(value=float(curve.centres[best]), p_hat=float(curve.acc[best]), n=n, k=k, ci=wilson(k, n))


def first_streak(correct: BoolArray, length: int = 6) -> int | None:
    """Index at which the first run of ``length`` consecutive correct windows starts, if any."""
    correct = np.asarray(correct, dtype=bool)
    if length < 1:
        raise ValueError(f"length must be >= 1, got {length}")
    if correct.size < length:
        return None
    runs = np.lib.stride_tricks.sliding_window_view(correct, length).all(axis=1)
    return int(np.argmax(runs)) if runs.any() else None


@dataclass
class LeadStats:
    """Lead_50 and Flip of Table II: how early predictions become stably correct, and how stable after."""

    lead_time_median: float  # s, time to event at the streak start (0 for episodes without a streak)
    lead_distance_median: float  # m, distance to target at the streak start (0 without a streak)
    flip_rate: float  # correct<->incorrect switches per second after the streak start; nan if undefined
    episodes: int
    with_streak: int


def lead_and_flips(
    episode: npt.NDArray[np.integer[Any]],
    order_key: npt.NDArray[np.floating[Any]],
    correct: BoolArray,
    time_to_event: npt.NDArray[np.floating[Any]],
    distance: npt.NDArray[np.floating[Any]],
    length: int = 6,
) -> LeadStats:
    """Per-episode lead at the first streak of ``length`` correct windows, and the flip rate after it.

    Windows are ordered by ``order_key`` (time, increasing within an episode) inside each episode. An
    episode that is never stably correct counts as lead 0 s / 0 m in the medians: no anticipation,
    rather than silently dropping the hardest episodes. The flip rate is the number of
    correct<->incorrect changes from the streak start to the episode's last window divided by the
    time between them, averaged over the episodes where both exist (nan if none does).
    """
    episode = np.asarray(episode)
    order_key = np.asarray(order_key, dtype=np.float64)
    correct = np.asarray(correct, dtype=bool)
    time_to_event = np.asarray(time_to_event, dtype=np.float64)
    distance = np.asarray(distance, dtype=np.float64)
    shapes = {a.shape for a in (episode, order_key, correct, time_to_event, distance)}
    if len(shapes) != 1 or episode.ndim != 1:
        raise ValueError(f"all inputs must be 1-D of one length, got shapes {sorted(shapes)}")
    lead_t: list[float] = []
    lead_d: list[float] = []
    rates: list[float] = []
    with_streak = 0
    for ep in np.unique(episode):
        rows = np.flatnonzero(episode == ep)
        rows = rows[np.argsort(order_key[rows], kind="stable")]
        c = correct[rows]
        start = first_streak(c, length)
        if start is None:
            lead_t.append(0.0)
            lead_d.append(0.0)
            continue
        with_streak += 1
        lead_t.append(float(time_to_event[rows[start]]))
        lead_d.append(float(distance[rows[start]]))
        duration = float(order_key[rows[-1]] - order_key[rows[start]])
        if duration > 0:
            flips = int(np.count_nonzero(c[start + 1 :] != c[start:-1]))
            rates.append(flips / duration)
    return LeadStats(
        lead_time_median=float(np.median(lead_t)) if lead_t else math.nan,
        lead_distance_median=float(np.median(lead_d)) if lead_d else math.nan,
        flip_rate=float(np.mean(rates)) if rates else math.nan,
        episodes=len(lead_t),
        with_streak=with_streak,
    )


@dataclass(eq=False)
class PhaseMetrics:
    """One row half of Table II (one method, one phase) plus the curves the crossings come from."""

    top1: float
    top3: float
    t1_cross_time: Crossing | None
    t1_cross_dist: Crossing | None
    t3_cross_time: Crossing | None
    t3_cross_dist: Crossing | None
    lead: LeadStats
    n_windows: int  # windows scored for accuracy and curves (the eval_rows subset)
    top1_vs_distance: Curve
    top3_vs_distance: Curve
    top1_vs_time: Curve
    top3_vs_time: Curve
    # Top-1 in the coarse bins (DIST_BINS, TIME_BINS by default), unsmoothed: the per-bin report.
    top1_by_distance_bin: Curve | None = None
    top1_by_time_bin: Curve | None = None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable summary (nan becomes ``None``); curves are included as lists."""

        def cross(c: Crossing | None) -> dict[str, Any] | None:
            return None if c is None else c.to_dict()

        return {
            "n_windows": self.n_windows,
            "top1": _float(self.top1),
            "top3": _float(self.top3),
            "t1_cross_time": cross(self.t1_cross_time),
            "t1_cross_dist": cross(self.t1_cross_dist),
            "t3_cross_time": cross(self.t3_cross_time),
            "t3_cross_dist": cross(self.t3_cross_dist),
            "lead": {k: _float(v) if isinstance(v, float) else v for k, v in asdict(self.lead).items()},
            "curves": {
                "top1_vs_distance": self.top1_vs_distance.to_dict(),
                "top3_vs_distance": self.top3_vs_distance.to_dict(),
                "top1_vs_time": self.top1_vs_time.to_dict(),
                "top3_vs_time": self.top3_vs_time.to_dict(),
            },
        }


def phase_metrics(
    probs: npt.NDArray[np.floating[Any]],
    mask: BoolArray,
    target: npt.NDArray[np.integer[Any]],
    centroids: npt.NDArray[np.floating[Any]],
    distance: npt.NDArray[np.floating[Any]],
    time_to_event: npt.NDArray[np.floating[Any]],
    episode: npt.NDArray[np.integer[Any]],
    t_end: npt.NDArray[np.floating[Any]],
    *,
    eval_rows: BoolArray | None = None,
    dist_edges: npt.NDArray[np.floating[Any]] = DIST_EDGES,
    time_edges: npt.NDArray[np.floating[Any]] = TIME_EDGES,
    dist_bins: npt.NDArray[np.floating[Any]] = DIST_BINS,
    time_bins: npt.NDArray[np.floating[Any]] = TIME_BINS,
    threshold: float = 0.8,
    min_count: int = 20,
    smooth: int = 3,
    streak: int = 6,
) -> PhaseMetrics:
    """All Table II metrics of one method on one phase's windows.

    Accuracy, curves and crossings use only ``eval_rows`` (the protocol's stride-5 subset; all rows if
    ``None``), so they match the paper's sampling. Lead and Flip use every row, because a streak of
    ``streak`` consecutive windows only means 0.1 s at 60 Hz when windows are one frame apart. Lead and
    Flip are computed from Top-1 correctness. ``dist_bins`` and ``time_bins`` are the coarse bins
    of the per-bin Top-1 (``top1_by_distance_bin``, ``top1_by_time_bin``; not smoothed). ``episode``
    ids must be unique across the rows given (combine fold and episode index when pooling LOSO folds).
    """
    top1_all, top3_all = correctness(probs, mask, target, centroids)
    distance = np.asarray(distance, dtype=np.float64)
    time_to_event = np.asarray(time_to_event, dtype=np.float64)
    rows = np.ones(top1_all.shape, dtype=bool) if eval_rows is None else np.asarray(eval_rows, dtype=bool)
    if rows.shape != top1_all.shape:
        raise ValueError(f"eval_rows {rows.shape} does not match {top1_all.shape}")
    t1, t3, d, tt = top1_all[rows], top3_all[rows], distance[rows], time_to_event[rows]
    curves = {
        "t1d": accuracy_curve(d, t1, dist_edges, smooth),
        "t3d": accuracy_curve(d, t3, dist_edges, smooth),
        "t1t": accuracy_curve(tt, t1, time_edges, smooth),
        "t3t": accuracy_curve(tt, t3, time_edges, smooth),
    }
    n = int(t1.size)
    return PhaseMetrics(
        top1=float(t1.mean()) if n else math.nan,
        top3=float(t3.mean()) if n else math.nan,
        t1_cross_time=crossing(curves["t1t"], threshold, min_count),
        t1_cross_dist=crossing(curves["t1d"], threshold, min_count),
        t3_cross_time=crossing(curves["t3t"], threshold, min_count),
        t3_cross_dist=crossing(curves["t3d"], threshold, min_count),
        lead=lead_and_flips(episode, t_end, top1_all, time_to_event, distance, streak),
        n_windows=n,
        top1_vs_distance=curves["t1d"],
        top3_vs_distance=curves["t3d"],
        top1_vs_time=curves["t1t"],
        top3_vs_time=curves["t3t"],
        top1_by_distance_bin=accuracy_curve(d, t1, dist_bins, 1),
        top1_by_time_bin=accuracy_curve(tt, t1, time_bins, 1),
    )


def _float(v: float) -> float | None:
    return None if not math.isfinite(v) else float(v)


def _floats(a: FloatArray) -> list[float | None]:
    return [_float(float(v)) for v in a]
