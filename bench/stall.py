"""A service that stalls for a few seconds while a headset streams: how soon fresh frames are answered.

``ahead serve`` (the learned default model, ``--robot sim``, recording on) runs in a subprocess. A
headset client written from docs/protocol.md alone (the ``websockets`` client, a plain hello) streams
scripted hand frames at 90 Hz in real time, each stamped with the client's own clock. After a quiet
spell the service is frozen with SIGSTOP for ``--stall`` seconds, then resumed with SIGCONT; the
client goes on streaming throughout and timestamps every intent that comes back.

The same run is made with shedding off (``--set server.shed_frames=false``: every frame answered in
turn, as before issue 25) and on (the default), one after the other, and reports for each:

- ``answered_from_stall``: intents for frames sent while the service was stopped;
- ``recovery_s``: from SIGCONT until ten frames sent after it in a row are each answered within
  20 ms of being sent (the answer to the tenth);
- ``quiet_rtt_p50_ms`` / ``p99``: frame-to-intent round trip at the client in the quiet spell before
  the stall (the quiet path's cost of shedding: compare off with on);
- the shed frames, overloads and arm holds the session's recording shows, and that the session stayed open.

And the quiet path's cost, shedding off against on with nothing backing up (``quiet_path``): the
service (the same config) runs in this process, the same client in a subprocess streams ``--quiet-path``
seconds at 90 Hz, and the service's own frame-to-intent latency (arrival to the intent handed to the
socket, ``Service.latencies_ns``, bench/pipeline.py's figure) is taken, off-on then on-off, ``--reps``
runs of each; and ``readahead_check_us``, one ``Readahead.more()`` on an idle connection, the only extra work
shedding does per quiet frame.

    python bench/stall.py [--stall 3] [--quiet 8] [--quiet-path 10] [--reps 4] [--out FILE.json]

Targets (issue 25, this 2-core machine): with shedding, ten fresh frames in a row within 20 ms no later
than 0.2 s after the resume, at most one frame from the stall answered, the session open.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import logging
import os
import platform
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench._machine import cpu_model, write_result  # noqa: E402

RATE_HZ = 90.0
FRESH_RUN = 10
FRESH_WITHIN_S = 0.020


def hand_frames(n: int) -> list[dict[str, Any]]:
    """``n`` scripted hand frames (pick-and-places on the tabletop scene) as plain protocol dicts."""
    from ahead.protocol.messages import Frame
    from ahead.scene_io import load_scene
    from ahead.synth.scripted import scripted_trials

    scene = load_scene(ROOT / "configs" / "scenes" / "tabletop.yaml")
    pairs = list(zip(scene.object_ids, scene.slot_ids, strict=True)) * 20
    out: list[dict[str, Any]] = []
    for m in scripted_trials(scene, pairs, rate_hz=RATE_HZ):
        if isinstance(m, Frame):
            out.append(m.model_dump(mode="json", exclude_none=True))
            if len(out) >= n:
                break
    return out


def start_service(record_dir: Path, shed: bool) -> tuple[subprocess.Popen[str], str]:
    command = [sys.executable, "-m", "ahead", "serve", "--robot", "sim", "--port", "0"]
    command += ["--record-dir", str(record_dir), "--set", f"server.shed_frames={str(shed).lower()}"]
    proc = subprocess.Popen(
        command,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    if "serving on" not in line:
        proc.kill()
        raise SystemExit(f"ahead serve did not start: {line!r}")
    return proc, line.split("serving on ")[1].split()[0]


async def stream(url: str, proc: subprocess.Popen[str], quiet_s: float, stall_s: float) -> dict[str, Any]:
    """The headset: hello, then frames at 90 Hz; SIGSTOP after ``quiet_s``, SIGCONT ``stall_s`` later."""
    from websockets.asyncio.client import connect
    from websockets.exceptions import ConnectionClosed

    after_s = 2.0
    frames = hand_frames(int((quiet_s + stall_s + after_s) * RATE_HZ) + 10)
    sent: list[tuple[float, float]] = []  # (headset t, monotonic when sent)
    answered: dict[float, float] = {}  # headset t -> monotonic when its intent arrived
    not_ready: dict[float, str] = {}  # headset t -> why its intent was not ready
    controller: list[dict[str, Any]] = []
    load: list[dict[str, Any]] = []
    closed: list[str] = []
    async with connect(url, compression=None, max_size=1 << 22) as ws:
        hello = {"type": "hello", "protocol": "1.7", "client": "bench/stall.py", "tracking_hz": RATE_HZ}
        await ws.send(json.dumps(hello))
        welcome = json.loads(await ws.recv())
        assert welcome["type"] == "welcome", welcome
        json.loads(await ws.recv())  # the scene

        async def read() -> None:
            try:
                async for data in ws:
                    msg = json.loads(data)
                    if msg["type"] == "intent":
                        answered[msg["t"]] = time.monotonic()
                        if not msg["ready"]:
                            not_ready[msg["t"]] = str(msg.get("hold_reason"))
                    elif msg["type"] == "controller":
                        controller.append(msg)
                    elif msg["type"] == "load":
                        load.append(msg)
                    elif msg["type"] == "error":
                        closed.append(f"error {msg['code']}: {msg['message']}")
            except ConnectionClosed as exc:
                closed.append(f"closed: {exc}")

        reader = asyncio.create_task(read())
        start = time.monotonic()
        stopped_at = resumed_at = None
        for k, frame in enumerate(frames):
            due = start + k / RATE_HZ
            await asyncio.sleep(max(0.0, due - time.monotonic()))
            now = time.monotonic()
            if stopped_at is None and now - start >= quiet_s:
                proc.send_signal(signal.SIGSTOP)
                stopped_at = time.monotonic()
            elif stopped_at is not None and resumed_at is None and now - stopped_at >= stall_s:
                proc.send_signal(signal.SIGCONT)
                resumed_at = time.monotonic()
            t = time.monotonic() - start  # the headset's clock: this client's
            await ws.send(json.dumps({**frame, "t": t}))
            sent.append((t, time.monotonic()))
        await asyncio.sleep(1.0)  # the last answers
        reader.cancel()
    assert stopped_at is not None and resumed_at is not None
    return figures(sent, answered, start, stopped_at, resumed_at, quiet_s) | {
        "welcome_shed_frames": welcome.get("shed_frames"),
        # the model's window after the stall: not ready while it holds a gap (shed frames reach no stage)
        "fresh_not_ready_s": round(
            max((t for t in not_ready if t >= resumed_at - start), default=resumed_at - start)
            - (resumed_at - start),
            3,
        ),
        "fresh_not_ready_reasons": sorted({r for t, r in not_ready.items() if t >= resumed_at - start}),
        "holds_after_resume": sum(
            m["state"] == "hold" for m in controller if m["t"] >= resumed_at - start - 0.001
        ),
        "hold_reasons": sorted({m["reason"] for m in controller if m["state"] == "hold"}),
        "load_messages": [(round(m["t"], 3), m["overloaded"], m["message"]) for m in load],
        "session_open": not closed,
        "closed": closed,
    }


def figures(
    sent: list[tuple[float, float]],
    answered: dict[float, float],
    start: float,
    stopped_at: float,
    resumed_at: float,
    quiet_s: float,
) -> dict[str, Any]:
    stall = (stopped_at - start, resumed_at - start)
    in_stall = [t for t, _ in sent if stall[0] <= t < stall[1]]
    quiet = [answered[t] - at for t, at in sent if 1.0 <= t < stall[0] and t in answered]  # warm: from 1 s
    fresh = [(t, at) for t, at in sent if t >= stall[1]]
    ok = [t in answered and answered[t] - at <= FRESH_WITHIN_S for t, at in fresh]
    recovery = None
    for i in range(len(ok) - FRESH_RUN + 1):
        if all(ok[i : i + FRESH_RUN]):
            recovery = answered[fresh[i + FRESH_RUN - 1][0]] - resumed_at
            break
    first_fresh = min((answered[t] for t, _ in fresh if t in answered), default=None)
    late = [answered[t] - at for t, at in fresh if t in answered]
    return {
        "stall_s": round(resumed_at - stopped_at, 3),
        "frames_sent": len(sent),
        "intents": len(answered),
        "sent_during_stall": len(in_stall),
        "answered_from_stall": sum(t in answered for t in in_stall),
        "recovery_s": None if recovery is None else round(recovery, 3),
        "first_fresh_answer_s": None if first_fresh is None else round(first_fresh - resumed_at, 3),
        "fresh_answered": sum(t in answered for t, _ in fresh),
        "fresh_sent": len(fresh),
        "fresh_rtt_max_ms": round(1e3 * max(late), 1) if late else None,
        "quiet_frames": len(quiet),
        "quiet_rtt_p50_ms": round(1e3 * float(np.percentile(quiet, 50)), 3),
        "quiet_rtt_p99_ms": round(1e3 * float(np.percentile(quiet, 99)), 3),
    }


def recording_figures(folder: Path) -> dict[str, Any]:
    from ahead.recording import summarize

    (path,) = folder.glob("*.mcap")
    s = summarize(path)
    return {
        "recorded_frames": s.topics.get("/frame", 0),
        "recorded_intents": s.topics.get("/intent", 0),
        "recorded_shed": s.shed_frames,
        "recorded_overloads": s.overloads,
    }


async def readahead_cost_us(n: int = 20000) -> float:
    """One ``Readahead.more()`` on an idle, open connection: what every quiet frame pays for shedding."""
    from websockets.asyncio.client import connect
    from websockets.asyncio.server import ServerConnection, serve

    from ahead.server.backlog import Readahead

    done = asyncio.Event()
    cost: list[float] = []

    async def handler(ws: ServerConnection) -> None:
        await ws.recv()
        readahead = Readahead(ws)
        assert readahead.works
        for _ in range(100):
            await readahead.more()
        t0 = time.perf_counter()
        for _ in range(n):
            await readahead.more()
        cost.append((time.perf_counter() - t0) / n * 1e6)
        done.set()

    async with serve(handler, "127.0.0.1", 0) as server:
        port = next(iter(server.sockets)).getsockname()[1]
        async with connect(f"ws://127.0.0.1:{port}") as ws:
            await ws.send("hello")
            await done.wait()
    return round(cost[0], 3)


async def client_main(url: str, seconds: float) -> None:
    """The quiet path's headset (a subprocess): a plain hello, frames at 90 Hz, the intents counted."""
    from websockets.asyncio.client import connect

    frames = hand_frames(int(seconds * RATE_HZ))
    intents = 0
    async with connect(url, compression=None, max_size=1 << 22) as ws:
        hello = {"type": "hello", "protocol": "1.7", "client": "bench/stall.py", "tracking_hz": RATE_HZ}
        await ws.send(json.dumps(hello))
        await ws.recv(), await ws.recv()  # welcome, scene

        async def read() -> None:
            nonlocal intents
            async for data in ws:
                intents += json.loads(data)["type"] == "intent"

        reader = asyncio.create_task(read())
        start = time.monotonic()
        for k, frame in enumerate(frames):
            await asyncio.sleep(max(0.0, start + k / RATE_HZ - time.monotonic()))
            await ws.send(json.dumps({**frame, "t": time.monotonic() - start}))
        await asyncio.sleep(0.5)
        reader.cancel()
    print(json.dumps({"sent": len(frames), "intents": intents}), flush=True)


