"""The learned intent model (paper III-C), served from the ONNX files that ``ahead export`` writes.

One model per phase, as the Decoupled design has it: ``object_model`` before a grasp, ``slot_model``
until its release (a Unified model is exported as one file per branch, so it is served the same
way). Only numpy and onnxruntime run here, never torch: the service does not need it.

Each call runs one window at batch 1. The inputs live in buffers allocated once per model and bound
to the session (onnxruntime's I/O binding), so a call copies the features in, runs the graph and
reads the probabilities out, with no per-call allocation besides the result.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import Field

import ahead
from ahead.core.fusion import FusionModel
from ahead.core.goal import PhaseFilters, softmax
from ahead.core.intent import Phase
from ahead.core.scene import MAX_ENTITIES, OBJECT_DIM, SLOT_DIM, Scene
from ahead.core.transform import Features
from ahead.errors import PluginError
from ahead.plugins import IntentModel, PluginConfig
from ahead_plugins.intent.adapting import Adapter

FORMAT = "ahead-intent-onnx"
VERSION = "1"
INPUTS = ("hand", "head", "entities", "mask")
JOINTS = 21
HEAD_DIM = 6
ENTITY_DIM = {Phase.OBJECT: OBJECT_DIM, Phase.SLOT: SLOT_DIM}
#: The repository root: the folder that holds ``weights/``.
ROOT = Path(ahead.__file__).resolve().parent.parent


class AheadConfig(PluginConfig):
    type: Literal["ahead"] = "ahead"
    object_model: Path = Field(
        default=Path("weights/ahead-object.onnx"), description="ONNX model of the object (pre-grasp) phase"
    )
    slot_model: Path = Field(
        default=Path("weights/ahead-slot.onnx"), description="ONNX model of the slot (post-grasp) phase"
    )
    threads: int = Field(default=1, ge=1, description="intra-op threads of each onnxruntime session")
    smooth_s: float = Field(
        default=0.05,
        ge=0,
        description="time constant of the log-probability average over frames (0: none); 0.05 s cut "
        "the shipped models' Flip about 3x for -0.005 Top-1 on the validation set",
    )
    fusion: Path | None = Field(
        default=Path("weights/fusion.json"),
        description="the distance-gated fusion of the model with the goal cues (`ahead fusion fit`); "
        "null serves the model alone",
    )
    adapt: bool = Field(
        default=True,
        description="learn each operator while they work: refit the fusion gate after every finished "
        "trial (in a worker process) and serve it while it beats the global gate on the operator's "
        "left-out trials (docs/model.md)",
    )
    adapt_dir: Path = Field(
        default=Path("operators"),
        description="where each named operator's trials are kept (`hello.operator`.npz), so their next "
        "session starts adapted; relative to the working directory",
    )


def resolve_model(path: Path, key: str, fix: str | None = None) -> Path:
    """``path`` as given (relative to the working directory), else relative to the repository root."""
    tried = [Path(path)]
    if not tried[0].is_absolute():
        tried.append(ROOT / path)
    for candidate in tried:
        if candidate.is_file():
            return candidate
    where = " or ".join(str(p) for p in tried)
    fix = fix or (
        f"train and export with `ahead train` / `ahead export`, or set intent.{key} to an exported .onnx file"
    )
    raise PluginError(f"intent.{key}: no model at {where}; {fix}")


class _Model:
    """One phase's onnxruntime session with its input and output buffers bound once."""

    def __init__(self, path: Path, key: str, phase: Phase, threads: int) -> None:
        try:
            import onnxruntime as ort  # type: ignore[import-untyped]
        except ImportError as exc:
            raise PluginError(
                f"intent plugin 'ahead' needs onnxruntime ({exc}); install it with `pip install onnxruntime`"
            ) from None
        self.path = path
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        options.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
        options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        options.log_severity_level = 3  # errors only: onnxruntime's warnings are about its own choices
        try:
            session = ort.InferenceSession(os.fspath(path), options, providers=["CPUExecutionProvider"])
        except Exception as exc:  # onnxruntime raises its own exception types for unreadable models
            raise PluginError(f"intent.{key}: {path} is not a readable ONNX model: {exc}") from None
        self.session = session
        frames = self._check(session, key, phase, path)

        self.hand = np.zeros((1, frames, JOINTS, 3), np.float32)
        self.head = np.zeros((1, frames, HEAD_DIM), np.float32)
        self.entities = np.zeros((1, MAX_ENTITIES, ENTITY_DIM[phase]), np.float32)
        self.mask = np.zeros((1, MAX_ENTITIES), np.bool_)
        self.probs = np.zeros((1, MAX_ENTITIES), np.float32)
        # Views of the batch-1 buffers with the features' own shapes: a call is four plain copies.
        self.hand0, self.head0 = self.hand[0], self.head[0]
        self.entities0, self.mask0 = self.entities[0], self.mask[0]
        self.feeds = dict(zip(INPUTS, (self.hand, self.head, self.entities, self.mask), strict=True))
        # OrtValues made from CPU numpy arrays share their memory: bound once, every run reads its
        # inputs from the buffers above and writes the probabilities into ``self.probs``. Measured at
        # batch 1, this costs 5 us a call against 9 us for ``session.run`` with a feed dict.
        self._values = {name: ort.OrtValue.ortvalue_from_numpy(a) for name, a in self.feeds.items()}
        self._values["probs"] = ort.OrtValue.ortvalue_from_numpy(self.probs)
        binding = session.io_binding()
        for name in INPUTS:
            binding.bind_ortvalue_input(name, self._values[name])
        binding.bind_ortvalue_output("probs", self._values["probs"])
        self.binding = binding

    @staticmethod
    def _check(session: Any, key: str, phase: Phase, path: Path) -> int:
        """Refuse a model that is not ours or not for ``phase``; return its window length T."""
        where = f"intent.{key}: {path}"
        meta = dict(session.get_modelmeta().custom_metadata_map)
        if meta.get("ahead.format") != FORMAT:
            raise PluginError(
                f"{where} is not an AHEAD intent model (metadata ahead.format is "
                f"{meta.get('ahead.format')!r}, expected {FORMAT!r}); export one with `ahead export`"
            )
        if meta.get("ahead.version") != VERSION:
            raise PluginError(
                f"{where} has AHEAD model version {meta.get('ahead.version')!r}; this AHEAD serves "
                f"{VERSION!r}. Export it again with this version's `ahead export`"
            )
        target = meta.get("ahead.target")
        if target != phase.value:
            raise PluginError(
                f"{where} predicts {target!r} candidates, but intent.{key} must be the {phase.value} model; "
                f"swap intent.object_model and intent.slot_model, or export the {phase.value} model"
            )
        inputs = {i.name: i for i in session.get_inputs()}
        if set(inputs) != set(INPUTS) or "probs" not in {o.name for o in session.get_outputs()}:
            raise PluginError(
                f"{where} has inputs {sorted(inputs)} and outputs {[o.name for o in session.get_outputs()]}; "
                f"expected inputs {list(INPUTS)} and an output 'probs'"
            )
        hand = inputs["hand"].shape
        frames = hand[1] if len(hand) == 4 and isinstance(hand[1], int) else None
        expected: dict[str, tuple[str, tuple[int | None, ...]]] = {
            "hand": ("tensor(float)", (frames, JOINTS, 3)),
            "head": ("tensor(float)", (frames, HEAD_DIM)),
            "entities": ("tensor(float)", (MAX_ENTITIES, ENTITY_DIM[phase])),
            "mask": ("tensor(bool)", (MAX_ENTITIES,)),
        }
        for name, (dtype, shape) in expected.items():
            got = inputs[name]
            if frames is None or got.type != dtype or tuple(got.shape[1:]) != shape:
                want = ", ".join(["batch", *(str(d) for d in shape)])
                raise PluginError(
                    f"{where}: input {name!r} is {got.type} of shape {got.shape}; expected {dtype} of "
                    f"shape ({want})"
                )
        assert frames is not None
        return frames

    def __call__(
        self,
        hand: npt.NDArray[np.float32],
        head: npt.NDArray[np.float32],
        entities: npt.NDArray[np.float32],
        mask: npt.NDArray[np.bool_],
    ) -> npt.NDArray[np.float32]:
        """The probabilities over all MAX_ENTITIES candidates (a view of the output buffer)."""
        np.copyto(self.hand0, hand)
        np.copyto(self.head0, head)
        np.copyto(self.entities0, entities)
        np.copyto(self.mask0, mask)
        self.session.run_with_iobinding(self.binding)
        probs: npt.NDArray[np.float32] = self.probs[0]
        return probs


