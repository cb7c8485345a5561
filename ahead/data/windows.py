"""Sliding windows over episodes, labelled by phase and target (paper III-B.3).

Windows are built with the service's own resampler and head-centric transform, so the model trains on
exactly what it will see when serving, at whatever rate the episode was recorded. A window is
**PreGrasp** if it ends before the grasp, **PostGrasp** if it starts after it, and **CrossOver** if
it contains it. Episodes end at the release, so no window runs past it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, fields
from enum import IntEnum
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from tqdm import tqdm

from ahead.core.resampler import Resampler, Sample, Window
from ahead.core.transform import HeadCentric
from ahead.data.episode import Episode


class WindowPhase(IntEnum):
    PRE_GRASP = 0
    CROSS_OVER = 1
    POST_GRASP = 2


@dataclass
class WindowSet:
    """Model inputs and labels of W windows, as stacked arrays (float32 features, head-centric)."""

    hand: npt.NDArray[np.float32]  # (W, T, 21, 3)
    head: npt.NDArray[np.float32]  # (W, T, 6)
    objects: npt.NDArray[np.float32]  # (W, 10, 27)
    object_mask: npt.NDArray[np.bool_]  # (W, 10)
    slots: npt.NDArray[np.float32]  # (W, 10, 4)
    slot_mask: npt.NDArray[np.bool_]  # (W, 10)
    phase: npt.NDArray[np.int8]  # (W,) WindowPhase
    object_target: npt.NDArray[np.int64]  # (W,) index of the target object in the scene
    slot_target: npt.NDArray[np.int64]  # (W,) index of the target slot
    participant: npt.NDArray[np.str_]  # (W,)
    episode: npt.NDArray[np.int64]  # (W,) index of the episode in the list it was built from
    t_end: npt.NDArray[np.float64]  # (W,) headset time of the window's last frame
    time_to_grasp: npt.NDArray[np.float64]  # (W,) grasp time minus t_end (negative after the grasp)
    time_to_release: npt.NDArray[np.float64]  # (W,)
    dist_object: npt.NDArray[np.float32]  # (W,) palm to target object centroid at t_end, metres
    dist_slot: npt.NDArray[np.float32]  # (W,) palm to target slot centre at t_end, metres

    def __len__(self) -> int:
        return int(self.phase.shape[0])

    def select(self, mask: npt.NDArray[np.bool_] | npt.NDArray[np.intp]) -> WindowSet:
        return WindowSet(**{f.name: getattr(self, f.name)[mask] for f in fields(self)})

    def candidates(
        self, target: str
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.bool_], npt.NDArray[np.int64]]:
        """``(descriptors, mask, target index)`` of the ``"object"`` or ``"slot"`` candidates."""
        if target == "object":
            return self.objects, self.object_mask, self.object_target
        return self.slots, self.slot_mask, self.slot_target

    def arrays(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def save(self, path: Path) -> None:
        np.savez_compressed(path, **self.arrays())

    @classmethod
    def load(cls, path: Path) -> WindowSet:
        with np.load(path) as data:
            return cls(**{f.name: data[f.name] for f in fields(cls)})

    @classmethod
    def concat(cls, sets: Sequence[WindowSet]) -> WindowSet:
        offsets = np.cumsum([0] + [int(s.episode.max()) + 1 if len(s) else 0 for s in sets[:-1]])
        out: dict[str, Any] = {}
        for f in fields(cls):
            parts = [getattr(s, f.name) for s in sets]
            if f.name == "episode":
                parts = [p + o for p, o in zip(parts, offsets, strict=True)]
            out[f.name] = np.concatenate(parts)
        return cls(**out)


def episode_windows(
    episode: Episode,
    index: int = 0,
    *,
    frames: int = 30,
    seconds: float = 0.5,
    stride: int = 5,
    max_gap_s: float = 0.1,
) -> WindowSet:
    """Every ``stride``-th ready window of one episode, in time order."""
    resampler = Resampler(frames=frames, seconds=seconds, max_gap_s=max_gap_s)
    transform = HeadCentric()
    scene = episode.scene
    span = resampler.span
    rows: list[tuple[Any, ...]] = []
    first_ready: int | None = None
    obj_centre = scene.objects[episode.object_index].position
    slot_centre = scene.slots[episode.slot_index].centre
    for j in range(len(episode.times)):
        sample = Sample(
            t=float(episode.times[j]),
            joints=episode.joints[j],
            hand_tracked=bool(episode.tracked[j]),
            head_position=episode.head_position[j],
            head_rotation=episode.head_rotation[j],
        )
        out = resampler.push(sample)
        if not isinstance(out, Window):
            continue
        first_ready = j if first_ready is None else first_ready
        if (j - first_ready) % stride:
            continue
        f = transform(out, scene)
        t_end = out.t_end
        if t_end < episode.t_grasp:
            phase = WindowPhase.PRE_GRASP
        elif t_end - span > episode.t_grasp:
            phase = WindowPhase.POST_GRASP
        else:
            phase = WindowPhase.CROSS_OVER
        palm = episode.joints[j, 0]
        rows.append(
            (
                f.hand,
                f.head,
                f.objects,
                f.object_mask,
                f.slots,
                f.slot_mask,
                phase,
                t_end,
                float(np.linalg.norm(palm - obj_centre)),
                float(np.linalg.norm(palm - slot_centre)),
            )
        )
    return _stack(rows, episode, index, frames)


def make_windows(
    episodes: Iterable[Episode],
    *,
    frames: int = 30,
    seconds: float = 0.5,
    stride: int = 5,
    max_gap_s: float = 0.1,
    progress: bool = False,
) -> WindowSet:
    eps = list(episodes)
    sets = [
        episode_windows(ep, k, frames=frames, seconds=seconds, stride=stride, max_gap_s=max_gap_s)
        for k, ep in enumerate(tqdm(eps, desc="windows", unit="episode", disable=not progress))
    ]
    if not sets:
        raise ValueError("no episodes to make windows from")
    out = {f.name: np.concatenate([getattr(s, f.name) for s in sets]) for f in fields(WindowSet)}
    return WindowSet(**out)


def _stack(rows: list[tuple[Any, ...]], episode: Episode, index: int, frames: int) -> WindowSet:
    w = len(rows)
    if not w:
        from ahead.core.scene import MAX_ENTITIES, OBJECT_DIM, SLOT_DIM

        z = np.zeros
        return WindowSet(
            z((0, frames, 21, 3), np.float32),
            z((0, frames, 6), np.float32),
            z((0, MAX_ENTITIES, OBJECT_DIM), np.float32),
            z((0, MAX_ENTITIES), bool),
            z((0, MAX_ENTITIES, SLOT_DIM), np.float32),
            z((0, MAX_ENTITIES), bool),
            z(0, np.int8),
            z(0, np.int64),
            z(0, np.int64),
            np.array([], dtype="<U32"),
            z(0, np.int64),
            z(0),
            z(0),
            z(0),
            z(0, np.float32),
            z(0, np.float32),
        )
    cols = list(zip(*rows, strict=True))
    t_end = np.array(cols[7], dtype=np.float64)
    return WindowSet(
        hand=np.stack(cols[0]),
        head=np.stack(cols[1]),
        objects=np.stack(cols[2]),
        object_mask=np.stack(cols[3]),
        slots=np.stack(cols[4]),
        slot_mask=np.stack(cols[5]),
        phase=np.array(cols[6], dtype=np.int8),
        object_target=np.full(w, episode.object_index, dtype=np.int64),
        slot_target=np.full(w, episode.slot_index, dtype=np.int64),
        participant=np.full(w, episode.participant, dtype="<U32"),
        episode=np.full(w, index, dtype=np.int64),
        t_end=t_end,
        time_to_grasp=episode.t_grasp - t_end,
        time_to_release=episode.t_release - t_end,
        dist_object=np.array(cols[8], dtype=np.float32),
        dist_slot=np.array(cols[9], dtype=np.float32),
    )
