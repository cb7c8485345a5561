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

Long runs (:mod:`ahead.model.resume`): the run keeps a resume file, rewritten every
``checkpoint_minutes`` and at every epoch's end, and ``train(resume_from=...)`` continues it exactly;
``max_minutes`` and the time part of the schedule count the training time of every sitting, so a
resumed run with a larger ``max_minutes`` goes on training (on a schedule stretched to the new budget:
the learning rate rises to where that schedule stands, a warm restart). Several processes
(:mod:`ahead.model.distributed`, ``torchrun``) train one model data-parallel, on CPUs or CUDA GPUs.

Batches and their augmentation: :mod:`ahead.model.batches`; the settings: :mod:`ahead.model.trainconfig`;
which windows: :mod:`ahead.model.rows`; probabilities: :mod:`ahead.model.inference`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import torch
from torch import Tensor, nn
from torch.nn.parallel import DistributedDataParallel
from tqdm import tqdm

from ahead.data.windows import WindowSet
from ahead.errors import ConfigError
from ahead.model.batches import AugmentConfig, Tensors, batch_loss, near_weights
from ahead.model.calibrate import calibrate
from ahead.model.checkpoint import save_checkpoint
from ahead.model.distributed import Dist, single
from ahead.model.inference import predict
from ahead.model.net import IntentNet, Target, UnifiedNet, build
from ahead.model.resume import EpochLog, RunState, fingerprint, load_resume, restore, save_resume
from ahead.model.rows import phase_rows, split_episodes, window_rank
from ahead.model.trainconfig import TrainConfig

__all__ = [
    "AugmentConfig",
    "EpochLog",
    "TrainConfig",
    "TrainResult",
    "evaluate_loss",
    "phase_rows",
    "predict",
    "split_episodes",
    "train",
    "window_rank",
]


Stop = Literal["epochs", "early", "time", "steps"]


@dataclass
class TrainResult:
    net: IntentNet | UnifiedNet
    history: list[EpochLog] = field(default_factory=list)
    best_epoch: int = 0
    best_val_loss: float = math.inf
    best_val_top1: float = 0.0
    seconds: float = 0.0
    windows_seen: int = 0
    stopped: Stop = "epochs"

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


@dataclass
class _Plan:
    """Which windows a run trains and validates on, and how many steps its epochs take."""

    rows: npt.NDArray[np.bool_]  # every window of the run's targets and participants
    train_rows: int
    val_idx: Tensor
    epoch_rows: list[npt.NDArray[np.int64]]  # the windows of each epoch offset
    total_steps: int


def _plan(config: TrainConfig, windows: WindowSet) -> _Plan:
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
    epoch_rows = [
        np.flatnonzero(train_rows & (rank % config.epoch_stride == k)) for k in range(config.epoch_stride)
    ]
    steps_per_epoch = [math.ceil(len(r) / config.batch_size) for r in epoch_rows]
    return _Plan(
        rows=rows,
        train_rows=int(train_rows.sum()),
        val_idx=torch.from_numpy(np.flatnonzero(val & (rank % config.val_stride == 0))),
        epoch_rows=epoch_rows,
        total_steps=sum(steps_per_epoch[e % config.epoch_stride] for e in range(config.epochs)),
    )


class _Clock:
    """Training seconds, those of earlier sittings included."""

    def __init__(self, before: float) -> None:
        self.before, self.start = before, time.perf_counter()

    def __call__(self) -> float:
        return self.before + time.perf_counter() - self.start


def train(
    config: TrainConfig,
    windows: WindowSet,
    *,
    out: Path | None = None,
    checkpoint_to: Path | None = None,
    resume_from: Path | None = None,
    dist: Dist | None = None,
    progress: bool = True,
    log: Callable[[str], None] = print,
) -> TrainResult:
    """Train one model on ``windows`` (stride 1, as :func:`ahead.data.cache.cached_windows` gives).

    ``out`` gets the finished model (the best validated weights). ``checkpoint_to`` is the resume file
    kept up to date while training, ``resume_from`` one to continue (:mod:`ahead.model.resume`).
    ``dist`` is this process's rank of a data-parallel run (default: one process on ``config.device``);
    only rank 0 writes files and logs. The returned ``net`` is on the CPU, in eval mode.
    """
    dist = dist if dist is not None else single(config.device)
    if not dist.main:
        progress, log = False, _quiet
    run = _Run(config, windows, dist, checkpoint_to, log)
    if resume_from is not None:
        run.resume(resume_from)
    stop = run.loop(progress)
    state, net = run.state, run.net
    result = TrainResult(
        net=net,
        history=state.history,
        best_epoch=state.best_epoch,
        best_val_loss=state.best_val_loss,
        best_val_top1=state.best_val_top1,
        seconds=run.clock(),
        windows_seen=state.windows_seen,
        stopped=stop,
    )
    if state.best_state is not None:
        net.load_state_dict(state.best_state)
    net.eval().to("cpu")
    extra: dict[str, Any] = {}
    if config.calibrate and isinstance(net, IntentNet) and dist.main:
        extra["calibration"] = calibrate(net, config, windows)
        log(f"calibrated: temperature {extra['calibration']['temperature']:.3f}")
    if out is not None and dist.main:
        save_checkpoint(out, net, result.meta(config, windows, extra))
    return result


