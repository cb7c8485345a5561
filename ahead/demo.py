"""`ahead demo`: the service with the MuJoCo robot, a simulated operator over a real WebSocket on
127.0.0.1, a per-trial timeline, and a replay check of the recording.

1. Start the service: the configured intent plugin (the shipped AHEAD weights by default) and the
   ``sim`` robot, in real time.
2. A simulated operator connects like a headset and moves the study layout's objects into their slots,
   watching the twin as a person would (``ahead.study.run.TwinOperator``).
3. Print, per trial, when the reach began and when the robot previewed, committed, grasped and placed,
   with the reaction times (IV-B), then whether the objects really ended in their slots.
4. Replay the recording into a fresh service without a robot and check that the intents come back
   identical.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from ahead.config import AheadConfig
from ahead.replay import replay
from ahead.server import Service
from ahead.study.run import MOTION, TrialRecord, TwinOperator, condition_of, finish
from ahead.synth.participants import participant
from ahead.synth.scenes import study_layout


def _at(t: float | dict[str, Any] | None, origin: float) -> str:
    """A time (or a transition's) from ``origin``."""
    if isinstance(t, dict):
        t = float(t["t"])
    return "   -  " if t is None else f"{t - origin:5.2f}s"


def _first(
    transitions: list[dict[str, Any]], phase: str, state: str, t0: float, t1: float
) -> dict[str, Any] | None:
    return next(
        (c for c in transitions if c["phase"] == phase and c["state"] == state and t0 <= c["t"] <= t1), None
    )


def timeline(r: TrialRecord, transitions: list[dict[str, Any]]) -> str:
    """One trial, times from its start cue: onset, preview, commit, grasp, place, and the reactions."""
    end = r.placed_at if r.placed_at is not None else np.inf
    grasp = _first(transitions, "object", "grasp", r.t_start, end)
    t_grasp = grasp["t"] if grasp else end
    preview = _first(transitions, "object", "preview", r.t_start, t_grasp)
    commit = _first(transitions, "object", "commit", r.t_start, t_grasp)
    s_preview = _first(transitions, "slot", "preview", t_grasp, end)
    s_commit = _first(transitions, "slot", "commit", t_grasp, end)
    place = _first(transitions, "slot", "place", t_grasp, end)

    def commit_str(c: dict[str, Any] | None, correct: str) -> str:
        if c is None:
            return "   -  "
        mark = "" if c["target_id"] == correct else f" (wrong: {c['target_id']})"
        return _at(c["t"], r.t_start) + mark

    def react(v: float | None) -> str:
        return " never" if v is None else f"{v:5.2f}s"

    o = r.t_start
    pad = " " * len(f"{r.object_id} -> {r.slot_id}  ")
    return (
        f"{r.object_id} -> {r.slot_id}  object: onset {_at(r.onset_obj, o)}  preview {_at(preview, o)}"
        f"  commit {commit_str(commit, r.object_id)}  grasp {_at(grasp, o)}      React {react(r.react_obj)}\n"
        f"  {pad}slot:   preview {_at(s_preview, o)}  commit {commit_str(s_commit, r.slot_id)}"
        f"  release {_at(place, o)}  placed {_at(r.placed_at, o)}  React {react(r.react_slot)}"
        f"  {'in its slot' if r.success else 'NOT in its slot'}"
    )


async def run_demo(
    config: AheadConfig,
    *,
    trials: int = 3,
    speed: float = 1.0,
    out: Path | None = None,
    who: str = "random:7",
) -> int:
    record_dir = out or Path(tempfile.mkdtemp(prefix="ahead-demo-"))
    robot = dict(config.robot or {"type": "sim"})
    if robot["type"] != "sim":
        raise ValueError("the demo drives the simulator: use --robot sim (or leave robot unset)")
    clock = "wall" if speed == 1.0 else "headset"  # faster than real time: the physics follows the frames
    robot.update({"clock": clock})
    config = config.model_copy(
        update={
            "robot": robot,
            "server": config.server.model_copy(update={"port": 0}),
            "recording": config.recording.model_copy(update={"enabled": True, "dir": record_dir}),
        }
    )
    intent = str(config.intent["type"])
    condition = condition_of(config)  # what the simulated operator does: select in a UI, dwell, or reach
    scene = study_layout()
    print(
        f"AHEAD demo: intent model '{intent}', interface '{config.interface.get('type', 'headset')}'"
        + (
            f" ({config.intent.get('object_model')}, {config.intent.get('slot_model')})"
            if intent == "ahead"
            else ""
        )
        + f"; robot: MuJoCo UR10e simulator ({clock} clock)"
    )
    async with Service(config, scene=scene) as service:
        pairs = [(scene.object_ids[i], scene.slot_ids[i]) for i in range(min(trials, len(scene.objects)))]
        print(
            f"service on {service.url}; study layout: {len(scene.objects)} objects, "
            f"{len(scene.slots)} slots; "
            f"simulated operator '{who}', {len(pairs)} trials, speed x{speed:g}"
        )
        motion = MOTION[condition]
        op = TwinOperator(service.url, participant(who), motion, seed=0, speed=0.0 if speed != 1.0 else 1.0)
        records = await op.run(scene, pairs, condition)
        finish(records, service, op.client.received)
        lat = np.array(service.latencies_ns) / 1e3
        received = op.client.received
    print(
        f"\n{len(received.intents)} intents for {op.frames} frames, {len(received.controller)} controller "
        f"transitions, {len(received.robot)} robot states, {len(received.errors)} errors; "
        f"frame-to-intent latency p50 {np.percentile(lat, 50):.0f} us, p99 {np.percentile(lat, 99):.0f} us"
    )
    print("\nper-trial timeline (seconds from the trial's start cue; React as in the paper's IV-B,")
    print("from the reach onset, and from the transport onset for the slot):")
    for r in records:
        print("  " + timeline(r, received.controller))
    placed = sum(r.success for r in records)
    print(f"\n{placed}/{len(records)} objects ended inside their slots (MuJoCo physics)")
    recordings = sorted(record_dir.glob("*.mcap"))
    print(f"recorded to {recordings[-1]}")
    quiet = config.model_copy(
        update={"robot": None, "recording": config.recording.model_copy(update={"enabled": False})}
    )
    async with Service(quiet, scene=scene) as fresh:
        result = await replay(recordings[-1], fresh.url, speed=0)
    comparison = result.compare()
    print(f"replayed into a fresh service (no robot) in {result.wall_s:.2f} s: {comparison.describe()}")
    ok = (
        comparison.identical
        and len(received.intents) == op.frames
        and not received.errors
        and placed == len(records)
    )
    return 0 if ok else 1
