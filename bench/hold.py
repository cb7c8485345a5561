"""How far and how long the simulated UR10e moves after a hold: stop distance and time at a few speeds.

The MuJoCo UR10e (the ``sim`` robot plugin, headset clock: deterministic, as fast as the CPU allows)
is sent a long hover move; once the TCP cruises at the speed under test a ``HoldGoal`` arrives (what
a tracking loss, a stalled headset or a session end sends), and the TCP is followed tick by tick from
the simulator's own state until it stands still (speed under 1 cm/s for good).

    python bench/hold.py [--out bench/results/hold.json]

Target (the hardening issue): the arm stops within 0.15 s and 3 cm of a hold at the speeds the
primitives use (up to the 0.5 m/s Cartesian limit).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import platform
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.config import load_config  # noqa: E402
from ahead.control.robot_scene import RobotScene  # noqa: E402
from ahead.core.scene import Scene  # noqa: E402
from ahead.motion.executor import MotionConfig  # noqa: E402
from ahead.motion.goals import HoldGoal, HoverGoal  # noqa: E402
from ahead.motion.trajectory import CartesianLimits  # noqa: E402
from plugins.ahead_plugins.robot.sim import SimConfig, SimRobot  # noqa: E402

STILL_M_S = 0.01


async def measure(speed: float, direction: tuple[float, float] = (0.0, -1.0)) -> dict[str, Any]:
    """One stop from ``speed`` m/s along ``direction`` (x, y in the base frame)."""
    motion = MotionConfig(limits=CartesianLimits(velocity=speed), approach_speed=min(0.25, speed))
    robot = SimRobot(SimConfig(clock="headset", motion=motion))
    await robot.start(RobotScene.build(Scene(), load_config(None, {}).calibration.build()))
    try:
        world, dt = robot.sim, robot.dt
        robot.advance(0.0)
        start, _ = world.tcp()
        start = np.asarray(start, dtype=np.float64)
        goal = (
            start
            + np.r_[np.asarray(direction, dtype=np.float64) * 0.9, 0.0]
            - np.array([0, 0, motion.h_clear])
        )
        robot.goal(HoverGoal(goal))
        t, prev = 0.0, start
        speed_now = 0.0
        while speed_now < 0.97 * speed:  # wait until it cruises
            t += dt
            robot.advance(t)
            pos = np.asarray(world.tcp()[0], dtype=np.float64)
            speed_now, prev = float(np.linalg.norm(pos - prev) / dt), pos
            if t > 5.0:
                raise RuntimeError(f"never reached {speed} m/s (at {speed_now:.3f} m/s)")
        robot.goal(HoldGoal())
        at_hold, t_hold, v_hold = prev.copy(), t, speed_now
        peak, still_since = speed_now, None
        while t - t_hold < 1.5:
            t += dt
            robot.advance(t)
            pos = np.asarray(world.tcp()[0], dtype=np.float64)
            v = float(np.linalg.norm(pos - prev) / dt)
            prev, peak = pos, max(peak, v)
            still_since = (t if still_since is None else still_since) if v < STILL_M_S else None
        assert still_since is not None, "the arm never stood still"
        return {
            "speed_m_s": speed,
            "speed_at_hold_m_s": round(v_hold, 4),
            "stop_distance_m": round(float(np.linalg.norm(prev - at_hold)), 4),
            "stop_time_s": round(still_since - t_hold, 4),
            "peak_speed_after_hold_m_s": round(peak, 4),
        }
    finally:
        await robot.stop()


async def run(speeds: list[float]) -> list[dict[str, Any]]:
    return [await measure(v) for v in speeds]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--speeds", type=float, nargs="+", default=[0.1, 0.25, 0.4, 0.5])
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "hold.json")
    args = ap.parse_args()
    results = asyncio.run(run(args.speeds))
    print(f"{'speed m/s':>10} {'at hold':>8} {'distance m':>11} {'time s':>7} {'peak m/s':>9}")
    for r in results:
        print(
            f"{r['speed_m_s']:>10.2f} {r['speed_at_hold_m_s']:>8.3f} {r['stop_distance_m']:>11.4f} "
            f"{r['stop_time_s']:>7.3f} {r['peak_speed_after_hold_m_s']:>9.3f}"
        )
    limits = CartesianLimits()
    out = {
        "target": {"stop_distance_m": 0.03, "stop_time_s": 0.15},
        "limits": {k: getattr(limits, k) for k in vars(limits)},
        "machine": platform.platform(),
        "results": results,
        "ok": all(r["stop_distance_m"] < 0.03 and r["stop_time_s"] < 0.15 for r in results),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=2) + "\n")
    print(f"ok: {out['ok']}; written to {args.out}")


if __name__ == "__main__":
    main()
