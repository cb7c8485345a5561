"""The UR10e driver's set-point loop against the controller emulator: does it hold 500 Hz, and how much
do the periods jitter, alone and under a full serving session?

The emulator (``EmulatedController``, what `ahead emulate ur10e` runs) runs in its own process, as a
controller would. Three runs:

* ``baseline``: the emulator's output stream read by a bare RTDE client that sends nothing back (what
  the loop could achieve with no work of its own);
* ``driver``: the driver alone, moved back and forth between two hover goals;
* ``session``: a whole `ahead serve --robot ur10e` service with the learned model and recording on,
  fed 90 Hz frames of scripted pick-and-places over a WebSocket in real time (inference, recording
  and the socket all share the process with the servo loop).

Each loop iteration reads one RTDE output package and writes one set-point, so its period is the
set-point period. Watchdog trips are counted from the driver's log.

Streaming smoothness (issue 24 item 7): during each session the emulator's process records the
program's servo target (what RTDE reports as ``target_q``) every 2 ms cycle. A **repeated
target** is a cycle whose target equals the one before while the target moves (over the cycle before
and after): a package that missed its cycle, re-servoed. **Velocity ripple** is the change of the
target's joint velocity from one cycle to the next (the largest joint, rad/s), RMS and p99 over the
moving cycles: a repeated target makes the velocity drop to 0 and jump back. The session runs
alternately with ``robot.extrapolate_cycles`` 0 (the program re-servos the last set-point, as before)
and the default (a missed cycle goes on at the target's velocity), ``--repeats`` times each, in one run.

    python bench/servo.py [--seconds 10] [--repeats 2] [--out bench/results/servo.json]

Targets: 500 Hz with period jitter p99 under 1 ms (issue 6), also under a full session, with no
watchdog trips (issue 12); fewer repeated targets and less ripple with extrapolation (issue 24); a
set-point rate of at least 490 Hz in every session (issue 25).
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import logging
import multiprocessing as mp
import platform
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
from ahead.motion.goals import HoverGoal  # noqa: E402
from ahead.synth.scenes import study_layout  # noqa: E402
from ahead.ur.urscript import EXTRAPOLATE_CYCLES  # noqa: E402


class Trips(logging.Handler):
    """Counts the driver's reports of its program stopping under it (the watchdog, a stop)."""

    def __init__(self) -> None:
        super().__init__()
        self.count = 0

    def emit(self, record: logging.LogRecord) -> None:
        if "servo program stopped" in record.getMessage():
            self.count += 1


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


def robot_config(ports: dict[str, int]) -> dict[str, Any]:
    return {
        "type": "ur10e",
        "host": "127.0.0.1",
        "rtde_port": ports["RTDE"],
        "primary_port": ports["primary"],
        "dashboard_port": ports["dashboard"],
        "gripper_port": ports["gripper"],
    }


async def driver(ports: dict[str, int], seconds: float) -> tuple[np.ndarray, int]:
    from ahead_plugins.robot.ur10e import UR10eConfig, UR10eRobot

    robot = UR10eRobot(UR10eConfig(**robot_config(ports)))
    scene = RobotScene.build(study_layout(), load_config().calibration.build())
    await robot.start(scene)
    goals = [np.array([0.8, -0.3, 0.05]), np.array([0.6, 0.3, 0.05])]
    end, k = time.perf_counter() + seconds, 0
    while time.perf_counter() < end:
        robot.goal(HoverGoal(goals[k % 2]))
        k += 1
        await asyncio.sleep(1.5)
    periods = np.array(robot.periods_s)[50:]
    await robot.stop()
    return periods, k


DT = 0.002  # the controller's cycle


MOVING_RAD = 1e-7  # per cycle: the target moves (0.05 mrad/s; Ruckig's first and last steps are tinier)


