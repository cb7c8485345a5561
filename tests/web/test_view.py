"""``ahead view``: a recording as a JSON timeline, served with the page, played back in a real browser.

The recording is a real session: a scripted pick-and-place streamed to a service with the sim robot
(once per module). The page is checked from its own state (``window.ahead``), as in test_observer.py.
"""

from __future__ import annotations

import asyncio
import json
import os
import signal
import subprocess
import sys
import threading
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import pytest

from ahead.cli import main
from ahead.client import HeadsetClient
from ahead.config import load_config
from ahead.recording import read_messages, read_raw_messages, summarize
from ahead.recording.timeline import SKIPPED_TOPICS, build_timeline
from ahead.scene_io import load_scene
from ahead.server import Service
from ahead.server.web import DIST
from ahead.synth.scripted import scripted_trials
from ahead.view import view_server
from tests.web.test_observer import ARGS, CHROMIUM, _playwright

ROOT = Path(__file__).resolve().parents[2]
TABLETOP = ROOT / "configs" / "scenes" / "tabletop.yaml"


async def _record(folder: Path) -> None:
    """One pick-and-place at twice real time, with the sim robot on the headset clock."""
    scene = load_scene(TABLETOP)
    config = load_config(
        ROOT / "configs" / "default.yaml",
        {
            "server.port": 0,
            "recording.dir": str(folder),
            "scene": str(TABLETOP),
            "robot": {"type": "sim", "clock": "headset"},
        },
    )
    messages = list(scripted_trials(scene, [(scene.object_ids[0], scene.slot_ids[0])]))
    frames = sum(m.type == "frame" for m in messages)
    async with Service(config) as service, HeadsetClient(service.url) as headset:
        await headset.stream([(m.t, m) for m in messages], speed=2.0)
        await headset.wait_until(lambda r: len(r.intents) >= frames and len(r.controller) >= 2, timeout=20)


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A recorded session, made in a thread with its own event loop (the tests' loops are per test)."""
    folder = tmp_path_factory.mktemp("recordings")
    failed: list[BaseException] = []

    def run() -> None:
        try:
            asyncio.run(_record(folder))
        except BaseException as exc:
            failed.append(exc)

    thread = threading.Thread(target=run)
    thread.start()
    thread.join(timeout=60)
    if failed:
        raise failed[0]
    assert not thread.is_alive(), "recording the session timed out"
    (path,) = folder.glob("*.mcap")
    return path


# ------------------------------------------------------------------------------------- the timeline


def test_the_timeline_holds_the_session_in_log_time_order(recording: Path) -> None:
    timeline = build_timeline(recording)
    summary = summarize(recording)
    data = json.loads(timeline.encode())
    messages = data["messages"]

    assert data["complete"] is True and data["path"] == str(recording)
    expected = {t.lstrip("/"): n for t, n in summary.topics.items() if t not in SKIPPED_TOPICS}
    assert data["counts"] == expected
    assert len(messages) == sum(expected.values())
    assert summary.start_ns is not None and summary.end_ns is not None
    assert summary.start_ns < data["t0_ns"] < summary.end_ns  # after the hello, which is left out
    assert abs(data["t0_ns"] + data["duration_s"] * 1e9 - summary.end_ns) < 1e3  # t: microseconds
    assert messages[0]["t"] == 0.0 and messages[0]["type"] == "welcome"
    assert data["duration_s"] == messages[-1]["t"] > 1.0
    times = [m["t"] for m in messages]
    assert times == sorted(times)
    assert all(m["type"] == m["msg"]["type"] for m in messages)
    assert data["metadata"]["session_id"] == messages[0]["msg"]["session_id"]
    assert not any("auth_token" in m["msg"] for m in messages)
    # each message keeps its headset time (the scripted trial starts at t = 100 s)
    frame = next(m["msg"] for m in messages if m["type"] == "frame")
    assert frame["t"] >= 100.0 and len(frame["joints"]) == 26
    assert {"preview", "commit"} <= {m["msg"]["state"] for m in messages if m["type"] == "controller"}
    assert {"grasp", "release"} <= {m["msg"]["kind"] for m in messages if m["type"] == "event"}
    assert b"\n" not in timeline.encode()
    # the messages pass through undecoded, and are the reader's decoded ones
    decoded = [m.data for m in read_messages(recording)]
    assert [json.loads(m.data) for m in read_raw_messages(recording)] == decoded


def test_a_truncated_recording_gives_what_it_holds(recording: Path, tmp_path: Path) -> None:
    full = build_timeline(recording)
    cut = tmp_path / "cut.mcap"
    data = recording.read_bytes()
    cut.write_bytes(data[: len(data) * 6 // 10])

    timeline = build_timeline(cut)
    assert timeline.complete is False
    assert 0 < len(timeline.messages) < len(full.messages)
    assert timeline.t0_ns == full.t0_ns
    assert timeline.messages == full.messages[: len(timeline.messages)]
    assert json.loads(timeline.encode())["complete"] is False


# ---------------------------------------------------------------------------------------- the CLI


def test_the_cli_names_a_missing_file_and_a_file_that_is_not_mcap(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = tmp_path / "nope.mcap"
    assert main(["view", str(missing), "--no-open"]) == 2
    err = capsys.readouterr().err
    assert f"ahead view: error: no recording at {missing}" in err and "check the path" in err

    text = tmp_path / "notes.mcap"
    text.write_text("not a recording")
    assert main(["view", str(text), "--no-open"]) == 2
    err = capsys.readouterr().err
    assert f"{text} is not an MCAP recording" in err


def test_the_command_prints_the_url_serves_and_stops_on_sigterm(recording: Path) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "ahead", "view", str(recording), "--port", "0", "--no-open"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        assert proc.stdout is not None
        summary, line = proc.stdout.readline(), proc.stdout.readline()
        assert f"{recording}: " in summary and " frames, " in summary, summary
        assert line.startswith("replay viewer: http://127.0.0.1:"), (summary, line)
        url = line.split()[2]
        assert url.endswith("/#replay=recording.json")
        status, _, body = _get(url.replace("#replay=", ""))
        assert status == 200 and json.loads(body)["counts"]["frame"] > 100
    finally:
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=10)
    assert proc.returncode == 0 and "stopped" in out, err


def _get(url: str, method: str = "GET") -> tuple[int, dict[str, str], bytes]:
    class NoRedirect(urllib.request.HTTPRedirectHandler):
        def redirect_request(self, *args: Any, **kwargs: Any) -> None:
            return None

    opener = urllib.request.build_opener(NoRedirect)
    try:
        with opener.open(urllib.request.Request(url, method=method), timeout=10) as r:
            return r.status, dict(r.headers), r.read()
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers), e.read()


@pytest.mark.asyncio
async def test_the_server_serves_the_timeline_and_the_page(recording: Path) -> None:
    body = build_timeline(recording).encode()
    async with view_server(body, "127.0.0.1", 0) as server:
        base = f"http://127.0.0.1:{server.port}"
        assert server.url == f"{base}/#replay=recording.json"
        status, headers, got = await asyncio.to_thread(_get, f"{base}/recording.json")
        assert (status, headers["Content-Type"], got) == (200, "application/json", body)
        status, headers, got = await asyncio.to_thread(_get, f"{base}/recording.json", "HEAD")
        assert status == 200 and headers["Content-Length"] == str(len(body)) and got == b""
        status, headers, _ = await asyncio.to_thread(_get, f"{base}/")
        assert status == 302 and headers["Location"] == "/index.html#replay=recording.json"
        if (DIST / "index.html").is_file():
            status, _, got = await asyncio.to_thread(_get, f"{base}/index.html")
            assert status == 200 and b'id="transport"' in got
        status, _, _ = await asyncio.to_thread(_get, f"{base}/../pyproject.toml")
        assert status == 404


# ------------------------------------------------------------------------------------ the browser

STATE = """() => { const a = window.ahead, r = a.replay; return {
  time: r.time, duration: r.duration, playing: r.playing, state: r.state,
  intents: a.intents, robot: a.robot, controller: a.controller, errors: a.errors,
  graph: a.sceneGraph(), listed: document.querySelectorAll('#timeline li').length,
  marks: document.querySelectorAll('#markers .mark').length, markers: r.markers().length,
  transport: !document.getElementById('transport').hidden, mode: a.mode }; }"""
# The player's time after ten more animation frames: the clock of a paused player stands still.
TIME_LATER = """() => new Promise((done) => {
  let n = 0;
  const f = () => (++n < 10 ? requestAnimationFrame(f) : done(window.ahead.replay.time));
  requestAnimationFrame(f);
})"""


@pytest.mark.asyncio
async def test_the_page_plays_pauses_and_seeks_a_recording(recording: Path) -> None:
    async_playwright = _playwright()
    assert (DIST / "index.html").is_file() and (DIST / "app.js").is_file(), "build the page: make web"
    timeline = json.loads(build_timeline(recording).encode())
    messages = timeline["messages"]
    controllers = [m["msg"] for m in messages if m["type"] == "controller"]
    last = {
        kind: next(m["msg"] for m in reversed(messages) if m["type"] == kind) for kind in ("intent", "robot")
    }
    body = build_timeline(recording).encode()
    async with view_server(body, "127.0.0.1", 0) as server, async_playwright() as p:
        browser = await p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            page = await browser.new_page(viewport={"width": 1280, "height": 720})
            console: list[str] = []
            page.on("console", lambda m: console.append(f"{m.type}: {m.text}"))
            page.on("pageerror", lambda e: console.append(f"pageerror: {e}"))
            await page.goto(server.url)
            # loaded: the opening (welcome, scene) is shown, paused at 0
            await page.wait_for_function(
                "() => window.ahead?.replay?.state === 'paused' && window.ahead.sceneGraph().objects > 0",
                timeout=30_000,
            )
            s = await page.evaluate(STATE)
            assert s["mode"] == "replay" and s["transport"] and s["time"] == 0 and not s["playing"], s
            assert s["duration"] == pytest.approx(timeline["duration_s"])
            assert s["intents"]["count"] == 0 and s["robot"]["updates"] == 0, s
            assert s["marks"] == s["markers"] > 0, s

            # play (at half speed: time for the checks before it ends): the arm moves, the intents come in
            await page.select_option("#speed", "0.5")
            await page.click("#play")
            await page.wait_for_function(
                "() => { const a = window.ahead, r = a.robot; return a.intents.count > 60 && r.joints &&"
                " Math.max(...r.joints.map((j, k) => Math.abs(j - r.firstJoints[k]))) > 0.05; }",
                timeout=20_000,
            )
            s = await page.evaluate(STATE)
            assert s["playing"] and s["state"] == "playing" and s["graph"]["handVisible"], s
            assert await page.text_content("#play") == "\u275a\u275a"  # the button shows pause

            # pause (the API: a click takes a second or two under swiftshader, the recording is only ~2 s)
            paused = await page.evaluate("window.ahead.replay.pause(), window.ahead.replay.time")
            assert 0 < paused < timeline["duration_s"]
            assert await page.evaluate(TIME_LATER) == paused
            count = await page.evaluate("window.ahead.intents.count")
            assert await page.evaluate("!window.ahead.replay.playing && window.ahead.intents.count") == count

            # back to 0: the page starts over (only the opening)
            await page.evaluate("window.ahead.replay.seek(0)")
            s = await page.evaluate(STATE)
            assert s["time"] == 0 and s["controller"] == [] and s["listed"] == 0, s
            assert s["intents"]["count"] == 0 and s["robot"]["updates"] == 0, s
            assert s["graph"]["objects"] > 0 and not s["graph"]["handVisible"], s

            # to the end: the state is the recording's last
            await page.evaluate(f"window.ahead.replay.seek({timeline['duration_s']})")
            s = await page.evaluate(STATE)
            assert s["time"] == pytest.approx(timeline["duration_s"])
            assert [(c["state"], c["target_id"]) for c in s["controller"]] == [
                (c["state"], c["target_id"]) for c in controllers
            ]
            assert s["listed"] == min(60, len(controllers)), s
            assert s["intents"]["last"]["t"] == last["intent"]["t"], s["intents"]
            assert s["robot"]["joints"] == last["robot"]["joints"], s["robot"]
            assert s["graph"]["armVisible"] and s["graph"]["handVisible"], s["graph"]
            assert not s["errors"], s["errors"]

            # speed 4x from the middle: it plays to the end and stops there
            await page.select_option("#speed", "4")
            await page.evaluate(f"window.ahead.replay.seek({timeline['duration_s'] / 2})")
            await page.click("#play")
            await page.wait_for_function("() => window.ahead.replay.state === 'ended'", timeout=20_000)
            assert await page.evaluate("window.ahead.replay.speed") == 4
            assert not [c for c in console if c.startswith(("error", "pageerror"))], json.dumps(console)
        finally:
            await browser.close()
