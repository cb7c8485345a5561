"""Resume files: what a training run needs to go on where it stopped, in this sitting or a later one.

``ahead train --out runs/m.pt`` keeps ``runs/m.resume.pt`` (:func:`resume_path`) up to date: rewritten
atomically every ``checkpoint_minutes`` of training, at the end of every epoch and when the run stops,
so a run killed at any moment loses at most those minutes. ``ahead train --resume runs/m.resume.pt``
continues it: the model and optimizer, the step, the epoch and the position inside it (its shuffled
order), the random states (torch, the batch generator, numpy), the best weights with their metrics and
the patience counter, the history, and the training seconds of every sitting, which ``max_minutes`` and
the time-based learning-rate schedule count. The file stays when the run ends, so a finished run can be
extended (``--set epochs=...`` or ``--set max_minutes=...``); ``--out`` is the finished model either way.

A resume file is the state of one run on one dataset: resuming checks that every setting that shapes
the run is the same (:data:`CHANGEABLE` lists those that may differ between sittings) and that the
windows are the same ones.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import torch
from torch import Tensor

from ahead.data.windows import WindowSet
from ahead.model.checkpoint import FORMAT, RESUME_FORMAT, CheckpointError, atomic_save, read_payload

if TYPE_CHECKING:
    from ahead.model.trainconfig import TrainConfig

VERSION = 1
CHANGEABLE = frozenset(
    {
        "epochs",
        "max_minutes",
        "max_steps",
        "patience",
        "checkpoint_minutes",
        "threads",
        "micro_batch",
        "device",
        "bf16",
        "calibrate",  # runs after the last step
    }
)
"""Settings a resumed run may change: how long it goes on, and how (not what) it computes."""
_FLAGS = {"model.kind": "--model", "model.target": "--model", "exclude": "--exclude"}


def resume_path(out: Path) -> Path:
    """The resume file kept next to the finished checkpoint ``out``: ``m.pt`` -> ``m.resume.pt``."""
    out = Path(out)
    stem = out.stem if out.suffix == ".pt" else out.name
    return out.with_name(stem + ".resume.pt")


@dataclass
class EpochLog:
    epoch: int
    train_loss: float
    val_loss: float
    val_top1: float
    seconds: float
    lr: float
    partial: bool = False  # validated when max_minutes cut the epoch short


@dataclass
class RunState:
    """Where a run stands between two optimizer steps (what :func:`save_resume` writes)."""

    step: int = 0  # optimizer steps taken
    epoch: int = 0  # the current epoch, from 0; those before it are complete
    position: int = 0  # windows of the current epoch already trained on
    order: Tensor | None = None  # the current epoch's shuffled windows (None: not started)
    epoch_loss: float = 0.0  # summed training loss of the current epoch so far (all ranks)
    epoch_count: int = 0
    epoch_started: float = 0.0  # training seconds when the current epoch started
    seconds: float = 0.0  # training seconds of every sitting, at the last save
    windows_seen: int = 0
    lr: float = 0.0
    stale: int = 0  # epochs since the best validation loss
    best_epoch: int = 0
    best_val_loss: float = math.inf
    best_val_top1: float = 0.0
    best_state: dict[str, Tensor] | None = None
    history: list[EpochLog] = field(default_factory=list)
    stopped: str | None = None


def fingerprint(windows: WindowSet) -> str:
    """A digest of which windows these are (episodes, phases, participants, times)."""
    h = hashlib.sha256(str(len(windows)).encode())
    for a in (windows.episode, windows.phase, windows.participant, windows.t_end):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


def save_resume(
    path: Path,
    *,
    config: TrainConfig,
    data: str,
    net: torch.nn.Module,
    opt: torch.optim.Optimizer,
    gen: torch.Generator,
    state: RunState,
) -> None:
    """Write the resume file ``path`` (atomically) with ``state.seconds`` as the time so far."""
    fields = {k: v for k, v in vars(state).items() if k not in ("history", "best_state")}
    atomic_save(
        path,
        {
            "format": RESUME_FORMAT,
            "version": VERSION,
            "train": config.model_dump(mode="json"),
            "data": data,
            "model": net.state_dict(),
            "optimizer": opt.state_dict(),
            "rng": _rng_state(gen, next(net.parameters()).device),
            "state": fields,
            "best_state": state.best_state,
            "history": [asdict(h) for h in state.history],
        },
    )


def load_resume(path: Path, config: TrainConfig, data: str) -> dict[str, Any]:
    """The payload of the resume file ``path``, checked against this run's ``config`` and ``data``."""
    path = Path(path)
    payload = read_payload(path, "resume file", "`ahead train --out M.pt` keeps one next to M.pt")
    kind = payload.get("format") if isinstance(payload, dict) else None
    if kind == FORMAT:
        raise CheckpointError(
            f"{path} is a finished model checkpoint; --resume takes the resume file that `ahead train` "
            f"keeps next to it ({resume_path(path).name})"
        )
    if kind != RESUME_FORMAT:
        raise CheckpointError(f"{path} is not an `ahead train` resume file (no format={RESUME_FORMAT!r})")
    if payload.get("version") != VERSION:
        raise CheckpointError(
            f"{path} is resume file version {payload.get('version')}; this AHEAD reads {VERSION}: "
            "start the run again without --resume"
        )
    _check_config(path, _flat(payload["train"]), _flat(config.model_dump(mode="json")))
    if payload["data"] != data:
        raise CheckpointError(
            f"{path} was written for other windows than this dataset's (fingerprint {payload['data']}, "
            f"now {data}): resume with the first sitting's --dataset and model.frames, or start again "
            "without --resume"
        )
    return dict(payload)


