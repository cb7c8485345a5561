"""Datasets on disk: a folder of episode files with a ``dataset.json`` manifest.

::

    DIR/dataset.json                 what is inside and how it was made
    DIR/episodes/p1/s000_t0.mcap     one episode per file (see ahead.data.episode)

``load_episodes`` reads such a folder, any folder of recordings (live sessions are split at their
releases), or a single recording.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from ahead import __version__
from ahead.data.episode import Episode, TrialInfo, read_episodes, write_episode
from ahead.errors import AheadError

MANIFEST = "dataset.json"
FORMAT = "ahead-dataset"
FORMAT_VERSION = 1


class DatasetError(AheadError, ValueError):
    """A dataset folder is missing, empty or inconsistent."""


def load_episodes(path: Path, *, progress: bool = False) -> list[Episode]:
    path = Path(path)
    if not path.exists():
        raise DatasetError(f"{path} does not exist; generate one with `ahead dataset generate --out {path}`")
    if path.is_file():
        return read_episodes(path)
    manifest = path / MANIFEST
    if manifest.exists():
        entries = json.loads(manifest.read_text())["episodes"]
        files = [path / e["file"] for e in entries]
    else:
        files = sorted(path.rglob("*.mcap"))
    if not files:
        raise DatasetError(f"{path} holds no episodes (.mcap files)")
    episodes: list[Episode] = []
    for f in tqdm(files, desc=f"load {path.name}", unit="file", disable=not progress):
        episodes.extend(read_episodes(f))
    return episodes


@dataclass(frozen=True)
class _Job:
    out: Path
    participant: str
    scene_index: int
    scene_seed: int
    trials: int
    trial_seed: int
    rate_hz: float
    mix: str = "paper"
    overrides: tuple[tuple[str, Any], ...] = ()


def generate_dataset(
    out: Path,
    *,
    participants: Sequence[str],
    scenes: int,
    trials: int,
    seed: int = 0,
    rate_hz: float = 60.0,
    workers: int | None = None,
    progress: bool = True,
    mix: str = "paper",
    overrides: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Synthetic operators x generated scenes x cued trials, written as episodes plus a manifest.

    ``mix="paper"``: every participant sees the same ``scenes`` scenes (scene k is drawn from ``seed``
    and k) at ``rate_hz`` with the paper's layout. ``mix="broad"``: every (participant, scene) draws its
    own conditions (:func:`ahead.synth.conditions.draw_conditions`: rate, rigid hand, drop bursts,
    layout) and its own scene. ``overrides`` fixes some of the conditions (e.g. ``{"layout": "box"}``).
    The cued object and slot of each trial are drawn without replacement within a scene, per participant.
    """
    from ahead.synth.conditions import Conditions
    from ahead.synth.participants import participant as get_participant

    out = Path(out)
    if (out / MANIFEST).exists():
        raise DatasetError(f"{out} already holds a dataset; choose another --out or delete it")
    if mix not in ("paper", "broad"):
        raise DatasetError(f"mix must be 'paper' or 'broad', got {mix!r}")
    fixed = dict(overrides or {})
    try:  # fail early on a bad override
        Conditions(**{"rate_hz": rate_hz, **fixed})
    except (TypeError, ValueError) as exc:
        raise DatasetError(f"conditions: {exc}") from None
    people = {name: get_participant(name) for name in participants}  # fail early on a bad name
    jobs = [
        _Job(
            out,
            name,
            k,
            scene_seed(seed, k) if mix == "paper" else _seed(seed, "scene", name, k),
            trials,
            _seed(seed, name, k),
            rate_hz,
            mix,
            tuple(sorted(fixed.items())),
        )
        for name in people
        for k in range(scenes)
    ]
    workers = workers or min(len(jobs), os.cpu_count() or 1)
    entries: list[dict[str, Any]] = []
    bar = tqdm(total=len(jobs) * trials, desc="episodes", unit="trial", disable=not progress)
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            for rows in pool.map(_run_job, jobs, chunksize=4):
                entries.extend(rows)
                bar.update(len(rows))
    else:
        for job in jobs:
            rows = _run_job(job)
            entries.extend(rows)
            bar.update(len(rows))
    bar.close()
    about = {
        "source": "synthetic",
        "seed": seed,
        "rate_hz": rate_hz,
        "mix": mix,
        "overrides": fixed,
        "scenes": scenes,
        "trials_per_scene": trials,
        "participants": {name: vars(p) for name, p in people.items()},
    }
    return write_manifest(out, about, entries)


