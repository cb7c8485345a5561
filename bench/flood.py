"""The controller's latency while other connections flood the service.

The service (learned ``ahead`` intent, recording on, no robot) runs in this process. A headset client
in a second process connects (its connect-to-welcome time is measured) and streams scripted frames
at 90 Hz; the service timestamps each frame's arrival and its intent's departure. The same run is
made three times: quiet; with ``--flooders`` connections from a third process (at nice 10) that send
garbage as fast as the socket takes it before any hello, and reconnect whenever they are closed
(the hardening issue's probe: p50 1.16 s, p99 1.99 s and a 7.2 s connect before admission control);
and with as many that connect, send one garbage message and close, over and over.

    python bench/flood.py [--seconds 20] [--flooders 8] [--out bench/results/flood.json]

Target (issue 16): the controller's p99 under the flood below 5 ms, nothing lost.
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
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.config import load_config  # noqa: E402
from bench._machine import cpu_model, write_result  # noqa: E402
from bench.pipeline import frames_at  # noqa: E402


async def client_main(url: str, rate: float, seconds: float) -> None:
    """The headset: connect, stream, count what comes back."""
    from ahead.client import HeadsetClient

    payloads = [f.model_dump_json(exclude_none=True) for f in frames_at(rate, seconds)]
    t0 = time.perf_counter()
    async with HeadsetClient(url, client="bench-flood", tracking_hz=rate) as client:
        connect_s = time.perf_counter() - t0
        start = time.perf_counter()
        for i, p in enumerate(payloads):
            await asyncio.sleep(max(0.0, start + i / rate - time.perf_counter()))
            await client.send(p)
        with contextlib.suppress(TimeoutError):
            await client.wait_for_intents(len(payloads), timeout=10.0)
    print(
        json.dumps(
            {
                "connect_s": connect_s,
                "sent": len(payloads),
                "intents": len(client.received.intents),
                "errors": len(client.received.errors),
            }
        ),
        flush=True,
    )


async def flood_main(url: str, flooders: int, kind: str) -> None:
    """The attackers: ``flooders`` connections sending garbage before hello, reconnecting when closed
    (``garbage``), or opening, sending one garbage message and closing again as fast as they can
    (``churn``)."""
    from websockets.asyncio.client import connect
    from websockets.exceptions import ConnectionClosed, InvalidHandshake

    sent = [0]

    async def one() -> None:
        junk = "x" * 200
        while True:
            try:
                async with connect(url, compression=None, open_timeout=5) as ws:
                    while True:
                        await ws.send(junk)
                        sent[0] += 1
                        if kind == "churn":
                            break
            except (ConnectionClosed, InvalidHandshake, OSError, TimeoutError):
                await asyncio.sleep(0.01)

    tasks = [asyncio.create_task(one()) for _ in range(flooders)]
    try:
        await asyncio.Event().wait()
    finally:
        for t in tasks:
            t.cancel()


async def run(seconds: float, rate: float, flooders: int, kind: str, record_dir: Path) -> dict[str, Any]:
    from ahead.server import Service

    config = load_config(
        ROOT / "configs" / "default.yaml",
        {"server.port": 0, "recording.dir": str(record_dir)},
    )
    async with Service(config) as service:
        flood = None
        if flooders:
            flood = await asyncio.create_subprocess_exec(
                "nice", "-n", "10", sys.executable, __file__, "--flood", service.url,
                "--flooders", str(flooders), "--kind", kind, cwd=ROOT,
            )  # fmt: skip
            await asyncio.sleep(2.0)  # the flood is on before the headset connects
        strikes_before = service.counters.get("strikes", 0)
        proc = await asyncio.create_subprocess_exec(
            sys.executable, __file__, "--client", service.url, "--rate", str(rate),
            "--seconds", str(seconds), stdout=subprocess.PIPE, cwd=ROOT,
        )  # fmt: skip
        stdout, _ = await proc.communicate()
        await service.pipeline.drain()
        if flood is not None:
            flood.terminate()
            await flood.wait()
        lat = np.array(service.latencies_ns) / 1e6
        counters = dict(service.counters)
    client = json.loads(stdout.decode().strip().splitlines()[-1])
    warm = lat[int(rate) :]  # the first second: imports and caches
    return {
        "flood": kind if flooders else "none",
        "flooders": flooders,
        "connect_ms": round(1e3 * client["connect_s"], 1),
        "frames_sent": client["sent"],
        "frames_without_intent": client["sent"] - client["intents"],
        "errors_to_controller": client["errors"],
        "p50_ms": round(float(np.percentile(warm, 50)), 3),
        "p99_ms": round(float(np.percentile(warm, 99)), 3),
        "max_ms": round(float(warm.max()), 3),
        "garbage_answered": counters.get("strikes", 0) - strikes_before,
        "evicted_pending": counters.get("evicted_pending", 0),  # over a pending cap: the oldest goes
        "connections_evicted_or_closed": counters.get("evicted_pending", 0)
        + counters.get("hello_timeouts", 0),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--rate", type=float, default=90.0)
    ap.add_argument("--flooders", type=int, default=8)
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "flood.json")
    ap.add_argument("--client", help=argparse.SUPPRESS)
    ap.add_argument("--flood", help=argparse.SUPPRESS)
    ap.add_argument("--kind", default="garbage", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.client:
        asyncio.run(client_main(args.client, args.rate, args.seconds))
        return 0
    if args.flood:
        with contextlib.suppress(KeyboardInterrupt):
            asyncio.run(flood_main(args.flood, args.flooders, args.kind))
        return 0
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n, kind in ((0, "none"), (args.flooders, "garbage"), (args.flooders, "churn")):
            rows.append(asyncio.run(run(args.seconds, args.rate, n, kind, Path(tmp))))
    quiet, flooded, churned = rows
    result = {
        "benchmark": "flood: controller frame -> intent latency with garbage floods before hello",
        "machine": f"{cpu_model()}, {os.cpu_count()} cores, python {platform.python_version()}",
        "seconds": args.seconds,
        "rate_hz": args.rate,
        "quiet": quiet,
        "flooded": flooded,
        "churned": churned,
        "p99_flooded_vs_quiet": round(flooded["p99_ms"] / quiet["p99_ms"], 2),
        "p99_churned_vs_quiet": round(churned["p99_ms"] / quiet["p99_ms"], 2),
        "target": {"p99_ms_below": 5.0, "frames_without_intent": 0},
        "meets_target": all(
            r["p99_ms"] < 5.0 and r["frames_without_intent"] == 0 for r in (flooded, churned)
        ),
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }
    head = f"{'':>10} {'connect ms':>10} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8} {'lost':>5}"
    print(head + f" {'garbage read':>12}")
    for name, r in (
        ("quiet", quiet),
        (f"{args.flooders} garbage", flooded),
        (f"{args.flooders} churn", churned),
    ):
        print(
            f"{name:>10} {r['connect_ms']:>10.1f} {r['p50_ms']:>8.2f} {r['p99_ms']:>8.2f} "
            f"{r['max_ms']:>8.2f} {r['frames_without_intent']:>5} {r['garbage_answered']:>12}"
        )
    print(
        f"p99 under the garbage flood {result['p99_flooded_vs_quiet']}x quiet, under the churn "
        f"{result['p99_churned_vs_quiet']}x; target p99 < 5 ms and nothing lost: "
        f"{'met' if result['meets_target'] else 'NOT met'}"
    )
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
