"""Williams squares, Friedman and Kendall's W against the textbook formula, Holm, Wilcoxon post-hoc."""

from __future__ import annotations

import math
from collections import Counter
from itertools import pairwise

import numpy as np
import pytest
from scipy import stats

from ahead.study.stats import _wilcoxon, describe, friedman, holm, latin_square, order_for, posthoc_wilcoxon

CONDITIONS = ["UI", "Dwell", "Nearest", "AHEAD"]


def _adjacent_pairs(rows: list[list[int]]) -> Counter[tuple[int, int]]:
    return Counter((a, b) for row in rows for a, b in pairwise(row))


@pytest.mark.parametrize("k", [2, 4, 6])
def test_latin_square_even_is_balanced(k: int) -> None:
    sq = latin_square(k)
    assert len(sq) == k
    assert all(sorted(row) == list(range(k)) for row in sq)
    assert all(sorted(col) == list(range(k)) for col in zip(*sq, strict=True))
    pairs = _adjacent_pairs(sq)
    assert set(pairs) == {(a, b) for a in range(k) for b in range(k) if a != b}
    assert set(pairs.values()) == {1}


@pytest.mark.parametrize("k", [3, 5])
def test_latin_square_odd_doubles_and_balances_twice(k: int) -> None:
    sq = latin_square(k)
    assert len(sq) == 2 * k
    assert all(sorted(row) == list(range(k)) for row in sq)
    pairs = _adjacent_pairs(sq)
    assert len(pairs) == k * (k - 1) and set(pairs.values()) == {2}


def test_order_for_cycles_rows() -> None:
    orders = [order_for(i, CONDITIONS) for i in range(8)]
    assert orders[:4] == orders[4:]
    assert len({tuple(o) for o in orders[:4]}) == 4
    assert all(sorted(o) == sorted(CONDITIONS) for o in orders)
    assert orders[0] == ["UI", "Dwell", "AHEAD", "Nearest"]


def test_describe() -> None:
    assert describe([1.0, 2.0, 3.0]) == (2.0, 1.0)
    mean, sd = describe([4.0])
    assert mean == 4.0 and math.isnan(sd)
    assert describe([1.0, float("nan"), 3.0]) == (2.0, math.sqrt(2.0))
    assert all(math.isnan(v) for v in describe([]))


def _textbook_chi2(data: np.ndarray) -> float:
    """12 / (N k (k+1)) * sum R_j^2 - 3 N (k+1), valid without ties."""
    n, k = data.shape
    ranks = data.argsort(axis=1).argsort(axis=1) + 1
    r = ranks.sum(axis=0)
    return float(12 / (n * k * (k + 1)) * np.sum(r**2) - 3 * n * (k + 1))


def test_friedman_matches_textbook_formula() -> None:
    # Within-row ranks [1,2,3], [1,3,2], [2,1,3], [1,2,3]: R = (5, 8, 11), chi2 = 52.5 - 48 = 4.5.
    data = np.array([[1.0, 2.0, 3.0], [10.0, 30.0, 20.0], [0.2, 0.1, 0.3], [5.0, 6.0, 7.0]])
    f = friedman(data)
    assert f.chi2 == pytest.approx(4.5) == pytest.approx(_textbook_chi2(data))
    assert f.w == pytest.approx(4.5 / (4 * 2))
    assert (f.n, f.k, f.dropped) == (4, 3, 0)
    assert not f.significant  # p = exp(-4.5 / 2) ≈ 0.105 for 2 df
    assert f.p == pytest.approx(math.exp(-2.25))


def test_friedman_random_data_agrees_and_w_in_unit_interval() -> None:
    rng = np.random.default_rng(1)
    data = rng.normal(size=(15, 4)) + np.array([0.0, 0.3, 0.6, 1.5])
    f = friedman(data)
    assert f.chi2 == pytest.approx(_textbook_chi2(data))
    assert 0.0 <= f.w <= 1.0
    assert f.significant == (f.p < 0.05)


