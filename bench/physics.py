"""Where the wall-clock simulator's physics runs, seen from the frame path: on the event loop, in a
thread (what ships, ``ahead/sim/stepper.py``) or in a process (the prototype in bench/_sim_process.py).

1. ``gil``: does MuJoCo release the GIL? A thread makes one long native call (``mj_step(nstep=N)``, a
   few 1280x720 renders) while the main thread runs pure Python and timestamps itself: its longest
   stall, and its work rate against alone. Control: a C call that keeps the GIL (``re`` backtracking).
2. ``period``: what one control period costs the physics thread, split into MuJoCo (GIL released) and
   the Python around it (the motion layer, the world's queries, the snapshot: what a frame can wait for).
3. ``frame_path``: no sockets, no client: an asyncio loop here runs the frame path at 90 Hz (decode,
   resample, transform, the learned ``ahead`` model, encode, the arm's ``advance``, ``state`` and a
   goal now and then) while the simulated UR10e moves between two hovers (the motion layer busy every
   period). A frame's latency runs from when it was due to when its work is done: what it waited for
   the loop or the GIL, plus its own work. Variants: no robot, ``loop``, ``thread``, ``process``; quiet
   and beside two CPU hogs; alternated ``--reps`` times. The process's pipe costs come with it.

    python bench/physics.py [--seconds 10] [--reps 2] [--out bench/results/physics.json]
"""

from __future__ import annotations

import argparse
import asyncio
import gc
import itertools
import os
import platform
import re
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")  # the render half of the GIL test, headless

from bench._machine import cpu_model, write_result  # noqa: E402
from bench.pipeline import SCENE, cpu_hogs, frames_at  # noqa: E402

RATE = 90.0
HOVERS = (np.array([0.8, -0.3, 0.05]), np.array([0.6, 0.3, 0.05]))  # base frame, reachable tool-down


def world() -> Any:
    from ahead.sim.model import SimObject, SimSlot
    from ahead.sim.world import SimWorld

    boxes = [SimObject(f"o{i}", (0.6 + 0.1 * i, 0.2, 0.05), (0.05, 0.05, 0.1), 0.0) for i in range(4)]
    return SimWorld(boxes, [SimSlot("s0", (0.7, -0.3, 0.0), 0.05)])


def gil_probe(what: str) -> dict[str, Any]:
    """One long call of ``what`` in a thread; the main thread's longest stall and work rate meanwhile."""
    w: Any = world() if what != "control" else None
    ready, span = threading.Event(), {}

    def call() -> None:
        if what == "render":
            w.render(1280, 720)  # the GL context is made, and current, in this thread
        ready.set()
        time.sleep(0.05)
        t0 = time.perf_counter()
        if what == "render":
            for _ in range(8):
                w.render(1280, 720)
        elif what == "mj_step":
            w.step(30_000)
        else:
            re.match(r"(a+)+b", "a" * 25)  # C code that keeps the GIL
        span["t"] = (t0, time.perf_counter())

    def spin(seconds: float) -> float:
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            for _ in range(500):
                n += 1
        return n / seconds

    alone = spin(0.3)
    thread = threading.Thread(target=call)
    thread.start()
    ready.wait()
    stamps = []
    while thread.is_alive():
        stamps.append(time.perf_counter())
        for _ in range(500):
            pass
    thread.join()
    t0, t1 = span["t"]
    inside = [t0, *(s for s in stamps if t0 <= s <= t1), t1]
    return {
        "call_ms": round(1e3 * (t1 - t0), 1),
        "main_longest_stall_ms": round(1e3 * max(b - a for a, b in itertools.pairwise(inside)), 1),
        "main_work_vs_alone": round(500 * (len(inside) - 2) / (t1 - t0) / alone, 3),
    }


