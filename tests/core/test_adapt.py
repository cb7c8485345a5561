"""Per-operator adaptation of the fusion gate (ahead.core.adapt): refit, leave-one-trial-out, the log."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ahead.core.adapt import (
    OPERATOR_NAME,
    AdaptConfig,
    OperatorLog,
    PhaseTrial,
    decide,
    thin,
)
from ahead.core.fusion import FEATURES, FusionParams, fusion_inputs


def trial(
    rng: np.random.Generator, *, releases_beside: bool, windows: int = 30, cands: int = 6
) -> PhaseTrial:
    """One phase of a trial. The model (feature 0) is right on most windows; for an operator who
    releases beside the target, it points at the neighbour next to the target on the last third of
    the approach, where the palm's distance still favours the target."""
    y = int(rng.integers(0, cands))
    other = (y + 1) % cands
    s = np.linspace(1.0, 0.0, windows)  # remaining path
    d = np.empty((windows, cands))
    d[:] = rng.uniform(0.3, 0.7, size=cands)
    d[:, y] = 0.02 + 0.6 * s
    d[:, other] = 0.07 + 0.6 * s
    logits = rng.normal(0, 0.5, size=(windows, cands))
    wrong = releases_beside & (s < 0.35)
    logits[np.arange(windows), np.where(wrong, other, y)] += 2.5
    logp = logits - np.log(np.exp(logits).sum(axis=1, keepdims=True))
    goal = np.zeros((windows, cands, 5))
    goal[..., 0] = d
    goal[..., 1] = np.log(d + 0.02)
    x = fusion_inputs(logp, goal, np.zeros((windows, cands, 4))).astype(np.float32)
    return PhaseTrial(x, np.ones((windows, cands), dtype=bool), y)


def test_too_few_trials_serve_the_global_gate() -> None:
    rng = np.random.default_rng(0)
    prior = FusionParams.identity()
    d = decide([trial(rng, releases_beside=True) for _ in range(2)], prior, AdaptConfig(min_trials=3))
    assert not d.applied and d.params == prior and d.trials == 2 and math.isnan(d.loo_top1)
    assert "too few" in d.describe()


def test_an_operator_the_global_gate_misreads_gets_an_adapted_gate() -> None:
    rng = np.random.default_rng(1)
    trials = [trial(rng, releases_beside=True) for _ in range(10)]
    d = decide(trials, FusionParams.identity())
    assert d.applied and d.loo_top1 > d.base_top1 + 0.1, d.describe()
    assert d.params != FusionParams.identity()
    assert "applied" in d.describe()


def test_a_well_modelled_operator_keeps_the_global_gate() -> None:
    rng = np.random.default_rng(2)
    trials = [trial(rng, releases_beside=False) for _ in range(10)]
    d = decide(trials, FusionParams.identity())
    assert d.base_top1 == 1.0  # nothing to gain ...
    assert not d.applied and d.params == FusionParams.identity()  # ... so nothing changes


def test_leave_one_out_beyond_max_folds_uses_folds_of_whole_trials() -> None:
    rng = np.random.default_rng(3)
    trials = [trial(rng, releases_beside=True, windows=10) for _ in range(25)]
    d = decide(trials, FusionParams.identity(), AdaptConfig(max_folds=5, max_trials=20))
    assert d.trials == 20 and d.applied


def test_thin_keeps_evenly_spaced_windows_and_the_last() -> None:
    x = np.arange(100, dtype=np.float64)[:, None, None] * np.ones((1, 2, len(FEATURES)))
    m = np.ones((100, 2), dtype=bool)
    tx, tm = thin(x, m, 10)
    assert len(tx) == 10 and tx[0, 0, 0] == 0 and tx[-1, 0, 0] == 99 and tm.shape == (10, 2)
    assert thin(x[:5], m[:5], 10)[0].shape[0] == 5


def test_a_trial_must_name_a_valid_candidate() -> None:
    x = np.zeros((3, 4, len(FEATURES)), np.float32)
    mask = np.ones((3, 4), bool)
    mask[:, 2] = False
    with pytest.raises(ValueError, match="target 2 is not a valid candidate"):
        PhaseTrial(x, mask, 2)
    with pytest.raises(ValueError, match="do not match"):
        PhaseTrial(x, mask[:, :3], 0)


def test_the_log_keeps_the_newest_trials_and_round_trips(tmp_path: Path) -> None:
    rng = np.random.default_rng(4)
    log = OperatorLog(name="alice")
    for _ in range(5):
        log.add("object", trial(rng, releases_beside=True, windows=5), max_trials=3)
    log.add("slot", trial(rng, releases_beside=False, windows=4, cands=8), max_trials=3)
    path = tmp_path / "operators" / "alice.npz"
    log.save(path)
    assert not path.with_name("alice.npz.tmp").exists()
    back = OperatorLog.load(path)
    assert back.name == "alice" and [len(back.trials[p]) for p in ("object", "slot")] == [3, 1]
    for a, b in zip(log.trials["object"], back.trials["object"], strict=True):
        assert np.array_equal(a.x, b.x) and np.array_equal(a.mask, b.mask) and a.target == b.target


def test_an_unreadable_log_names_the_file_and_the_fix(tmp_path: Path) -> None:
    path = tmp_path / "bob.npz"
    path.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match=r"bob\.npz: unreadable operator log .*delete it"):
        OperatorLog.load(path)
    np.savez(path, format=np.array("something-else"), features=np.array(["x"]))
    with pytest.raises(ValueError, match="not an AHEAD operator log"):
        OperatorLog.load(path)


@pytest.mark.parametrize("name", ["alice", "P07", "lab-2.op_3", "a" * 64])
def test_operator_names_that_are_safe_file_names(name: str) -> None:
    assert OPERATOR_NAME.match(name)


@pytest.mark.parametrize("name", ["", "../etc", ".hidden", "a/b", "a b", "a" * 65, "é"])
def test_operator_names_that_are_refused(name: str) -> None:
    assert not OPERATOR_NAME.match(name)
