"""The goal baseline's features, its filter, and the plugin over a scripted reach."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ahead.core.goal import FEATURES, GoalFilter, GoalModel, GoalParams, goal_features, goal_logits, softmax
from ahead.core.hand import PALM21


def _window(
    path: np.ndarray, ray: tuple[float, float, float] = (0.0, 0.0, 1.0)
) -> tuple[np.ndarray, np.ndarray]:
    """A window whose palm follows ``path`` (T, 3); the other joints ride along; the head at the origin."""
    t = len(path)
    hand = np.repeat(path[:, None, :], 21, axis=1) + 0.01
    hand[:, PALM21] = path
    head = np.zeros((t, 6))
    head[:, 3:] = ray
    return hand, head


def test_features_measure_distance_progress_heading_and_head_ray() -> None:
    path = np.linspace([0.0, 0.0, 0.0], [0.0, 0.0, 0.2], 30)  # 0.2 m forward in 0.5 s
    hand, head = _window(path)
    centres = np.array([[0.0, 0.0, 0.5], [0.3, 0.0, 0.2]])  # ahead, and to the side
    f = goal_features(hand, head, centres)
    d, logd, progress, heading, ray = f.T
    assert d == pytest.approx([0.3, 0.3])
    assert logd == pytest.approx(np.log([0.33, 0.33]))
    assert progress[0] == pytest.approx(0.2) and progress[1] == pytest.approx(math.hypot(0.3, 0.2) - 0.3)
    speed = 0.2 / 0.5
    assert heading[0] == pytest.approx(speed / (speed + 0.1)) and heading[1] == pytest.approx(0.0, abs=1e-9)
    assert ray[0] == pytest.approx(1.0) and ray[1] == pytest.approx(0.2 / math.hypot(0.3, 0.2))
    # batched: the same values per window
    fb = goal_features(np.stack([hand, hand]), np.stack([head, head]), np.stack([centres, centres]))
    assert np.allclose(fb[1], f)


def test_a_resting_hand_has_no_heading() -> None:
    hand, head = _window(np.zeros((30, 3)))
    f = goal_features(hand, head, np.array([[0.0, 0.0, 0.5], [0.5, 0.0, 0.0]]))
    assert np.all(f[:, 3] == 0.0) and np.all(f[:, 2] == 0.0)


def test_the_filter_forgets_at_its_time_constant_at_any_rate() -> None:
    a, b = np.array([2.0, 0.0]), np.array([0.0, 2.0])
    for rate in (20.0, 120.0):
        f = GoalFilter(tau_s=0.1)
        f.update(0.0, a)
        n = int(rate * 0.1)  # 0.1 s of the other evidence: the state moves 1 - 1/e of the way
        for k in range(1, n + 1):
            p = f.update(k / rate, b)
        state = np.log(p)
        assert state[1] - state[0] == pytest.approx(2.0 * (1 - 2 * math.exp(-1)), abs=0.05)
    f = GoalFilter(tau_s=0.0)  # no filter: the latest evidence alone
    f.update(0.0, a)
    assert np.allclose(f.update(0.1, b), softmax(b))


def test_params_are_validated_and_round_trip(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="expected 5"):
        GoalParams(weights=(1.0,))
    with pytest.raises(ValueError, match="tau_s"):
        GoalParams(tau_s=-1)
    model = GoalModel(object=GoalParams((1, 2, 3, 4, 5), 0.2), about={"source": "x"})
    model.save(tmp_path / "g.json")
    again = GoalModel.load(tmp_path / "g.json")
    assert again.object == GoalParams((1.0, 2.0, 3.0, 4.0, 5.0), 0.2) and again.about == {"source": "x"}
    with pytest.raises(ValueError, match="does not exist"):
        GoalModel.load(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text('{"format": "other"}')
    with pytest.raises(ValueError, match="not a goal model"):
        GoalModel.load(tmp_path / "bad.json")


def test_logits_are_the_weighted_features() -> None:
    f = np.arange(10.0).reshape(2, 5)
    w = (1.0, 0.0, 0.0, 0.0, -1.0)
    assert np.allclose(goal_logits(f, GoalParams(w)), [0.0 - 4.0, 5.0 - 9.0])
    assert len(FEATURES) == 5
