"""``ahead report`` against the simulated study's own measures on the same session.

The demo's machinery runs in-process: the service with the ``sim`` robot on the headset clock, recording,
and the study's twin operator over a real socket; ``ahead.study.run.finish`` measures every trial from
the simulation's truth (the operator's own reach onset). The report, reading only the recording, must
find the same trials, the recorded grasp and release times exactly, the robot's place exactly, and React
per phase within a frame.
"""

from __future__ import annotations

import asyncio
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from ahead.cli import main
from ahead.config import AheadConfig, load_config
from ahead.recording import read_messages
from ahead.report.build import hover_height
from ahead.report.session import load_session
from ahead.report.trials import Trial, find_trials
from ahead.server import Service
from ahead.study.run import INTERFACES, MOTION, TrialRecord, TwinOperator, condition_of, finish
from ahead.synth.participants import participant
from ahead.synth.scenes import study_layout


@dataclass
class Simulated:
    config: AheadConfig
    records: list[TrialRecord]
    recording: Path


async def _simulate(
    config: AheadConfig, out: Path, trials: int, who: str
) -> tuple[AheadConfig, list[TrialRecord]]:
    """`ahead demo --speed 0` without its printout and replay: the records and the recording."""
    robot = dict(config.robot or {"type": "sim"})
    robot.update({"type": "sim", "clock": "headset"})
    config = config.model_copy(
        update={
            "robot": robot,
            "server": config.server.model_copy(update={"port": 0}),
            "recording": config.recording.model_copy(update={"enabled": True, "dir": out}),
        }
    )
    scene = study_layout()
    pairs = [(scene.object_ids[i], scene.slot_ids[i]) for i in range(trials)]
    async with Service(config, scene=scene) as service:
        op = TwinOperator(service.url, participant(who), MOTION[condition_of(config)], seed=0)
        records = await op.run(scene, pairs, condition_of(config))
        finish(records, service, op.client.received)
    return config, records


def simulate(config: AheadConfig, out: Path, trials: int = 2, who: str = "random:7") -> Simulated:
    config, records = asyncio.run(_simulate(config, out, trials, who))
    [recording] = sorted(out.glob("*.mcap"))
    return Simulated(config, records, recording)


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> Simulated:
    """The demo's session: the shipped AHEAD intent model, the headset interface, two trials."""
    return simulate(load_config(), tmp_path_factory.mktemp("demo"))


def _frame_interval(times: np.ndarray, t: float) -> float:
    """The frame interval around headset time ``t``: the longer of the two next to the nearest frame."""
    i = int(np.argmin(np.abs(times - t)))
    return float(np.diff(times[max(i - 1, 0) : i + 2]).max())


def check(sim: Simulated) -> dict[str, float]:
    """Assert the report's trials against the simulation's; return the largest differences."""
    config = sim.config
    h_clear, _ = hover_height(config)
    session = load_session(sim.recording)
    trials: list[Trial] = find_trials(session, config.calibration.build(), h_clear)
    events = [m.data for m in read_messages(sim.recording, ["/event", "/select"])]
    grasps = [
        e["t"]
        for e in events
        if e.get("kind") == "grasp"
        or (e["type"] == "select" and e["target"] == "object" and e["action"] == "execute")
    ]
    releases = [
        e["t"]
        for e in events
        if e.get("kind") == "release"
        or (e["type"] == "select" and e["target"] == "slot" and e["action"] == "execute")
    ]
    assert len(trials) == len(sim.records) == len(grasps) == len(releases)
    times = session.t
    worst = {"react_obj": 0.0, "react_slot": 0.0}
    for trial, record, t_grasp, t_release in zip(trials, sim.records, grasps, releases, strict=True):
        assert (trial.object_id, trial.slot_id) == (record.object_id, record.slot_id)
        assert trial.t_grasp == t_grasp and trial.t_release == t_release == record.released_at
        assert trial.t_placed == record.placed_at
        for name, mine, truth, onset in (
            ("react_obj", trial.reach, record.react_obj, record.onset_obj),
            ("react_slot", trial.transport, record.react_slot, record.onset_slot),
        ):
            assert mine is not None and truth is not None and mine.react is not None, (name, trial, record)
            diff = abs(mine.react - truth)
            assert diff <= _frame_interval(times, onset) + 1e-9, (name, mine.react, truth)
            worst[name] = max(worst[name], diff)
    return worst


def test_the_report_measures_the_demo_session_as_the_simulation_does(demo: Simulated) -> None:
    worst = check(demo)
    print(f"max |React_report - React_demo|: {worst}")


def test_ahead_report_on_the_demo_recording(
    demo: Simulated, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "report"
    assert main(["report", str(demo.recording), "--out", str(out), "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "| React_obj [s] |" in printed and str(out / "report.md") in printed
    md = (out / "report.md").read_text()
    assert (
        "## Per participant and condition" in md and "headset/ahead" in md and "![timeline](timeline-" in md
    )
    doc = json.loads((out / "report.json").read_text())
    [react] = doc["react"]
    assert react["participant"] == "ahead twin operator (random:7)" and react["condition"] == "ahead"
    reacts = [r.react_obj for r in demo.records]
    assert react["react_obj_s"] == pytest.approx(float(np.mean(reacts)), abs=1 / 30)
    [session] = doc["sessions"]
    assert len(session["trials"]) == len(demo.records) and session["complete"]
    for name in session["figures"] + [doc["figures"]["accuracy"]]:
        assert (out / name).stat().st_size > 5000


@pytest.mark.slow
@pytest.mark.parametrize("condition", ["ui", "dwell", "nearest"])
def test_the_report_measures_every_study_condition_as_the_simulation_does(
    condition: str, tmp_path: Path
) -> None:
    config = load_config(
        overrides={"interface": {"type": INTERFACES[condition]}, "intent": {"type": "nearest"}}
    )
    worst = check(simulate(config, tmp_path, trials=3, who="random:5"))
    print(f"{condition}: max |React_report - React_study|: {worst}")
