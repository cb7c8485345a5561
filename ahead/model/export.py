"""Export one phase of an intent model to a single ONNX file that the ``ahead`` intent plugin serves.

The graph has four inputs, as :class:`ahead.core.transform.Features` holds them with a batch axis in
front: ``hand`` (B, T, 21, 3) float32, ``head`` (B, T, 6) float32, ``entities`` (B, 10, 27) for objects
or (B, 10, 4) for slots, float32, and ``mask`` (B, 10) bool. It has two outputs: ``probs`` (B, 10), the
softmax of the masked logits (padded candidates get no probability), and ``logits`` (B, 10). The
batch axis is dynamic.

The file carries what the server checks before it serves it (``metadata_props``): ``ahead.format``
(``ahead-intent-onnx``), ``ahead.version``, ``ahead.target`` and ``ahead.model_args`` (the JSON of
:class:`ahead.model.net.ModelArgs`), plus any metadata the caller adds (checkpoint, data, metrics).

Every export is checked before it is kept: the file must load in onnxruntime and give the torch
model's probabilities on an example batch.
"""

from __future__ import annotations

import contextlib
import io
import logging
import os
import sys
import warnings
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import torch
from torch import Tensor, nn

from ahead.errors import AheadError
from ahead.model.net import ENTITY_DIM, HEAD_DIM, IntentNet, PhaseView, Target, UnifiedNet

FORMAT = "ahead-intent-onnx"
VERSION = "1"
INPUTS = ("hand", "head", "entities", "mask")
OUTPUTS = ("probs", "logits")
JOINTS = 21
#: Largest difference of probabilities between torch and onnxruntime that an export may show.
TOLERANCE = 1e-4
#: Batch of the example input: a batch of 1 would fix the batch axis at 1 (FACTS.md).
EXAMPLE_BATCH = 3


class ExportError(AheadError, RuntimeError):
    """An exported model does not load in onnxruntime or does not match the torch model."""


class _Served(nn.Module):
    """What the ONNX graph computes: one phase's masked logits and their softmax."""

    def __init__(self, net: IntentNet | UnifiedNet, target: Target) -> None:
        super().__init__()
        self.view = PhaseView(net, target)

    def forward(self, hand: Tensor, head: Tensor, entities: Tensor, mask: Tensor) -> tuple[Tensor, Tensor]:
        logits = self.view(hand, head, entities, mask)
        return torch.softmax(logits, dim=-1), logits


def _check_target(net: IntentNet | UnifiedNet, target: str) -> Target:
    if target not in ENTITY_DIM:
        raise ValueError(f"target must be 'object' or 'slot', not {target!r}")
    if isinstance(net, IntentNet):
        if net.args.target != target:
            raise ValueError(
                f"this decoupled model predicts {net.args.target}s; "
                f"it cannot be exported as the {target} model"
            )
    elif not isinstance(net, UnifiedNet):
        raise TypeError(f"expected an IntentNet or a UnifiedNet, not {type(net).__name__}")
    return "object" if target == "object" else "slot"


