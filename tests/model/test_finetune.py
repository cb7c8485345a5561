"""Fine-tuning (`ahead train --init`): the start is the checkpoint's weights, the encoders move at
``encoder_lr`` of the rate (frozen at 0), a mismatched model is refused, and `ahead eval --checkpoints`
gives the before/after table."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch
import yaml

from ahead.cli import main
from ahead.data.cache import cached_windows
from ahead.data.dataset import generate_dataset
from ahead.data.windows import WindowSet
from ahead.model.checkpoint import load_checkpoint
from ahead.model.net import ModelArgs
from ahead.model.train import ENCODERS, TrainConfig, train

SMALL = {"kind": "relational", "dim": 16, "heads": 2, "hidden": 16, "dropout": 0.0}


@pytest.fixture(scope="module")
def dataset(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ds") / "tiny"
    generate_dataset(out, participants=["p3"], scenes=2, trials=3, seed=5, workers=1, progress=False)
    return out


@pytest.fixture(scope="module")
def windows(dataset: Path) -> WindowSet:
    torch.set_num_threads(1)
    return cached_windows(dataset, progress=False)


def _config(target: str, **kw: object) -> TrainConfig:
    base: dict[str, object] = {
        "model": ModelArgs(target=target, **SMALL),  # type: ignore[arg-type]
        "epochs": 1,
        "epoch_stride": 4,
        "bf16": False,
        "calibrate": False,
    }
    return TrainConfig.model_validate({**base, **kw})


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory, windows: WindowSet) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("base")
    paths = {}
    for target in ("object", "slot"):
        paths[target] = out / f"{target}.pt"
        train(_config(target), windows, out=paths[target], progress=False, log=lambda _: None)
    return paths


def _encoder(name: str) -> bool:
    return name.startswith(ENCODERS["relational"])


@pytest.mark.parametrize("encoder_lr", [0.0, 0.1])
def test_fine_tuning_starts_from_the_checkpoint_and_scales_the_encoder(
    windows: WindowSet, base: dict[str, Path], tmp_path: Path, encoder_lr: float
) -> None:
    start = dict(load_checkpoint(base["object"])[0].named_parameters())
    config = _config("object", init=base["object"], encoder_lr=encoder_lr, lr=1e-3)
    result = train(config, windows, out=tmp_path / "ft.pt", progress=False, log=lambda _: None)
    after = dict(result.net.named_parameters())
    moved = {k: not torch.equal(start[k], after[k]) for k in start}
    assert any(moved[k] for k in moved if not _encoder(k))  # the decision layers moved
    if encoder_lr == 0:
        assert not any(moved[k] for k in moved if _encoder(k))  # frozen
    else:
        assert any(moved[k] for k in moved if _encoder(k))
    meta = load_checkpoint(tmp_path / "ft.pt")[1]
    assert meta["train"]["init"] == str(base["object"]) and meta["train"]["encoder_lr"] == encoder_lr


def test_cli_fine_tune_and_the_before_after_table(
    dataset: Path, base: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tmp_path / "ft.yaml"
    cfg.write_text(yaml.safe_dump({"epochs": 1, "epoch_stride": 4, "bf16": False, "calibrate": False}))
    common = ["--dataset", str(dataset), "--config", str(cfg), "--no-progress"]
    for target in ("object", "slot"):
        out = tmp_path / f"ft-{target}.pt"
        assert main(["train", "--init", str(base[target]), "--out", str(out), *common]) == 0
        assert load_checkpoint(out)[0].args == load_checkpoint(base[target])[0].args  # the checkpoint's model
    capsys.readouterr()
    # the checkpoint's model is the model: another one in the config is refused, naming the field
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"epochs": 1, "model": {"dim": 32}}))
    args = [
        "train",
        "--init",
        str(base["object"]),
        "--out",
        str(tmp_path / "x.pt"),
        "--dataset",
        str(dataset),
    ]
    assert main([*args, "--config", str(bad), "--no-progress"]) == 2
    assert "dim" in capsys.readouterr().err
    assert main([*args, "--resume", str(tmp_path / "x.resume.pt")]) == 2
    assert "--init starts a run" in capsys.readouterr().err
    # before / after on the operator's data
    before = f"before={base['object']},{base['slot']}"
    after = f"after={tmp_path / 'ft-object.pt'},{tmp_path / 'ft-slot.pt'}"
    out = tmp_path / "eval"
    ev = ["eval", "--dataset", str(dataset), "--checkpoints", before, "--checkpoints", after]
    assert main([*ev, "--out", str(out), "--no-progress"]) == 0
    table = capsys.readouterr().out
    assert "before obj T1/T3" in table and "after obj T1/T3" in table and "nearest obj" in table
    assert "after against before" in table and "95 % interval" in table  # the paired per-trial comparison
    assert (out / "metrics.json").is_file()
