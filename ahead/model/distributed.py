"""Where training runs: the device, and the ranks of a ``torchrun`` launch (data-parallel).

``torchrun --nproc-per-node N -m ahead train ...`` (or ``torchrun --no-python ... ahead train ...``)
starts N copies of the command with ``WORLD_SIZE``, ``RANK``, ``LOCAL_RANK``, ``MASTER_ADDR`` and
``MASTER_PORT`` set; :func:`launch` reads them and joins the process group: NCCL when the ranks train
on CUDA GPUs (one per ``LOCAL_RANK``), gloo on CPU. Without those variables training is one process.

Every rank builds the same global batch (the same shuffled order and augmentation, from generators
seeded alike) and trains on its own slice of it; DistributedDataParallel averages the gradients, so N
ranks take the update one process takes on the whole batch. Only rank 0 writes files and logs.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Literal

import torch
import torch.distributed as td

from ahead.errors import ConfigError

Device = Literal["auto", "cpu", "cuda"]
TORCHRUN_VARS = ("WORLD_SIZE", "RANK", "LOCAL_RANK", "MASTER_ADDR", "MASTER_PORT")


@dataclass(frozen=True)
class Dist:
    """This process's place in a run: rank ``rank`` of ``world`` on ``device``."""

    rank: int = 0
    world: int = 1
    local_rank: int = 0
    device: torch.device = field(default_factory=lambda: torch.device("cpu"))

    @property
    def main(self) -> bool:
        """Whether this process writes checkpoints, logs and progress bars."""
        return self.rank == 0

    @property
    def parallel(self) -> bool:
        return self.world > 1

    def shard(self, n: int) -> slice:
        """This rank's contiguous part of ``n`` rows (the parts of all ranks tile ``range(n)``)."""
        base, extra = divmod(n, self.world)
        start = self.rank * base + min(self.rank, extra)
        return slice(start, start + base + (1 if self.rank < extra else 0))

    def sum(self, *values: float) -> list[float]:
        """``values`` summed over the ranks (as they are when training in one process)."""
        if not self.parallel:
            return list(values)
        t = torch.tensor(values, dtype=torch.float64, device=self._collective_device)
        td.all_reduce(t, op=td.ReduceOp.SUM)
        return t.tolist()

    def max(self, value: float) -> float:
        """The largest ``value`` over the ranks: one clock for decisions every rank must share."""
        if not self.parallel:
            return value
        t = torch.tensor([value], dtype=torch.float64, device=self._collective_device)
        td.all_reduce(t, op=td.ReduceOp.MAX)
        return float(t.item())

    @property
    def _collective_device(self) -> torch.device:
        return self.device if self.device.type == "cuda" else torch.device("cpu")


def resolve_device(device: Device, local_rank: int = 0) -> torch.device:
    """``auto`` is CUDA where a GPU exists, else CPU; ranks of one machine take GPU ``LOCAL_RANK``."""
    if device == "cpu" or (device == "auto" and not torch.cuda.is_available()):
        return torch.device("cpu")
    if not torch.cuda.is_available():
        raise ConfigError("device: cuda was asked for but torch sees no CUDA GPU; use --set device=auto")
    count = torch.cuda.device_count()
    if local_rank >= count:
        raise ConfigError(
            f"LOCAL_RANK {local_rank} has no GPU (this machine has {count}): "
            f"start at most {count} processes per node (torchrun --nproc-per-node {count})"
        )
    return torch.device("cuda", local_rank)


def single(device: Device = "auto") -> Dist:
    """One process on ``device``."""
    return Dist(device=resolve_device(device))


def _env_int(name: str) -> int:
    value = os.environ.get(name)
    if value is None:
        raise ConfigError(
            f"WORLD_SIZE is set but {name} is not: start data-parallel training with torchrun, "
            f"which sets {', '.join(TORCHRUN_VARS)}"
        )
    try:
        return int(value)
    except ValueError:
        raise ConfigError(f"environment variable {name}={value!r} is not an integer") from None


@contextmanager
def launch(device: Device = "auto") -> Iterator[Dist]:
    """The :class:`Dist` of this process: a torchrun rank (joining, and at the end leaving, the
    process group) when ``WORLD_SIZE`` > 1 is set, else one process."""
    world = int(os.environ.get("WORLD_SIZE", "1") or "1")
    if world <= 1:
        yield single(device)
        return
    rank, local_rank = _env_int("RANK"), _env_int("LOCAL_RANK")
    for name in ("MASTER_ADDR", "MASTER_PORT"):
        if name not in os.environ:
            raise ConfigError(f"WORLD_SIZE={world} but {name} is not set: start the ranks with torchrun")
    where = resolve_device(device, local_rank)
    if where.type == "cuda":
        torch.cuda.set_device(where)
    owned = not td.is_initialized()
    if owned:
        td.init_process_group(
            backend="nccl" if where.type == "cuda" else "gloo",
            init_method="env://",
            world_size=world,
            rank=rank,
        )
    try:
        yield Dist(rank=rank, world=world, local_rank=local_rank, device=where)
    finally:
        if owned:
            td.destroy_process_group()


@contextmanager
def main_first(dist: Dist) -> Iterator[None]:
    """Rank 0 runs the block before the others do (it writes a cache they then read)."""
    if dist.parallel and not dist.main:
        _barrier(dist)
    yield
    if dist.parallel and dist.main:
        _barrier(dist)


def _barrier(dist: Dist) -> None:
    td.barrier(device_ids=[dist.local_rank] if dist.device.type == "cuda" else None)