def smoothness(samples: list[tuple[float, tuple[float, ...], bool]]) -> dict[str, float]:
    """Repeated targets and velocity ripple of the program's servo target over the cycles in motion.

    ``samples``: every cycle's (controller time, target, the emulator re-syncing after its own stall:
    counted, for how busy the machine was; its clock paused meanwhile, so its cycles are still
    consecutive). Cycle k is in motion when the target moves both two cycles before it and two after
    (so a start from rest, or a stop, is not a repeated target). Repeated: the target equals the one
    before. Ripple: the change of the target's joint velocity from one cycle to the next, the largest
    joint, rad/s."""
    t = np.array([s[0] for s in samples])
    q = np.array([s[1] for s in samples])
    resync = np.array([s[2] for s in samples], dtype=bool)
    if len(q) < 5:
        return {"cycles": len(q), "moving_cycles": 0}
    step = np.abs(np.diff(q, axis=0)).max(axis=1)  # step[i]: from cycle i to i+1
    k = np.arange(2, len(q) - 2)
    regular = np.all(np.abs(np.diff(t) - DT) < DT / 4)
    moving = (step[k - 2] > MOVING_RAD) & (step[k + 1] > MOVING_RAD)
    repeated = moving & (step[k - 1] < 1e-12)
    dv = np.abs(q[k + 1] - 2 * q[k] + q[k - 1]).max(axis=1)[moving] / DT
    n = int(moving.sum())
    return {
        "cycles": len(q),
        "resync_cycles": int(resync.sum()),
        "regular_clock": bool(regular),
        "moving_cycles": n,
        "repeated_target_share": round(float(repeated.sum()) / max(n, 1), 4),
        "velocity_ripple_rms_rad_s": round(float(np.sqrt(np.mean(dv**2))) if n else 0.0, 4),
        "velocity_ripple_p99_rad_s": round(float(np.percentile(dv, 99)) if n else 0.0, 4),
        "target_speed_mean_rad_s": round(float(step[k - 1][moving].mean()) / DT if n else 0.0, 4),
    }


def _emulator_main(conn: Any) -> None:
    """The child: an emulated controller on free ports that records every cycle's (controller time,
    servo target) while told to, in the controller's own process, so no cycle is lost however busy
    the bench is. ("start",) / ("stop",) over ``conn`` begin and end a recording; the reply to stop
    is its smoothness and the program's missed and extrapolated cycles."""
    from ahead.ur.emulator.controller import EmulatedController, EmulatorPorts

    class Recording(EmulatedController):
        def __init__(self) -> None:
            super().__init__(EmulatorPorts.ephemeral())
            self.recording = False
            self.samples: list[tuple[float, tuple[float, ...], bool]] = []

        def step(self, dt: float) -> None:
            super().step(dt)
            if self.recording:
                self.samples.append((self.arm.time, tuple(self.arm.target), self.arm.resyncing))

    async def serve() -> None:
        async with Recording() as ur:
            ports = {"RTDE": ur.rtde.port, "primary": ur.primary.port}
            conn.send(ports | {"dashboard": ur.dashboard.port, "gripper": ur.gripper.port})
            loop = asyncio.get_running_loop()
            missed = extrapolated = 0
            while (message := await loop.run_in_executor(None, conn.recv)) != "quit":
                if message == "start":
                    ur.samples.clear()
                    missed, extrapolated = ur.arm.missed, ur.arm.extrapolated
                    ur.recording = True
                    conn.send("started")
                elif message == "stop":
                    ur.recording = False
                    conn.send(
                        smoothness(ur.samples)
                        | {
                            "missed_cycles": ur.arm.missed - missed,
                            "extrapolated_cycles": ur.arm.extrapolated - extrapolated,
                        }
                    )

    asyncio.run(serve())


async def session(
    ports: dict[str, int], seconds: float, emulator: Any, rate_hz: float = 90.0, **robot: Any
) -> dict[str, Any]:
    """A serving session: the learned model, recording, 90 Hz frames in real time over a WebSocket
    (``robot``: more of the robot's config, e.g. ``extrapolate_cycles``); ``emulator``: the pipe to
    the emulator's process, which records the servo target meanwhile."""
    from websockets.asyncio.client import connect

    from ahead.protocol.messages import PROTOCOL_VERSION, Hello
    from ahead.server import Service
    from ahead.synth.scripted import scripted_trials

    scene = study_layout()
    with tempfile.TemporaryDirectory() as tmp:
        config = load_config(
            ROOT / "configs" / "default.yaml",
            {"server.port": 0, "recording.dir": tmp, "robot": robot_config(ports) | robot},
        )
        async with Service(config, scene=scene) as service:
            pairs = [(scene.object_ids[i], scene.slot_ids[i]) for i in range(len(scene.objects))]
            messages = list(scripted_trials(scene, pairs * 4, rate_hz=rate_hz))
            received = {"intent": 0, "controller": 0, "robot": 0, "error": 0}
            async with connect(service.url, compression=None) as ws:
                hello = Hello(protocol=PROTOCOL_VERSION, client="bench/servo.py", tracking_hz=rate_hz)
                await ws.send(hello.model_dump_json())

                async def read() -> None:
                    async for data in ws:
                        kind = json.loads(data).get("type")
                        if kind in received:
                            received[kind] += 1

                reader = asyncio.create_task(read())
                emulator.send("start")
                assert emulator.recv() == "started"
                arm: Any = service.robot
                start_periods = len(arm.periods_s)
                t0, first = time.perf_counter(), messages[0].t
                sent = 0
                for m in messages:
                    due = t0 + (m.t - first)
                    if due - t0 > seconds:
                        break
                    await asyncio.sleep(max(0.0, due - time.perf_counter()))
                    await ws.send(m.model_dump_json())
                    sent += 1
                periods = np.array(list(arm.periods_s)[start_periods + 50 :])
                emulator.send("stop")
                targets = emulator.recv()
                await ws.close()
                reader.cancel()
            intents = len(service.latencies_ns)
            lat = np.array(service.latencies_ns)[100:] / 1e3
    return {
        "intent": config.intent["type"],  # the learned model (`ahead`), as served
        "recording": config.recording.enabled,
        "messages_sent": sent,
        "intents": intents,
        "received": received,
        "frame_to_intent_us_p50": round(float(np.percentile(lat, 50)), 1),
        "frame_to_intent_us_p99": round(float(np.percentile(lat, 99)), 1),
        "set_point_loop": stats(periods),
        "servo_target": targets,
    }


