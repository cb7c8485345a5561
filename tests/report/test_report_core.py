"""The report's core on hand-made sessions: onsets, React, a wrong commit and its correction, the robot's
place, frame gaps and tracking losses, a recording cut short, a session without trials, the CLI's errors."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ahead.cli import main
from ahead.core.frames import Calibration
from ahead.errors import AheadError
from ahead.recording import Recorder
from ahead.report.build import build_report, expand, hover_height
from ahead.report.pool import analyse, participant_of, spread
from ahead.report.session import frame_stats, load_session, session_from_messages
from ahead.report.trials import ONSET_RADIUS_M, _at_rest, find_trials, reach_onset

RATE = 60.0
H = 0.3  # hover height
CAL = Calibration.identity()  # robot z = Unity y: a hover point is the target + (0, H, 0) in Unity
REST = np.array([0.0, 0.25, -0.2])
A = np.array([0.2, 0.05, 0.2])  # the object grasped
B = np.array([-0.2, 0.05, 0.2])  # the other one
S = np.array([0.0, 0.1, 0.45])  # the slot
HOME = np.array([0.0, 0.8, 0.0])  # the robot's TCP at rest
SCENE = {
    "type": "scene",
    "objects": [
        {"id": "a", "position": list(A), "rotation": [0, 0, 0, 1], "size": [0.05, 0.05, 0.05]},
        {"id": "b", "position": list(B), "rotation": [0, 0, 0, 1], "size": [0.05, 0.05, 0.05]},
    ],
    "slots": [{"id": "s", "centre": list(S), "radius": 0.08}],
}
UP = np.array([0.0, H, 0.0])


def _path(t: float, keys: list[tuple[float, np.ndarray]]) -> np.ndarray:
    """Piecewise-linear position through ``(time, point)`` keys, held outside them."""
    times = [k[0] for k in keys]
    return np.array([np.interp(t, times, [k[1][i] for k in keys]) for i in range(3)])


def frame(t: float, palm: np.ndarray, tracked: bool = True) -> tuple[str, dict[str, Any]]:
    return "/frame", {"type": "frame", "t": t, "joints": [list(palm)] * 26, "tracked": tracked, "head": {}}


def robot(
    t: float, tcp: np.ndarray, state: str = "hover", holding: str | None = None
) -> tuple[str, dict[str, Any]]:
    return "/robot", {
        "type": "robot",
        "t": t,
        "tcp": {"position": list(tcp), "rotation": [0, 0, 0, 1]},
        "state": state,
        "holding_id": holding,
    }


def ctl(
    t: float, phase: str, state: str, target: str | None, previous: str = "idle"
) -> tuple[str, dict[str, Any]]:
    return "/controller", {
        "type": "controller",
        "t": t,
        "phase": phase,
        "state": state,
        "previous": previous,
        "target_id": target,
        "candidates": None,
    }


def event(t: float, kind: str, **ids: str) -> tuple[str, dict[str, Any]]:
    return "/event", {"type": "event", "t": t, "kind": kind, **ids}


PALM_KEYS = [(1.0, REST), (2.0, A), (2.5, A), (3.5, S)]  # reach 1-2 s, grasp at 2.2, transport 2.5-3.5
ROBOT_KEYS = [
    (1.1, HOME),
    (1.4, HOME + 0.5 * (B + UP - HOME)),  # toward b (the wrong commit) ...
    (1.605, HOME + 0.5 * (B + UP - HOME)),  # ... a pause ...
    (2.4, A + UP),  # ... then to a's hover point
    (3.005, A + UP),
    (3.8, S + UP),
]


def messages(*, tracked: Any = None) -> list[tuple[str, dict[str, Any]]]:
    """One trial: a reach to ``a`` with a wrong commit to ``b`` corrected, the transport into ``s``."""
    out = [
        ("/hello", {"type": "hello", "client": "tester (p7)", "tracking_hz": RATE}),
        ("/welcome", {"type": "welcome", "intent": "nearest", "interface": "headset", "robot": "sim"}),
        ("/scene", SCENE),
    ]
    timed: list[tuple[float, int, tuple[str, dict[str, Any]]]] = []
    for k in range(int(6.0 * RATE) + 1):
        t = k / RATE
        ok = True if tracked is None else tracked(t)
        timed.append((t, 0, frame(t, _path(t, PALM_KEYS), ok)))
        if t < 3.8:
            holding = "a" if t >= 2.4 else None
            timed.append((t, 2, robot(t, _path(t, ROBOT_KEYS), holding=holding)))
        else:  # the place: lower (holding), open, retreat, then hover holding nothing
            state, holding = (
                ("descend", "a")
                if t < 4.0
                else ("open", None)
                if t < 4.2
                else ("retreat", None)
                if t < 4.45
                else ("hover", None)
            )
            timed.append((t, 2, robot(t, S + UP, state, holding)))
        i = {"intent": "a" if t > 1.5 else "b", "slot": "s"}
        phase = "object" if t <= 2.2 else "slot" if t <= 3.8 else "object"
        timed.append(
            (
                t,
                1,
                (
                    "/intent",
                    {
                        "t": t,
                        "phase": phase,
                        "ready": t > 0.5,
                        "top1": i["intent"] if phase == "object" else "s",
                    },
                ),
            )
        )
    timed += [
        (1.1, 3, ctl(1.1, "object", "commit", "b")),
        (1.5, 3, ctl(1.5, "object", "commit", "a", "commit")),
        (2.2, 3, event(2.2, "grasp", object_id="a")),
        (2.2, 4, ctl(2.2, "object", "grasp", "a", "commit")),
        (2.9, 3, ctl(2.9, "slot", "commit", "s")),
        (3.3, 3, event(3.3, "slot_entry", slot_id="s")),
        (3.8, 3, event(3.8, "release", object_id="a")),
        (3.8, 4, ctl(3.8, "slot", "place", "s", "commit")),
    ]
    timed.sort(key=lambda x: (x[0], x[1]))
    return out + [m for _, _, m in timed]


def first_frame_beyond(start: np.ndarray, t0: float) -> float:
    for k in range(int(6.0 * RATE) + 1):
        t = k / RATE
        if t >= t0 and np.linalg.norm(_path(t, PALM_KEYS) - start) > ONSET_RADIUS_M:
            return t
    raise AssertionError


def test_one_trial_onsets_react_a_corrected_wrong_commit_and_the_place() -> None:
    session = session_from_messages(messages(), name="one")
    [trial] = find_trials(session, CAL, H)
    assert (trial.object_id, trial.slot_id, trial.slot_from) == ("a", "s", "slot_entry")
    assert (trial.t_start, trial.t_grasp, trial.t_release, trial.t_slot_entry) == (0.0, 2.2, 3.8, 3.3)
    reach, transport = trial.reach, trial.transport
    assert reach is not None and transport is not None
    assert reach.onset == first_frame_beyond(REST, 0.0)
    assert transport.onset == first_frame_beyond(A, 2.2)  # from where the palm grasped
    # The robot moved toward b first (the controller's goal was b: not toward a), paused, then went to a.
    assert reach.motion == pytest.approx(97 / RATE)
    assert reach.react == pytest.approx(97 / RATE - reach.onset)
    assert transport.motion == pytest.approx(181 / RATE)
    assert transport.react == pytest.approx(181 / RATE - transport.onset)
    assert [c["target_id"] for c in reach.commits] == ["b", "a"]
    assert (reach.wrong_commits, reach.corrections, reach.correction_s) == (1, 1, [pytest.approx(0.4)])
    assert (reach.commit, reach.correct_commit) == (1.1, 1.5)
    assert (transport.wrong_commits, transport.corrections) == (0, 0)
    assert trial.t_robot_grasped == pytest.approx(2.4, abs=1 / RATE)
    assert trial.t_place == 3.8 and trial.t_let_go == pytest.approx(4.0, abs=1 / RATE)
    assert trial.t_placed == pytest.approx(4.45, abs=1 / RATE)  # open and retreat done, holding nothing
    report = analyse(session, CAL, H, "p7")
    summary = report.to_json()["summary"]
    assert summary["object"]["wrong_commits"] == 1 and summary["object"]["wrong_rate"] == 0.5
    assert summary["object"]["corrections"] == 1 and summary["slot"]["react"]["n"] == 1
    acc = report.accuracy["object"]
    # Object-phase intents from the session start to the grasp: ready after 0.5 s, right after 1.5 s.
    assert acc.not_ready == 31 and len(acc.correct) == int(2.2 * RATE) - 30
    assert sum(acc.correct) == int(2.2 * RATE) - int(1.5 * RATE)
    assert min(acc.tte) == pytest.approx(0.0, abs=1 / RATE) and max(acc.dist) == pytest.approx(
        np.linalg.norm(REST - A)
    )


def test_a_tracking_loss_and_a_gap_are_counted_and_untracked_frames_ignored() -> None:
    lost = lambda t: not (1.0 <= t < 1.5 or 5.0 <= t < 5.1)  # noqa: E731
    msgs = [m for m in messages(tracked=lost) if not (m[0] == "/frame" and 3.0 < m[1]["t"] < 3.25)]
    session = session_from_messages(msgs)
    stats = frame_stats(session)
    assert stats.nominal_hz == RATE and len(stats.gaps) == 1
    assert stats.gaps[0]["dt"] == pytest.approx(15 / RATE) and stats.gaps[0]["t"] == pytest.approx(195 / RATE)
    assert [x["frames"] for x in stats.losses] == [30, 6]
    assert stats.losses[0]["t0"] == 1.0 and stats.losses[0]["t1"] == pytest.approx(1.5)
    assert stats.lost_time_s == pytest.approx(0.6) and stats.longest_loss_s == pytest.approx(0.5)
    # The hand was lost as it left: the onset is the first tracked frame beyond 0.1 m, at 1.5 s.
    [trial] = find_trials(session, CAL, H)
    assert trial.reach is not None and trial.reach.onset == pytest.approx(1.5)


def test_the_reach_onset_is_the_departure_from_where_the_hand_rested() -> None:
    t = np.arange(0.0, 4.0, 1 / RATE)
    release = np.array([0.0, 0.1, 0.5])
    rest, shifted, target = (
        np.array([0.0, 0.25, -0.2]),
        np.array([0.06, 0.25, -0.2]),
        np.array([0.3, 0.05, 0.3]),
    )
    panel = target + np.array([0.0, 0.13, -0.05])
    keys = [
        (0.0, release),
        (0.6, rest),
        (1.2, rest),
        (1.5, shifted),
        (2.0, shifted),
        (2.8, target),
        (3.2, target),
        (3.5, panel),
    ]
    palm = np.array([_path(x, keys) for x in t])
    rest_mask = _at_rest(t, palm)
    onset = reach_onset(t, palm, rest_mask, target)
    # Not the return to rest (0 s), not the shift of the resting hand, not the move to the UI panel.
    beyond = next(
        x for x, p in zip(t, palm, strict=True) if x > 2.0 and np.linalg.norm(p - shifted) > ONSET_RADIUS_M
    )
    assert onset == beyond
    assert (
        reach_onset(t, palm, rest_mask, None)
        == t[1 + np.argmax(np.linalg.norm(palm[1:] - release, axis=1) > 0.1)]
    )


def test_a_session_without_trials_still_reports_its_frames(tmp_path: Path) -> None:
    msgs = [m for m in messages() if m[0] not in ("/event", "/controller")]
    report = analyse(session_from_messages(msgs, name="idle"), CAL, H, "p")
    assert report.trials == [] and report.frames.frames == 361
    assert any("no trials" in n for n in report.notes)
    path = _record(tmp_path / "idle.mcap", msgs)
    result = build_report([path], tmp_path / "out", calibration=CAL, h_clear=H, progress=False)
    md = result.markdown.read_text()
    assert "no trials" in md and "Frames: 361 over 6.0 s, 60.0 Hz" in md
    assert json.loads(result.json.read_text())["sessions"][0]["frame_stats"]["frames"] == 361


def _record(
    path: Path, msgs: list[tuple[str, dict[str, Any]]], metadata: dict[str, str] | None = None
) -> Path:
    meta = {"client": "tester (p7)", "intent": "nearest", "interface": "headset", "robot": "sim"}
    with Recorder(path, metadata={**meta, **(metadata or {})}) as rec:
        for topic, data in msgs:
            rec.write_json(topic, topic[1:], {"type": "object"}, data)
    return path


def test_a_truncated_recording_is_read_up_to_its_cut(tmp_path: Path) -> None:
    full = _record(tmp_path / "full.mcap", messages())
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(full.read_bytes()[: int(full.stat().st_size * 0.8)])
    session = load_session(cut)
    assert not session.complete and session.metadata["client"] == "tester (p7)"
    assert 0 < session.t.shape[0] < 361
    report = analyse(session, CAL, H, participant_of(session))
    assert report.participant == "tester (p7)" and any("cut short" in n for n in report.notes)
    [trial] = report.trials  # the grasp and release come early in the file
    assert trial.t_release == 3.8


def test_several_recordings_are_pooled_per_participant_and_condition(tmp_path: Path) -> None:
    paths = [
        _record(tmp_path / "s1.mcap", messages(), {"participant": "p1"}),
        _record(tmp_path / "s2.mcap", messages(), {"participant": "p1"}),
        _record(tmp_path / "s3.mcap", messages(), {"participant": "p2", "interface": "follow"}),
    ]
    result = build_report(
        expand([tmp_path]), tmp_path / "out", calibration=CAL, h_clear=H, figures=False, progress=False
    )
    assert [(g.participant, g.condition, len(g.reports)) for g in result.by_participant] == [
        ("p1", "headset/nearest", 2),
        ("p2", "follow/nearest", 1),
    ]
    doc = json.loads(result.json.read_text())
    assert [(r["participant"], r["condition"], r["trials"]) for r in doc["react"]] == [
        ("p1", "ahead", 2),
        ("p2", "nearest", 1),
    ]
    assert doc["groups"][0]["object"]["react"]["sd"] == pytest.approx(0.0)
    named = build_report(
        paths,
        tmp_path / "o2",
        calibration=CAL,
        h_clear=H,
        participants=["x", "y", "z"],
        figures=False,
        progress=False,
    )
    assert [r.participant for r in named.reports] == ["x", "y", "z"]
    stems = build_report(
        paths[:1],
        tmp_path / "o3",
        calibration=CAL,
        h_clear=H,
        participant_rule="re:/(s\\d)\\.mcap$",
        figures=False,
        progress=False,
    )
    assert stems.reports[0].participant == "s1"
    with pytest.raises(AheadError, match="once per recording"):
        build_report(
            paths, tmp_path / "o4", calibration=CAL, h_clear=H, participants=["x", "y"], progress=False
        )


def test_spread_and_the_hover_height() -> None:
    assert spread([1.0, 2.0, 3.0]) == {"n": 3, "mean": 2.0, "sd": 1.0, "median": 2.0, "min": 1.0, "max": 3.0}
    assert spread([])["mean"] is None and spread([2.0])["sd"] is None
    from ahead.config import load_config

    assert hover_height(load_config())[0] == 0.3
    config = load_config(overrides={"robot": {"type": "sim", "motion": {"h_clear": 0.25}}})
    assert hover_height(config) == (0.25, "robot.motion.h_clear of the sim robot's config")
    assert hover_height(config, 0.2)[0] == 0.2


def test_the_cli_names_a_missing_or_foreign_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "nope.mcap"
    assert main(["report", str(missing), "--out", str(tmp_path / "o")]) == 2
    assert str(missing) in capsys.readouterr().err
    foreign = tmp_path / "notes.mcap"
    foreign.write_text("hello")
    assert main(["report", str(foreign), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert str(foreign) in err and "not an MCAP recording" in err
    assert main(["report", str(missing), "--participant-from", "nonsense"]) == 2
    assert "--participant-from" in capsys.readouterr().err


def test_the_cli_reports_a_recording(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _record(tmp_path / "one.mcap", messages())
    out = tmp_path / "rep"
    args = [
        "report",
        str(path),
        "--out",
        str(out),
        "--no-progress",
        "--participant",
        "p9",
        "--h-clear",
        "0.3",
    ]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "one: p9, headset/nearest: 1 trial" in printed and "| p9 | headset/nearest |" in printed
    assert (out / "timeline-one-1.png").stat().st_size > 5000 and (out / "accuracy.png").exists()
