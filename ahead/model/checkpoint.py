"""Checkpoints: the weights together with the arguments that rebuild the model and how it was trained."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch

from ahead.errors import AheadError
from ahead.model.net import IntentNet, ModelArgs, UnifiedNet, build

FORMAT = "ahead-intent-checkpoint"
VERSION = 1
RESUME_FORMAT = "ahead-train-resume"  # written by ahead.model.resume, read by `ahead train --resume`


class CheckpointError(AheadError, ValueError):
    """A checkpoint file is missing, not ours, or from an incompatible version."""


def save_checkpoint(path: Path, net: IntentNet | UnifiedNet, meta: dict[str, Any]) -> None:
    """Write ``net`` with its ``ModelArgs`` and ``meta`` (training config, history, metrics)."""
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "args": net.args.model_dump(mode="json"),
        "state_dict": net.state_dict(),
        "meta": meta,
    }
    atomic_save(path, payload)


def atomic_save(path: Path, payload: dict[str, Any]) -> None:
    """``torch.save`` to a temporary file, then rename it over ``path``: a reader (or a run killed
    while writing) sees the old file or the new one, never half of one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(payload, tmp)
    tmp.replace(path)


def read_payload(path: Path, what: str, fix: str) -> Any:
    """The object in the torch file ``path`` (tensors on the CPU); a :class:`CheckpointError` that
    says ``fix`` if there is no such file or it is not one torch can read."""
    if not path.exists():
        raise CheckpointError(f"{what} {path} does not exist; {fix}")
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises a zoo of types for a file that is not a checkpoint
        raise CheckpointError(f"{path} is not a readable torch checkpoint: {exc}") from None


def load_checkpoint(path: Path) -> tuple[IntentNet | UnifiedNet, dict[str, Any]]:
    """The model (in eval mode) and its ``meta``."""
    path = Path(path)
    payload = read_payload(path, "checkpoint", "make one with `ahead train`")
    if isinstance(payload, dict) and payload.get("format") == RESUME_FORMAT:
        raise CheckpointError(
            f"{path} is the resume file of an `ahead train` run: continue that run with "
            f"`ahead train --resume {path}`, or use the finished checkpoint that run writes to --out"
        )
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not an AHEAD intent checkpoint (no format={FORMAT!r})")
    if payload.get("version") != VERSION:
        raise CheckpointError(
            f"{path} has checkpoint version {payload.get('version')}; this AHEAD reads {VERSION}"
        )
    net = build(ModelArgs.model_validate(payload["args"]))
    net.load_state_dict(payload["state_dict"])
    net.eval()
    return net, dict(payload["meta"])
