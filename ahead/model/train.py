"""Training of the intent models (paper III-C), on windows cut by the service's own resampler.

What trains on what (III-C.1): a Decoupled object model on PreGrasp windows, a Decoupled slot model on
CrossOver + PostGrasp windows, and a Unified model on all of them with each window routed to the
branch of its phase. Validation holds out whole episodes of the training participants.

CPU budget (this project trains on 2 cores): an epoch is every ``epoch_stride``-th window of each
episode, starting at a different offset each epoch, so consecutive epochs see different frames while
one epoch costs a fraction of the whole set. Batches of 100 are run as micro-batches (gradients
accumulated: the same update) because the GATv2 edge tensors of 25 windows stay in cache. The
learning-rate schedule follows the larger of step and time progress, so a run cut short by
``max_minutes`` still anneals.

Augmentation, for people and motion the model has not seen: a random rotation of the whole window
about the head's vertical axis (the head-centric frame turns with the head, so an operator who turns
their head further than our synthetic ones puts the scene at other bearings), tracking noise on the
joints, and a random order of the candidates (the entity tokens carry positional encodings; the
order of a scene's objects means nothing).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import torch
from pydantic import BaseModel, ConfigDict, Field
from torch import Tensor
from tqdm import tqdm

from ahead.data.windows import WindowPhase, WindowSet
from ahead.model.checkpoint import save_checkpoint
from ahead.model.net import IntentNet, ModelArgs, PhaseView, Target, UnifiedNet, build


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class AugmentConfig(_Strict):
    yaw_deg: float = Field(
        default=45.0,
        ge=0,
        description="uniform rotation about the head's up axis: people turn their heads differently",
    )
    joint_noise_m: float = Field(default=0.002, ge=0, description="per-joint Gaussian tracking noise")
    permute: bool = Field(default=True, description="shuffle the order of the valid candidates")


class TrainConfig(_Strict):
    """One training run. ``ahead train`` builds it from a YAML file and ``--set`` overrides."""

    model: ModelArgs = Field(default_factory=ModelArgs)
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
    max_minutes: float | None = Field(default=None, gt=0, description="stop after this long (keeps the best)")
    bf16: bool = Field(default=True, description="bfloat16 autocast on CPU: about 1.4x faster")
    threads: int | None = Field(default=None, ge=1, description="torch threads (default: all cores)")
    seed: int = 0
    augment: AugmentConfig = Field(default_factory=AugmentConfig)
    exclude: tuple[str, ...] = Field(default=(), description="participants left out (LOSO hold-out)")


@dataclass
class EpochLog:
    epoch: int
    train_loss: float
    val_loss: float
    val_top1: float
    seconds: float
    lr: float


@dataclass
class TrainResult:
    net: IntentNet | UnifiedNet
    history: list[EpochLog] = field(default_factory=list)
    best_epoch: int = 0
    best_val_loss: float = math.inf
    best_val_top1: float = 0.0
    seconds: float = 0.0
    windows_seen: int = 0
    stopped: Literal["epochs", "early", "time"] = "epochs"

    def meta(
        self, config: TrainConfig, windows: WindowSet, extra: dict[str, Any] | None = None
    ) -> dict[str, Any]:
        return {
            "train": config.model_dump(mode="json"),
            "participants": sorted(set(windows.participant.tolist()) - set(config.exclude)),
            "history": [vars(h) for h in self.history],
            "best_epoch": self.best_epoch,
            "best_val_loss": self.best_val_loss,
            "best_val_top1": self.best_val_top1,
            "seconds": self.seconds,
            "windows_seen": self.windows_seen,
            "stopped": self.stopped,
            **(extra or {}),
        }


def phase_rows(windows: WindowSet, target: Target) -> npt.NDArray[np.bool_]:
    """Windows a ``target`` model trains and is evaluated on (III-B.3)."""
    if target == "object":
        return np.asarray(windows.phase == WindowPhase.PRE_GRASP)
    return np.asarray(windows.phase != WindowPhase.PRE_GRASP)


def window_rank(windows: WindowSet) -> npt.NDArray[np.int64]:
    """Position of each window within its episode (windows are stored in time order per episode)."""
    episode = windows.episode
    start = np.r_[0, np.flatnonzero(np.diff(episode)) + 1]
    lengths = np.diff(np.r_[start, len(episode)])
    return np.arange(len(episode)) - np.repeat(start, lengths)


class _Tensors:
    """Zero-copy torch views of a WindowSet and the batch preparation (augmentation) on them."""

    def __init__(self, windows: WindowSet) -> None:
        self.hand = torch.from_numpy(windows.hand)
        self.head = torch.from_numpy(windows.head)
        self.objects = torch.from_numpy(windows.objects)
        self.object_mask = torch.from_numpy(windows.object_mask)
        self.slots = torch.from_numpy(windows.slots)
        self.slot_mask = torch.from_numpy(windows.slot_mask)
        self.object_target = torch.from_numpy(windows.object_target)
        self.slot_target = torch.from_numpy(windows.slot_target)
        self.pre = torch.from_numpy(windows.phase == WindowPhase.PRE_GRASP)

    def batch(self, idx: Tensor, aug: AugmentConfig | None, gen: torch.Generator | None) -> dict[str, Tensor]:
        hand = self.hand[idx].clone()
        head = self.head[idx].clone()
        objects = self.objects[idx].clone()
        slots = self.slots[idx].clone()
        object_mask, slot_mask = self.object_mask[idx], self.slot_mask[idx]
        object_target, slot_target = self.object_target[idx], self.slot_target[idx]
        if aug is not None:
            n = idx.numel()
            if aug.yaw_deg > 0:
                yaw = (torch.rand(n, generator=gen) * 2 - 1) * math.radians(aug.yaw_deg)
                hand = _yaw(hand, yaw)
                head = torch.cat([_yaw(head[..., :3], yaw), _yaw(head[..., 3:], yaw)], dim=-1)
                objects = _yaw(objects.unflatten(-1, (-1, 3)), yaw).flatten(-2)
                slots = torch.cat([_yaw(slots[..., :3], yaw), slots[..., 3:]], dim=-1)
            if aug.joint_noise_m > 0:
                hand = hand + torch.randn(hand.shape, generator=gen) * aug.joint_noise_m
            if aug.permute:
                objects, object_mask, object_target = _permute(objects, object_mask, object_target, gen)
                slots, slot_mask, slot_target = _permute(slots, slot_mask, slot_target, gen)
        return {
            "hand": hand,
            "head": head,
            "objects": objects,
            "object_mask": object_mask,
            "slots": slots,
            "slot_mask": slot_mask,
            "object_target": object_target,
            "slot_target": slot_target,
            "pre": self.pre[idx],
        }


def _yaw(points: Tensor, yaw: Tensor) -> Tensor:
    """Rotate (n, ..., 3) points about y by yaw (n,): y is up in the head-centric frame, whose axes are
    the head's own (Unity's: x right, y up, z forward)."""
    c, s = torch.cos(yaw), torch.sin(yaw)
    shape = (-1,) + (1,) * (points.dim() - 2)
    c, s = c.view(shape), s.view(shape)
    x, y, z = points.unbind(-1)
    return torch.stack([c * x + s * z, y, c * z - s * x], dim=-1)


def _permute(
    entities: Tensor, mask: Tensor, target: Tensor, gen: torch.Generator | None
) -> tuple[Tensor, Tensor, Tensor]:
    """Shuffle the valid candidates of each row (padding stays last) and follow the target."""
    keys = torch.rand(mask.shape, generator=gen).masked_fill(~mask, 2.0)
    order = keys.argsort(dim=1)  # new position -> old index
    entities = entities.gather(1, order.unsqueeze(-1).expand_as(entities))
    mask = mask.gather(1, order)
    target = (order == target.unsqueeze(1)).int().argmax(dim=1)
    return entities, mask, target


def _loss(net: IntentNet | UnifiedNet, b: dict[str, Tensor]) -> tuple[Tensor, Tensor, int]:
    """Summed cross-entropy, number of correct Top-1 predictions, and windows in the batch."""
    ce = torch.nn.functional.cross_entropy
    n = int(b["hand"].shape[0])
    if isinstance(net, UnifiedNet):
        encoded = net.hand(b["hand"], b["head"])
        pre = b["pre"]
        loss = encoded.new_zeros(())
        correct = torch.zeros((), dtype=torch.long)
        for rows, branch, ent, mask, tgt in (
            (pre, net.object, "objects", "object_mask", "object_target"),
            (~pre, net.slot, "slots", "slot_mask", "slot_target"),
        ):
            if bool(rows.any()):
                logits = branch(encoded[rows], b[ent][rows], b[mask][rows]).float()
                loss = loss + ce(logits, b[tgt][rows], reduction="sum")
                correct = correct + (logits.argmax(1) == b[tgt][rows]).sum()
        return loss, correct, n
    target = net.args.target
    ent, mask, tgt = (
        ("objects", "object_mask", "object_target")
        if target == "object"
        else ("slots", "slot_mask", "slot_target")
    )
    logits = net(b["hand"], b["head"], b[ent], b[mask]).float()
    return ce(logits, b[tgt], reduction="sum"), (logits.argmax(1) == b[tgt]).sum(), n


def split_episodes(
    windows: WindowSet, rows: npt.NDArray[np.bool_], fraction: float, seed: int
) -> npt.NDArray[np.bool_]:
    """A validation mask over ``rows``: whole episodes, about ``fraction`` of them."""
    episodes = np.unique(windows.episode[rows])
    rng = np.random.default_rng(seed)
    k = max(1, round(fraction * len(episodes)))
    val_eps = rng.choice(episodes, size=min(k, len(episodes) - 1) if len(episodes) > 1 else 0, replace=False)
    return rows & np.isin(windows.episode, val_eps)


def train(
    config: TrainConfig,
    windows: WindowSet,
    *,
    out: Path | None = None,
    progress: bool = True,
    log: Callable[[str], None] = print,
) -> TrainResult:
    """Train one model on ``windows`` (stride 1, as :func:`ahead.data.cache.cached_windows` gives)."""
    torch.manual_seed(config.seed)
    gen = torch.Generator().manual_seed(config.seed)
    if config.threads is not None:
        torch.set_num_threads(config.threads)
    args = config.model
    targets: tuple[Target, ...] = ("object", "slot") if args.kind == "unified" else (args.target or "object",)
    rows = np.zeros(len(windows), dtype=bool)
    for t in targets:
        rows |= phase_rows(windows, t)
    rows &= ~np.isin(windows.participant, list(config.exclude))
    if not rows.any():
        raise ValueError(f"no training windows for {args.kind} {targets} after excluding {config.exclude}")
    val = split_episodes(windows, rows, config.val_fraction, config.seed)
    rank = window_rank(windows)
    train_rows = rows & ~val
    val_idx = torch.from_numpy(np.flatnonzero(val & (rank % config.val_stride == 0)))
    tensors = _Tensors(windows)
    net = build(args)
    opt = torch.optim.AdamW(net.parameters(), lr=config.lr, weight_decay=config.weight_decay)
    epoch_rows = [
        np.flatnonzero(train_rows & (rank % config.epoch_stride == k)) for k in range(config.epoch_stride)
    ]
    steps_per_epoch = [math.ceil(len(r) / config.batch_size) for r in epoch_rows]
    total_steps = sum(steps_per_epoch[e % config.epoch_stride] for e in range(config.epochs))
    budget = None if config.max_minutes is None else config.max_minutes * 60.0
    result = TrainResult(net=net)
    best_state: dict[str, Tensor] | None = None
    stale = 0
    start = time.perf_counter()
    step = 0
    log(
        f"training {args.kind}{'' if args.kind == 'unified' else ' ' + str(args.target)}: "
        f"{int(train_rows.sum())} windows ({len(epoch_rows[0])} per epoch), {len(val_idx)} validation, "
        f"participants {sorted(set(windows.participant[rows].tolist()))}"
    )
    for epoch in range(config.epochs):
        t0 = time.perf_counter()
        net.train()
        idx = torch.from_numpy(epoch_rows[epoch % config.epoch_stride])
        idx = idx[torch.randperm(len(idx), generator=gen)]
        total, count = 0.0, 0
        bar = tqdm(
            range(0, len(idx), config.batch_size),
            desc=f"epoch {epoch + 1}/{config.epochs}",
            unit="batch",
            disable=not progress,
            leave=False,
        )
        lr = config.lr
        for s in bar:
            elapsed = time.perf_counter() - start
            p = max(step / max(total_steps, 1), elapsed / budget if budget else 0.0)
            lr = _lr(config, min(p, 1.0))
            for g in opt.param_groups:
                g["lr"] = lr
            batch_idx = idx[s : s + config.batch_size]
            opt.zero_grad(set_to_none=True)
            for m in range(0, len(batch_idx), config.micro_batch):
                b = tensors.batch(batch_idx[m : m + config.micro_batch], config.augment, gen)
                with torch.autocast("cpu", dtype=torch.bfloat16, enabled=config.bf16):
                    loss, _, _ = _loss(net, b)
                (loss / len(batch_idx)).backward()
                total += float(loss.detach())
            count += len(batch_idx)
            torch.nn.utils.clip_grad_norm_(net.parameters(), 5.0)
            opt.step()
            step += 1
            bar.set_postfix(loss=f"{total / max(count, 1):.3f}")
            if budget is not None and time.perf_counter() - start > budget:
                break
        result.windows_seen += count
        val_loss, val_top1 = evaluate_loss(net, tensors, val_idx)
        entry = EpochLog(epoch + 1, total / max(count, 1), val_loss, val_top1, time.perf_counter() - t0, lr)
        result.history.append(entry)
        improved = val_loss < result.best_val_loss
        log(
            f"epoch {entry.epoch:2d}  train {entry.train_loss:.3f}  val {val_loss:.3f}  "
            f"val top-1 {val_top1:.3f}  {entry.seconds:.0f} s{'  *' if improved else ''}"
        )
        if improved:
            result.best_val_loss, result.best_val_top1, result.best_epoch = val_loss, val_top1, epoch + 1
            best_state = {k: v.detach().clone() for k, v in net.state_dict().items()}
            stale = 0
        else:
            stale += 1
        if budget is not None and time.perf_counter() - start > budget:
            result.stopped = "time"
            break
        if stale >= config.patience:
            result.stopped = "early"
            break
    if best_state is not None:
        net.load_state_dict(best_state)
    net.eval()
    result.seconds = time.perf_counter() - start
    if out is not None:
        save_checkpoint(out, net, result.meta(config, windows))
    return result


def _lr(config: TrainConfig, progress: float) -> float:
    if progress < config.warmup:
        return config.lr * (progress / config.warmup + 1e-3)
    q = (progress - config.warmup) / (1 - config.warmup)
    return config.lr * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * q)))


@torch.no_grad()
def evaluate_loss(
    net: IntentNet | UnifiedNet, tensors: _Tensors, idx: Tensor, batch: int = 50
) -> tuple[float, float]:
    """Mean cross-entropy and Top-1 accuracy on ``idx`` (no augmentation, float32)."""
    if len(idx) == 0:
        return math.nan, math.nan
    net.eval()
    total, correct = 0.0, 0
    for s in range(0, len(idx), batch):
        loss, right, _ = _loss(net, tensors.batch(idx[s : s + batch], None, None))
        total += float(loss)
        correct += int(right)
    return total / len(idx), correct / len(idx)


@torch.no_grad()
def predict(
    net: IntentNet | UnifiedNet,
    windows: WindowSet,
    target: Target,
    rows: npt.NDArray[np.bool_] | None = None,
    batch: int = 50,
) -> npt.NDArray[np.float32]:
    """Softmax probabilities (len(rows), 10) of ``target`` for the selected windows, float32."""
    net.eval()
    view = PhaseView(net, target)
    idx = np.flatnonzero(rows) if rows is not None else np.arange(len(windows))
    tensors = _Tensors(windows)
    ent, mask = (
        (tensors.objects, tensors.object_mask) if target == "object" else (tensors.slots, tensors.slot_mask)
    )
    out = np.empty((len(idx), ent.shape[1]), dtype=np.float32)
    for s in range(0, len(idx), batch):
        i = torch.from_numpy(idx[s : s + batch])
        logits = view(tensors.hand[i], tensors.head[i], ent[i], mask[i])
        out[s : s + len(i)] = torch.softmax(logits, dim=-1).numpy()
    return out