# The feature encoders of each model kind (parameter-name prefixes); the rest decides between candidates.
ENCODERS: dict[str, tuple[str, ...]] = {
    "relational": ("core.token.", "core.window."),
    "decoupled": ("hand.", "branch.entities."),
    "unified": ("hand.", "objects.", "slots."),
}


def _load_init(net: nn.Module, config: TrainConfig) -> None:
    """Fine-tuning: the weights of ``config.init``, whose model must be the one configured."""
    from ahead.model.checkpoint import load_checkpoint

    assert config.init is not None
    start, _ = load_checkpoint(config.init)
    theirs = start.args.model_dump()
    ours = config.model.model_dump()
    diff = {k: (theirs.get(k), v) for k, v in ours.items() if theirs.get(k) != v}
    if diff:
        raise ConfigError(
            f"init {config.init}: its model differs from the configured one in {diff} (theirs, ours): "
            "leave `model` out of the fine-tuning config, `ahead train --init` takes the checkpoint's"
        )
    net.load_state_dict(start.state_dict())


def _param_groups(net: nn.Module, config: TrainConfig) -> list[dict[str, Any]]:
    """One group at the full rate; the encoders at ``encoder_lr`` of it (frozen at 0)."""
    if config.encoder_lr == 1.0:
        return [{"params": list(net.parameters()), "scale": 1.0}]
    prefixes = ENCODERS[config.model.kind]
    encoder: list[nn.Parameter] = []
    rest: list[nn.Parameter] = []
    for name, p in net.named_parameters():
        (encoder if name.startswith(prefixes) else rest).append(p)
    if not encoder:
        raise ConfigError(f"encoder_lr: no encoder parameters found in a {config.model.kind} model")
    if config.encoder_lr == 0:
        for p in encoder:
            p.requires_grad_(False)
        return [{"params": rest, "scale": 1.0}]
    return [{"params": rest, "scale": 1.0}, {"params": encoder, "scale": config.encoder_lr}]


def _quiet(line: str) -> None:
    """The log of ranks other than 0."""