def streaming(runs: dict[int, list[dict[str, Any]]]) -> dict[str, Any]:
    """Repeated targets and ripple per setting (all its sessions pooled by cycle count), and the ratios."""
    out: dict[str, Any] = {}
    for cycles, sessions in runs.items():
        moving = sum(r["servo_target"]["moving_cycles"] for r in sessions)
        share = sum(
            r["servo_target"]["repeated_target_share"] * r["servo_target"]["moving_cycles"] for r in sessions
        )
        rms = sum(
            r["servo_target"]["velocity_ripple_rms_rad_s"] ** 2 * r["servo_target"]["moving_cycles"]
            for r in sessions
        )
        out[f"extrapolate_cycles_{cycles}"] = {
            "sessions": [r["servo_target"] | {"watchdog_trips": r["watchdog_trips"]} for r in sessions],
            "repeated_target_share": round(share / max(moving, 1), 4),
            "velocity_ripple_rms_rad_s": round(float(np.sqrt(rms / max(moving, 1))), 4),
            "jitter_p99_ms": [r["set_point_loop"]["jitter_p99_ms"] for r in sessions],
        }
    before, after = out["extrapolate_cycles_0"], out[f"extrapolate_cycles_{EXTRAPOLATE_CYCLES}"]
    out["after_over_before"] = {
        key: round(after[key] / before[key], 3) if before[key] else None
        for key in ("repeated_target_share", "velocity_ripple_rms_rad_s")
    }
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--repeats", type=int, default=2, help="sessions with and without extrapolation, each")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "servo.json")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    ctx = mp.get_context("spawn")  # the emulator in its own process, as a controller would be
    conn, child = ctx.Pipe()
    emulator = ctx.Process(target=_emulator_main, args=(child,), name="ur-emulator", daemon=True)
    emulator.start()
    try:
        ports = conn.recv()
        trips = Trips()
        logging.getLogger("ahead_plugins.robot.ur10e").addHandler(trips)
        base = asyncio.run(baseline(ports["RTDE"], min(5.0, args.seconds)))
        periods, goals = asyncio.run(driver(ports, args.seconds))
        driver_trips = trips.count
        runs: dict[int, list[dict[str, Any]]] = {0: [], EXTRAPOLATE_CYCLES: []}
        for _ in range(args.repeats):  # alternately, so both see the same machine
            for cycles in runs:
                before = trips.count
                run = asyncio.run(session(ports, args.seconds, conn, extrapolate_cycles=cycles))
                run["watchdog_trips"] = trips.count - before
                runs[cycles].append(run)
        serving = runs[EXTRAPOLATE_CYCLES][-1]
    finally:
        with contextlib.suppress(OSError):
            conn.send("quit")
        emulator.join(10)
        if emulator.is_alive():
            emulator.terminate()
    result: dict[str, Any] = {
        "machine": f"{platform.machine()}, python {platform.python_version()}",
        "seconds": args.seconds,
        "goals_sent": goals,
        "driver_set_point_loop": stats(periods),
        "driver_watchdog_trips": driver_trips,
        "session_90hz_learned_model": serving,
        # issue 25: the set-point rate in every session (learned model, recording on) at least 490 Hz
        "session_set_point_rates_hz": [r["set_point_loop"]["rate_hz"] for rs in runs.values() for r in rs],
        "session_rate_at_least_490_hz": all(
            r["set_point_loop"]["rate_hz"] >= 490.0 for rs in runs.values() for r in rs
        ),
        "streaming": streaming(runs),
        "baseline_bare_rtde_stream": stats(base),
        "target": "500 Hz, period jitter p99 < 1 ms, alone and in a session; no watchdog trips; fewer "
        "repeated servo targets and less velocity ripple with extrapolation",
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