async def period_cost(periods: int = 600) -> dict[str, float]:
    """A moving arm's control periods in line (headset clock), MuJoCo's share timed apart."""
    import mujoco
    from ahead_plugins.robot.sim import SimConfig, SimRobot

    from ahead.config import load_config
    from ahead.control.robot_scene import RobotScene
    from ahead.motion.goals import HoverGoal
    from ahead.synth.scenes import study_layout

    native = [0.0]
    step, forward = mujoco.mj_step, mujoco.mj_forward

    def timed(fn: Any) -> Any:
        def call(*a: Any, **k: Any) -> Any:
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                native[0] += time.perf_counter() - t0

        return call

    robot = SimRobot(SimConfig(clock="headset"))
    await robot.start(RobotScene.build(study_layout(), load_config().calibration.build()))
    mujoco.mj_step, mujoco.mj_forward = timed(step), timed(forward)
    try:
        robot.advance(0.0)
        robot.goal(HoverGoal(HOVERS[0]))
        t0 = time.perf_counter()
        for k in range(1, periods + 1):
            robot.advance(k * robot.dt)
            robot.state()
            robot.object_poses()  # what the thread's snapshot reads each period
        total = time.perf_counter() - t0
    finally:
        mujoco.mj_step, mujoco.mj_forward = step, forward
        await robot.stop()
    return {
        "period_us": round(1e6 * total / periods, 1),
        "mujoco_us_gil_released": round(1e6 * native[0] / periods, 1),
        "python_us_gil_held": round(1e6 * (total - native[0]) / periods, 1),
        "period_s": robot.dt,
    }