class _Run:
    """One sitting of a training run: what it trains with, and where it stands (``state``)."""

    def __init__(
        self,
        config: TrainConfig,
        windows: WindowSet,
        dist: Dist,
        checkpoint_to: Path | None,
        log: Callable[[str], None],
    ) -> None:
        self.config, self.dist, self.checkpoint_to, self.log = config, dist, checkpoint_to, log
        torch.manual_seed(config.seed)
        self.gen = torch.Generator().manual_seed(config.seed)
        if config.threads is not None:
            torch.set_num_threads(config.threads)
        self.plan = _plan(config, windows)
        target = str(config.model.target) if config.model.kind != "unified" else "unified"
        self.tensors = Tensors(windows, near_weights(windows, target, config.near_weight, config.near_band_m))
        self.data = fingerprint(windows)
        self.net = build(config.model)
        if config.init is not None:
            _load_init(self.net, config)
        self.net = self.net.to(dist.device)
        self.opt = torch.optim.AdamW(
            _param_groups(self.net, config), lr=config.lr, weight_decay=config.weight_decay
        )
        self.state = RunState()
        self.clock = _Clock(0.0)
        self.budget = None if config.max_minutes is None else config.max_minutes * 60.0
        self.ddp: DistributedDataParallel | None = None
        args, plan = config.model, self.plan
        log(
            f"training {args.kind}{'' if args.kind == 'unified' else ' ' + str(args.target)}"
            f"{f' on {dist.world} ranks' if dist.parallel else ''} ({dist.device}): "
            f"{plan.train_rows} windows ({len(plan.epoch_rows[0])} per epoch), {len(plan.val_idx)} "
            f"validation, participants {sorted(set(windows.participant[plan.rows].tolist()))}"
        )

    def resume(self, path: Path) -> None:
        """Continue the run whose resume file is ``path``."""
        self.state = s = restore(load_resume(path, self.config, self.data), self.net, self.opt, self.gen)
        self.log(f"resuming {path}: epoch {s.epoch + 1}, step {s.step}, {s.seconds / 60:.1f} min trained")

    def save(self) -> None:
        """Rewrite the resume file (rank 0)."""
        if self.checkpoint_to is None or not self.dist.main:
            return
        self.state.seconds = self.clock()
        save_resume(
            self.checkpoint_to,
            config=self.config,
            data=self.data,
            net=self.net,
            opt=self.opt,
            gen=self.gen,
            state=self.state,
        )

    def elapsed(self) -> float:
        """Training seconds, the same on every rank (they decide on the lr and the time budget); 0
        without a time budget (nothing then depends on the clock but logs and checkpoint times)."""
        return self.dist.max(self.clock()) if self.budget is not None else 0.0

    def loop(self, progress: bool) -> Stop:
        """Train epoch after epoch until a stop criterion; keep the resume file up to date."""
        config, state, dist = self.config, self.state, self.dist
        if dist.rank:  # other dropout on each rank (the batch generator stays the same on all)
            torch.manual_seed(config.seed + 7919 * dist.rank + state.step)
        self.ddp = _parallel(self.net, dist)
        self.clock = _Clock(state.seconds)  # this sitting's time counts from here
        while (stop := self.stop_reason()) is None:
            if state.order is None:  # a new epoch: every epoch_stride-th window at the next offset
                idx = torch.from_numpy(self.plan.epoch_rows[state.epoch % config.epoch_stride])
                state.order = idx[torch.randperm(len(idx), generator=self.gen)]
                state.position, state.epoch_loss, state.epoch_count = 0, 0.0, 0
                state.epoch_started = self.clock()
            cut = self.epoch(progress)
            if cut == "steps":  # as if killed: no validation, the resume file holds this very step
                stop = cut
                break
            self.validate(partial=cut == "time")
            if cut is None:
                state.epoch, state.order = state.epoch + 1, None
            self.save()
            if cut is not None:
                stop = cut
                break
        state.stopped = stop
        self.save()
        return stop

    def stop_reason(self) -> Stop | None:
        """Why the run ends before its next epoch (or before going on with the current one), if it does."""
        config, state = self.config, self.state
        if config.max_steps is not None and state.step >= config.max_steps:
            return "steps"
        if self.budget is not None and self.elapsed() > self.budget:
            return "time"
        if state.order is None and state.epoch >= config.epochs:
            return "epochs"
        if state.order is None and state.stale >= config.patience:
            return "early"
        return None

    def epoch(self, progress: bool) -> Literal["time", "steps"] | None:
        """Train on the rest of the current epoch; why it stopped before the epoch's end, if it did."""
        config, state, budget = self.config, self.state, self.budget
        assert state.order is not None
        self.net.train()
        next_save = self.clock() + config.checkpoint_minutes * 60.0
        bar = tqdm(
            range(state.position, len(state.order), config.batch_size),
            desc=f"epoch {state.epoch + 1}/{config.epochs}",
            unit="batch",
            disable=not progress,
            leave=False,
        )
        for s in bar:
            if config.max_steps is not None and state.step >= config.max_steps:
                return "steps"
            elapsed = self.elapsed()
            if budget is not None and elapsed > budget:
                return "time"
            p = max(state.step / max(self.plan.total_steps, 1), elapsed / budget if budget else 0.0)
            state.lr = _lr(config, min(p, 1.0))
            for g in self.opt.param_groups:
                g["lr"] = state.lr * g.get("scale", 1.0)
            batch_idx = state.order[s : s + config.batch_size]
            self.opt.zero_grad(set_to_none=True)
            (loss,) = self.dist.sum(self.gradients(batch_idx))
            torch.nn.utils.clip_grad_norm_(self.net.parameters(), 5.0)
            self.opt.step()
            state.step += 1
            state.position = s + len(batch_idx)
            state.epoch_loss += loss
            state.epoch_count += len(batch_idx)
            state.windows_seen += len(batch_idx)
            bar.set_postfix(loss=f"{state.epoch_loss / state.epoch_count:.3f}")
            if self.clock() >= next_save:
                self.save()
                next_save = self.clock() + config.checkpoint_minutes * 60.0
        return None

    def gradients(self, batch_idx: Tensor) -> float:
        """Accumulate the gradient of the batch's mean loss; the loss summed over this rank's windows.

        Every rank augments the whole batch (so the generator draws the same on all ranks, and as in
        one process) and trains on its slice in micro-batches; the last backward all-reduces (averages)
        the gradients, hence the weight ``world / len(batch)``: the average is the one-process gradient.
        """
        config, dist = self.config, self.dist
        b = self.tensors.batch(batch_idx, config.augment, self.gen)
        mine = dist.shard(len(batch_idx))
        weight = dist.world / len(batch_idx)
        if mine.start == mine.stop:  # fewer windows than ranks: take part in the all-reduce with none
            mine, weight = slice(0, 1), 0.0
        starts = range(mine.start, mine.stop, config.micro_batch)
        total = 0.0
        for k, m in enumerate(starts):
            end = min(m + config.micro_batch, mine.stop)
            part = {key: v[m:end].to(dist.device) for key, v in b.items()}
            local = self.ddp.no_sync() if self.ddp is not None and k < len(starts) - 1 else nullcontext()
            with local:
                with torch.autocast(dist.device.type, dtype=torch.bfloat16, enabled=config.bf16):
                    loss, _, _ = self.ddp(part) if self.ddp is not None else batch_loss(self.net, part)
                (loss * weight).backward()
            if weight:
                total += float(loss.detach())
        return total

    def validate(self, partial: bool) -> None:
        """Validate the weights after (part of) an epoch: history, best weights, patience."""
        state, val_idx = self.state, self.plan.val_idx
        mine = val_idx[self.dist.shard(len(val_idx))]
        loss_sum, correct = self.dist.sum(*_eval_sums(self.net, self.tensors, mine))
        n = len(val_idx)
        val_loss, val_top1 = (loss_sum / n, correct / n) if n else (math.nan, math.nan)
        train_loss = state.epoch_loss / max(state.epoch_count, 1)
        seconds = self.clock() - state.epoch_started
        entry = EpochLog(state.epoch + 1, train_loss, val_loss, val_top1, seconds, state.lr, partial)
        state.history.append(entry)
        improved = val_loss < state.best_val_loss
        self.log(
            f"epoch {entry.epoch:2d}  train {entry.train_loss:.3f}  val {val_loss:.3f}  "
            f"val top-1 {val_top1:.3f}  {entry.seconds:.0f} s{' (cut short)' if partial else ''}"
            f"{'  *' if improved else ''}"
        )
        if improved:
            state.best_val_loss, state.best_val_top1, state.best_epoch = val_loss, val_top1, entry.epoch
            state.best_state = {k: v.detach().to("cpu", copy=True) for k, v in self.net.state_dict().items()}
            state.stale = 0
        else:
            state.stale += 1


