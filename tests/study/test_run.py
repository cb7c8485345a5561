"""The simulated study end to end: a service with the sim robot, the twin operator over a real socket."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ahead.cli import main
from ahead.config import load_config
from ahead.study.run import run_condition
from ahead.synth.participants import participant


@pytest.mark.parametrize("condition", ["ui", "dwell", "nearest", "ahead"])
async def test_a_condition_moves_the_objects_into_their_slots(condition: str) -> None:
    config = load_config()
    record = await run_condition(config, participant("random:3"), condition, trials=1, seed=3)
    [trial] = record.trials
    assert trial.grasped and trial.success, trial
    assert trial.placed_at is not None and record.completion_s is not None and record.completion_s > 0
    assert trial.react_obj is not None and 0.0 <= trial.react_obj < 5.0
    assert trial.react_slot is not None and 0.0 <= trial.react_slot < 5.0
    if condition == "ahead" and config.thresholds.object.d_top1 is None:
        assert trial.commits_obj == []  # the shipped object model never reaches Top-1 0.8: preview only
    else:
        assert trial.commits_obj and trial.commits_obj[-1] == trial.object_id  # it ended on the target
    assert trial.commits_slot == [trial.slot_id]


@pytest.mark.slow
def test_a_small_study_writes_its_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["study", "--participants", "2", "--trials", "1", "--jobs", "1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "| React_obj [s] |" in out and "## Targets" in out and "full report" in out
    results = json.loads((tmp_path / "results.json").read_text())
    assert len(results["conditions"]) == 8 and results["simulated_s"] > results["wall_s"]
    report = (tmp_path / "report.md").read_text()
    assert "| React_obj [s] |" in report and "| React_slot [s] |" in report and "## Targets" in report
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert {c["target"] for c in metrics["checks"]} >= {"100% task success in every condition"}
    assert metrics["conditions"]["nearest"]["trials"] == 2
    assert (tmp_path / "react.png").stat().st_size > 1000
