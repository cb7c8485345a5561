"""How far and how long the simulated UR10e moves after a hold: stop distance and time at a few speeds.

The MuJoCo UR10e (the ``sim`` robot plugin, headset clock: deterministic, as fast as the CPU allows)
is sent a long hover move; once the TCP cruises at the speed under test a ``HoldGoal`` arrives (what
a tracking loss, a stalled headset or a session end sends), and the TCP is followed tick by tick from
the simulator's own state until it stands still (speed under 1 cm/s for good).

    python bench/hold.py [--out bench/results/hold.json] [--headset-trials 3]

Target (the hardening issue): the arm stops within 0.15 s and 3 cm of a hold at the speeds the
primitives use (up to the 0.5 m/s Cartesian limit).

Then the same stop through the service (``headset``): the ``sim`` arm on the wall clock, a headset on
a real socket streaming a scripted reach in real time. Once the arm moves, the headset either goes on
reading (for 1.3 s) or stops reading (it goes on streaming until the service's send buffer for it is
over websockets' 32 KiB write limit, then 0.3 s more); then it freezes, its socket open. The staleness
watchdog must hold the arm 0.1 s after the last frame and the arm stop as after any hold, whether the
headset reads or not (issue 25: a headset that stopped reading made the service's sends wait, under
the pipeline's lock, and the arm went on to its goal). The service's kernel send buffer for the
headset is shrunk to ~8 KB so that the stall shows within a second, as over a slow link. Target:
<= 15 mm of travel once the hold is due, reading or not.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import itertools
import json
import platform
import socket
import sys
import tempfile
import time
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
HOLD_AFTER_S = 0.1  # controller.hold_after_s, the default
MOVING_M_S = 0.15  # the headset stops reading once the tool goes faster than this
WRITE_HIGH_WATER = 1 << 15  # websockets' default write limit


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


async def headset(read: bool) -> dict[str, Any]:
    """One reach through the service by a headset that goes on reading (``read``) or stops, then freezes."""
    from websockets.asyncio.client import connect
    from websockets.exceptions import ConnectionClosed

    from ahead.protocol.messages import Frame
    from ahead.scene_io import load_scene
    from ahead.server import Service
    from ahead.synth.scripted import scripted_trials

    scene_file = ROOT / "configs" / "scenes" / "tabletop.yaml"
    with tempfile.TemporaryDirectory() as tmp:
        config = load_config(
            ROOT / "configs" / "default.yaml",
            {"server.port": 0, "recording.dir": tmp, "scene": str(scene_file), "robot.type": "sim",
             "robot.state_hz": 60, "intent.adapt_dir": tmp},
        )  # fmt: skip
        scene = load_scene(scene_file)
        frames = [m for m in scripted_trials(scene, [(scene.object_ids[0], scene.slot_ids[0])]) if
                  isinstance(m, Frame)]  # fmt: skip
        async with Service(config) as service:
            robot = service.robot
            assert robot is not None
            sock = socket.socket()
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
            sock.connect(("127.0.0.1", service.port))
            sock.setblocking(False)
            ws = await connect(service.url, sock=sock, max_queue=1, compression=None)
            hello = {"type": "hello", "protocol": "1.0", "client": "bench/hold.py", "tracking_hz": 60}
            await ws.send(json.dumps(hello))
            for _ in range(2):  # welcome, scene: the session is open
                await ws.recv()
            assert service.controller is not None
            connection = service.controller.connection
            connection.transport.get_extra_info("socket").setsockopt(
                socket.SOL_SOCKET, socket.SO_SNDBUF, 4096
            )
            samples: list[tuple[float, np.ndarray, str, int]] = []

            async def sample() -> None:
                while True:
                    state = robot.state()
                    assert state is not None
                    handled = service.counters["frames"] + service.counters.get("frames_shed", 0)
                    samples.append((time.monotonic(), np.array(state.tcp_position), state.status, handled))
                    await asyncio.sleep(0.002)

            async def reader() -> None:
                with contextlib.suppress(ConnectionClosed):
                    async for _ in ws:
                        pass

            def speed() -> float:
                if len(samples) < 10:
                    return 0.0
                (t0, p0, *_), (t1, p1, *_) = samples[-10], samples[-1]
                return float(np.linalg.norm(p1 - p0) / (t1 - t0))

            tasks = [asyncio.create_task(sample()), asyncio.create_task(reader())]
            sent, phase, mark, last_sent = 0, "reading", 0.0, 0.0
            start = time.perf_counter()
            try:
                for frame in frames:
                    await asyncio.sleep(max(0.0, start + frame.t - frames[0].t - time.perf_counter()))
                    await ws.send(frame.model_dump_json())
                    sent, last_sent = sent + 1, time.monotonic()
                    if phase == "reading" and speed() > MOVING_M_S:
                        if not read:
                            tasks[1].cancel()
                        phase, mark = "moving", last_sent
                    elif phase == "moving" and (
                        connection.transport.get_write_buffer_size() > WRITE_HIGH_WATER
                        or last_sent - mark > (1.0 if read else 4.0)
                    ):
                        phase, mark = "backed up", last_sent
                    elif phase == "backed up" and last_sent - mark > 0.3:
                        break
                at_freeze = speed()
                await asyncio.sleep(last_sent + 1.5 - time.monotonic())  # the arm comes to rest
            finally:
                for task in tasks:
                    task.cancel()
                await asyncio.gather(*tasks, return_exceptions=True)
                ws.transport.abort()
            counters = dict(service.counters)
    handled = samples[-1][3]
    last_handled = next(t for t, *_, n in samples if n == handled)
    held = next((t for t, _, status, _ in samples if t > last_sent and status == "hold"), None)
    due = last_handled + HOLD_AFTER_S + 0.03  # the watchdog's period (20 ms) and a sample

    def travel(since: float) -> float:
        path = [p for t, p, *_ in samples if t >= since]
        return float(sum(np.linalg.norm(b - a) for a, b in itertools.pairwise(path)))

    return {
        "reads": read,
        "speed_at_freeze_m_s": round(at_freeze, 3),
        "frames_sent": sent,
        "frames_handled": handled,
        "held_after_last_frame_s": None if held is None else round(held - last_sent, 3),
        "travel_after_hold_m": None if held is None else round(travel(held), 4),
        "travel_after_hold_due_m": round(travel(due), 4),
        "sends_dropped": counters.get("sends_dropped", 0),
    }


async def run_headset(trials: int) -> list[dict[str, Any]]:
    return [await headset(read) for _ in range(trials) for read in (True, False)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--speeds", type=float, nargs="+", default=[0.1, 0.25, 0.4, 0.5])
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "hold.json")
    ap.add_argument("--headset-trials", type=int, default=3, help="reaches through the service per case")
    args = ap.parse_args()
    results = asyncio.run(run(args.speeds))
    print(f"{'speed m/s':>10} {'at hold':>8} {'distance m':>11} {'time s':>7} {'peak m/s':>9}")
    for r in results:
        print(
            f"{r['speed_m_s']:>10.2f} {r['speed_at_hold_m_s']:>8.3f} {r['stop_distance_m']:>11.4f} "
            f"{r['stop_time_s']:>7.3f} {r['peak_speed_after_hold_m_s']:>9.3f}"
        )
    trials = asyncio.run(run_headset(args.headset_trials)) if args.headset_trials else []
    print(
        f"{'headset':>12} {'m/s':>6} {'frames':>9} {'held s':>7} {'after hold mm':>14} {'after due mm':>13}"
    )
    for r in trials:
        held = "never" if r["held_after_last_frame_s"] is None else f"{r['held_after_last_frame_s']:.3f}"
        after = "-" if r["travel_after_hold_m"] is None else f"{1e3 * r['travel_after_hold_m']:.1f}"
        print(
            f"{'reads' if r['reads'] else 'not reading':>12} {r['speed_at_freeze_m_s']:>6.3f} "
            f"{r['frames_handled']:>4}/{r['frames_sent']:<4} {held:>7} {after:>14} "
            f"{1e3 * r['travel_after_hold_due_m']:>13.1f}"
        )
    limits = CartesianLimits()
    out = {
        "target": {"stop_distance_m": 0.03, "stop_time_s": 0.15, "headset_travel_after_hold_due_m": 0.015},
        "limits": {k: getattr(limits, k) for k in vars(limits)},
        "machine": platform.platform(),
        "results": results,
        "headset": trials,
        "ok": all(r["stop_distance_m"] < 0.03 and r["stop_time_s"] < 0.15 for r in results)
        and all(r["travel_after_hold_due_m"] <= 0.015 for r in trials),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=2) + "\n")
    print(f"ok: {out['ok']}; written to {args.out}")


if __name__ == "__main__":
    main()