class _Objective(torch.nn.Module):
    """The summed loss of a batch as a module's forward: what DistributedDataParallel wraps."""

    def __init__(self, net: IntentNet | UnifiedNet) -> None:
        super().__init__()
        self.net = net

    def forward(self, b: dict[str, Tensor]) -> tuple[Tensor, Tensor, int]:
        return batch_loss(self.net, b)


def _parallel(net: IntentNet | UnifiedNet, dist: Dist) -> DistributedDataParallel | None:
    """``net``'s loss wrapped for data-parallel training, or None in one process."""
    if not dist.parallel:
        return None
    return DistributedDataParallel(
        _Objective(net),
        device_ids=[dist.device] if dist.device.type == "cuda" else None,
        forward_sync_buffers=False,  # the only buffers are constant positional encodings
        # A unified batch slice may hold no window of one phase, leaving that branch without gradient.
        # The relational ablation without the goal prior leaves that layer unused.
        find_unused_parameters=isinstance(net, UnifiedNet) or not net.args.goal_prior,
    )


def _lr(config: TrainConfig, progress: float) -> float:
    if progress < config.warmup:
        return config.lr * (progress / config.warmup + 1e-3)
    q = (progress - config.warmup) / (1 - config.warmup)
    return config.lr * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * q)))


def evaluate_loss(
    net: IntentNet | UnifiedNet, tensors: Tensors, idx: Tensor, batch: int = 50
) -> tuple[float, float]:
    """Mean cross-entropy and Top-1 accuracy on ``idx`` (no augmentation, float32)."""
    if len(idx) == 0:
        return math.nan, math.nan
    total, correct = _eval_sums(net, tensors, idx, batch)
    return total / len(idx), correct / len(idx)


@torch.no_grad()
def _eval_sums(
    net: IntentNet | UnifiedNet, tensors: Tensors, idx: Tensor, batch: int = 50
) -> tuple[float, int]:
    """Summed cross-entropy and number of correct Top-1 predictions on ``idx``, on the net's device."""
    net.eval()
    device = next(net.parameters()).device
    total, correct = 0.0, 0
    for s in range(0, len(idx), batch):
        b = {k: v.to(device) for k, v in tensors.batch(idx[s : s + batch], None, None).items()}
        loss, right, _ = batch_loss(net, b)
        total += float(loss)
        correct += int(right)
    return total, correct
