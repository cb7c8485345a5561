"""The `ahead` command, in-process (``main(argv)``) and as a real process."""

from __future__ import annotations

import asyncio
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest

from ahead import __version__
from ahead.cli import main
from ahead.client import HeadsetClient
from ahead.protocol.messages import Frame
from ahead.recording import Recorder, read_messages, summarize
from tests.polling import wait_until
from tests.serving import start_serve

ROOT = Path(__file__).resolve().parents[2]


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"ahead {__version__}"


def test_serve_without_a_reachable_robot_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    # Nothing listens on this port: the driver says where it looked and what to check.
    assert main(["serve", "--set", "robot={type: ur10e, dashboard_port: 9}"]) == 2
    err = capsys.readouterr().err
    assert "cannot reach the dashboard server at 127.0.0.1:9" in err and "check the robot is on" in err


def test_unknown_intent_lists_the_known(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["serve", "--intent", "psychic"]) == 2
    assert "available: ahead, goal, nearest" in capsys.readouterr().err


def test_bad_set_flag(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["serve", "--set", "window.frames"]) == 2
    assert "KEY=VALUE" in capsys.readouterr().err


def test_tls_auto_and_a_given_certificate_conflict(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["serve", "--tls", "auto", "--tls-cert", "c.pem", "--tls-key", "k.pem"]) == 2
    assert "--tls auto makes its own certificate" in capsys.readouterr().err


def test_inspect(tmp_path: Path, capsys: pytest.CaptureFixture[str], trial_messages: Any) -> None:
    path = tmp_path / "r.mcap"
    with Recorder(path) as rec:
        for m in trial_messages[:50]:
            rec.write("/frame" if isinstance(m, Frame) else "/event", m)
    assert main(["inspect", str(path)]) == 0
    out = capsys.readouterr().out
    assert "/frame" in out and "50" in out


def test_inspect_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["inspect", str(tmp_path / "nope.mcap")]) == 2
    assert "error" in capsys.readouterr().err


def test_protocol_docs_are_up_to_date(tmp_path: Path) -> None:
    assert main(["protocol-docs", "--check", "--out", str(ROOT / "docs")]) == 0
    assert main(["protocol-docs", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "protocol.md").read_text() == (ROOT / "docs" / "protocol.md").read_text()


def test_demo_runs_end_to_end_then_replays(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # --speed 0: the simulated clock, so CI does not wait for real time (`make demo` runs in real time).
    code = main(["demo", "--trials", "1", "--speed", "0", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "intent model 'ahead', interface 'headset'" in out and "MuJoCo UR10e simulator" in out
    # the twin's page, before the first trial (the timeline comes after the trials)
    assert "watch it in 3D: open http://127.0.0.1:" in out
    assert out.index("watch it in 3D") < out.index("per-trial timeline")
    assert "obj_0 -> slot_0" in out and "React" in out and "in its slot" in out
    assert "1/1 objects ended inside their slots" in out
    assert "identical to the recording" in out
    recording = next(tmp_path.glob("*.mcap"))
    assert main(["replay", str(recording), "--serve", "--speed", "0"]) == 0
    assert "identical to the recording" in capsys.readouterr().out


def _start_server(tmp_path: Path) -> tuple[subprocess.Popen[str], str]:
    return start_serve(tmp_path)


async def _stream(url: str, frames: list[Frame], seconds: float, then: Any = None) -> None:
    async with HeadsetClient(url) as client:
        start = time.perf_counter()
        for i, f in enumerate(frames):
            # paced on purpose, as a 60 Hz headset streams (the sigkill test needs frames over 2.5 s)
            await asyncio.sleep(max(0.0, start + i / 60 - time.perf_counter()))
            await client.send(f)
            if time.perf_counter() - start > seconds:
                break
        if then is not None:
            then()  # while the session is still open


def _complete_recordings(folder: Path) -> int:
    return sum(summarize(path).complete for path in folder.glob("*.mcap"))


def test_serve_stops_cleanly_on_sigterm(tmp_path: Path, trial_messages: Any) -> None:
    proc, url = _start_server(tmp_path)
    try:
        frames = [m for m in trial_messages if isinstance(m, Frame)]
        asyncio.run(_stream(url, frames, seconds=0.5))
        wait_until(lambda: _complete_recordings(tmp_path) == 1, "the server to close the session's recording")
    finally:
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=10)
        assert proc.returncode == 0, err
    (recording,) = tmp_path.glob("*.mcap")
    assert summarize(recording).complete


def test_sigkill_leaves_a_readable_recording(tmp_path: Path, trial_messages: Any) -> None:
    proc, url = _start_server(tmp_path)
    frames = [m for m in trial_messages if isinstance(m, Frame)]
    killed_at = 0.0

    def kill() -> None:
        nonlocal killed_at
        killed_at = time.time()
        proc.send_signal(signal.SIGKILL)

    try:
        asyncio.run(_stream(url, frames, seconds=2.5, then=kill))
    finally:
        proc.kill()
        proc.communicate(timeout=10)
    (recording,) = tmp_path.glob("*.mcap")
    summary = summarize(recording)
    assert not summary.complete
    frames_read = list(read_messages(recording, topics={"/frame"}))
    assert frames_read, "nothing readable after SIGKILL"
    # Everything the server received up to ~1 s before the kill is on disk.
    assert killed_at - frames_read[-1].log_time_ns / 1e9 < 1.0
    assert len(frames_read) >= 60


def test_dataset_generate_info_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "ds"
    args = ["dataset", "generate", "--participants", "p1,random:3", "--scenes", "2", "--trials", "2"]
    assert main([*args, "--out", str(out), "--workers", "1"]) == 0
    assert "wrote 8 episodes" in capsys.readouterr().out
    assert main(["dataset", "info", str(out)]) == 0
    assert "8 episodes from 2 participants" in capsys.readouterr().out
    assert main(["dataset", "plot", str(out), "--participant", "random:3"]) == 0
    png = out / "plots" / "episodes.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # Generating into an existing dataset is refused rather than mixed.
    assert main([*args, "--out", str(out)]) == 2
    assert "already holds a dataset" in capsys.readouterr().err


def test_operator_command_against_a_server(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    proc, url = _start_server(tmp_path)
    try:
        assert main(["operator", "--url", url, "--participant", "p5", "--trials", "2", "--speed", "0"]) == 0
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=10)
    out = capsys.readouterr().out
    assert "simulated quest (p5, natural) on a serve server: 2 trials" in out
    assert "0 errors" in out


@pytest.mark.parametrize("url", ["ws://127.0.0.1:1", "ws://127.0.0.1:99999", "http://127.0.0.1:8765"])
def test_operator_with_a_bad_url_is_a_clear_error(url: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["operator", "--url", url, "--trials", "1"]) == 2
    assert "cannot connect to" in capsys.readouterr().err
