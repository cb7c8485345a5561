"""Per-frame latency of the service, from a frame's arrival to its intent leaving the socket.

The service (the default config: the learned ``ahead`` intent, recording on) runs in this process; a
headset client runs in a separate process and streams scripted frames at 60, 90 and 120 Hz over a real
WebSocket on 127.0.0.1. The service timestamps each frame on arrival and each intent after it is handed
to the socket.

Baseline, measured in the same run: the per-frame work called directly (decode, resample, transform,
Nearest, encode), without asyncio, queues, sockets or recording. The ratio shows what the service
glue costs on top of the computation.

The ``robot`` section (issue 25): the same, at 90 Hz with the trials' grasps and releases, with
``--robot sim`` on the wall clock, so the controller commits and the simulated arm picks and places
meanwhile. Its physics runs on the event loop (``physics: loop``, as before), in a thread
(``thread``, the default) or, for comparison, in a process of its own (``process``: the prototype in
bench/_sim_process.py, with what its pipe costs); ``none`` is the same session without a robot. Each
runs quiet and beside two CPU hogs (``python -c 'while True: pass'``, started and killed here),
alternated ``--robot-reps`` times in one run. With ``--video`` the loop and the thread also film at
1280x720 (MUJOCO_GL=egl, llvmpipe on one core: LP_NUM_THREADS=0, as the thread sets it), quiet.

    python bench/pipeline.py [--seconds 10] [--sections rates,adapt,robot] [--robot-seconds 20]
                             [--robot-reps 2] [--physics none,loop,thread,process] [--video]
                             [--out bench/results/pipeline.json]

Sections not run keep their figures from the last run in ``--out``.

Target (issue 2): p99 < 1 ms on this 2-core machine, and no frame without its intent at 120 Hz.
Issue 22: with the per-operator adapter on (a refit in a worker process after every trial), p50 and
p99 within 5 % of adaptation off, measured in the same run (the ``adapt`` section).
Issue 25: the learned model with ``--robot sim``: p99 <= 3 ms quiet, <= 10 ms beside two CPU hogs.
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
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")  # --video: headless rendering, chosen before mujoco is imported
os.environ.setdefault("LP_NUM_THREADS", "0")  # --video: llvmpipe on one core in loop and thread alike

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
    """Runs in the client process: stream frames at ``rate``, count the intents that come back and time
    each from its frame's send to its arrival here (the round trip: it includes the time a frame waits in
    the socket while the service's event loop is busy, which the service's own clock cannot see)."""
    from ahead.client import HeadsetClient

    arrived: list[float] = []

    def timed(msg: dict[str, Any]) -> None:
        if msg.get("type") == "intent":
            arrived.append(time.perf_counter())

    messages = frames_at(rate, seconds, events)
    payloads = [(isinstance(m, Frame), m.model_dump_json(exclude_none=True)) for m in messages]
    sent_at: list[float] = []
    async with HeadsetClient(
        url, client="bench", tracking_hz=rate, operator=operator, on_message=timed
    ) as client:
        start = time.perf_counter()
        for is_frame, p in payloads:
            if is_frame:
                await asyncio.sleep(max(0.0, start + len(sent_at) / rate - time.perf_counter()))
                sent_at.append(time.perf_counter())
            await client.send(p)
        with contextlib.suppress(TimeoutError):  # a lost intent is counted below, not raised
            await client.wait_for_intents(len(sent_at), timeout=5.0)
    # one intent per frame, in order: the k-th intent answers the k-th frame
    rtt = (np.array(arrived[: len(sent_at)]) - np.array(sent_at[: len(arrived)])) * 1e6
    rtt = rtt[int(rate) :] if len(rtt) > 2 * rate else rtt  # the first second: imports, caches
    out: dict[str, Any] = {
        "sent": len(sent_at),
        "intents": len(client.received.intents),
        "errors": len(client.received.errors),
    }
    if len(rtt):
        out |= {
            f"round_trip_{k}_us": round(float(np.percentile(rtt, q)), 1)
            for k, q in (("p50", 50), ("p99", 99))
        }
        out["round_trip_max_us"] = round(float(rtt.max()), 1)
    print(json.dumps(out))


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
    us: np.ndarray = np.array(out) / 1e3
    return us


async def run_rate(
    rate: float,
    seconds: float,
    record_dir: Path,
    overrides: dict[str, Any] | None = None,
    operator: str | None = None,
    events: bool = False,
) -> dict[str, Any]:
    """One service run; with ``operator`` the client also sends the trials' events under that name (with
    ``events`` without one: the grasps and releases that make a robot pick and place)."""
    from ahead.server import Service

    config = load_config(
        ROOT / "configs" / "default.yaml",
        {"server.port": 0, "scene": str(SCENE), "recording.dir": str(record_dir), **(overrides or {})},
    )
    extra = ["--operator", operator] if operator else []
    extra += ["--events"] if events or operator else []
    async with Service(config) as service:
        robot: Any = service.robot
        ticks0 = getattr(robot, "ticks", 0)
        start = time.perf_counter()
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
        elapsed = time.perf_counter() - start
        await service.pipeline.drain()
        lat = np.array(service.latencies_ns) / 1e3
        arm = None
        if robot is not None and service.arm is not None:
            target = np.array(service.arm.latencies_ns)[int(rate) :] / 1e3
            arm = {
                "robot": robot.name,
                "frame_to_robot_target_p99_us": round(float(np.percentile(target, 99)), 1),
                "robot_events": len(robot.log),
            }
            if hasattr(robot, "ticks"):  # the simulator's own pace over the run
                late_ms = np.array(robot.lateness_s)[10:] * 1e3
                arm |= {
                    "control_hz_achieved": round((robot.ticks - ticks0) / elapsed, 1),
                    "sim_slipped_s": round(float(robot.slipped_s), 3),
                    "control_periods": len(late_ms),
                    "control_period_late_p99_ms": round(float(np.percentile(late_ms, 99)), 1)
                    if len(late_ms)
                    else None,
                }
            if hasattr(robot, "exchange"):
                arm["exchange"] = robot.exchange()
    client = json.loads(stdout.decode().strip().splitlines()[-1])
    warm = lat[int(rate) :] if len(lat) > 2 * rate else lat  # skip the first second (imports, JIT caches)
    row = {
        "rate_hz": rate,
        "frames_sent": client["sent"],
        "intents_received": client["intents"],
        "frames_without_intent": client["sent"] - client["intents"],
        "errors": client["errors"],
        "p50_us": round(float(np.percentile(warm, 50)), 1),
        "p99_us": round(float(np.percentile(warm, 99)), 1),
        "max_us": round(float(warm.max()), 1),
    }
    row |= {k: v for k, v in client.items() if k.startswith("round_trip_")}
    return row | ({"arm": arm} if arm is not None else {})


@contextlib.contextmanager
def cpu_hogs(n: int) -> Iterator[None]:
    """``n`` busy processes beside the service for as long as the block runs (killed by their pid)."""
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]
    try:
        yield
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()


ROBOT_RATE = 90.0
ROBOT_TARGETS_US = {"quiet": 3000.0, "hogs": 10_000.0}  # frame path p99 with the learned model + sim


def robot_overrides(physics: str, video: Path | None = None) -> dict[str, Any]:
    if physics == "none":  # the same session without a robot: what the arm adds
        return {"robot": None}
    if physics == "process":
        return {"robot": {"type": "sim-process"}}
    robot: dict[str, Any] = {"type": "sim", "clock": "wall", "physics": physics}
    return {"robot": robot | ({"video": str(video)} if video is not None else {})}


def robot_section(args: argparse.Namespace, tmp: Path) -> dict[str, Any]:
    """Issue 25: the frame path with the learned model and the simulated arm on the wall clock, its
    physics on the loop, in a thread or in a process, quiet and beside two CPU hogs."""
    if "process" in args.physics:
        from ahead.plugins import ROBOT
        from bench._sim_process import ProcessSim

        ROBOT.register("sim-process", ProcessSim)
    runs: dict[str, dict[str, list[dict[str, Any]]]] = {p: {"quiet": [], "hogs": []} for p in args.physics}
    for _ in range(args.robot_reps):  # alternated, so every variant sees the same machine
        for load, hogs in (("quiet", 0), ("hogs", 2)):
            with cpu_hogs(hogs):
                for physics in args.physics:
                    load_before = os.getloadavg()[0]
                    overrides = robot_overrides(physics)
                    row = asyncio.run(run_rate(ROBOT_RATE, args.robot_seconds, tmp, overrides, events=True))
                    row["load_avg_1min_before"] = round(load_before, 2)
                    runs[physics][load].append(row)
                    print(
                        f"  {physics:8} {load:5}: p50 {row['p50_us']:7.0f}  p99 {row['p99_us']:7.0f}  "
                        f"max {row['max_us']:7.0f} us; round trip p99 {row.get('round_trip_p99_us', 0):7.0f} "
                        f"us (load {load_before:.2f})",
                        flush=True,
                    )
    summary: dict[str, Any] = {}
    for physics, loads in runs.items():
        summary[physics] = {}
        for load, rows in loads.items():
            if not rows:
                continue
            summary[physics][load] = {
                "p50_us": round(float(np.mean([r["p50_us"] for r in rows])), 1),
                "p99_us": round(float(np.mean([r["p99_us"] for r in rows])), 1),
                "max_us": round(float(max(r["max_us"] for r in rows)), 1),
                "frames_without_intent": sum(r["frames_without_intent"] for r in rows),
                "round_trip_p50_us": round(
                    float(np.mean([r.get("round_trip_p50_us", np.nan) for r in rows])), 1
                ),
                "round_trip_p99_us": round(
                    float(np.mean([r.get("round_trip_p99_us", np.nan) for r in rows])), 1
                ),
                "round_trip_max_us": round(float(max(r.get("round_trip_max_us", np.nan) for r in rows)), 1),
            }
            summary[physics][load]["meets_target"] = (
                summary[physics][load]["p99_us"] <= ROBOT_TARGETS_US[load]
            )
    video: dict[str, Any] = {}
    if args.video:
        for physics in ("loop", "thread"):
            try:
                row = asyncio.run(
                    run_rate(
                        ROBOT_RATE,
                        args.robot_seconds,
                        tmp,
                        robot_overrides(physics, tmp / "v.mp4"),
                        events=True,
                    )
                )
            except Exception as exc:  # no OpenGL here: say so, the rest stands
                video[physics] = {"skipped": f"{type(exc).__name__}: {exc}"[:300]}
                continue
            video[physics] = row
            print(
                f"  {physics:8} video: p50 {row['p50_us']:7.0f}  p99 {row['p99_us']:7.0f}  "
                f"max {row['max_us']:7.0f} us",
                flush=True,
            )
    default = "thread"
    return {
        "what": "frame received -> intent sent, learned model, --robot sim (wall clock), 90 Hz scripted "
        "trials with their grasps and releases; hogs: two `python -c 'while True: pass'` beside it",
        "seconds_per_run": args.robot_seconds,
        "alternations": args.robot_reps,
        "summary": summary,
        "runs": runs,
        **({"video_1280x720_quiet": video} if video else {}),
        "target_p99_us": ROBOT_TARGETS_US,
        "meets_target": default in summary and all(v["meets_target"] for v in summary[default].values()),
        "load_avg_1_5_15_at_end": [round(x, 2) for x in os.getloadavg()],
    }


def rates_section(args: argparse.Namespace, tmp: Path) -> dict[str, Any]:
    hot = baseline_us(frames_at(60.0, args.seconds), None)[60:]
    rows = []
    for rate in (60.0, 90.0, 120.0):
        row = asyncio.run(run_rate(rate, args.seconds, tmp))
        paced = baseline_us(frames_at(rate, args.seconds), rate)[int(rate) :]
        row["baseline_paced_p50_us"] = round(float(np.percentile(paced, 50)), 1)
        row["baseline_paced_p99_us"] = round(float(np.percentile(paced, 99)), 1)
        row["p50_vs_paced_baseline"] = round(row["p50_us"] / row["baseline_paced_p50_us"], 2)
        rows.append(row)
    return {
        "seconds_per_rate": args.seconds,
        "baseline_direct_compute_back_to_back": {
            "p50_us": round(float(np.percentile(hot, 50)), 1),
            "p99_us": round(float(np.percentile(hot, 99)), 1),
        },
        "rates": rows,
        "target": {"p99_us_below": 1000, "frames_without_intent_at_120hz": 0},
        "meets_target": all(r["p99_us"] < 1000 for r in rows) and rows[-1]["frames_without_intent"] == 0,
    }


def adapt_section(args: argparse.Namespace, tmp: Path) -> dict[str, Any]:
    # Issue 22: the per-operator adapter must not slow the frame path. The learned model with its
    # fusion gate at 90 Hz, trials with their grasps and releases under an operator name (a refit in
    # the worker after every trial), adaptation on vs off, alternated --adapt-reps times.
    adapt: dict[str, list[dict[str, Any]]] = {"on": [], "off": []}
    for rep in range(args.adapt_reps):
        for mode in ("on", "off"):
            ops = tmp / f"operators-{rep}-{mode}"
            overrides = {"intent.adapt": mode == "on", "intent.adapt_dir": str(ops)}
            row = asyncio.run(run_rate(90.0, args.adapt_seconds, tmp, overrides, operator="bench"))
            row["refits_kept"] = (ops / "bench.npz").exists()
            adapt[mode].append(row)
    summary: dict[str, Any] = {
        mode: {
            "p50_us": round(float(np.mean([r["p50_us"] for r in runs])), 1),
            "p99_us": round(float(np.mean([r["p99_us"] for r in runs])), 1),
            "frames_without_intent": sum(r["frames_without_intent"] for r in runs),
        }
        for mode, runs in adapt.items()
    }
    summary["p50_on_vs_off"] = round(summary["on"]["p50_us"] / summary["off"]["p50_us"], 3)
    summary["p99_on_vs_off"] = round(summary["on"]["p99_us"] / summary["off"]["p99_us"], 3)
    summary["within_5_percent"] = max(summary["p50_on_vs_off"], summary["p99_on_vs_off"]) <= 1.05
    return {
        "runs": adapt,
        "summary": summary,
        "seconds_per_run": args.adapt_seconds,
        "alternations": args.adapt_reps,
    }


def print_rates(result: dict[str, Any]) -> None:
    base = result["baseline_direct_compute_back_to_back"]
    print(
        "baseline, direct compute back to back (best case): "
        f"p50 {base['p50_us']:.0f} us, p99 {base['p99_us']:.0f} us"
    )
    print(
        f"{'rate':>6} {'sent':>6} {'lost':>5} {'p50 us':>8} {'p99 us':>8} {'max us':>8} "
        f"{'paced base p50/p99':>19} {'p50/base':>9}"
    )
    for r in result["rates"]:
        print(
            f"{r['rate_hz']:>6.0f} {r['frames_sent']:>6} {r['frames_without_intent']:>5} {r['p50_us']:>8.0f} "
            f"{r['p99_us']:>8.0f} {r['max_us']:>8.0f} "
            f"{r['baseline_paced_p50_us']:>10.0f}/{r['baseline_paced_p99_us']:<8.0f}"
            f" {r['p50_vs_paced_baseline']:>9.2f}"
        )
    print(
        f"target p99 < 1000 us and nothing lost at 120 Hz: {'met' if result['meets_target'] else 'NOT met'}"
    )


def print_adapt(adapt: dict[str, Any]) -> None:
    a = adapt["summary"]
    print(
        f"adaptation on vs off at 90 Hz (mean of {adapt['alternations']} runs each): "
        f"p50 {a['on']['p50_us']:.0f} vs {a['off']['p50_us']:.0f} us ({a['p50_on_vs_off']:.3f}x), "
        f"p99 {a['on']['p99_us']:.0f} vs {a['off']['p99_us']:.0f} us ({a['p99_on_vs_off']:.3f}x); "
        f"within 5 %: {a['within_5_percent']}"
    )


def print_robot(robot: dict[str, Any]) -> None:
    keys = ("p50_us", "p99_us", "max_us", "round_trip_p50_us", "round_trip_p99_us", "round_trip_max_us")

    def cells(r: dict[str, Any]) -> str:
        return " ".join(f"{r.get(k, float('nan')):>8.0f}" for k in keys) + f" {r['frames_without_intent']:>5}"

    print(f"learned model + --robot sim at 90 Hz (mean of {robot['alternations']} runs; max over them):")
    print("  service: frame arrival -> intent sent; rtt: the client's send -> the intent back")
    print(
        f"{'physics':>9} {'load':>6} {'p50':>8} {'p99':>8} {'max':>8} {'rtt p50':>8} {'rtt p99':>8} "
        f"{'rtt max':>8} {'lost':>5}  (us)"
    )
    for physics, loads in robot["summary"].items():
        for load, r in loads.items():
            verdict = "met" if r["meets_target"] else "NOT met"
            print(f"{physics:>9} {load:>6} {cells(r)}  p99 <= {ROBOT_TARGETS_US[load]:.0f}: {verdict}")
    for physics, row in robot.get("video_1280x720_quiet", {}).items():
        if "skipped" in row:
            print(f"{physics:>9} video: skipped ({row['skipped']})")
        else:
            print(f"{physics:>9} {'video':>6} {cells(row)}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0, help="streaming time per rate")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "pipeline.json")
    ap.add_argument("--client", help=argparse.SUPPRESS)
    ap.add_argument("--rate", type=float, help=argparse.SUPPRESS)
    ap.add_argument("--operator", help=argparse.SUPPRESS)
    ap.add_argument("--events", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--sections", default="rates,adapt,robot", help="which to run: rates, adapt, robot")
    ap.add_argument("--adapt-seconds", type=float, default=30.0, help="streaming time per adapt on/off run")
    ap.add_argument(
        "--adapt-reps",
        type=int,
        default=4,
        help="on/off alternations (p99 of one 30 s run varies by ~20 %% between identical runs here)",
    )
    ap.add_argument("--robot-seconds", type=float, default=20.0, help="streaming time per robot run")
    ap.add_argument("--robot-reps", type=int, default=2, help="alternations of the robot runs")
    ap.add_argument(
        "--physics",
        type=lambda v: v.split(","),
        default=["none", "loop", "thread", "process"],
        help="the robot section's variants: none (no robot), loop, thread, process (comma-separated)",
    )
    ap.add_argument("--video", action="store_true", help="the robot section also films (loop vs thread)")
    args = ap.parse_args()
    if args.client:
        asyncio.run(client_main(args.client, args.rate, args.seconds, args.events, args.operator))
        return 0

    sections = set(args.sections.split(","))
    unknown = sections - {"rates", "adapt", "robot"}
    if unknown:
        ap.error(f"unknown sections {sorted(unknown)}: rates, adapt, robot")
    result: dict[str, Any] = json.loads(args.out.read_text()) if args.out.exists() else {}
    result |= {
        "benchmark": "pipeline: frame received -> intent sent (default config: ahead model, recording on)",
        "machine": f"{platform.machine()} {os.cpu_count()} cores, python {platform.python_version()}",
    }
    with tempfile.TemporaryDirectory() as tmp:
        if "rates" in sections:
            result |= rates_section(args, Path(tmp))
            print_rates(result)
        if "adapt" in sections:
            result["adapt"] = adapt_section(args, Path(tmp))
            print_adapt(result["adapt"])
        if "robot" in sections:
            result["robot"] = robot_section(args, Path(tmp))
            print_robot(result["robot"])
    result["date"] = time.strftime("%Y-%m-%d %H:%M:%S")
    result["sections_run_last"] = sorted(sections)
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