def restore(
    payload: dict[str, Any], net: torch.nn.Module, opt: torch.optim.Optimizer, gen: torch.Generator
) -> RunState:
    """Load a :func:`load_resume` payload into ``net``, ``opt``, ``gen`` and the global random states."""
    net.load_state_dict(payload["model"])
    opt.load_state_dict(payload["optimizer"])
    _set_rng_state(payload["rng"], gen, next(net.parameters()).device)
    state = RunState(**payload["state"])
    state.best_state = payload["best_state"]
    state.history = [EpochLog(**h) for h in payload["history"]]
    return state


def _flat(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[prefix + k] = v
    return out


def _check_config(path: Path, saved: dict[str, Any], now: dict[str, Any]) -> None:
    for key in sorted(saved.keys() | now.keys()):
        if key in CHANGEABLE or saved.get(key) == now.get(key):
            continue
        was = saved.get(key, "(not a setting then)")
        flag = _FLAGS.get(key, f"--set {key}={json.dumps(was)}")
        raise CheckpointError(
            f"{path} was written by a run with {key}={json.dumps(was)}, this run has "
            f"{key}={json.dumps(now.get(key))}: resume with the settings of the first sitting "
            f"(its --model, --config and --set; here {flag}), or start again without --resume. "
            f"Only {', '.join(sorted(CHANGEABLE))} may change between sittings."
        )


def _rng_state(gen: torch.Generator, device: torch.device) -> dict[str, Any]:
    np_state = np.random.get_state(legacy=False)
    state: dict[str, Any] = {
        "torch": torch.get_rng_state(),
        "generator": gen.get_state(),
        "numpy": {
            "key": torch.from_numpy(np_state["state"]["key"].astype(np.int64)),
            "pos": int(np_state["state"]["pos"]),
            "has_gauss": int(np_state["has_gauss"]),
            "gauss": float(np_state["gauss"]),
        },
    }
    if device.type == "cuda":
        state["cuda"] = torch.cuda.get_rng_state(device)
    return state


def _set_rng_state(state: dict[str, Any], gen: torch.Generator, device: torch.device) -> None:
    torch.set_rng_state(state["torch"])
    gen.set_state(state["generator"])
    n = state["numpy"]
    np.random.set_state(
        {
            "bit_generator": "MT19937",
            "state": {"key": n["key"].numpy().astype(np.uint32), "pos": n["pos"]},
            "has_gauss": n["has_gauss"],
            "gauss": n["gauss"],
        }
    )
    if "cuda" in state and device.type == "cuda":
        torch.cuda.set_rng_state(state["cuda"], device)
