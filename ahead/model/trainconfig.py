"""The settings of one training run (:class:`TrainConfig`), apart from the training loop.

``ahead.model.train`` runs it, ``ahead.model.resume`` checks a resumed run against it and
``ahead.model.calibrate`` reads its validation split: they all import it from here, so none of them
needs another (``ahead.model.train`` re-exports it).
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, field_validator

from ahead.model.batches import AugmentConfig
from ahead.model.distributed import Device
from ahead.model.net import ModelArgs

__all__ = ["TrainConfig"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class TrainConfig(_Strict):
    """One training run. ``ahead train`` builds it from a YAML file and ``--set`` overrides."""

    model: ModelArgs = Field(default_factory=ModelArgs)
    calibrate: bool = Field(
        default=True,
        description="per-phase models: fit a temperature on the validation windows and fold it in, so "
        "confidence means what it says (the controller latches at 0.65)",
    )
    epochs: int = Field(default=12, ge=1)
    batch_size: int = Field(default=100, ge=1, description="B of the paper")
    micro_batch: int = Field(default=25, ge=1, description="windows per forward pass; same gradient")
    epoch_stride: int = Field(default=10, ge=1, description="an epoch takes every n-th window of an episode")
    lr: float = Field(default=1e-3, gt=0)
    weight_decay: float = Field(default=1e-4, ge=0)
    warmup: float = Field(default=0.05, ge=0, lt=1, description="fraction of the run spent warming up")
    patience: int = Field(default=3, ge=1, description="epochs without a better validation loss")
    val_fraction: float = Field(default=0.1, gt=0, lt=1, description="episodes held out for validation")
    val_stride: int = Field(default=5, ge=1)
    max_minutes: float | None = Field(
        default=None,
        gt=0,
        description="stop after this much training time, summed over resumed sittings (keeps the best)",
    )
    max_steps: int | None = Field(
        default=None,
        ge=1,
        description="stop after this many optimizer steps, as if killed (no validation; the lr "
        "schedule still spans `epochs`): to cut a run at a known point and resume it",
    )
    checkpoint_minutes: float = Field(
        default=3.0, gt=0, description="rewrite the resume file this often (and at every epoch's end)"
    )
    device: Device = Field(default="auto", description="auto: a CUDA GPU where there is one, else the CPU")
    bf16: bool = Field(default=True, description="bfloat16 autocast (on CPU about 1.4x faster)")
    threads: int | None = Field(default=None, ge=1, description="torch threads (default: all cores)")
    seed: int = 0
    augment: AugmentConfig = Field(default_factory=AugmentConfig)
    exclude: tuple[str, ...] = Field(default=(), description="participants left out (LOSO hold-out)")
    init: Path | None = Field(
        default=None,
        description="fine-tune: start from this checkpoint's weights (its model args must be `model`)",
    )
    encoder_lr: float = Field(
        default=1.0,
        ge=0,
        description="the encoder's learning rate as a fraction of lr (0 freezes it): fine-tuning on a "
        "little data moves the decision layers and keeps the features",
    )
    near_weight: float = Field(
        default=1.0,
        ge=1.0,
        description="loss weight of the windows whose palm is `near_band_m` from the true target (1: all "
        "windows equal); issue 22: where the commit is decided and the learned model lost to goal",
    )
    near_band_m: tuple[float, float] = Field(
        default=(0.10, 0.35), description="[from, to) metres from the palm to the phase's true target"
    )

    @field_validator("near_band_m")
    @classmethod
    def _band(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not 0.0 <= v[0] < v[1]:
            raise ValueError(f"give [from, to) metres with 0 <= from < to, e.g. [0.10, 0.35]; got {list(v)}")
        return v
