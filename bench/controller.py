"""The per-frame path with the robot: from a frame's arrival to the robot having its target, and whether
the simulator's control loop holds its rate while the service serves.

The service runs in this process with the shipped AHEAD model and the ``sim`` robot on the wall clock
(the serving configuration); a headset client in a separate process streams a synthetic operator's
pick-and-place session on the study layout at 60 Hz over a real WebSocket on 127.0.0.1.

* frame -> robot target: the controller hands a frame's goal to the robot before its intent, so the
  time at which the robot stage has handled the frame's intent is when the arm has its target.
* baseline, same run: the same session against the same service without a robot (frame -> intent).
* control loop: how late each 125 Hz control period starts (jitter), and the rate it achieved.

    python bench/controller.py [--seconds 30] [--out bench/results/controller.json]

Targets (issue 5): frame -> robot target p99 < 3 ms; the control loop holds its rate.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.config import load_config  # noqa: E402
from ahead.protocol.messages import Event, Frame  # noqa: E402
from ahead.synth.operator import SyntheticOperator  # noqa: E402
from ahead.synth.participants import participant  # noqa: E402
from ahead.synth.scenes import study_layout  # noqa: E402


def session(seconds: float) -> list[Frame | Event]:
    """A continuous synthetic session: trials on the study layout with rests, ``seconds`` long."""
    scene = study_layout()
    op = SyntheticOperator(participant("random:11"), seed=5)
    out: list[Frame | Event] = []
    t, k = 100.0, 0
    while not out or out[-1].t - out[0].t < seconds:
        rest = op.rest(t, 1.0)
        out += rest.messages()
        trial = op.trial(
            scene,
            scene.object_ids[k % 6],
            scene.slot_ids[k % 6],
            t0=float(rest.times[-1]) + 1 / 60,
            start_palm=rest.end_palm,
        )
        out += [m for m in trial.messages() if isinstance(m, Frame | Event)]
        t, k = float(trial.times[-1]) + 1 / 60, k + 1
    return out


async def client_main(url: str, seconds: float) -> None:
    from ahead.client import HeadsetClient

    messages = session(seconds)
    async with HeadsetClient(url, client="bench-controller") as client:
        await client.stream(((m.t, m) for m in messages), speed=1.0)
        frames = sum(isinstance(m, Frame) for m in messages)
        await client.wait_for_intents(frames, timeout=10.0)
    print(
        json.dumps(
            {"frames": frames, "intents": len(client.received.intents), "errors": len(client.received.errors)}
        )
    )


def pct(values: Any, q: float) -> float:
    return round(float(np.percentile(np.asarray(values), q)), 1)


async def run(seconds: float, robot: bool, threads: int) -> dict[str, Any]:
    from ahead.server import Service

    overrides: dict[str, Any] = {"server.port": 0, "recording.enabled": False, "intent.threads": threads}
    if robot:
        overrides["robot"] = {"type": "sim", "clock": "wall"}
    config = load_config(ROOT / "configs" / "default.yaml", overrides)
    async with Service(config, scene=study_layout()) as service:
        proc = await asyncio.create_subprocess_exec(
            sys.executable,
            __file__,
            "--client",
            service.url,
            "--seconds",
            str(seconds),
            stdout=subprocess.PIPE,
            cwd=ROOT,
        )
        start = time.perf_counter()
        stdout, _ = await proc.communicate()
        elapsed = time.perf_counter() - start
        await service.pipeline.drain()
        client = json.loads(stdout.decode().strip().splitlines()[-1])
        skip = 60  # the first second: imports, caches
        intent_us = np.array(service.latencies_ns)[skip:] / 1e3
        out: dict[str, Any] = {
            "robot": "sim (wall clock)" if robot else None,
            "frames": client["frames"],
            "frames_without_intent": client["frames"] - client["intents"],
            "errors": client["errors"],
            "frame_to_intent_p50_us": pct(intent_us, 50),
            "frame_to_intent_p99_us": pct(intent_us, 99),
        }
        if robot:
            assert service.arm is not None
            target_us = np.array(service.arm.latencies_ns)[skip:] / 1e3
            sim = service.robot
            late_ms = np.array(sim.lateness_s)[125:] * 1e3  # type: ignore[union-attr]
            out |= {
                "frame_to_robot_target_p50_us": pct(target_us, 50),
                "frame_to_robot_target_p99_us": pct(target_us, 99),
                "control_hz_configured": sim.cfg.motion.control_hz,  # type: ignore[union-attr]
                "control_hz_achieved": round(sim.ticks / elapsed, 1),  # type: ignore[union-attr]
                "sim_time_over_wall_time": round(sim.sim.time / elapsed, 3),  # type: ignore[union-attr]
                "control_period_late_p50_ms": pct(late_ms, 50),
                "control_period_late_p99_ms": pct(late_ms, 99),
                "control_period_late_max_ms": round(float(late_ms.max()), 1),
                "robot_events": len(sim.log),  # type: ignore[union-attr]
            }
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "controller.json")
    ap.add_argument("--threads", type=int, default=2, help="onnxruntime intra-op threads (intent.threads)")
    ap.add_argument("--client", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.client:
        asyncio.run(client_main(args.client, args.seconds))
        return
    baseline = asyncio.run(run(args.seconds, robot=False, threads=args.threads))
    served = asyncio.run(run(args.seconds, robot=True, threads=args.threads))
    result = {
        "machine": f"{platform.machine()}, python {platform.python_version()}",
        "seconds": args.seconds,
        "intent_threads": args.threads,
        "baseline_intent_only": baseline,
        "with_controller_and_sim": served,
        "ratio_p99_robot_target_over_intent_only": round(
            served["frame_to_robot_target_p99_us"] / baseline["frame_to_intent_p99_us"], 2
        ),
        "target": "frame -> robot target p99 < 3000 us; control loop at its configured rate",
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
