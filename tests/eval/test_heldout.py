"""The goal fit and the held-out evaluation on a tiny dataset (through the CLI, as a user runs them)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ahead.cli import main
from ahead.core.goal import GoalModel, GoalParams
from ahead.data.cache import cached_windows
from ahead.data.dataset import generate_dataset
from ahead.eval.goalfit import filtered, fit_goal, goal_probs
from ahead.eval.heldout import check_targets, evaluate_sets, goal_predictor, nearest_predictor, score_set
from ahead.eval.loso import nearest_probs
from ahead.model.train import phase_rows


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("held") / "tiny"
    generate_dataset(
        out,
        participants=["broad:1", "broad:2"],
        scenes=2,
        trials=3,
        seed=1,
        workers=1,
        progress=False,
        mix="broad",
    )
    return out


def test_the_filter_resets_at_every_episode() -> None:
    logits = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    mask = np.ones((3, 2), bool)
    p = filtered(logits, mask, np.array([0, 0, 1]), np.array([0.0, 0.1, 0.2]), tau_s=10.0)
    assert p[1, 0] > 0.5  # the first episode still remembers its first window
    assert p[2, 1] == pytest.approx(np.exp(1) / (1 + np.exp(1)))  # the second starts afresh


def test_the_fit_beats_the_untuned_weights_on_its_own_windows(tiny: Path) -> None:
    w = cached_windows(tiny, progress=False)
    model = fit_goal(w)
    assert model.about["participants"] == ["broad:1", "broad:2"]
    untuned = GoalModel(object=GoalParams(tau_s=0.0), slot=GoalParams(tau_s=0.0))
    for t in ("object", "slot"):
        rows = phase_rows(w, t)
        _, _, tgt = w.candidates(t)
        nll = {}
        for name, m in (("fitted", model), ("untuned", untuned)):
            p = goal_probs(w, t, rows, m)
            nll[name] = float(-np.log(np.maximum(p[np.arange(len(p)), tgt[rows]], 1e-9)).mean())
        assert nll["fitted"] <= nll["untuned"] + 1e-6
    excluded = fit_goal(w, exclude=["broad:2"])
    assert excluded.about["participants"] == ["broad:1"]


def test_scores_reports_and_targets(tiny: Path, tmp_path: Path) -> None:
    w = cached_windows(tiny, progress=False)
    GoalModel().save(tmp_path / "g.json")
    methods = {"nearest": nearest_predictor, "goal": goal_predictor(tmp_path / "g.json")}
    results = score_set(w, methods)
    rows = phase_rows(w, "object")
    assert np.array_equal(nearest_predictor(w, "object", rows), nearest_probs(w, "object", rows))
    checks = check_targets(results, "goal", dense=True)
    assert any(name.startswith("dense") for name, _, _ in checks)
    assert all(isinstance(ok, bool) for _, ok, _ in checks)
    data = evaluate_sets({"a": w}, methods, tmp_path / "out", primary="goal", progress=False)
    assert "targets" in data["sets"]["a"] and (tmp_path / "out" / "report.md").exists()


def test_the_cli_fits_scores_and_writes_thresholds(
    tiny: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    params = tmp_path / "goal.json"
    assert main(["goal", "fit", "--dataset", str(tiny), "--out", str(params)]) == 0
    assert json.loads(params.read_text())["format"] == "ahead-goal"
    config = tmp_path / "service.yaml"
    config.write_text("intent: {type: goal}\n")
    out = tmp_path / "report"
    argv = ["heldout", "--set", f"tiny={tiny}", "--goal", str(params), "--out", str(out), "--no-progress"]
    assert main([*argv, "--write-config", str(config)]) == 0
    assert "thresholds:" in config.read_text() and "tiny" in config.read_text()
    assert "| tiny |" in (out / "report.md").read_text()
    assert main(["heldout", "--set", "oops", "--out", str(out)]) == 2
    assert "NAME=VALUE" in capsys.readouterr().err
