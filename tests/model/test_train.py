"""Training, LOSO evaluation and the CLI on a tiny synthetic dataset (small models, a few steps)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch
import yaml

from ahead.cli import main
from ahead.data.cache import cached_windows
from ahead.data.dataset import generate_dataset
from ahead.data.windows import WindowPhase, WindowSet
from ahead.eval.loso import nearest_probs, run_loso
from ahead.model.batches import permute_candidates, rotate_yaw
from ahead.model.checkpoint import CheckpointError, load_checkpoint
from ahead.model.net import ModelArgs
from ahead.model.resume import resume_path
from ahead.model.train import TrainConfig, phase_rows, train, window_rank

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


def _quiet(line: str) -> None:
    pass


def _resumable(**kw: object) -> TrainConfig:
    # small batches: several steps per epoch, so a cut can fall inside one; dropout and augmentation
    # stay on, so the random states must travel with the resume file too
    return _config(epochs=3, batch_size=16, micro_batch=8, threads=1, **kw)


def test_an_interrupted_run_resumes_to_the_same_weights(tmp_path: Path, windows: WindowSet) -> None:
    whole = train(_resumable(), windows, progress=False, log=_quiet)
    per_epoch = whole.windows_seen // 3 // 16  # about; cut inside the second epoch
    state = tmp_path / "m.resume.pt"
    cut = train(_resumable(max_steps=per_epoch + 2), windows, checkpoint_to=state, progress=False, log=_quiet)
    assert cut.stopped == "steps" and len(cut.history) == 1  # killed mid-epoch: no validation of it
    saved = torch.load(state, weights_only=True)["state"]
    assert saved["epoch"] == 1 and 0 < saved["position"] < len(saved["order"])
    logs: list[str] = []
    out = tmp_path / "m.pt"
    again = train(
        _resumable(),
        windows,
        out=out,
        checkpoint_to=state,
        resume_from=state,
        progress=False,
        log=logs.append,
    )
    assert any("resuming" in line and "epoch 2" in line for line in logs)
    assert again.stopped == whole.stopped and again.windows_seen == whole.windows_seen
    assert [(h.epoch, h.train_loss, h.val_loss) for h in again.history] == [
        (h.epoch, h.train_loss, h.val_loss) for h in whole.history
    ]
    assert again.best_epoch == whole.best_epoch
    a, b = whole.net.state_dict(), again.net.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert again.seconds >= cut.seconds  # the time of both sittings
    net, meta = load_checkpoint(out)  # the finished checkpoint is what it always was
    assert all(torch.equal(a[k], v) for k, v in net.state_dict().items())
    assert meta["stopped"] == "epochs" and len(meta["history"]) == 3


def test_max_minutes_counts_the_time_of_earlier_sittings(tmp_path: Path, windows: WindowSet) -> None:
    state = tmp_path / "m.resume.pt"
    first = train(_resumable(max_steps=2), windows, checkpoint_to=state, progress=False, log=_quiet)
    assert first.windows_seen == 32
    payload = torch.load(state, weights_only=True)
    payload["state"]["seconds"] = 600.0  # as if the first sitting had trained for ten minutes
    torch.save(payload, state)
    spent = train(_resumable(max_minutes=5), windows, resume_from=state, progress=False, log=_quiet)
    assert spent.stopped == "time" and spent.windows_seen == 32 and spent.seconds >= 600
    more = train(
        _resumable(max_minutes=20, max_steps=4), windows, resume_from=state, progress=False, log=_quiet
    )
    assert more.stopped == "steps" and more.windows_seen == 64  # a larger budget trains on


def test_the_resume_file_is_rewritten_every_checkpoint_minutes(
    tmp_path: Path, windows: WindowSet, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ahead.model.train as train_module

    steps: list[int] = []
    real = train_module.save_resume

    def spy(path: Path, **kw: Any) -> None:
        steps.append(kw["state"].step)
        real(path, **kw)

    monkeypatch.setattr(train_module, "save_resume", spy)
    state = tmp_path / "m.resume.pt"
    train(_resumable(max_steps=3), windows, checkpoint_to=state, progress=False, log=_quiet)
    assert steps == [3]  # the default 3 minutes have not passed: only the stop writes it
    steps.clear()
    train(
        _resumable(max_steps=3, checkpoint_minutes=1e-9),
        windows,
        checkpoint_to=state,
        progress=False,
        log=_quiet,
    )
    assert steps == [1, 2, 3, 3] and not state.with_suffix(".pt.tmp").exists()


def test_resume_refuses_another_run_and_names_the_setting(tmp_path: Path, windows: WindowSet) -> None:
    state = tmp_path / "m.resume.pt"
    out = tmp_path / "m.pt"
    train(_resumable(max_steps=1), windows, out=out, checkpoint_to=state, progress=False, log=_quiet)
    assert resume_path(out) == state
    with pytest.raises(CheckpointError, match=r"model\.dim=16.*model\.dim=32.*--set model\.dim=16"):
        train(
            _resumable(model=ModelArgs(target="object", **{**SMALL, "dim": 32})),
            windows,
            resume_from=state,
            progress=False,
            log=_quiet,
        )
    with pytest.raises(CheckpointError, match=r"model\.target.*--model"):
        train(_resumable(model=ModelArgs(target="slot", **SMALL)), windows, resume_from=state, progress=False)
    with pytest.raises(CheckpointError, match=r"other windows"):
        train(_resumable(), windows.select(np.arange(len(windows) - 5)), resume_from=state, progress=False)
    with pytest.raises(CheckpointError, match="does not exist"):
        train(_resumable(), windows, resume_from=tmp_path / "none.pt", progress=False)
    with pytest.raises(CheckpointError, match="finished model checkpoint"):
        train(_resumable(), windows, resume_from=out, progress=False)
    with pytest.raises(CheckpointError, match="--resume"):
        load_checkpoint(state)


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
    turned = rotate_yaw(pts, yaw)
    # a rotation about the head's up axis (y) keeps lengths, heights and pairwise distances
    torch.testing.assert_close(turned.norm(dim=-1), pts.norm(dim=-1))
    torch.testing.assert_close(turned[..., 1], pts[..., 1])
    quarter = rotate_yaw(
        torch.tensor([[[0.0, 0.0, 1.0]]]), torch.tensor([math.pi / 2])
    )  # forward turns to the right
    torch.testing.assert_close(quarter, torch.tensor([[[1.0, 0.0, 0.0]]]), atol=1e-6, rtol=0)
    torch.testing.assert_close(torch.cdist(turned, turned), torch.cdist(pts, pts), atol=1e-5, rtol=1e-5)
    ent = torch.arange(2 * 10 * 4, dtype=torch.float32).reshape(2, 10, 4)
    mask = torch.zeros(2, 10, dtype=torch.bool)
    mask[0, :6], mask[1, :3] = True, True
    target = torch.tensor([4, 2])
    e2, m2, t2 = permute_candidates(ent, mask, target, gen)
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


def test_loso_fits_the_goal_baseline_per_fold_and_trains_the_relational_variant(
    tmp_path: Path, windows: WindowSet
) -> None:
    config = _config(epochs=1, model=ModelArgs(kind="relational", target="object", **SMALL))
    logs: list[str] = []
    result = run_loso(
        windows,
        tmp_path / "eval",
        methods=["nearest", "goal", "relational"],
        train_config=config,
        progress=False,
        log=logs.append,
    )
    text = result.report.read_text()
    assert "| goal |" in text and "| relational |" in text and "Controller thresholds (relational" in text
    assert (tmp_path / "eval" / "folds" / "p2" / "relational-slot.pt").exists()
    assert set(result.per_fold["goal"]) == {"p1", "p2"}
    assert all(0 <= v <= 1 for c in result.per_fold["goal"].values() for v in c.values())


def test_cli_train_export_eval(tmp_path: Path, dataset: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "train.yaml"
    cfg.write_text(yaml.safe_dump({"model": SMALL, "epochs": 1, "epoch_stride": 4, "bf16": False}))
    ckpt = tmp_path / "o.pt"
    common = ["--dataset", str(dataset), "--config", str(cfg), "--no-progress"]
    assert main(["train", "--model", "decoupled-object", "--out", str(ckpt), *common]) == 0
    assert "validation top-1" in capsys.readouterr().out
    # the run kept a resume file beside its checkpoint: a second sitting adds an epoch
    resume = ["--resume", str(tmp_path / "o.resume.pt")]
    assert main(["train", "--out", str(ckpt), *common, *resume, "--set", "epochs=2"]) == 0
    assert "resuming" in capsys.readouterr().out
    assert len(load_checkpoint(ckpt)[1]["history"]) == 2
    assert main(["train", "--model", "unified", "--out", str(ckpt), *common, *resume]) == 2
    assert "model.kind" in (err := capsys.readouterr().err) and "--model" in err
    assert main(["train", "--out", str(ckpt), *common, "--resume", str(tmp_path / "none.pt")]) == 2
    assert "does not exist" in capsys.readouterr().err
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


def test_near_windows_weigh_more_in_the_loss(windows: WindowSet) -> None:
    from ahead.model.batches import Tensors, batch_loss, near_weights
    from ahead.model.net import IntentNet

    assert near_weights(windows, "object", 1.0, (0.1, 0.35)) is None  # the default: every window 1
    w = near_weights(windows, "object", 3.0, (0.1, 0.35))
    assert w is not None and w.shape == (len(windows),)
    near = (windows.dist_object >= 0.1) & (windows.dist_object < 0.35)
    assert near.any() and (~near).any()
    assert np.all(w[near] == 3.0) and np.all(w[~near] == 1.0)
    slot = near_weights(windows, "slot", 2.0, (0.0, 0.2))
    assert slot is not None and np.array_equal(slot == 2.0, windows.dist_slot < 0.2)
    torch.manual_seed(0)
    net = IntentNet(ModelArgs(target="object", dim=16, heads=2, hidden=16)).eval()
    idx = torch.from_numpy(np.flatnonzero(phase_rows(windows, "object"))[:40])
    plain = batch_loss(net, Tensors(windows).batch(idx, None, None))[0]
    weighted = batch_loss(net, Tensors(windows, w).batch(idx, None, None))[0]
    b = Tensors(windows).batch(idx, None, None)
    per = torch.nn.functional.cross_entropy(
        net(b["hand"], b["head"], b["objects"], b["object_mask"]),
        torch.from_numpy(windows.object_target)[idx],
        reduction="none",
    )
    assert torch.allclose(plain, per.sum(), atol=1e-4)
    assert torch.allclose(weighted, (per * torch.from_numpy(w)[idx]).sum(), atol=1e-4)