def example_inputs(
    net: IntentNet | UnifiedNet, target: Target, batch: int = EXAMPLE_BATCH, seed: int = 0
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32], npt.NDArray[np.float32], npt.NDArray[np.bool_]]:
    """A random batch for ``target`` (every row has at least one valid candidate), as numpy arrays."""
    rng = np.random.default_rng(seed)
    frames, entities = net.args.frames, net.args.max_entities
    hand = rng.normal(0.0, 0.3, (batch, frames, JOINTS, 3)).astype(np.float32)
    head = rng.normal(0.0, 0.5, (batch, frames, HEAD_DIM)).astype(np.float32)
    ents = rng.normal(0.0, 0.5, (batch, entities, ENTITY_DIM[target])).astype(np.float32)
    counts = rng.integers(1, entities + 1, batch)
    mask = np.arange(entities)[None, :] < counts[:, None]
    return hand, head, ents, mask


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence the exporter: its warnings (the suite turns warnings into errors), its log lines (on
    the ``torch.onnx`` and ``onnxscript`` loggers) and anything it prints, unless it fails."""
    loggers = [logging.getLogger(name) for name in ("torch.onnx", "torch.export", "onnxscript", "onnx_ir")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.ERROR)
    captured = io.StringIO()
    try:
        with (
            warnings.catch_warnings(),
            contextlib.redirect_stdout(captured),
            contextlib.redirect_stderr(captured),
        ):
            warnings.simplefilter("ignore")
            yield
    except Exception:
        sys.stderr.write(captured.getvalue())  # what the exporter said helps with why it failed
        raise
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


@contextlib.contextmanager
def _eval(net: nn.Module) -> Iterator[None]:
    """``net`` in eval mode (no dropout) for the duration, then back to the mode it was in."""
    training = net.training
    net.eval()
    try:
        yield
    finally:
        net.train(training)


def _torch_probs(
    net: IntentNet | UnifiedNet, target: Target, arrays: Sequence[npt.NDArray[Any]]
) -> npt.NDArray[Any]:
    with _eval(net), torch.no_grad():
        probs, _ = _Served(net, target)(*(torch.from_numpy(np.array(a)) for a in arrays))  # copies
    result: npt.NDArray[Any] = probs.numpy()
    return result


def _as_arrays(
    inputs: Mapping[str, npt.ArrayLike | Tensor] | Sequence[npt.ArrayLike | Tensor],
) -> list[npt.NDArray[Any]]:
    values = [inputs[name] for name in INPUTS] if isinstance(inputs, Mapping) else list(inputs)
    if len(values) != len(INPUTS):
        raise ValueError(f"expected the {len(INPUTS)} inputs {', '.join(INPUTS)}, got {len(values)}")
    arrays = [v.detach().cpu().numpy() if isinstance(v, Tensor) else np.asarray(v) for v in values]
    dtypes = (np.float32, np.float32, np.float32, np.bool_)
    return [np.array(a, dtype=d, order="C") for a, d in zip(arrays, dtypes, strict=True)]


def _onnx_probs(path: Path, arrays: Sequence[npt.NDArray[Any]]) -> npt.NDArray[Any]:
    import onnxruntime as ort  # type: ignore[import-untyped]

    options = ort.SessionOptions()
    options.log_severity_level = 3  # errors only
    options.intra_op_num_threads = 1
    session = ort.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])
    (probs,) = session.run(["probs"], dict(zip(INPUTS, arrays, strict=True)))
    result: npt.NDArray[Any] = np.asarray(probs)
    return result


def check_onnx_against_torch(
    net: IntentNet | UnifiedNet,
    target: Literal["object", "slot"],
    path: Path,
    inputs: Mapping[str, npt.ArrayLike | Tensor] | Sequence[npt.ArrayLike | Tensor],
) -> float:
    """The largest absolute difference between the probabilities of ``net`` (in eval mode) and of the
    ONNX file at ``path`` on ``inputs``: ``hand, head, entities, mask`` in that order, or a mapping
    keyed by those names (numpy arrays or tensors, batched)."""
    target = _check_target(net, target)
    arrays = _as_arrays(inputs)
    expected = _torch_probs(net, target, arrays)
    got = _onnx_probs(Path(path), arrays)
    if got.shape != expected.shape:
        raise ExportError(f"{path}: probs have shape {got.shape}, the torch model gives {expected.shape}")
    return float(np.max(np.abs(got.astype(np.float64) - expected.astype(np.float64)), initial=0.0))


def export_onnx(
    net: IntentNet | UnifiedNet,
    target: Literal["object", "slot"],
    path: Path,
    *,
    opset: int = 18,
    metadata: dict[str, str] | None = None,
) -> Path:
    """Write the ``target`` phase of ``net`` to ``path`` (one self-contained file) and return the path.

    A decoupled model exports only the target it was trained for (else ``ValueError``); a unified one
    exports either branch. The file is written next to ``path`` first and only replaces ``path`` once
    onnxruntime has loaded it and matched the torch model (else :class:`ExportError`).
    """
    target = _check_target(net, target)
    path = Path(path)
    props = {
        "ahead.format": FORMAT,
        "ahead.version": VERSION,
        "ahead.target": target,
        "ahead.model_args": net.args.model_dump_json(),
    }
    for key, value in (metadata or {}).items():
        if key in props:
            raise ValueError(f"metadata key {key!r} is set by the exporter")
        if not isinstance(key, str) or not isinstance(value, str):
            raise TypeError(f"metadata must map str to str, not {key!r}: {value!r}")
        props[key] = value

    arrays = example_inputs(net, target)
    example = tuple(torch.from_numpy(a) for a in arrays)
    batch = torch.export.Dim("batch", min=1)
    served = _Served(net, target)
    with _eval(net), torch.no_grad(), _quiet():
        program = torch.onnx.export(
            served,
            example,
            input_names=list(INPUTS),
            output_names=list(OUTPUTS),
            dynamic_shapes={name: {0: batch} for name in INPUTS},
            opset_version=opset,
            dynamo=True,
            external_data=False,
            optimize=True,
            verbose=False,
        )
        if program is None:  # only the legacy exporter returns None
            raise ExportError("torch.onnx.export returned no program")
        program.model.metadata_props.update(props)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            program.save(str(tmp), external_data=False)
            _verify(net, target, tmp, arrays, path)
            tmp.replace(path)
        finally:
            tmp.unlink(missing_ok=True)
    return path


def _verify(
    net: IntentNet | UnifiedNet, target: Target, written: Path, arrays: Sequence[npt.NDArray[Any]], path: Path
) -> None:
    try:
        got = _onnx_probs(written, arrays)
    except Exception as exc:  # onnxruntime raises its own types for a graph it cannot load or run
        raise ExportError(f"the ONNX export of {path} does not run in onnxruntime: {exc}") from exc
    expected = _torch_probs(net, target, arrays)
    if got.shape != expected.shape:
        raise ExportError(
            f"the ONNX export of {path} gives probs of shape {got.shape}, torch {expected.shape}"
        )
    diff = float(np.max(np.abs(got.astype(np.float64) - expected.astype(np.float64))))
    if not diff <= TOLERANCE:
        raise ExportError(
            f"the ONNX export of {path} does not match the torch model: probabilities differ by {diff:.3g} "
            f"(tolerance {TOLERANCE:g}); the model uses an operation the exporter gets wrong"
        )
