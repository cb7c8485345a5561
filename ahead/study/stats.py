"""Counterbalancing and the nonparametric tests behind the paper's Table III.

The study is within-subject (every participant runs every condition), so order effects are balanced with a
Williams Latin square, the omnibus test is Friedman's (ranks within participant, no normality assumed) with
Kendall's W as its effect size, and significant effects are followed by pairwise Wilcoxon signed-rank tests
with Holm's step-down correction, which controls the family-wise error without Bonferroni's loss of power.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations

import numpy as np
from numpy.typing import ArrayLike
from scipy import stats


def latin_square(k: int) -> list[list[int]]:
    """Williams design: rows are presentation orders of conditions ``0..k-1``.

    For even ``k`` the ``k`` rows balance first-order carry-over (each condition follows every other exactly
    once). No single square can do that for odd ``k``, so the square is followed by its row reversals (``2k``
    rows, each ordered pair adjacent exactly twice).
    """
    if k < 1:
        raise ValueError(f"latin_square needs k >= 1 conditions, got {k}")
    # First row 0, 1, k-1, 2, k-2, ...: its successive differences hit every non-zero residue once.
    first = [0]
    lo, hi = 1, k - 1
    for i in range(1, k):
        if i % 2:
            first.append(lo)
            lo += 1
        else:
            first.append(hi)
            hi -= 1
    square = [[(c + r) % k for c in first] for r in range(k)]
    return square if k % 2 == 0 else square + [row[::-1] for row in square]


def order_for(participant_index: int, conditions: Sequence[str]) -> list[str]:
    """The presentation order for one participant, cycling through the Latin square's rows."""
    if not conditions:
        raise ValueError("order_for needs at least one condition")
    rows = latin_square(len(conditions))
    return [conditions[i] for i in rows[participant_index % len(rows)]]


def describe(values: ArrayLike) -> tuple[float, float]:
    """Mean and sample SD (ddof=1) of the finite values; NaN where there are too few to define them."""
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    mean = float(v.mean()) if v.size else float("nan")
    sd = float(v.std(ddof=1)) if v.size >= 2 else float("nan")
    return mean, sd


@dataclass(frozen=True)
class Friedman:
    """Friedman's omnibus test over ``k`` conditions; ``w`` is Kendall's W = chi2 / (n (k - 1))."""

    chi2: float
    p: float
    w: float
    n: int  # participants used (after dropping incomplete ones)
    k: int
    significant: bool
    dropped: int = 0  # participants dropped for a missing (NaN) value


def _complete_rows(data: ArrayLike) -> tuple[np.ndarray, int]:
    """The rows with no NaN (a participant missing one condition cannot be ranked), and how many were cut."""
    x = np.asarray(data, dtype=float)
    if x.ndim != 2:
        raise ValueError(f"expected an (N participants x k conditions) array, got shape {x.shape}")
    keep = ~np.isnan(x).any(axis=1)
    return x[keep], int((~keep).sum())


def friedman(data: ArrayLike, alpha: float = 0.05) -> Friedman:
    """Friedman test on an ``(N, k)`` array (rows participants); rows with any NaN are dropped."""
    x, dropped = _complete_rows(data)
    n, k = x.shape
    if k < 3:
        raise ValueError(f"the Friedman test needs k >= 3 conditions, got {k}; use a Wilcoxon test for 2")
    if n < 2:
        raise ValueError(f"the Friedman test needs >= 2 complete participants, got {n} ({dropped} dropped)")
    if np.all(x == x[:, :1]):
        # Every participant tied all conditions: scipy's tie correction divides 0 by 0; there is no effect.
        chi2, p = 0.0, 1.0
    else:
        res = stats.friedmanchisquare(*x.T)
        chi2, p = float(res.statistic), float(res.pvalue)
    w = chi2 / (n * (k - 1))
    return Friedman(chi2=chi2, p=p, w=w, n=n, k=k, significant=p < alpha, dropped=dropped)


def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm step-down adjusted p-values, in input order: ``max_{j<=i} (m - j) p_(j)``, capped at 1."""
    p = np.asarray(pvalues, dtype=float)
    m = p.size
    order = np.argsort(p, kind="stable")
    scaled = (m - np.arange(m)) * p[order]
    adjusted = np.minimum(np.maximum.accumulate(scaled), 1.0)
    out = np.empty(m)
    out[order] = adjusted
    return [float(v) for v in out]


@dataclass(frozen=True)
class PairTest:
    """One Wilcoxon signed-rank comparison; ``median_diff`` is the median of ``a - b`` over participants."""

    a: str
    b: str
    statistic: float
    p: float
    p_holm: float
    significant: bool  # on the Holm-corrected p
    median_diff: float


# scipy's bound: with ties or zero differences, up to this many pairs its p is a permutation test over all
# 2**n sign flips, beyond it the normal approximation.
PERMUTATION_MAX_N = 13


def _wilcoxon(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Two-sided signed-rank test dropping zero differences; no differences at all means no evidence (p=1)."""
    d = x - y
    if not np.any(d):
        return 0.0, 1.0
    moved = np.abs(d[d != 0])
    if d.size <= PERMUTATION_MAX_N and (moved.size < d.size or np.unique(moved).size < moved.size):
        return _signed_rank_permutation(d)
    res = stats.wilcoxon(x, y, zero_method="wilcox", alternative="two-sided")
    return float(res.statistic), float(res.pvalue)


def _signed_rank_permutation(d: np.ndarray) -> tuple[float, float]:
    """What ``stats.wilcoxon`` returns for ties or zeros in at most 13 pairs (Likert ratings), in ms.

    scipy runs an exact permutation test there, re-ranking each of the 2**n sign flips in Python (seconds a
    test at n = 13). A flip changes no absolute difference, so the ranks are computed once and the statistic,
    the positive rank sum R+, is vectorised; the p-value is scipy's (tests/study/test_stats.py compares).
    """
    ranks = np.zeros(d.size)
    moved = d != 0  # Wilcoxon's zero method: zero differences take no rank
    ranks[moved] = stats.rankdata(np.abs(d[moved]))

    def r_plus(flipped: np.ndarray, axis: int) -> np.ndarray:
        return np.asarray(np.sum((flipped > 0) * ranks, axis=axis))

    res = stats.permutation_test(
        (d,), r_plus, permutation_type="samples", vectorized=True, n_resamples=np.inf, alternative="two-sided"
    )
    plus = float(r_plus(d, -1))
    return min(plus, float(ranks.sum()) - plus), float(res.pvalue)


def posthoc_wilcoxon(data: ArrayLike, names: Sequence[str], alpha: float = 0.05) -> list[PairTest]:
    """All pairwise Wilcoxon tests between the columns of ``data``, Holm-corrected over the family.

    Participants with any NaN are dropped, as in :func:`friedman`, so the post-hoc tests use the same sample.
    """
    x, _ = _complete_rows(data)
    if x.shape[1] != len(names):
        raise ValueError(f"{len(names)} names for {x.shape[1]} conditions")
    if x.shape[0] < 1:
        raise ValueError("post-hoc tests need at least one complete participant")
    pairs = list(combinations(range(len(names)), 2))
    raw = [_wilcoxon(x[:, i], x[:, j]) for i, j in pairs]
    adjusted = holm([p for _, p in raw])
    return [
        PairTest(
            a=names[i],
            b=names[j],
            statistic=stat,
            p=p,
            p_holm=ph,
            significant=ph < alpha,
            median_diff=float(np.median(x[:, i] - x[:, j])),
        )
        for (i, j), (stat, p), ph in zip(pairs, raw, adjusted, strict=True)
    ]
