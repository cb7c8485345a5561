"""The UR10e driver's set-point loop against the controller emulator: does it hold 500 Hz, and how much
do the periods jitter, alone and under a full serving session?

The emulator (`ahead emulate ur10e`) runs in its own process, as a controller would. Three runs:

* ``baseline``: the emulator's output stream read by a bare RTDE client that sends nothing back (what
  the loop could achieve with no work of its own);
* ``driver``: the driver alone, moved back and forth between two hover goals;
* ``session``: a whole `ahead serve --robot ur10e` service with the learned model and recording on,
  fed 90 Hz frames of scripted pick-and-places over a WebSocket in real time (inference, recording
  and the socket all share the process with the servo loop).

Each loop iteration reads one RTDE output package and writes one set-point, so its period is the
set-point period. Watchdog trips are counted from the driver's log.

    python bench/servo.py [--seconds 10] [--out bench/results/servo.json]

Targets: 500 Hz with period jitter p99 under 1 ms (issue 6), also under a full session, with no
watchdog trips (issue 12).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import logging
import platform
import re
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
from ahead.control.robot_scene import RobotScene  # noqa: E402
from ahead.motion.goals import HoverGoal  # noqa: E402
from ahead.synth.scenes import study_layout  # noqa: E402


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
        "secondary_port": ports["secondary"],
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


async def session(ports: dict[str, int], seconds: float, rate_hz: float = 90.0) -> dict[str, Any]:
    """A serving session: the learned model, recording, 90 Hz frames in real time over a WebSocket."""
    from websockets.asyncio.client import connect

    from ahead.protocol.messages import PROTOCOL_VERSION, Hello
    from ahead.server import Service
    from ahead.synth.scripted import scripted_trials

    scene = study_layout()
    with tempfile.TemporaryDirectory() as tmp:
        config = load_config(
            ROOT / "configs" / "default.yaml",
            {"server.port": 0, "recording.dir": tmp, "robot": robot_config(ports)},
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
                robot: Any = service.robot
                start_periods = len(robot.periods_s)
                t0, first = time.perf_counter(), messages[0].t
                sent = 0
                for m in messages:
                    due = t0 + (m.t - first)
                    if due - t0 > seconds:
                        break
                    await asyncio.sleep(max(0.0, due - time.perf_counter()))
                    await ws.send(m.model_dump_json())
                    sent += 1
                periods = np.array(list(robot.periods_s)[start_periods + 50 :])
                await ws.close()
                reader.cancel()
            intents = len(service.latencies_ns)
            lat = np.array(service.latencies_ns)[100:] / 1e3
    return {
        "messages_sent": sent,
        "intents": intents,
        "received": received,
        "frame_to_intent_us_p50": round(float(np.percentile(lat, 50)), 1),
        "frame_to_intent_us_p99": round(float(np.percentile(lat, 99)), 1),
        "set_point_loop": stats(periods),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "servo.json")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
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
        trips = Trips()
        logging.getLogger("ahead_plugins.robot.ur10e").addHandler(trips)
        base = asyncio.run(baseline(ports["RTDE"], min(5.0, args.seconds)))
        periods, goals = asyncio.run(driver(ports, args.seconds))
        driver_trips = trips.count
        serving = asyncio.run(session(ports, args.seconds))
        serving["watchdog_trips"] = trips.count - driver_trips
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
        "driver_watchdog_trips": driver_trips,
        "session_90hz_learned_model": serving,
        "baseline_bare_rtde_stream": stats(base),
        "target": "500 Hz, period jitter p99 < 1 ms, alone and in a session; no watchdog trips",
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