def test_friedman_identical_rankings_give_w_one() -> None:
    rng = np.random.default_rng(2)
    data = np.sort(rng.uniform(1, 5, size=(8, 4)), axis=1)  # every participant ranks them the same
    f = friedman(data)
    assert f.w == pytest.approx(1.0)
    assert f.chi2 == pytest.approx(8 * 3)
    assert f.significant


def test_friedman_all_tied_means_no_effect() -> None:
    f = friedman(np.ones((5, 4)))
    assert (f.chi2, f.p, f.w, f.significant) == (0.0, 1.0, 0.0, False)


def test_friedman_drops_rows_with_nan() -> None:
    data = np.array([[1.0, 2.0, 3.0], [10.0, 30.0, 20.0], [0.2, 0.1, 0.3], [5.0, 6.0, 7.0]])
    with_missing = np.vstack([data, [[1.0, np.nan, 2.0]], [[np.nan] * 3]])
    f = friedman(with_missing)
    assert f.dropped == 2 and f.n == 4
    assert f.chi2 == pytest.approx(friedman(data).chi2)


def test_friedman_rejects_too_little_data() -> None:
    with pytest.raises(ValueError, match="k >= 3"):
        friedman(np.ones((5, 2)))
    with pytest.raises(ValueError, match=">= 2 complete participants"):
        friedman(np.array([[1.0, 2.0, 3.0], [1.0, np.nan, 3.0]]))
    with pytest.raises(ValueError, match="N participants x k conditions"):
        friedman(np.ones(4))


def test_holm_known_example() -> None:
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.6]) == [1.0, 1.0]  # capped
    assert holm([]) == []
    adjusted = holm([0.001, 0.2, 0.01, 0.04, 0.03])
    order = np.argsort([0.001, 0.2, 0.01, 0.04, 0.03])
    assert np.all(np.diff(np.array(adjusted)[order]) >= 0)  # monotone in the raw p order


def test_posthoc_all_zero_differences_give_p_one() -> None:
    col = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    tests = posthoc_wilcoxon(np.column_stack([col, col, col + 1]), ["A", "B", "C"])
    ab = tests[0]
    assert (ab.a, ab.b, ab.p, ab.p_holm, ab.significant, ab.median_diff) == ("A", "B", 1.0, 1.0, False, 0.0)


def test_posthoc_pairs_holm_and_direction() -> None:
    rng = np.random.default_rng(3)
    data = rng.normal(size=(20, 4)) * 0.2 + np.array([3.0, 2.5, 2.4, 1.0])
    tests = posthoc_wilcoxon(data, CONDITIONS)
    assert [(t.a, t.b) for t in tests] == [
        ("UI", "Dwell"),
        ("UI", "Nearest"),
        ("UI", "AHEAD"),
        ("Dwell", "Nearest"),
        ("Dwell", "AHEAD"),
        ("Nearest", "AHEAD"),
    ]
    assert [t.p_holm for t in tests] == pytest.approx(holm([t.p for t in tests]))
    ui_ahead = tests[2]
    assert ui_ahead.median_diff > 1.5 and ui_ahead.significant
    assert ui_ahead.statistic == 0.0  # every participant slower with UI
    assert all(t.significant == (t.p_holm < 0.05) for t in tests)
    with pytest.raises(ValueError, match="names"):
        posthoc_wilcoxon(data, CONDITIONS[:3])


def test_tied_wilcoxon_permutation_path_is_scipys() -> None:
    # Likert-like ties and zeros in <= 13 pairs: scipy's exact permutation test, computed faster here.
    rng = np.random.default_rng(5)
    for n in (4, 6, 8, 8):
        x, y = rng.integers(0, 4, n).astype(float), rng.integers(0, 4, n).astype(float)
        if not np.any(x - y):
            continue
        ref = stats.wilcoxon(x, y, zero_method="wilcox", alternative="two-sided")
        assert _wilcoxon(x, y) == (float(ref.statistic), float(ref.pvalue))
