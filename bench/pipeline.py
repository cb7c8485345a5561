"""Per-frame latency of the service, from a frame's arrival to its intent leaving the socket.

The service (Nearest intent, recording on) runs in this process; a headset client runs in a separate
process and streams scripted frames at 60, 90 and 120 Hz over a real WebSocket on 127.0.0.1. The
service timestamps each frame on arrival and each intent after it is handed to the socket.

Baseline, measured in the same run: the same per-frame work called directly (decode, resample,
transform, Nearest, encode), without asyncio, queues, sockets or recording. The ratio shows what the
service glue costs on top of the computation.

    python bench/pipeline.py [--seconds 10] [--out bench/results/pipeline.json]

Target (issue 2): p99 < 1 ms on this 2-core machine, and no frame without its intent at 120 Hz.
Issue 22: with the per-operator adapter on (a refit in a worker process after every trial), p50 and
p99 within 5 % of adaptation off, measured in the same run (the ``adapt`` section).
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
from ahead.protocol.messages import Frame  # noqa: E402
from ahead.scene_io import load_scene  # noqa: E402
from ahead.synth.scripted import scripted_trials  # noqa: E402
from bench._machine import write_result  # noqa: E402

SCENE = ROOT / "configs" / "scenes" / "tabletop.yaml"


def frames_at(rate: float, seconds: float, events: bool = False) -> list[Any]:
    """Scripted pick-and-places at ``rate``: their frames (and, with ``events``, their grasps and
    releases, so that an adapting model refits after each trial), ``seconds`` of frames."""
    scene = load_scene(SCENE)
    pairs = list(zip(scene.object_ids, scene.slot_ids, strict=True)) * 8
    out, frames = [], 0
    for m in scripted_trials(scene, pairs, rate_hz=rate):
        if isinstance(m, Frame):
            if frames >= int(rate * seconds):
                break
            frames += 1
        elif not events:
            continue
        out.append(m)
    return out


async def client_main(url: str, rate: float, seconds: float, events: bool, operator: str | None) -> None:
    """Runs in the client process: stream frames at ``rate`` and count the intents that come back."""
    from ahead.client import HeadsetClient

    messages = frames_at(rate, seconds, events)
    payloads = [(isinstance(m, Frame), m.model_dump_json(exclude_none=True)) for m in messages]
    sent = 0
    async with HeadsetClient(url, client="bench", tracking_hz=rate, operator=operator) as client:
        start = time.perf_counter()
        for is_frame, p in payloads:
            if is_frame:
                await asyncio.sleep(max(0.0, start + sent / rate - time.perf_counter()))
                sent += 1
            await client.send(p)
        with contextlib.suppress(TimeoutError):  # a lost intent is counted below, not raised
            await client.wait_for_intents(sent, timeout=5.0)
    print(
        json.dumps(
            {"sent": sent, "intents": len(client.received.intents), "errors": len(client.received.errors)}
        )
    )


def baseline_us(frames: list[Frame], rate: float | None) -> np.ndarray:
    """The per-frame computation alone, called directly: the same stages, no service around them.

    With ``rate``, frames are paced as in the service run (the process sleeps between them). On these
    VMs a sleeping process wakes with cold caches and runs the same code several times slower, so
    the paced baseline is the fair one to compare the service with; back-to-back is the best case.
    """
    from ahead_plugins.intent.nearest import NearestConfig, NearestIntent

    from ahead.core.resampler import Hold, Resampler
    from ahead.core.transform import HeadCentric
    from ahead.plugins import Phase
    from ahead.protocol.codec import decode
    from ahead.protocol.convert import frame_to_sample
    from ahead.protocol.messages import Intent

    scene = load_scene(SCENE)
    payloads = [f.model_dump_json(exclude_none=True) for f in frames]
    resampler, transform, plugin = Resampler(), HeadCentric(), NearestIntent(NearestConfig())
    out = []
    start = time.perf_counter()
    for n, p in enumerate(payloads):
        if rate:
            time.sleep(max(0.0, start + n / rate - time.perf_counter()))
        t0 = time.perf_counter_ns()
        msg = decode(p)
        assert isinstance(msg, Frame)
        w = resampler.push(frame_to_sample(msg))
        if not isinstance(w, Hold):
            probs = plugin.predict(transform(w, scene), Phase.OBJECT)
            Intent(
                t=msg.t,
                phase="object",
                ready=True,
                candidates=list(scene.object_ids),
                probs=[float(x) for x in probs],
                top1=scene.object_ids[int(np.argmax(probs))],
                plugin="nearest",
            ).model_dump_json()
        out.append(time.perf_counter_ns() - t0)
    return np.array(out) / 1e3


async def run_rate(
    rate: float,
    seconds: float,
    record_dir: Path,
    overrides: dict[str, Any] | None = None,
    operator: str | None = None,
) -> dict[str, Any]:
    """One service run; with ``operator`` the client also sends the trials' events under that name."""
    from ahead.server import Service

    config = load_config(
        ROOT / "configs" / "default.yaml",
        {"server.port": 0, "scene": str(SCENE), "recording.dir": str(record_dir), **(overrides or {})},
    )
    extra = ["--operator", operator] if operator else []
    async with Service(config) as service:
        proc = await asyncio.create_subprocess_exec(
            sys.executable,
            __file__,
            "--client",
            service.url,
            "--rate",
            str(rate),
            "--seconds",
            str(seconds),
            *extra,
            stdout=subprocess.PIPE,
            cwd=ROOT,
        )
        stdout, _ = await proc.communicate()
        await service.pipeline.drain()
        lat = np.array(service.latencies_ns) / 1e3
    client = json.loads(stdout.decode().strip().splitlines()[-1])
    warm = lat[int(rate) :] if len(lat) > 2 * rate else lat  # skip the first second (imports, JIT caches)
    return {
        "rate_hz": rate,
        "frames_sent": client["sent"],
        "intents_received": client["intents"],
        "frames_without_intent": client["sent"] - client["intents"],
        "errors": client["errors"],
        "p50_us": round(float(np.percentile(warm, 50)), 1),
        "p99_us": round(float(np.percentile(warm, 99)), 1),
        "max_us": round(float(warm.max()), 1),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0, help="streaming time per rate")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "pipeline.json")
    ap.add_argument("--client", help=argparse.SUPPRESS)
    ap.add_argument("--rate", type=float, help=argparse.SUPPRESS)
    ap.add_argument("--operator", help=argparse.SUPPRESS)
    ap.add_argument("--adapt-seconds", type=float, default=30.0, help="streaming time per adapt on/off run")
    ap.add_argument(
        "--adapt-reps",
        type=int,
        default=4,
        help="on/off alternations (p99 of one 30 s run varies by ~20 %% between identical runs here)",
    )
    args = ap.parse_args()
    if args.client:
        asyncio.run(client_main(args.client, args.rate, args.seconds, bool(args.operator), args.operator))
        return 0

    hot = baseline_us(frames_at(60.0, args.seconds), None)[60:]
    hot_p50, hot_p99 = float(np.percentile(hot, 50)), float(np.percentile(hot, 99))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for rate in (60.0, 90.0, 120.0):
            row = asyncio.run(run_rate(rate, args.seconds, Path(tmp)))
            paced = baseline_us(frames_at(rate, args.seconds), rate)[int(rate) :]
            row["baseline_paced_p50_us"] = round(float(np.percentile(paced, 50)), 1)
            row["baseline_paced_p99_us"] = round(float(np.percentile(paced, 99)), 1)
            row["p50_vs_paced_baseline"] = round(row["p50_us"] / row["baseline_paced_p50_us"], 2)
            rows.append(row)
        # Issue 22: the per-operator adapter must not slow the frame path. The learned model with its
        # fusion gate at 90 Hz, trials with their grasps and releases under an operator name (a refit
        # in the worker after every trial), adaptation on vs off, alternated --adapt-reps times.
        adapt: dict[str, list[dict[str, Any]]] = {"on": [], "off": []}
        for rep in range(args.adapt_reps):
            for mode in ("on", "off"):
                ops = Path(tmp) / f"operators-{rep}-{mode}"
                overrides = {"intent.adapt": mode == "on", "intent.adapt_dir": str(ops)}
                row = asyncio.run(run_rate(90.0, args.adapt_seconds, Path(tmp), overrides, operator="bench"))
                row["refits_kept"] = (ops / "bench.npz").exists()
                adapt[mode].append(row)
    adapt_summary = {
        mode: {
            "p50_us": round(float(np.mean([r["p50_us"] for r in runs])), 1),
            "p99_us": round(float(np.mean([r["p99_us"] for r in runs])), 1),
            "frames_without_intent": sum(r["frames_without_intent"] for r in runs),
        }
        for mode, runs in adapt.items()
    }
    adapt_summary["p50_on_vs_off"] = round(adapt_summary["on"]["p50_us"] / adapt_summary["off"]["p50_us"], 3)
    adapt_summary["p99_on_vs_off"] = round(adapt_summary["on"]["p99_us"] / adapt_summary["off"]["p99_us"], 3)
    adapt_summary["within_5_percent"] = (
        max(adapt_summary["p50_on_vs_off"], adapt_summary["p99_on_vs_off"]) <= 1.05
    )
    result = {
        "benchmark": "pipeline: frame received -> intent sent (default config: ahead model, recording on)",
        "machine": f"{platform.machine()} {os.cpu_count()} cores, python {platform.python_version()}",
        "seconds_per_rate": args.seconds,
        "baseline_direct_compute_back_to_back": {"p50_us": round(hot_p50, 1), "p99_us": round(hot_p99, 1)},
        "rates": rows,
        "adapt": {
            "runs": adapt,
            "summary": adapt_summary,
            "seconds_per_run": args.adapt_seconds,
            "alternations": args.adapt_reps,
        },
        "target": {"p99_us_below": 1000, "frames_without_intent_at_120hz": 0},
        "meets_target": all(r["p99_us"] < 1000 for r in rows) and rows[-1]["frames_without_intent"] == 0,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }
    print(f"baseline, direct compute back to back (best case): p50 {hot_p50:.0f} us, p99 {hot_p99:.0f} us")
    print(
        f"{'rate':>6} {'sent':>6} {'lost':>5} {'p50 us':>8} {'p99 us':>8} {'max us':>8} "
        f"{'paced base p50/p99':>19} {'p50/base':>9}"
    )
    for r in rows:
        print(
            f"{r['rate_hz']:>6.0f} {r['frames_sent']:>6} {r['frames_without_intent']:>5} {r['p50_us']:>8.0f} "
            f"{r['p99_us']:>8.0f} {r['max_us']:>8.0f} "
            f"{r['baseline_paced_p50_us']:>10.0f}/{r['baseline_paced_p99_us']:<8.0f}"
            f" {r['p50_vs_paced_baseline']:>9.2f}"
        )
    print(
        f"target p99 < 1000 us and nothing lost at 120 Hz: {'met' if result['meets_target'] else 'NOT met'}"
    )
    a = adapt_summary
    print(
        f"adaptation on vs off at 90 Hz (mean of {args.adapt_reps} runs each): "
        f"p50 {a['on']['p50_us']:.0f} vs {a['off']['p50_us']:.0f} us ({a['p50_on_vs_off']:.3f}x), "
        f"p99 {a['on']['p99_us']:.0f} vs {a['off']['p99_us']:.0f} us ({a['p99_on_vs_off']:.3f}x); "
        f"within 5 %: {a['within_5_percent']}"
    )
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
