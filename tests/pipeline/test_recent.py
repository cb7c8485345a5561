"""Recent: the fixed-size record of per-frame measurements keeps the newest values, oldest first."""

from __future__ import annotations

import numpy as np
import pytest

from ahead.pipeline.recent import Recent


def test_keeps_the_newest_values_in_order_across_the_wrap() -> None:
    r = Recent(5)
    assert len(r) == 0 and np.array(r).shape == (0,)
    for v in range(12):
        r.append(v)
    assert r.total == 12 and len(r) == 5
    assert np.array(r).tolist() == [7, 8, 9, 10, 11]
    assert r.latest(3).tolist() == [9, 10, 11]
    assert r.latest(4).tolist() == [8, 9, 10, 11]  # across the wrap: the tail of the array, then its head
    assert r.latest(99).tolist() == [7, 8, 9, 10, 11]
    latest = r.latest(2)
    r.append(12)
    assert latest.tolist() == [10, 11]  # a copy, not a view that later appends change


def test_floats_and_conversions() -> None:
    r = Recent(3, np.float64)
    r.append(0.25)
    r.append(1.5)
    assert (np.array(r) * 1e3).tolist() == [250.0, 1500.0]
    assert np.array(r, dtype=np.float32).dtype == np.float32


def test_capacity_must_be_positive() -> None:
    with pytest.raises(ValueError, match="capacity"):
        Recent(0)