async def frame_path(physics: str, seconds: float) -> dict[str, Any]:
    from ahead_plugins.intent.learned import AheadConfig, AheadIntent

    from ahead.config import load_config
    from ahead.control.robot_scene import RobotScene
    from ahead.core.resampler import Hold, Resampler
    from ahead.core.transform import HeadCentric
    from ahead.motion.goals import HoverGoal
    from ahead.plugins import Phase
    from ahead.protocol.codec import decode
    from ahead.protocol.convert import frame_to_sample
    from ahead.protocol.messages import Frame, Intent
    from ahead.scene_io import load_scene
    from ahead.synth.scenes import study_layout

    scene = load_scene(SCENE)
    model = AheadIntent(AheadConfig(adapt=False))
    model.set_scene(scene)
    resampler, transform = Resampler(), HeadCentric()
    payloads = [f.model_dump_json(exclude_none=True) for f in frames_at(RATE, seconds)]
    robot: Any = None
    if physics != "none":
        robot_scene = RobotScene.build(study_layout(), load_config().calibration.build())
        if physics == "process":
            from bench._sim_process import ProcessSim, ProcessSimConfig

            robot = ProcessSim(ProcessSimConfig())
        else:
            from ahead_plugins.robot.sim import SimConfig, SimRobot

            robot = SimRobot(SimConfig(clock="wall", physics=physics))
        await robot.start(robot_scene)
        robot.new_session()
    lat, work = [], []
    pauses: list[tuple[float, float, str]] = []  # garbage collections: (start, seconds, thread)
    began: dict[int, float] = {}

    def gc_timer(phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            began[threading.get_ident()] = time.perf_counter()
        elif (t0 := began.pop(threading.get_ident(), None)) is not None:
            pauses.append((t0, time.perf_counter() - t0, threading.current_thread().name))

    gc.callbacks.append(gc_timer)
    start = time.perf_counter() + 0.2
    goal_every = int(1.5 * RATE)
    for n, p in enumerate(payloads):
        due = start + n / RATE
        await asyncio.sleep(max(0.0, due - time.perf_counter()))
        t0 = time.perf_counter()
        msg = decode(p)
        assert isinstance(msg, Frame)
        w = resampler.push(frame_to_sample(msg))
        if not isinstance(w, Hold):
            probs = model.predict(transform(w, scene), Phase.OBJECT)
            Intent(
                t=msg.t,
                phase="object",
                ready=True,
                candidates=list(scene.object_ids),
                probs=[float(x) for x in probs],
                top1=scene.object_ids[int(np.argmax(probs))],
                plugin="ahead",
            ).model_dump_json()
        if robot is not None:
            if n % goal_every == 0:
                robot.goal(HoverGoal(HOVERS[(n // goal_every) % 2]))
            robot.advance(msg.t)
            robot.state()
        end = time.perf_counter()
        lat.append(end - due)
        work.append(end - t0)
    gc.callbacks.remove(gc_timer)
    worst = int(np.argmax(lat))
    due_worst = start + worst / RATE
    out: dict[str, Any] = {
        "worst_frame": {
            "index": worst,
            "latency_us": round(lat[worst] * 1e6, 1),
            "work_us": round(work[worst] * 1e6, 1),
            # collections in the 0.5 s before the worst frame was done (a pause holds the GIL)
            "gc_pauses_before_ms": [
                (round(d * 1e3, 1), name)
                for t0, d, name in pauses
                if due_worst - 0.5 <= t0 <= due_worst + lat[worst]
            ],
        },
        "gc_pauses": len(pauses),
        "gc_max_ms": round(max((d for _, d, _ in pauses), default=0.0) * 1e3, 1),
    }
    if robot is not None:
        out["robot_events_or_ticks"] = getattr(robot, "ticks", None)
        if hasattr(robot, "exchange"):
            out["exchange"] = robot.exchange()
        await robot.stop()
    model.close()
    skip = int(RATE)  # the first second: caches
    a, b = np.array(lat[skip:]) * 1e6, np.array(work[skip:]) * 1e6
    return {
        "latency_p50_us": round(float(np.percentile(a, 50)), 1),
        "latency_p99_us": round(float(np.percentile(a, 99)), 1),
        "latency_max_us": round(float(a.max()), 1),
        "work_p50_us": round(float(np.percentile(b, 50)), 1),
        "work_p99_us": round(float(np.percentile(b, 99)), 1),
        **out,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0, help="frame path streaming time per run")
    ap.add_argument("--reps", type=int, default=2, help="alternations of the frame path runs")
    ap.add_argument("--physics", default="none,loop,thread,process")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "physics.json")
    args = ap.parse_args()
    variants = args.physics.split(",")

    gil: dict[str, Any] = {}
    for what in ("control", "mj_step", "render"):
        try:
            gil[what] = gil_probe(what)
        except Exception as exc:  # no OpenGL for the render probe: say so
            gil[what] = {"skipped": f"{type(exc).__name__}: {exc}"[:200]}
        print(f"GIL {what:8}: {gil[what]}", flush=True)
    period = asyncio.run(period_cost())
    print(f"control period: {period}", flush=True)

    runs: dict[str, dict[str, list[dict[str, Any]]]] = {v: {"quiet": [], "hogs": []} for v in variants}
    for _ in range(args.reps):
        for load, hogs in (("quiet", 0), ("hogs", 2)):
            with cpu_hogs(hogs):
                for physics in variants:
                    row = asyncio.run(frame_path(physics, args.seconds))
                    row["load_avg_1min"] = round(os.getloadavg()[0], 2)
                    runs[physics][load].append(row)
                    print(
                        f"  {physics:8} {load:5}: latency p50 {row['latency_p50_us']:7.0f}  p99 "
                        f"{row['latency_p99_us']:7.0f}  max {row['latency_max_us']:7.0f} us; work p50 "
                        f"{row['work_p50_us']:6.0f} us (load {row['load_avg_1min']})",
                        flush=True,
                    )
    summary = {
        v: {
            load: {
                k: round(float(np.mean([r[k] for r in rows])), 1)
                for k in ("latency_p50_us", "latency_p99_us", "work_p50_us")
            }
            | {"latency_max_us": round(float(max(r["latency_max_us"] for r in rows)), 1)}
            for load, rows in loads.items()
            if rows
        }
        for v, loads in runs.items()
    }
    for v, loads in summary.items():
        for load, r in loads.items():
            print(f"{v:>8} {load:>5}: {r}")
    write_result(
        args.out,
        {
            "benchmark": "physics placement (loop / thread / process) seen from the frame path",
            "machine": f"{cpu_model()}, {os.cpu_count()} cores, python {platform.python_version()}",
            "gil": gil,
            "control_period": period,
            "frame_path_90hz": {"summary": summary, "runs": runs, "seconds_per_run": args.seconds},
            "load_avg_1_5_15_at_end": [round(x, 2) for x in os.getloadavg()],
            "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        },
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