class AheadIntent(IntentModel):
    """The AHEAD model: GATv2 hand encoder, entity encoder and attention fusion, one model per phase."""

    name = "ahead"
    Config = AheadConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        if not isinstance(config, AheadConfig):
            raise PluginError(f"intent plugin 'ahead' needs an AheadConfig, not {type(config).__name__}")
        # One filter per phase, restarted with the phase and with the scene (ahead.core.goal).
        self.smooth_s = config.smooth_s
        self.filters = PhaseFilters({p.value: config.smooth_s for p in Phase})
        self.models = {
            Phase.OBJECT: _Model(
                resolve_model(config.object_model, "object_model"),
                "object_model",
                Phase.OBJECT,
                config.threads,
            ),
            Phase.SLOT: _Model(
                resolve_model(config.slot_model, "slot_model"), "slot_model", Phase.SLOT, config.threads
            ),
        }
        self.adapter: Adapter | None = None
        if config.fusion is not None or config.adapt:
            fusion = FusionModel()  # without a fitted gate, adaptation starts from the model alone
            if config.fusion is not None:
                path = resolve_model(
                    config.fusion,
                    "fusion",
                    f"fit one with `ahead fusion fit --out {config.fusion}`, or set intent.fusion to null "
                    "to serve the model alone",
                )
                try:
                    fusion = FusionModel.load(path)
                except (ValueError, KeyError, TypeError) as exc:
                    raise PluginError(f"intent.fusion: {exc}") from None
            self.adapter = Adapter(fusion, adapt=config.adapt, directory=config.adapt_dir)
        self._counts = {Phase.OBJECT: 0, Phase.SLOT: 0}
        self._ids: tuple[tuple[str, ...], tuple[str, ...]] = ((), ())

    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        entities, mask = features.candidates(phase)
        if not mask.any():
            return np.zeros(0)
        model = self.models[phase]
        if features.hand.shape != model.hand0.shape:
            raise PluginError(
                f"intent.{phase.value}_model {model.path} takes windows of {model.hand0.shape[0]} frames, "
                f"this one has {features.hand.shape[0]}: set the resampler's frames to match the model"
            )
        probs = model(features.hand, features.head, entities, mask)[mask].astype(np.float64)
        total = probs.sum()
        if not total > 0.0:  # cannot happen with a softmax, unless the model gives NaN
            raise PluginError(
                f"intent.{phase.value}_model {model.path} gave probabilities summing to {total}"
            )
        probs /= total
        if self.adapter is not None:
            scores = self.adapter.scores(phase, probs, features.hand, features.head, entities[mask, :3])
        else:
            scores = np.log(np.maximum(probs, 1e-12))
        if self.smooth_s > 0:
            return self.filters.update(phase.value, features.t, scores)
        out: npt.NDArray[np.float64] = softmax(scores) if self.adapter is not None else probs
        return out

    def reset(self) -> None:
        self.filters.reset()

    def set_scene(self, scene: Scene) -> None:
        self.reset()  # the averaged evidence was about the old candidates
        counts = {Phase.OBJECT: len(scene.object_ids), Phase.SLOT: len(scene.slot_ids)}
        ids = (scene.object_ids, scene.slot_ids)
        if self.adapter is not None and ids != self._ids:
            self.adapter.discard()  # windows of an unfinished trial among other candidates
        self._counts, self._ids = counts, ids

    def set_operator(self, operator: str | None) -> None:
        if self.adapter is not None:
            self.adapter.set_operator(operator)

    def outcome(self, phase: Phase, index: int | None) -> None:
        if self.adapter is not None:
            self.adapter.outcome(phase, index, self._counts[phase])

    def close(self) -> None:
        if self.adapter is not None:
            self.adapter.close()
