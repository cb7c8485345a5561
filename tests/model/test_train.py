"""Training, LOSO evaluation and the CLI on a tiny synthetic dataset (small models, a few steps)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from ahead.cli import main
from ahead.data.cache import cached_windows
from ahead.data.dataset import generate_dataset
from ahead.data.windows import WindowPhase, WindowSet
from ahead.eval.loso import nearest_probs, run_loso
from ahead.model.checkpoint import CheckpointError, load_checkpoint
from ahead.model.net import ModelArgs
from ahead.model.train import TrainConfig, _permute, _yaw, phase_rows, train, window_rank

SMALL = {"dim": 16, "heads": 2, "hidden": 16}


@pytest.fixture(scope="module")
def dataset(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ds") / "tiny"
    generate_dataset(out, participants=["p1", "p2"], scenes=2, trials=2, seed=3, workers=1, progress=False)
    return out


@pytest.fixture(scope="module")
def windows(dataset: Path) -> WindowSet:
    torch.set_num_threads(1)
    return cached_windows(dataset, progress=False)


def _config(**kw: object) -> TrainConfig:
    base: dict[str, object] = {
        "model": ModelArgs(target="object", **SMALL),
        "epochs": 2,
        "epoch_stride": 4,
        "bf16": False,
    }
    return TrainConfig.model_validate({**base, **kw})


def test_cache_is_reused_and_keyed_by_the_manifest(dataset: Path, windows: WindowSet) -> None:
    files = list((dataset / "cache").glob("windows-*.npz"))
    assert len(files) == 1
    again = cached_windows(dataset, progress=False)
    assert np.array_equal(again.hand, windows.hand)
    # window ranks count up within each episode
    rank = window_rank(windows)
    assert rank[0] == 0 and np.all(rank[np.r_[False, np.diff(windows.episode) == 0]] > 0)


def test_training_writes_a_checkpoint_that_rebuilds_the_model(tmp_path: Path, windows: WindowSet) -> None:
    out = tmp_path / "m.pt"
    result = train(_config(), windows, out=out, progress=False, log=lambda s: None)
    assert len(result.history) == 2 and result.best_epoch in (1, 2)
    net, meta = load_checkpoint(out)
    assert net.args == ModelArgs(target="object", **SMALL)
    assert meta["participants"] == ["p1", "p2"] and meta["train"]["epochs"] == 2
    x = torch.from_numpy(windows.hand[:4])
    with torch.no_grad():
        a = net(
            x,
            torch.from_numpy(windows.head[:4]),
            torch.from_numpy(windows.objects[:4]),
            torch.from_numpy(windows.object_mask[:4]),
        )
        b = result.net(
            x,
            torch.from_numpy(windows.head[:4]),
            torch.from_numpy(windows.objects[:4]),
            torch.from_numpy(windows.object_mask[:4]),
        )
    torch.testing.assert_close(a, b)


def test_training_is_seeded(windows: WindowSet) -> None:
    a = train(_config(epochs=1), windows, progress=False, log=lambda s: None)
    b = train(_config(epochs=1), windows, progress=False, log=lambda s: None)
    assert a.history[0].train_loss == b.history[0].train_loss


def test_unified_and_slot_models_train_and_exclusion_is_honoured(windows: WindowSet) -> None:
    r = train(
        _config(model=ModelArgs(kind="unified", target=None, **SMALL), epochs=1),
        windows,
        progress=False,
        log=lambda s: None,
    )
    assert np.isfinite(r.history[0].train_loss)
    with pytest.raises(ValueError, match="no training windows"):
        train(_config(exclude=("p1", "p2")), windows, progress=False, log=lambda s: None)


def test_a_bad_checkpoint_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(CheckpointError, match="does not exist"):
        load_checkpoint(tmp_path / "none.pt")
    (tmp_path / "junk.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="not a readable"):
        load_checkpoint(tmp_path / "junk.pt")


def test_augmentation_is_a_rigid_relabelling() -> None:
    gen = torch.Generator().manual_seed(0)
    pts = torch.randn(4, 7, 3)
    yaw = torch.tensor([0.0, 0.5, -1.0, 3.0])
    turned = _yaw(pts, yaw)
    # a rotation about the head's up axis (y) keeps lengths, heights and pairwise distances
    torch.testing.assert_close(turned.norm(dim=-1), pts.norm(dim=-1))
    torch.testing.assert_close(turned[..., 1], pts[..., 1])
    quarter = _yaw(
        torch.tensor([[[0.0, 0.0, 1.0]]]), torch.tensor([math.pi / 2])
    )  # forward turns to the right
    torch.testing.assert_close(quarter, torch.tensor([[[1.0, 0.0, 0.0]]]), atol=1e-6, rtol=0)
    torch.testing.assert_close(torch.cdist(turned, turned), torch.cdist(pts, pts), atol=1e-5, rtol=1e-5)
    ent = torch.arange(2 * 10 * 4, dtype=torch.float32).reshape(2, 10, 4)
    mask = torch.zeros(2, 10, dtype=torch.bool)
    mask[0, :6], mask[1, :3] = True, True
    target = torch.tensor([4, 2])
    e2, m2, t2 = _permute(ent, mask, target, gen)
    assert torch.equal(m2, mask)  # padding stays last
    for row in range(2):
        torch.testing.assert_close(e2[row, t2[row]], ent[row, target[row]])  # the target follows its row
        assert sorted(e2[row][m2[row]][:, 0].tolist()) == sorted(ent[row][mask[row]][:, 0].tolist())


def test_nearest_and_loso_end_to_end(tmp_path: Path, windows: WindowSet) -> None:
    rows = phase_rows(windows, "slot")
    probs = nearest_probs(windows, "slot", rows)
    assert np.all(probs.sum(1) == 1) and np.all(probs[~windows.slot_mask[rows]] == 0)
    assert np.all(phase_rows(windows, "object") == (windows.phase == WindowPhase.PRE_GRASP))
    config = _config(epochs=1)
    result = run_loso(
        windows,
        tmp_path / "eval",
        methods=["nearest", "decoupled"],
        train_config=config,
        progress=False,
        log=lambda s: None,
    )
    text = result.report.read_text()
    assert "| nearest |" in text and "| decoupled |" in text and "accuracy_vs_distance.png" in text
    assert (tmp_path / "eval" / "folds" / "p1" / "decoupled-object.pt").exists()
    assert set(result.per_fold["decoupled"]) == {"p1", "p2"}
    # a second run reuses the fold models instead of training again
    logs: list[str] = []
    run_loso(
        windows,
        tmp_path / "eval",
        methods=["decoupled"],
        train_config=config,
        progress=False,
        log=logs.append,
    )
    assert sum("reusing" in line for line in logs) == 4


def test_cli_train_export_eval(tmp_path: Path, dataset: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "train.yaml"
    cfg.write_text(yaml.safe_dump({"model": SMALL, "epochs": 1, "epoch_stride": 4, "bf16": False}))
    ckpt = tmp_path / "o.pt"
    common = ["--dataset", str(dataset), "--config", str(cfg), "--no-progress"]
    assert main(["train", "--model", "decoupled-object", "--out", str(ckpt), *common]) == 0
    assert "validation top-1" in capsys.readouterr().out
    assert (
        main(["train", "--model", "unified", "--out", str(tmp_path / "u.pt"), *common, "--set", "epohcs=3"])
        == 2
    )
    assert "epohcs" in capsys.readouterr().err
    assert main(["export", str(tmp_path / "u.pt"), "--out", str(tmp_path / "u.onnx")]) == 2
    assert main(["export", str(ckpt), "--out", str(tmp_path / "o.onnx")]) == 0
    assert (tmp_path / "o.onnx").exists()
    service = tmp_path / "service.yaml"
    service.write_text("intent:\n  type: nearest\n# keep me\n")
    out = tmp_path / "ev"
    assert (
        main(["eval", "--methods", "nearest", "--out", str(out), "--write-config", str(service), *common])
        == 0
    )
    text = service.read_text()
    assert "# keep me" in text and "thresholds:" in text and "source:" in text