async def quiet_path(seconds: float, shed: bool, record_dir: Path) -> dict[str, Any]:
    """The service in this process, the client in another: the service's own latency, nothing stalled."""
    from ahead.config import load_config
    from ahead.server import Service

    logging.getLogger("ahead").setLevel(logging.ERROR)  # its holds and overloads are counted, not printed
    overrides = {"server.port": 0, "recording.dir": str(record_dir), "server.shed_frames": shed}
    config = load_config(ROOT / "configs" / "default.yaml", overrides | {"robot": {"type": "sim"}})
    async with Service(config) as service:
        proc = await asyncio.create_subprocess_exec(
            sys.executable, __file__, "--client", service.url, "--quiet-path", str(seconds),
            stdout=subprocess.PIPE, cwd=ROOT,
        )  # fmt: skip
        out, _ = await proc.communicate()
        await service.pipeline.drain()
        lat = np.array(service.latencies_ns)[int(RATE_HZ) :] / 1e3  # from the second second
        shed_count = service.counters["frames_shed"]
    client = json.loads(out.decode().strip().splitlines()[-1])
    return {
        "frames_sent": client["sent"],
        "intents": client["intents"],
        "shed": shed_count,
        "p50_us": round(float(np.percentile(lat, 50)), 1),
        "p99_us": round(float(np.percentile(lat, 99)), 1),
    }


