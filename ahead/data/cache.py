"""Windows of a dataset, cut once and cached next to it.

Reading a paper-sized dataset and cutting its windows takes about a minute; training and evaluation
run many times over the same windows. The cache is an uncompressed ``.npz`` (it loads in seconds) in
``DIR/cache/``, named by the window settings and keyed by a hash of the manifest, so regenerating the
dataset or changing the settings makes a fresh one.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from ahead.data.dataset import MANIFEST, DatasetError, load_episodes
from ahead.data.windows import WindowSet, make_windows


def cached_windows(
    dataset: Path,
    *,
    frames: int = 30,
    seconds: float = 0.5,
    stride: int = 1,
    max_gap_s: float = 0.1,
    progress: bool = True,
) -> WindowSet:
    """Every ``stride``-th window of every episode in ``dataset``, from the cache when it is current."""
    dataset = Path(dataset)
    manifest = dataset / MANIFEST
    if not manifest.exists():
        # A folder of recordings has no manifest to key a cache on: cut the windows every time.
        return make_windows(
            load_episodes(dataset, progress=progress),
            frames=frames,
            seconds=seconds,
            stride=stride,
            max_gap_s=max_gap_s,
            progress=progress,
        )
    key = hashlib.sha256(manifest.read_bytes()).hexdigest()[:16]
    path = dataset / "cache" / f"windows-T{frames}-{seconds:g}s-gap{max_gap_s:g}-stride{stride}-{key}.npz"
    if path.exists():
        return WindowSet.load(path)
    episodes = load_episodes(dataset, progress=progress)
    if not episodes:
        raise DatasetError(f"{dataset} holds no episodes")
    windows = make_windows(
        episodes, frames=frames, seconds=seconds, stride=stride, max_gap_s=max_gap_s, progress=progress
    )
    path.parent.mkdir(exist_ok=True)
    # One temporary file per writer: two trainings started side by side (`make weights`) both build
    # the cache, and the second must not rename the first one's file away under it.
    tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp.npz")
    np.savez(tmp, **windows.arrays())
    tmp.replace(path)  # a crash mid-write never leaves a truncated cache behind
    (path.parent / "README.json").write_text(
        json.dumps({"note": "derived from dataset.json; safe to delete", "latest": path.name}, indent=1)
    )
    return windows
