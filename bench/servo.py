"""The UR10e driver's set-point loop against the controller emulator: does it hold 500 Hz, and how much
do the periods jitter?

The emulator (`ahead emulate ur10e`) runs in its own process, as a controller would; the driver
(`--robot ur10e`) runs here and moves the arm back and forth between two hover goals. Each loop
iteration reads one RTDE output package and writes one set-point, so its period is the set-point
period. Baseline in the same run: the emulator's output stream read by a bare RTDE client that sends
nothing back (what the loop could achieve with no work of its own).

    python bench/servo.py [--seconds 10] [--out bench/results/servo.json]

Target (issue 6): 500 Hz with period jitter p99 under 1 ms.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import platform
import re
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.config import load_config  # noqa: E402
from ahead.control.robot_scene import RobotScene  # noqa: E402
from ahead.motion.goals import HoverGoal  # noqa: E402
from ahead.pipeline.items import GoalOut  # noqa: E402
from ahead.synth.scenes import study_layout  # noqa: E402


def stats(periods: np.ndarray) -> dict[str, float]:
    jitter = np.abs(periods - 0.002) * 1e3
    return {
        "rate_hz": round(float(1.0 / periods.mean()), 1),
        "period_p50_ms": round(float(np.percentile(periods, 50) * 1e3), 3),
        "jitter_p50_ms": round(float(np.percentile(jitter, 50)), 3),
        "jitter_p99_ms": round(float(np.percentile(jitter, 99)), 3),
        "jitter_max_ms": round(float(jitter.max()), 3),
    }


async def baseline(port: int, seconds: float) -> np.ndarray:
    from ahead.ur.rtde.client import RTDEClient

    async with RTDEClient("127.0.0.1", port) as rtde:
        await rtde.setup_outputs(["actual_q", "robot_mode"], frequency=500.0)
        await rtde.start()
        times = []
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            await rtde.receive(timeout=1.0)
            times.append(time.perf_counter())
    return np.diff(times)[50:]


async def driver(ports: dict[str, int], seconds: float) -> tuple[np.ndarray, int]:
    from ahead_plugins.robot.ur10e import UR10eConfig, UR10eRobot

    config = UR10eConfig(
        host="127.0.0.1",
        rtde_port=ports["RTDE"],
        secondary_port=ports["secondary"],
        dashboard_port=ports["dashboard"],
        gripper_port=ports["gripper"],
    )
    robot = UR10eRobot(config)
    scene = RobotScene.build(study_layout(), load_config().calibration.build())
    await robot.start(scene)
    goals = [np.array([0.8, -0.3, 0.05]), np.array([0.6, 0.3, 0.05])]
    end, k = time.perf_counter() + seconds, 0
    while time.perf_counter() < end:
        await robot.handle(GoalOut(HoverGoal(goals[k % 2]), 0.0, 0))
        k += 1
        await asyncio.sleep(1.5)
    periods = np.array(robot.periods_s)[50:]
    await robot.stop()
    return periods, k


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "servo.json")
    args = ap.parse_args()
    ports_flags = [
        "--rtde-port",
        "0",
        "--secondary-port",
        "0",
        "--dashboard-port",
        "0",
        "--gripper-port",
        "0",
    ]
    emulator = subprocess.Popen(
        [sys.executable, "-m", "ahead", "emulate", "ur10e", *ports_flags],
        stdout=subprocess.PIPE,
        text=True,
        cwd=ROOT,
    )
    try:
        assert emulator.stdout is not None
        line = emulator.stdout.readline()
        ports = {k: int(v) for k, v in re.findall(r"(RTDE|secondary|dashboard|gripper) (\d+)", line)}
        base = asyncio.run(baseline(ports["RTDE"], min(5.0, args.seconds)))
        periods, goals = asyncio.run(driver(ports, args.seconds))
    finally:
        emulator.terminate()
        emulator.wait(timeout=10)
        if emulator.stdout is not None:
            emulator.stdout.close()
    result: dict[str, Any] = {
        "machine": f"{platform.machine()}, python {platform.python_version()}",
        "seconds": args.seconds,
        "goals_sent": goals,
        "driver_set_point_loop": stats(periods),
        "baseline_bare_rtde_stream": stats(base),
        "target": "500 Hz, period jitter p99 < 1 ms",
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