def main() -> None:
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=raw)
    parser.add_argument("--stall", type=float, default=3.0, help="seconds the service is stopped")
    parser.add_argument("--quiet", type=float, default=8.0, help="seconds streamed before the stall")
    parser.add_argument("--quiet-path", type=float, default=10.0, help="seconds of each quiet-path run")
    parser.add_argument("--reps", type=int, default=4, help="quiet-path runs of each, alternated")
    parser.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "stall.json")
    parser.add_argument("--client", help=argparse.SUPPRESS)  # the quiet path's headset, in a subprocess
    args = parser.parse_args()
    if args.client:
        asyncio.run(client_main(args.client, args.quiet_path))
        return
    runs: dict[str, Any] = {}
    for mode, shed in (("shedding_off", False), ("shedding_on", True)):
        with tempfile.TemporaryDirectory() as tmp:
            load_before = os.getloadavg()[0]
            proc, url = start_service(Path(tmp), shed)
            try:
                row = asyncio.run(stream(url, proc, args.quiet, args.stall))
            finally:
                proc.send_signal(signal.SIGCONT)
                proc.send_signal(signal.SIGINT)
                proc.communicate(timeout=30)
            runs[mode] = row | recording_figures(Path(tmp)) | {"load_avg_1min_before": round(load_before, 2)}
        r = runs[mode]
        print(
            f"{mode:13}  from the stall: {r['answered_from_stall']:3d} of {r['sent_during_stall']} answered; "
            f"10 fresh in a row within 20 ms {r['recovery_s']} s after the resume (first fresh answer "
            f"{r['first_fresh_answer_s']} s); quiet RTT p50 {r['quiet_rtt_p50_ms']} ms, p99 "
            f"{r['quiet_rtt_p99_ms']} ms; shed {r['recorded_shed']}, overloads {r['recorded_overloads']}, "
            f"session open: {r['session_open']}",
            flush=True,
        )
    quiet: dict[str, list[dict[str, Any]]] = {"shedding_off": [], "shedding_on": []}
    modes = [("shedding_off", False), ("shedding_on", True)]
    for rep in range(args.reps):
        for mode, shed in modes if rep % 2 == 0 else modes[::-1]:  # alternated: no order bias
            with tempfile.TemporaryDirectory() as tmp:
                row = asyncio.run(quiet_path(args.quiet_path, shed, Path(tmp)))
            quiet[mode].append(row)
            counts = f"{row['intents']} intents for {row['frames_sent']} frames, {row['shed']} shed"
            print(f"quiet path, {mode:13}  p50 {row['p50_us']} us, p99 {row['p99_us']} us ({counts})")
    medians = {
        mode: {f"{k}_median": round(float(np.median([r[k] for r in rows])), 1) for k in ("p50_us", "p99_us")}
        for mode, rows in quiet.items()
    }
    print(f"quiet path, medians of the runs: {medians}")
    check = asyncio.run(readahead_cost_us())
    print(f"the quiet path's readahead check: {check} us per frame")
    on = runs["shedding_on"]
    result = {
        "bench": "stall",
        "issue": 25,
        "machine": {"cpu": cpu_model(), "cores": os.cpu_count(), "python": platform.python_version()},
        "setup": {
            "service": "ahead serve --robot sim (learned default model, recording on), a subprocess",
            "client": "websockets client from docs/protocol.md, 90 Hz real time, plain hello",
            "stall_s": args.stall,
            "quiet_s": args.quiet,
        },
        "runs": runs,
        "quiet_path": quiet | {"seconds": args.quiet_path, "medians": medians},
        "readahead_check_us": check,
        "targets": {
            "recovery_s_at_most": 0.2,
            "answered_from_stall_at_most": 1,
            "met": on["recovery_s"] is not None
            and on["recovery_s"] <= 0.2
            and on["answered_from_stall"] <= 1
            and on["session_open"],
        },
    }
    write_result(args.out, result)


if __name__ == "__main__":
    main()
