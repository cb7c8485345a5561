"""`ahead demo`: the service, a simulated Quest over a real WebSocket on 127.0.0.1, and a replay.

1. Start the service (the configured intent plugin; no robot plugin exists yet).
2. A simulated Quest (a synthetic operator, `ahead.synth`) connects like a headset and performs
   pick-and-place trials in real time (or ``--speed`` faster); every intent that comes back is kept,
   and the session is recorded.
3. The recording is replayed into a fresh service, and the replayed intents are compared with the
   recorded ones.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ahead.config import AheadConfig
from ahead.replay import replay
from ahead.server import Service
from ahead.synth.operator import TrialMotion
from ahead.synth.participants import participant
from ahead.synth.quest import SimulatedQuest


@dataclass
class TrialTimeline:
    object_id: str
    slot_id: str
    onset: float  # headset time the palm left a 0.1 m sphere around its start (paper IV-B)
    grasp: float
    release: float
    object_locked: float | None  # from when top-1 stayed on the object until the grasp
    slot_locked: float | None  # the same for the slot until the release

    def row(self) -> str:
        def lead(locked: float | None, event: float) -> str:
            if locked is None:
                return "      never        "
            return f"{locked - self.onset:5.2f}s ({event - locked:4.2f}s early)"

        return (
            f"{self.object_id:>8} -> {self.slot_id:<7} object locked {lead(self.object_locked, self.grasp)}"
            f"  grasp {self.grasp - self.onset:5.2f}s  slot locked {lead(self.slot_locked, self.release)}"
            f"  release {self.release - self.onset:5.2f}s"
        )


def timeline(motion: TrialMotion, intents: dict[float, dict[str, Any]]) -> TrialTimeline:
    return TrialTimeline(
        motion.object_id,
        motion.slot_id,
        motion.t_onset,
        motion.t_grasp,
        motion.t_release,
        _locked(motion.times, intents, motion.object_id, motion.t_start, motion.t_grasp),
        _locked(motion.times, intents, motion.slot_id, motion.t_grasp, motion.t_release),
    )


def _locked(
    times: np.ndarray, intents: dict[float, dict[str, Any]], target: str, t0: float, t1: float
) -> float | None:
    """The start of the last unbroken run of correct top-1 predictions that reaches ``t1``."""
    locked: float | None = None
    for t in times[(times >= t0) & (times <= t1)]:
        intent = intents.get(round(float(t), 6))
        if intent is not None and intent["top1"] == target:
            locked = float(t) if locked is None else locked
        else:
            locked = None
    return locked


async def run_demo(
    config: AheadConfig,
    *,
    trials: int = 3,
    speed: float = 1.0,
    out: Path | None = None,
    who: str = "p1",
) -> int:
    record_dir = out or Path(tempfile.mkdtemp(prefix="ahead-demo-"))
    config = config.model_copy(
        update={
            "server": config.server.model_copy(update={"port": 0}),
            "recording": config.recording.model_copy(update={"enabled": True, "dir": record_dir}),
        }
    )
    print(
        f"AHEAD demo: intent plugin '{config.intent['type']}', robot: none (no robot plugin is built yet, "
        "so this demo predicts intent only)"
    )
    async with Service(config) as service:
        print(
            f"service on {service.url}, scene {config.scene or '(empty)'}: "
            f"{len(service.scene.objects)} objects, {len(service.scene.slots)} slots; "
            f"simulated Quest '{who}', {trials} trials, speed x{speed:g}"
        )
        quest = SimulatedQuest(service.url, participant(who), speed=speed, seed=0)
        report = await quest.run(trials)
        lat = np.array(service.latencies_ns) / 1e3
    intents = {round(float(i["t"]), 6): i for i in quest.client.received.intents}
    print(
        f"\n{report.intents} intents for {quest.frames_sent} frames, {len(report.errors)} errors; "
        f"frame-to-intent latency in the service p50 {np.percentile(lat, 50):.0f} us, "
        f"p99 {np.percentile(lat, 99):.0f} us"
    )
    print("\nper-trial timeline (from reach onset; 'locked' = top-1 correct from then until the event):")
    for motion in report.trials:
        print("  " + timeline(motion, intents).row())
    recordings = sorted(record_dir.glob("*.mcap"))
    print(f"\nrecorded to {recordings[-1]}")
    quiet = config.model_copy(update={"recording": config.recording.model_copy(update={"enabled": False})})
    async with Service(quiet) as fresh:
        result = await replay(recordings[-1], fresh.url, speed=0)
    comparison = result.compare()
    print(f"replayed into a fresh service in {result.wall_s:.2f} s: {comparison.describe()}")
    ok = comparison.identical and report.intents == quest.frames_sent and not report.errors
    return 0 if ok else 1