def episode_path(participant: str, scene_index: int, trial_index: int) -> Path:
    """Where an episode goes inside a dataset folder."""
    return Path("episodes") / participant / f"s{scene_index:03d}_t{trial_index}.mcap"


def episode_entry(
    rel: Path, info: TrialInfo, frames: int, t_release: float, conditions: dict[str, Any] | None = None
) -> dict[str, Any]:
    """The manifest row of one episode."""
    extra = {} if conditions is None else {"conditions": conditions}
    return {
        **extra,
        "file": str(rel),
        "participant": info.participant,
        "scene": info.scene_index,
        "trial": info.trial_index,
        "object_id": info.object_id,
        "slot_id": info.slot_id,
        "frames": frames,
        "duration_s": round(t_release - info.t_start, 3),
    }


def write_manifest(out: Path, about: dict[str, Any], entries: list[dict[str, Any]]) -> dict[str, Any]:
    """Write ``dataset.json`` atomically (a crash mid-write leaves the previous one)."""
    manifest = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "generator": f"ahead {__version__}",
        **about,
        "episodes": sorted(entries, key=lambda e: (e["participant"], e["scene"], e["trial"])),
    }
    out.mkdir(parents=True, exist_ok=True)
    tmp = out / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(manifest, indent=1) + "\n")
    tmp.replace(out / MANIFEST)
    return manifest


def scene_seed(seed: int, index: int) -> int:
    """The seed of scene ``index`` of a dataset: the same scenes for every participant and source."""
    return _seed(seed, "scene", index)


def _seed(seed: int, *keys: object) -> int:
    """A stable seed from the dataset seed and a key (Python's hash() changes between processes)."""
    import hashlib

    digest = hashlib.sha256(repr((seed, *keys)).encode()).digest()
    return int.from_bytes(digest[:8], "little")


def _run_job(job: _Job) -> list[dict[str, Any]]:
    from dataclasses import replace

    from ahead.synth.conditions import Conditions, draw_conditions, family_conditions, make_scene
    from ahead.synth.operator import SyntheticOperator
    from ahead.synth.participants import family_of
    from ahead.synth.participants import participant as get_participant

    scene_rng = np.random.default_rng(job.scene_seed)
    family = family_of(job.participant)
    if family is not None:  # a held-out family brings its own session; the flags' overrides still win
        base = draw_conditions(scene_rng) if job.mix == "broad" else Conditions(rate_hz=job.rate_hz)
        drawn = family_conditions(family, np.random.default_rng([job.trial_seed, 0xFA3C0]), base)
        conditions = replace(drawn, **dict(job.overrides))
    elif job.mix == "broad":
        conditions = replace(draw_conditions(scene_rng), **dict(job.overrides))
    else:
        conditions = Conditions(rate_hz=job.rate_hz, **dict(job.overrides))
    scene = make_scene(scene_rng, conditions.layout)
    rng = np.random.default_rng(job.trial_seed)
    operator = SyntheticOperator(
        get_participant(job.participant),
        rate_hz=conditions.rate_hz,
        seed=job.trial_seed,
        rigid_hand=conditions.rigid_hand,
        drop_bursts_per_s=conditions.drop_bursts_per_s,
    )
    n = min(job.trials, len(scene.objects), len(scene.slots))
    objects = rng.choice(len(scene.objects), size=n, replace=False)
    slots = rng.choice(len(scene.slots), size=n, replace=False)
    rows = []
    t0 = 10.0 + 1000.0 * job.scene_index  # each scene on its own stretch of the headset clock
    for k, (oi, si) in enumerate(zip(objects, slots, strict=True)):
        obj, slot = scene.object_ids[int(oi)], scene.slot_ids[int(si)]
        motion = operator.trial(scene, obj, slot, t0=t0)
        info = TrialInfo(
            participant=job.participant,
            scene_index=job.scene_index,
            trial_index=k,
            object_id=obj,
            slot_id=slot,
            t_start=motion.t_start,
            source="synthetic",
        )
        rel = episode_path(job.participant, job.scene_index, k)
        write_episode(job.out / rel, info, scene, motion.messages())
        rows.append(
            episode_entry(rel, info, len(motion.times), float(motion.t_release), conditions.to_dict())
        )
        t0 = float(motion.t_release) + 5.0
    return rows
