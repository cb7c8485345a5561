"""Episodes: read and write one pick-and-place trial in the recording format of live sessions.

An episode file is an MCAP recording with the topics a live session has (``/scene``, ``/frame``,
``/event``, ``/select``) plus one ``/trial`` message that names the participant and the cued targets.
``episodes_from_recording`` also splits a plain session recording (no ``/trial`` messages) into
episodes at its release events, so a headset session recorded by ``ahead serve`` is data too.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from ahead.core.geometry import FloatArray
from ahead.core.hand import PALM
from ahead.core.scene import Scene
from ahead.errors import RecordingError
from ahead.protocol.convert import scene_from_msg, scene_to_msg
from ahead.protocol.messages import Event, Frame, SceneMsg, Select
from ahead.recording import Recorder, read_messages

BoolArray = npt.NDArray[np.bool_]
log = logging.getLogger(__name__)


class TrialInfo(BaseModel):
    """The ``/trial`` record of an episode: who did it and what they were cued to do."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    type: Literal["trial"] = "trial"
    participant: str = Field(description="participant id, the unit of leave-one-subject-out splits")
    scene_index: int = Field(ge=0, description="index of the scene within the dataset")
    trial_index: int = Field(ge=0, description="index of the trial within its scene")
    object_id: str
    slot_id: str
    t_start: float = Field(description="headset time of the start signal")
    source: Literal["synthetic", "collect", "session"]
    interface: Literal["natural", "ui", "dwell"] = "natural"


@dataclass
class Episode:
    """One trial as arrays, in the headset world frame, with its scene and targets."""

    info: TrialInfo
    scene: Scene
    times: FloatArray  # (n,)
    joints: FloatArray  # (n, 26, 3)
    tracked: BoolArray  # (n,)
    head_position: FloatArray  # (n, 3)
    head_rotation: FloatArray  # (n, 4)
    t_grasp: float
    t_release: float
    path: Path | None = None

    @property
    def participant(self) -> str:
        return self.info.participant

    @property
    def object_index(self) -> int:
        return self.scene.object_ids.index(self.info.object_id)

    @property
    def slot_index(self) -> int:
        return self.scene.slot_ids.index(self.info.slot_id)

    @property
    def duration(self) -> float:
        return float(self.t_release - self.info.t_start)

    @property
    def palm(self) -> FloatArray:
        return self.joints[:, PALM]


def write_episode(
    path: Path,
    info: TrialInfo,
    scene: Scene,
    messages: Sequence[Frame | Event | Select],
    metadata: dict[str, str] | None = None,
) -> None:
    """Write one episode; ``messages`` in time order, as the headset would send them."""
    meta = {"participant": info.participant, **(metadata or {})}
    with Recorder(path, metadata=meta, overwrite=True, compress=True) as rec:
        rec.write("/scene", scene_to_msg(scene))
        rec.write("/trial", info, publish_time_ns=_ns(info.t_start))
        for m in messages:
            topic = "/frame" if isinstance(m, Frame) else "/event" if isinstance(m, Event) else "/select"
            rec.write(topic, m, publish_time_ns=_ns(m.t))


def read_episodes(path: Path) -> list[Episode]:
    """Every episode in one file: an episode file, or a session recording split at its releases."""
    scene: Scene | None = None
    trials: list[TrialInfo] = []
    frames: list[dict[str, Any]] = []
    events: list[dict[str, Any]] = []
    for rec in read_messages(path, topics={"/scene", "/trial", "/frame", "/event"}):
        if rec.topic == "/scene" and scene is None:
            scene = scene_from_msg(SceneMsg.model_validate(rec.data))
        elif rec.topic == "/trial":
            trials.append(TrialInfo.model_validate(rec.data))
        elif rec.topic == "/frame":
            frames.append(rec.data)
        else:
            events.append(rec.data)
    if scene is None:
        raise RecordingError(f"{path} has no /scene message; it is not an AHEAD recording")
    if not frames:
        return []
    times, joints, tracked, head_position, head_rotation = _frame_arrays(frames)
    out = []
    for info, (lo, hi), (t_grasp, t_release) in _segments(path, trials, times, events):
        cut = slice(lo, hi)
        out.append(
            Episode(
                info,
                scene,
                times[cut],
                joints[cut],
                tracked[cut],
                head_position[cut],
                head_rotation[cut],
                t_grasp=t_grasp,
                t_release=t_release,
                path=path,
            )
        )
    return out


def _ns(t: float) -> int:
    return max(0, round(t * 1e9))


def _frame_arrays(
    frames: list[dict[str, Any]],
) -> tuple[FloatArray, FloatArray, BoolArray, FloatArray, FloatArray]:
    times = np.array([f["t"] for f in frames], dtype=np.float64)
    joints = np.array([f["joints"] for f in frames], dtype=np.float64)
    tracked = np.array(
        [f.get("tracked", True) and all(f.get("joint_tracked") or [True]) for f in frames], dtype=bool
    )
    head_position = np.array([f["head"]["position"] for f in frames], dtype=np.float64)
    head_rotation = np.array([f["head"]["rotation"] for f in frames], dtype=np.float64)
    return times, joints, tracked, head_position, head_rotation


def _segments(
    path: Path, trials: list[TrialInfo], times: FloatArray, events: list[dict[str, Any]]
) -> Iterator[tuple[TrialInfo, tuple[int, int], tuple[float, float]]]:
    """(trial, frame range, (grasp time, release time)) for each complete trial in the file."""
    grasps = [e for e in events if e["kind"] == "grasp"]
    releases = [e for e in events if e["kind"] == "release"]
    if trials:
        bounds = [t.t_start for t in trials] + [np.inf]
        for k, info in enumerate(trials):
            grasp = next((e for e in grasps if bounds[k] <= e["t"] < bounds[k + 1]), None)
            release = next((e for e in releases if bounds[k] <= e["t"] < bounds[k + 1]), None)
            if grasp is None or release is None:
                continue  # an interrupted trial (redo, a dropped session): not an episode
            lo = int(np.searchsorted(times, info.t_start, side="left"))
            hi = int(np.searchsorted(times, release["t"], side="right"))
            yield info, (lo, hi), (float(grasp["t"]), float(release["t"]))
        return
    # A session recording: each release ends a trial that began after the previous one.
    start = float(times[0])
    participant = path.stem
    for k, release in enumerate(releases):
        grasp = next((g for g in reversed(grasps) if start <= g["t"] <= release["t"]), None)
        if grasp is None:
            start = release["t"]
            continue
        entries = [e for e in events if e["kind"] == "slot_entry" and grasp["t"] <= e["t"] <= release["t"]]
        if not entries:
            log.warning(
                "%s: release at t=%.3f has no slot_entry before it; trial skipped", path, release["t"]
            )
            start = release["t"]
            continue
        lo = int(np.searchsorted(times, start, side="right" if k else "left"))
        hi = int(np.searchsorted(times, release["t"], side="right"))
        slot = entries[-1]["slot_id"]
        info = TrialInfo(
            participant=participant,
            scene_index=0,
            trial_index=k,
            object_id=grasp["object_id"],
            slot_id=slot,
            t_start=start,
            source="session",
        )
        yield info, (lo, hi), (float(grasp["t"]), float(release["t"]))
        start = release["t"]
