"""Data-parallel training: two gloo ranks on 127.0.0.1 take the update one process takes."""

from __future__ import annotations

import socket
from pathlib import Path

import numpy as np
import pytest
import torch
import torch.multiprocessing as mp

from ahead.core.scene import MAX_ENTITIES, OBJECT_DIM, SLOT_DIM
from ahead.data.windows import WindowPhase, WindowSet
from ahead.model.distributed import Dist, launch
from ahead.model.net import ModelArgs
from ahead.model.train import TrainConfig, train

FRAMES = 6


def synthetic_windows(n: int = 96, seed: int = 0) -> WindowSet:
    """``n`` random windows in 8 episodes of 2 participants, both phases."""
    rng = np.random.default_rng(seed)
    count = rng.integers(3, MAX_ENTITIES + 1, size=n)
    mask = np.arange(MAX_ENTITIES) < count[:, None]
    episode = np.repeat(np.arange(8), n // 8)
    return WindowSet(
        hand=rng.normal(0, 0.1, (n, FRAMES, 21, 3)).astype(np.float32),
        head=rng.normal(0, 0.5, (n, FRAMES, 6)).astype(np.float32),
        objects=rng.normal(0, 0.3, (n, MAX_ENTITIES, OBJECT_DIM)).astype(np.float32),
        object_mask=mask,
        slots=rng.normal(0, 0.3, (n, MAX_ENTITIES, SLOT_DIM)).astype(np.float32),
        slot_mask=mask,
        phase=np.where(np.arange(n) % 3 == 0, WindowPhase.POST_GRASP, WindowPhase.PRE_GRASP).astype(np.int8),
        object_target=rng.integers(0, count),
        slot_target=rng.integers(0, count),
        participant=np.where(episode < 4, "p1", "p2"),
        episode=episode,
        t_end=np.arange(n, dtype=np.float64),
        time_to_grasp=np.zeros(n),
        time_to_release=np.zeros(n),
        dist_object=np.zeros(n, dtype=np.float32),
        dist_slot=np.zeros(n, dtype=np.float32),
    )


def _config(kind: str) -> TrainConfig:
    # dropout 0: the ranks' dropout masks cannot match one process's; augmentation stays on (every
    # rank draws the whole batch's). batch 40 over 2 ranks: 20 each, in micro-batches of 8.
    target = None if kind == "unified" else "object"
    model = ModelArgs(kind=kind, target=target, dim=16, heads=2, hidden=16, dropout=0.0, frames=FRAMES)
    return TrainConfig(
        model=model,
        batch_size=40,
        micro_batch=8,
        epoch_stride=1,
        max_steps=1,
        bf16=False,
        threads=1,
        calibrate=False,  # rank 0 alone calibrates the model it writes: compare the raw update
    )


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _rank(rank: int, world: int, port: int, windows: WindowSet, out: str) -> None:
    import os

    os.environ.update(
        WORLD_SIZE=str(world),
        RANK=str(rank),
        LOCAL_RANK=str(rank),
        MASTER_ADDR="127.0.0.1",
        MASTER_PORT=str(port),
    )
    with launch("cpu") as dist:
        assert dist == Dist(rank=rank, world=world, local_rank=rank)
        for kind in ("decoupled", "unified"):
            result = train(_config(kind), windows, progress=False, log=lambda s: None, dist=dist)
            grads = {n: p.grad for n, p in result.net.named_parameters()}
            torch.save({"state": result.net.state_dict(), "grads": grads}, Path(out) / f"{kind}-{rank}.pt")


def test_two_ranks_take_the_one_process_step(tmp_path: Path) -> None:
    windows = synthetic_windows()
    mp.spawn(_rank, args=(2, _free_port(), windows, str(tmp_path)), nprocs=2, join=True)
    for kind in ("decoupled", "unified"):
        one = train(_config(kind), windows, progress=False, log=lambda s: None)
        assert one.stopped == "steps" and one.windows_seen == 40
        state = one.net.state_dict()
        grads = {n: p.grad for n, p in one.net.named_parameters()}
        for rank in (0, 1):
            ranked = torch.load(tmp_path / f"{kind}-{rank}.pt", weights_only=True)
            for name, g in grads.items():
                # the all-reduced gradient of the rank's half batch is the whole batch's gradient
                assert g is not None, name
                torch.testing.assert_close(ranked["grads"][name], g, rtol=1e-4, atol=1e-6, msg=name)
            for name, w in state.items():
                torch.testing.assert_close(ranked["state"][name], w, rtol=1e-5, atol=1e-6, msg=name)


def test_a_batch_is_split_into_disjoint_shards() -> None:
    for n in (0, 1, 5, 40, 41):
        for world in (1, 2, 3):
            parts = [Dist(rank=r, world=world).shard(n) for r in range(world)]
            assert [i for p in parts for i in range(n)[p]] == list(range(n))
            assert max(p.stop - p.start for p in parts) - min(p.stop - p.start for p in parts) <= 1


def test_torchrun_variables_are_checked(monkeypatch: pytest.MonkeyPatch) -> None:
    from ahead.errors import ConfigError

    monkeypatch.setenv("WORLD_SIZE", "2")
    monkeypatch.delenv("RANK", raising=False)
    with pytest.raises(ConfigError, match="RANK is not"), launch("cpu"):
        pass
    monkeypatch.setenv("WORLD_SIZE", "1")
    with launch("cpu") as dist:
        assert not dist.parallel and dist.main
