"""The goal plugin: anticipates a reach before the palm is nearest the target, at any frame rate."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from ahead_plugins.intent.goal import GoalConfig, GoalIntent

from ahead.core.goal import GoalModel, GoalParams
from ahead.core.scene import MAX_ENTITIES
from ahead.core.transform import Features
from ahead.errors import PluginError
from ahead.plugins import INTENT, Phase


def reach(t_end: float, start: np.ndarray, goal: np.ndarray, duration: float = 1.0) -> np.ndarray:
    """Palm positions of the 30 window frames ending at ``t_end`` of a straight reach."""
    t = np.clip(t_end - 0.5 + np.arange(30) * (0.5 / 29), 0.0, duration) / duration
    s = 10 * t**3 - 15 * t**4 + 6 * t**5
    return start + s[:, None] * (goal - start)


def window(t_end: float, palm: np.ndarray, objects: np.ndarray) -> Features:
    hand = np.repeat(palm[:, None, :], 21, axis=1).astype(np.float32)
    head = np.zeros((30, 6), np.float32)
    head[:, 3:] = (0.0, -0.5, 0.866)  # looking down and ahead
    obj = np.zeros((MAX_ENTITIES, 27), np.float32)
    obj[: len(objects), :3] = objects
    return Features(
        t=t_end,
        hand=hand,
        head=head,
        objects=obj,
        object_mask=np.arange(MAX_ENTITIES) < len(objects),
        slots=np.zeros((MAX_ENTITIES, 4), np.float32),
        slot_mask=np.zeros(MAX_ENTITIES, bool),
    )


def test_it_is_registered_as_an_intent_model() -> None:
    plugin = INTENT.create(INTENT.config({"type": "goal"}, "intent"))
    assert isinstance(plugin, GoalIntent) and plugin.name == "goal"


@pytest.mark.parametrize("rate", [20.0, 60.0, 120.0])
def test_it_picks_the_far_target_of_a_reach_while_a_distractor_is_nearer(rate: float) -> None:
    plugin = GoalIntent(GoalConfig())  # the shipped parameters
    start = np.array([0.0, -0.3, 0.2])
    target, distractor = np.array([0.25, -0.45, 0.6]), np.array([0.0, -0.45, 0.35])
    objects = np.stack([distractor, target])
    right_while_farther = False
    for t in np.arange(0.55, 1.0, 1.0 / rate):
        palm = reach(t, start, target)
        probs = plugin.predict(window(t, palm, objects), Phase.OBJECT)
        assert probs.shape == (2,) and probs.sum() == pytest.approx(1.0)
        d = np.linalg.norm(objects - palm[-1], axis=1)
        if d[0] < d[1] and probs[1] > 0.5:
            right_while_farther = True
    assert right_while_farther
    assert probs[1] > 0.9


def test_a_missing_or_foreign_parameter_file_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(PluginError, match=r"intent\.params"):
        GoalIntent(GoalConfig(params=tmp_path / "none.json"))
    (tmp_path / "x.json").write_text("{}")
    with pytest.raises(PluginError, match="not a goal model"):
        GoalIntent(GoalConfig(params=tmp_path / "x.json"))
    GoalModel(object=GoalParams(tau_s=0.0)).save(tmp_path / "ok.json")
    assert GoalIntent(GoalConfig(params=tmp_path / "ok.json")).filters.filters["object"].tau_s == 0.0
