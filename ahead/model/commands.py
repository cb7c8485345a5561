"""``ahead train``, ``ahead calibrate`` and ``ahead export``: the offline side of the intent model
(``ahead eval``, which trains fold models, registers in ``ahead.eval.commands``).

Settings come from ``configs/train.yaml`` (a :class:`TrainConfig` plus the dataset), then ``--model``,
``--exclude`` and ``--set KEY=VALUE`` overrides, validated as one model so a typo names its key.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from ahead.errors import ConfigError

ROOT = Path(__file__).resolve().parent.parent.parent
TRAIN_CONFIG = ROOT / "configs" / "train.yaml"
FINETUNE_CONFIG = ROOT / "configs" / "finetune.yaml"
MODELS: dict[str, dict[str, Any]] = {
    "decoupled-object": {"kind": "decoupled", "target": "object"},
    "decoupled-slot": {"kind": "decoupled", "target": "slot"},
    "unified": {"kind": "unified", "target": None},
    "relational-object": {"kind": "relational", "target": "object"},
    "relational-slot": {"kind": "relational", "target": "slot"},
}


def add_train(sub: Any) -> None:
    """Register train on the ``ahead`` sub-parser."""
    train = sub.add_parser(
        "train",
        help="train an intent model on a dataset's windows",
        description="Train an intent model. The run keeps OUT's resume file (runs/m.pt: runs/m.resume.pt) "
        "up to date every checkpoint_minutes and at every epoch's end; --resume continues it, and "
        "max_minutes counts the training time of every sitting (resume with a larger --set "
        "max_minutes=... to train on). Data-parallel: torchrun --nproc-per-node N -m ahead train ... "
        "(gloo on CPUs, NCCL on one GPU per process).",
    )
    train.add_argument(
        "--model",
        choices=sorted(MODELS),
        help="what to train (default decoupled-object; with --init: its model)",
    )
    train.add_argument(
        "--init",
        type=Path,
        metavar="CHECKPOINT",
        help="fine-tune this checkpoint (e.g. weights/ahead-object.pt) on --dataset; the training settings "
        "default to configs/finetune.yaml's small-data recipe",
    )
    train.add_argument(
        "--out", type=Path, required=True, help="checkpoint to write (.pt); its resume file goes beside it"
    )
    train.add_argument(
        "--resume",
        type=Path,
        metavar="RESUME",
        help="continue the run of this resume file (e.g. runs/m.resume.pt), with the first sitting's "
        "--model, --dataset, --config and --set; epochs, max_minutes, max_steps, patience and how it "
        "computes (device, threads, micro_batch, bf16, checkpoint_minutes) may change",
    )
    common_flags(train)
    train.add_argument("--exclude", default="", help="participants to leave out, e.g. p1,p2")

    train.set_defaults(func=run)


def add_calibrate(csub: Any) -> None:
    """Register ``ahead calibrate model`` (in the calibrate group that ahead/cli.py makes)."""
    cal = csub.add_parser(
        "model", help="fit a per-phase checkpoint's temperature on its run's validation windows"
    )
    cal.add_argument("checkpoint", type=Path)
    cal.add_argument("--dataset", type=Path, required=True, help="the dataset the checkpoint trained on")
    cal.add_argument("--out", type=Path, required=True, help="calibrated checkpoint to write (.pt)")
    cal.set_defaults(func=run)


def add_offline(sub: Any) -> None:
    """Register export (after ``eval``, in ``ahead --help``)."""
    export = sub.add_parser("export", help="write a checkpoint as a single-file ONNX model")
    export.add_argument("checkpoint", type=Path)
    export.add_argument("--out", type=Path, required=True, help=".onnx file")
    export.add_argument("--target", choices=["object", "slot"], help="branch (needed for a unified model)")
    export.set_defaults(func=run)


def common_flags(p: argparse.ArgumentParser) -> None:
    """The flags of every command that trains: --dataset, --config, --set, --no-progress."""
    p.add_argument("--dataset", type=Path, help="dataset folder (default: the one in the train config)")
    p.add_argument(
        "--config", type=Path, help=f"training settings (default: {TRAIN_CONFIG.relative_to(ROOT)})"
    )
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="e.g. --set epochs=4")
    p.add_argument("--no-progress", action="store_true", help="no progress bars (logs only)")


def load_train_config(args: argparse.Namespace, model: dict[str, Any] | None = None) -> tuple[Any, Path]:
    """The training config of ``args`` (its file, --dataset, --set, --exclude) and the dataset folder."""
    from ahead.config import _set  # the same dotted-key rules as the service config
    from ahead.model.train import TrainConfig

    source = args.config or TRAIN_CONFIG
    try:
        data = yaml.safe_load(Path(source).read_text()) or {}
    except FileNotFoundError:
        raise ConfigError(f"training config {source} does not exist") from None
    if not isinstance(data, dict):
        raise ConfigError(f"training config {source} must hold a mapping")
    dataset = Path(args.dataset or data.pop("dataset", "data/paper"))
    data.pop("dataset", None)
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            raise ConfigError(f"--set {item!r}: write KEY=VALUE, e.g. --set epochs=4")
        _set(data, key, yaml.safe_load(value))
    if model is not None:
        data.setdefault("model", {}).update(model)
    if getattr(args, "exclude", ""):
        data["exclude"] = [p.strip() for p in args.exclude.split(",") if p.strip()]
    try:
        return TrainConfig.model_validate(data), dataset
    except ValidationError as exc:
        problems = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in exc.errors())
        raise ConfigError(f"training config {source}: {problems}") from None


def training_windows(dataset: Path, config: Any, progress: bool) -> Any:
    from ahead.data.cache import cached_windows

    return cached_windows(
        dataset, frames=config.model.frames, seconds=0.5, stride=1, max_gap_s=0.1, progress=progress
    )


def _train(args: argparse.Namespace) -> int:
    from ahead.model.checkpoint import CheckpointError
    from ahead.model.distributed import launch, main_first
    from ahead.model.resume import resume_path
    from ahead.model.train import train

    model = MODELS[args.model or "decoupled-object"]
    if args.init is not None:
        from ahead.model.checkpoint import load_checkpoint

        if args.resume is not None:
            raise ConfigError("--init starts a run and --resume continues one: give one of them")
        net, _ = load_checkpoint(args.init)
        model = net.args.model_dump()
        if args.config is None:
            args.config = FINETUNE_CONFIG
        if args.model is not None and any(model.get(k) != v for k, v in MODELS[args.model].items()):
            raise ConfigError(
                f"--model {args.model}: {args.init} is a {net.args.kind} {net.args.target} model"
            )
        configured = (yaml.safe_load(Path(args.config).read_text()) or {}).get("model") or {}
        clash = {k: (model.get(k), v) for k, v in configured.items() if model.get(k) != v}
        if clash:
            raise ConfigError(
                f"{args.config}: model {clash} (checkpoint, config) differs from {args.init}'s: fine-tuning "
                "keeps the checkpoint's model; leave `model` out of the fine-tuning config"
            )
        args.set = [*args.set, f"init={args.init}"]
    config, dataset = load_train_config(args, model)
    if args.resume is not None and not args.resume.exists():
        raise CheckpointError(
            f"--resume {args.resume} does not exist; `ahead train --out M.pt` keeps M.resume.pt beside M.pt"
        )
    state = resume_path(args.out)
    with launch(config.device) as dist:
        progress = not args.no_progress and dist.main
        with main_first(dist):  # rank 0 builds the window cache, the others read it
            windows = training_windows(dataset, config, progress)
        result = train(
            config,
            windows,
            out=args.out,
            checkpoint_to=state,
            resume_from=args.resume,
            dist=dist,
            progress=progress,
        )
    if dist.main:
        print(
            f"wrote {args.out}: best epoch {result.best_epoch}, validation top-1 {result.best_val_top1:.3f}, "
            f"{result.seconds / 60:.1f} min ({result.stopped}); continue with --resume {state}"
        )
    return 0


def run(args: argparse.Namespace) -> int:
    if args.command == "train":
        return _train(args)
    if args.command == "calibrate":
        from ahead.model.calibrate import calibrate
        from ahead.model.checkpoint import load_checkpoint, save_checkpoint
        from ahead.model.net import IntentNet
        from ahead.model.train import TrainConfig

        net, meta = load_checkpoint(args.checkpoint)
        if not isinstance(net, IntentNet):
            raise ConfigError(f"{args.checkpoint} is a unified model: calibrate the per-phase models only")
        if "calibration" in meta:
            raise ConfigError(f"{args.checkpoint} is calibrated already ({meta['calibration']})")
        config = TrainConfig.model_validate(meta["train"])
        windows = training_windows(args.dataset, config, True)
        meta["calibration"] = calibrate(net, config, windows)
        save_checkpoint(args.out, net, meta)
        print(f"wrote {args.out}: {json.dumps(meta['calibration'])}")
        return 0
    if args.command == "export":
        from ahead.model.checkpoint import load_checkpoint
        from ahead.model.export import export_onnx

        net, meta = load_checkpoint(args.checkpoint)
        target = args.target or net.args.target
        if target is None:
            raise ConfigError(f"{args.checkpoint} is a unified model: pass --target object or --target slot")
        extra = {
            "ahead.checkpoint": args.checkpoint.name,
            "ahead.participants": ",".join(meta.get("participants", [])),
        }
        path = export_onnx(net, target, args.out, metadata=extra)
        print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB, {target} model)")
        return 0
    raise AssertionError(args.command)
