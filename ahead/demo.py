"""`ahead demo`: the service, a scripted operator over a real WebSocket on 127.0.0.1, and a replay.

1. Start the service (the configured intent plugin; no robot plugin exists yet).
2. A scripted operator connects like a headset and performs pick-and-place trials in real time
   (or ``--speed`` faster); every intent that comes back is kept, and the session is recorded.
3. The recording is replayed into a fresh service, and the replayed intents are compared with the
   recorded ones.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ahead.client import HeadsetClient
from ahead.config import AheadConfig
from ahead.core.hand import PALM
from ahead.protocol.messages import Event, Frame
from ahead.replay import replay
from ahead.scene_io import load_scene
from ahead.server import Service
from ahead.synth.scripted import scripted_trials

START_RADIUS_M = 0.1  # reach onset: the palm leaves a 0.1 m sphere around its start (paper IV-B)


@dataclass
class TrialTimeline:
    object_id: str
    slot_id: str
    onset: float  # headset time the palm left its start sphere
    grasp: float
    release: float
    object_correct: float | None  # first time from which top-1 stayed on the object until the grasp
    slot_correct: float | None  # same for the slot until the release

    def row(self) -> str:
        def lead(correct: float | None, event: float) -> str:
            return (
                "   never"
                if correct is None
                else f"{correct - self.onset:7.2f}s ({event - correct:4.2f}s early)"
            )

        return (
            f"{self.object_id:>10} -> {self.slot_id:<7} onset 0.00s"
            f"  object locked {lead(self.object_correct, self.grasp)}"
            f"  grasp {self.grasp - self.onset:5.2f}s  slot locked {lead(self.slot_correct, self.release)}"
            f"  release {self.release - self.onset:5.2f}s"
        )


def timelines(
    messages: list[Frame | Event], intents: list[dict[str, Any]], trials: list[tuple[str, str]]
) -> list[TrialTimeline]:
    by_t = {round(i["t"], 6): i for i in intents}
    out = []
    frames = [m for m in messages if isinstance(m, Frame)]
    events = [m for m in messages if isinstance(m, Event)]
    grasps = [e for e in events if e.kind == "grasp"]
    releases = [e for e in events if e.kind == "release"]
    prev_release = -np.inf
    for (obj, slot), g, r in zip(trials, grasps, releases, strict=True):
        trial_frames = [f for f in frames if prev_release < f.t <= r.t]
        palm = np.array([f.joints[PALM] for f in trial_frames])
        times = np.array([f.t for f in trial_frames])
        speed = np.r_[0.0, np.linalg.norm(np.diff(palm, axis=0), axis=1) / np.diff(times)]
        # The reach starts from the last moment of rest away from where the grasp happens.
        at_grasp = palm[np.searchsorted(times, g.t)]
        far = np.linalg.norm(palm - at_grasp, axis=1) > START_RADIUS_M
        rest = int(np.flatnonzero((speed < 0.02) & (times < g.t) & far)[-1])
        away = np.flatnonzero(np.linalg.norm(palm - palm[rest], axis=1) > START_RADIUS_M)
        onset = float(times[away[away > rest][0]])
        out.append(
            TrialTimeline(
                obj,
                slot,
                onset,
                g.t,
                r.t,
                _locked(trial_frames, by_t, obj, onset, g.t),
                _locked(trial_frames, by_t, slot, g.t, r.t),
            )
        )
        prev_release = r.t
    return out


def _locked(
    frames: list[Frame], by_t: dict[float, dict[str, Any]], target: str, t0: float, t1: float
) -> float | None:
    locked: float | None = None
    for f in frames:
        if not t0 <= f.t <= t1:
            continue
        intent = by_t.get(round(f.t, 6))
        if intent is not None and intent["top1"] == target:
            locked = f.t if locked is None else locked
        else:
            locked = None
    return locked


async def run_demo(
    config: AheadConfig, *, trials: int = 3, speed: float = 1.0, out: Path | None = None
) -> int:
    if config.scene is None:
        raise SystemExit("the demo needs a scene: set `scene:` in the config or pass --scene")
    scene = load_scene(config.scene)
    pairs = list(zip(scene.object_ids, scene.slot_ids, strict=False))[:trials]
    record_dir = out or Path(tempfile.mkdtemp(prefix="ahead-demo-"))
    config = config.model_copy(
        update={
            "server": config.server.model_copy(update={"port": 0}),
            "recording": config.recording.model_copy(update={"enabled": True, "dir": record_dir}),
        }
    )
    messages = list(scripted_trials(scene, pairs))
    n_frames = sum(isinstance(m, Frame) for m in messages)
    print(
        f"AHEAD demo: intent plugin '{config.intent['type']}', robot: none (no robot plugin is built yet, "
        "so this demo predicts intent only)"
    )
    print(
        f"scene {config.scene}: {len(scene.objects)} objects, {len(scene.slots)} slots; "
        f"scripted operator, {len(pairs)} trials, {n_frames} frames at 60 Hz, speed x{speed:g}"
    )
    async with Service(config) as service:
        print(f"service listening on {service.url}")
        async with HeadsetClient(service.url, client="ahead-demo scripted operator") as client:
            await client.stream(((m.t, m) for m in messages), speed)
            await client.wait_for_intents(n_frames)
        intents = client.received.intents
        lat = np.array(service.latencies_ns) / 1e3
    print(
        f"\n{len(intents)} intents for {n_frames} frames; frame-to-intent latency in the service "
        f"p50 {np.percentile(lat, 50):.0f} us, p99 {np.percentile(lat, 99):.0f} us"
    )
    print("\nper-trial timeline (times from reach onset; 'locked' = top-1 correct from then on):")
    for tl in timelines(messages, intents, pairs):
        print("  " + tl.row())
    recordings = sorted(record_dir.glob("*.mcap"))
    print(f"\nrecorded to {recordings[-1]}")
    async with Service(
        config.model_copy(update={"recording": config.recording.model_copy(update={"enabled": False})})
    ) as fresh:
        result = await replay(recordings[-1], fresh.url, speed=0)
    comparison = result.compare()
    print(f"replayed into a fresh service in {result.wall_s:.2f} s: {comparison.describe()}")
    return 0 if comparison.identical and len(intents) == n_frames else 1
