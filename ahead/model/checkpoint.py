"""Checkpoints: the weights together with the arguments that rebuild the model and how it was trained."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch

from ahead.errors import AheadError
from ahead.model.net import IntentNet, ModelArgs, UnifiedNet, build

FORMAT = "ahead-intent-checkpoint"
VERSION = 1


class CheckpointError(AheadError, ValueError):
    """A checkpoint file is missing, not ours, or from an incompatible version."""


def save_checkpoint(path: Path, net: IntentNet | UnifiedNet, meta: dict[str, Any]) -> None:
    """Write ``net`` with its ``ModelArgs`` and ``meta`` (training config, history, metrics)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "args": net.args.model_dump(mode="json"),
        "state_dict": net.state_dict(),
        "meta": meta,
    }
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(payload, tmp)
    tmp.replace(path)


def load_checkpoint(path: Path) -> tuple[IntentNet | UnifiedNet, dict[str, Any]]:
    """The model (in eval mode) and its ``meta``."""
    path = Path(path)
    if not path.exists():
        raise CheckpointError(f"checkpoint {path} does not exist; make one with `ahead train`")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises a zoo of types for a file that is not a checkpoint
        raise CheckpointError(f"{path} is not a readable torch checkpoint: {exc}") from None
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
