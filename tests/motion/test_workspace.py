"""The workspace box, the annulus about the base, and the routes that keep clear of the base."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from pydantic import ValidationError

from ahead.motion.workspace import Workspace

WS = Workspace()


def test_points_inside_are_untouched() -> None:
    p = np.array([0.6, -0.2, 0.3])
    out, moved = WS.clamp(p)
    assert not moved
    np.testing.assert_array_equal(out, p)
    assert WS.reason(p) is None


def test_box_and_radii_clamp() -> None:
    out, moved = WS.clamp([0.5, 0.0, 1.4])
    assert moved and out[2] == 1.0
    out, moved = WS.clamp([1.5, 0.0, 0.2])
    assert moved and math.hypot(out[0], out[1]) == pytest.approx(1.15)
    out, moved = WS.clamp([0.1, 0.05, 0.2])  # over the base: pushed straight out
    assert moved and math.hypot(out[0], out[1]) == pytest.approx(0.25)
    assert math.atan2(out[1], out[0]) == pytest.approx(math.atan2(0.05, 0.1))
    out, _ = WS.clamp([0.0, 0.0, 0.2])  # on the axis: towards +x
    np.testing.assert_allclose(out, [0.25, 0.0, 0.2])
    assert "radius" in (WS.reason([0.1, 0.05, 0.2]) or "")
    assert "z 1.400 outside" in (WS.reason([0.5, 0.0, 1.4]) or "")


def test_validation() -> None:
    with pytest.raises(ValidationError, match="below max"):
        Workspace(min=(0.0, 0.0, 0.0), max=(1.0, -1.0, 1.0))
    with pytest.raises(ValidationError, match="radii"):
        Workspace(min_radius=1.2, max_radius=1.0)
    with pytest.raises(ValidationError, match="extra"):
        Workspace.model_validate({"mni": (0, 0, 0)})
    with pytest.raises(ValidationError):
        WS.min_radius = 0.1  # type: ignore[misc]


def test_route_is_direct_unless_it_crosses_the_base() -> None:
    legs = WS.route([0.6, -0.4, 0.3], [0.5, 0.5, 0.2])
    assert len(legs) == 1
    np.testing.assert_array_equal(legs[0], [0.5, 0.5, 0.2])


@pytest.mark.parametrize(
    ("start", "end"),
    [
        ([-0.49, -0.17, 0.48], [0.6, 0.0, 0.35]),
        ([0.3, 0.0, 0.2], [-0.3, 0.01, 0.5]),
        ([0.2, 0.3, 0.1], [0.1, -0.4, 0.1]),
    ],
)
def test_route_around_the_base_keeps_clear(start: list[float], end: list[float]) -> None:
    legs = WS.route(start, end)
    assert len(legs) > 1
    np.testing.assert_array_equal(legs[-1], end)
    points = [np.asarray(start), *legs]
    for a, b in itertools.pairwise(points):
        for t in np.linspace(0.0, 1.0, 201):
            p = a + t * (b - a)
            assert math.hypot(p[0], p[1]) >= WS.min_radius - 1e-9
