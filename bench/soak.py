"""Soak: hours of frames at 90 Hz through the learned model and the simulated arm; does anything grow?

The service (``ahead`` intent, ``--robot sim``, recording on) runs in this process; a headset client in
another process streams scripted pick-and-place trials at ``--rate`` over a real WebSocket on
127.0.0.1, looping them with the headset clock running on. Every ``--sample-s`` the service's RSS
(``/proc/self/status``) is read, with the frame-to-intent latency p50/p99 of the frames since the
last sample. At the end, ``--churn`` connections open, stay idle without a hello, and close (in
batches under ``server.max_pending``), and the RSS is read again: what they took must come back.

    python bench/soak.py [--minutes 60] [--rate 90] [--robot sim|none] [--churn 8000] [--tracemalloc]
                         [--out bench/results/soak.json]

Targets (issue 16): RSS growth < 5 % after the first 5 minutes, p99 < 5 ms on a quiet machine, no
frame without its intent. ``--tracemalloc`` also prints the Python allocations that grew most
between the 5-minute mark and the end (slower: use it to find a leak, not to measure).
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.config import load_config  # noqa: E402
from ahead.protocol.messages import Event, Frame  # noqa: E402
from ahead.scene_io import load_scene  # noqa: E402
from ahead.synth.scripted import scripted_trials  # noqa: E402
from bench._machine import cpu_model, write_result  # noqa: E402

SCENE = ROOT / "configs" / "scenes" / "tabletop.yaml"
SETTLE_S = 300.0  # growth is measured from here: imports, caches and the first recording chunks are warm


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS in /proc/self/status (this benchmark needs Linux)")


def one_cycle(rate: float) -> list[Frame | Event]:
    """Every object to its slot once, then back: a cycle that leaves the scene as it found it."""
    scene = load_scene(SCENE)
    pairs = list(zip(scene.object_ids, scene.slot_ids, strict=True))
    return list(scripted_trials(scene, pairs, rate_hz=rate, t0=0.0))


async def client_main(url: str, rate: float, seconds: float) -> None:
    """Runs in the client process: stream looped trials for ``seconds`` and count what comes back."""
    from websockets.asyncio.client import connect

    cycle = one_cycle(rate)
    span = cycle[-1].t + 1.0 / rate
    counts = {"frames": 0, "events": 0, "intents": 0, "errors": 0}
    first_error: list[str] = []
    finished: list[bool] = []  # the last frame is sent
    async with connect(url, compression=None, max_size=1 << 22) as ws:
        hello = {"type": "hello", "protocol": "1.3", "client": "soak", "tracking_hz": rate}
        await ws.send(json.dumps(hello))

        async def read() -> None:
            async for raw in ws:
                kind = json.loads(raw).get("type")
                if kind == "intent":
                    counts["intents"] += 1
                    if finished and counts["intents"] >= counts["frames"]:
                        all_answered.set()
                elif kind == "error":
                    counts["errors"] += 1
                    if not first_error:
                        first_error.append(str(raw)[:300])

        reader = asyncio.create_task(read())
        all_answered = asyncio.Event()
        start = time.perf_counter()
        n = 0
        offset = 100.0
        while time.perf_counter() - start < seconds:
            for msg in cycle:
                if time.perf_counter() - start >= seconds:
                    break
                if isinstance(msg, Frame):
                    await asyncio.sleep(max(0.0, start + n / rate - time.perf_counter()))
                    n += 1
                    counts["frames"] += 1
                else:
                    counts["events"] += 1
                await ws.send(msg.model_copy(update={"t": msg.t + offset}).model_dump_json(exclude_none=True))
            offset += span
        finished.append(True)
        if counts["intents"] < counts["frames"]:
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(all_answered.wait(), 5.0)
        reader.cancel()
    print(json.dumps({**counts, "first_error": first_error[0] if first_error else None}), flush=True)


async def churn(url: str, n: int, batch: int) -> int:
    """Open ``n`` connections that never say hello, ``batch`` at a time, and close them."""
    from websockets.asyncio.client import connect
    from websockets.exceptions import InvalidStatus

    done = refused = 0
    while done < n:
        k = min(batch, n - done)
        opened = await asyncio.gather(
            *(connect(url, compression=None) for _ in range(k)), return_exceptions=True
        )
        conns = [c for c in opened if not isinstance(c, BaseException)]
        for c in opened:
            if isinstance(c, InvalidStatus):  # a 503: older servers refused over max_pending
                refused += 1
            elif isinstance(c, BaseException):
                raise c
        await asyncio.gather(*(c.close() for c in conns))
        done += len(conns)
        if len(conns) < k:
            await asyncio.sleep(0.05)
    return done


async def soak(args: argparse.Namespace, record_dir: Path) -> dict[str, Any]:
    from ahead.server import Service

    config = load_config(
        ROOT / "configs" / "default.yaml",
        {
            "server.port": 0,
            "scene": str(SCENE),
            "recording.dir": str(record_dir),
            "robot": {"type": "sim", "clock": "wall"} if args.robot == "sim" else None,
        },
    )
    seconds = args.minutes * 60.0
    samples: list[dict[str, Any]] = []
    snapshot_at_settle = None
    async with Service(config) as service:
        proc = await asyncio.create_subprocess_exec(
            sys.executable,
            __file__,
            "--client",
            service.url,
            "--rate",
            str(args.rate),
            "--seconds",
            str(seconds),
            stdout=subprocess.PIPE,
            cwd=ROOT,
        )
        start = time.monotonic()
        seen = 0
        waiter = asyncio.ensure_future(proc.wait())
        while not waiter.done():
            await asyncio.wait([waiter], timeout=args.sample_s)
            lat = service.latencies_ns
            new = lat.total - seen
            window = lat.latest(new) / 1e6
            seen = lat.total
            elapsed = time.monotonic() - start
            row = {
                "t_s": round(elapsed, 1),
                "rss_mb": round(rss_mb(), 2),
                "intents": int(new),
                "p50_ms": round(float(np.percentile(window, 50)), 3) if len(window) else None,
                "p99_ms": round(float(np.percentile(window, 99)), 3) if len(window) else None,
            }
            samples.append(row)
            print(
                f"{row['t_s']:>8.0f} s  RSS {row['rss_mb']:7.1f} MB  {new:>6} intents  "
                f"p50 {row['p50_ms']} ms  p99 {row['p99_ms']} ms",
                flush=True,
            )
            if args.tracemalloc and snapshot_at_settle is None and elapsed >= min(SETTLE_S, seconds / 2):
                snapshot_at_settle = tracemalloc.take_snapshot()
        assert proc.stdout is not None
        lines = (await proc.stdout.read()).decode().strip().splitlines()
        if not lines or proc.returncode:
            raise RuntimeError(f"the headset client failed (exit {proc.returncode}); see its traceback above")
        client = json.loads(lines[-1])
        await service.pipeline.drain()
        grew = []
        if args.tracemalloc and snapshot_at_settle is not None:
            top = tracemalloc.take_snapshot().compare_to(snapshot_at_settle, "lineno")
            grew = [str(s) for s in top[:15]]
            print("\nPython allocations that grew most since the settle mark:")
            print("\n".join("  " + g for g in grew))
        rss_before_churn = rss_mb()
        t0 = time.perf_counter()
        opened = await churn(service.url, args.churn, batch=config.server.max_pending_per_address // 2)
        churn_s = time.perf_counter() - t0
        for _ in range(100):  # let the server side of the last batch finish closing
            if not service.observers and len(asyncio.all_tasks()) < 20:
                break
            await asyncio.sleep(0.05)
        rss_after_churn = rss_mb()
        counters = dict(service.counters)
        # simulated time the wall-clock simulator gave up when it could not keep real time
        slipped = getattr(service.robot, "slipped_s", None)
    return {
        "samples": samples,
        "client": client,
        "counters": counters,
        "sim_slipped_s": None if slipped is None else round(float(slipped), 2),
        "tracemalloc_top": grew,
        "churn": {
            "connections": opened,
            "seconds": round(churn_s, 1),
            "rss_before_mb": round(rss_before_churn, 2),
            "rss_after_mb": round(rss_after_churn, 2),
        },
    }


def summarise(run: dict[str, Any], args: argparse.Namespace) -> dict[str, Any]:
    samples = run["samples"]
    settled = [s for s in samples if s["t_s"] >= min(SETTLE_S, args.minutes * 30.0)]
    base = settled[0]["rss_mb"] if settled else samples[0]["rss_mb"]
    peak = max(s["rss_mb"] for s in settled) if settled else base
    end = samples[-1]["rss_mb"]
    p99s = [s["p99_ms"] for s in samples[1:] if s["p99_ms"] is not None]
    p50s = [s["p50_ms"] for s in samples[1:] if s["p50_ms"] is not None]
    client = run["client"]
    shed = run["counters"].get("frames_shed", 0)  # recorded, not answered: a newer frame had arrived
    lost = client["frames"] - client["intents"] - shed
    growth = 100.0 * (end - base) / base
    churn = run["churn"]
    return {
        "rss_at_settle_mb": base,
        "rss_end_mb": end,
        "rss_peak_after_settle_mb": peak,
        "rss_growth_after_settle_pct": round(growth, 2),
        "latency_p50_ms_median_window": round(float(np.median(p50s)), 3) if p50s else None,
        "latency_p99_ms_median_window": round(float(np.median(p99s)), 3) if p99s else None,
        "latency_p99_ms_worst_window": round(max(p99s), 3) if p99s else None,
        "frames": client["frames"],
        "frames_shed": shed,
        "frames_without_intent": lost,
        "errors": client["errors"],
        "churn_rss_delta_mb": round(churn["rss_after_mb"] - churn["rss_before_mb"], 2),
        "meets_target": growth < 5.0 and lost == 0 and bool(p99s) and float(np.median(p99s)) < 5.0,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--minutes", type=float, default=60.0)
    ap.add_argument("--rate", type=float, default=90.0)
    ap.add_argument("--sample-s", type=float, default=30.0, help="seconds between RSS/latency samples")
    ap.add_argument("--churn", type=int, default=8000, help="idle connections opened and closed at the end")
    ap.add_argument("--robot", choices=("sim", "none"), default="sim")
    ap.add_argument("--tracemalloc", action="store_true", help="report the Python allocations that grew")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "soak.json")
    ap.add_argument("--client", help=argparse.SUPPRESS)
    ap.add_argument("--seconds", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.client:
        asyncio.run(client_main(args.client, args.rate, args.seconds))
        return 0
    if args.tracemalloc:
        tracemalloc.start(8)
    with tempfile.TemporaryDirectory() as tmp:
        run = asyncio.run(soak(args, Path(tmp)))
    summary = summarise(run, args)
    result = {
        "benchmark": "soak: learned model + sim arm at a steady rate, RSS and latency over time",
        "machine": f"{cpu_model()}, {os.cpu_count()} cores, python {platform.python_version()}",
        "minutes": args.minutes,
        "rate_hz": args.rate,
        "robot": args.robot,
        "tracemalloc": args.tracemalloc,
        "summary": summary,
        **run,
        "target": {"rss_growth_after_5_min_pct_below": 5.0, "p99_ms_below": 5.0, "frames_without_intent": 0},
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }
    s = summary
    print(
        f"\nRSS {s['rss_at_settle_mb']:.1f} MB at the settle mark -> {s['rss_end_mb']:.1f} MB at the end "
        f"({s['rss_growth_after_settle_pct']:+.2f} %); latency p50 {s['latency_p50_ms_median_window']} ms, "
        f"p99 {s['latency_p99_ms_median_window']} ms (median window), worst window p99 "
        f"{s['latency_p99_ms_worst_window']} ms; {s['frames']} frames, {s['frames_without_intent']} "
        f"without an intent, {s['errors']} errors"
    )
    c = run["churn"]
    print(
        f"{c['connections']} idle connections in {c['seconds']} s: RSS {c['rss_before_mb']:.1f} -> "
        f"{c['rss_after_mb']:.1f} MB"
    )
    print(f"target (growth < 5 %, p99 < 5 ms, nothing lost): {'met' if s['meets_target'] else 'NOT met'}")
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
