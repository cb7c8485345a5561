"""The goal fit and the held-out evaluation on a tiny dataset (through the CLI, as a user runs them)."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from ahead.cli import main
from ahead.core.goal import GoalModel, GoalParams
from ahead.data.cache import cached_windows
from ahead.data.dataset import generate_dataset
from ahead.eval.goalfit import filtered, fit_goal, goal_probs
from ahead.eval.heldout import (
    Targets,
    bin_rows,
    check_targets,
    cue_margin,
    evaluate_sets,
    goal_predictor,
    nearest_predictor,
    score_set,
    set_bins,
    worst_bin,
    worst_bin_line,
)
from ahead.eval.loso import nearest_probs
from ahead.eval.metrics import DIST_BINS, TIME_BINS, PhaseMetrics, accuracy_curve, bin_labels, phase_metrics
from ahead.model.train import phase_rows


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("held") / "tiny"
    generate_dataset(
        out,
        participants=["broad:1", "broad:2"],
        scenes=2,
        trials=3,
        seed=1,
        workers=1,
        progress=False,
        mix="broad",
    )
    return out


def test_the_filter_resets_at_every_episode() -> None:
    logits = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    mask = np.ones((3, 2), bool)
    p = filtered(logits, mask, np.array([0, 0, 1]), np.array([0.0, 0.1, 0.2]), tau_s=10.0)
    assert p[1, 0] > 0.5  # the first episode still remembers its first window
    assert p[2, 1] == pytest.approx(np.exp(1) / (1 + np.exp(1)))  # the second starts afresh


def test_the_fit_beats_the_untuned_weights_on_its_own_windows(tiny: Path) -> None:
    w = cached_windows(tiny, progress=False)
    model = fit_goal(w)
    assert model.about["participants"] == ["broad:1", "broad:2"]
    untuned = GoalModel(object=GoalParams(tau_s=0.0), slot=GoalParams(tau_s=0.0))
    for t in ("object", "slot"):
        rows = phase_rows(w, t)
        _, _, tgt = w.candidates(t)
        nll = {}
        for name, m in (("fitted", model), ("untuned", untuned)):
            p = goal_probs(w, t, rows, m)
            nll[name] = float(-np.log(np.maximum(p[np.arange(len(p)), tgt[rows]], 1e-9)).mean())
        assert nll["fitted"] <= nll["untuned"] + 1e-6
    excluded = fit_goal(w, exclude=["broad:2"])
    assert excluded.about["participants"] == ["broad:1"]


def test_scores_reports_and_targets(tiny: Path, tmp_path: Path) -> None:
    w = cached_windows(tiny, progress=False)
    GoalModel().save(tmp_path / "g.json")
    methods = {"nearest": nearest_predictor, "goal": goal_predictor(tmp_path / "g.json")}
    results = score_set(w, methods)
    rows = phase_rows(w, "object")
    assert np.array_equal(nearest_predictor(w, "object", rows), nearest_probs(w, "object", rows))
    checks = check_targets(results, "goal", dense=True)
    assert any(name.startswith("dense") for name, _, _ in checks)
    assert all(isinstance(ok, bool) for _, ok, _ in checks)
    data = evaluate_sets({"a": w}, methods, tmp_path / "out", primary="goal", progress=False)
    assert "targets" in data["sets"]["a"] and (tmp_path / "out" / "report.md").exists()
    for phase in ("object", "slot"):
        n = results["goal"][phase].n_windows
        for axis in ("distance", "time"):
            rows = data["sets"]["a"]["bins"][phase][axis]
            assert len(rows) == 6 and all(set(r["top1"]) == {"nearest", "goal"} for r in rows)
            if axis == "distance":
                assert sum(r["n"] for r in rows) == n  # every scored window lies in a distance bin
    assert (tmp_path / "out" / "a" / "accuracy_by_bin.png").exists()


def test_the_cli_fits_scores_and_writes_thresholds(
    tiny: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    params = tmp_path / "goal.json"
    assert main(["goal", "fit", "--dataset", str(tiny), "--out", str(params)]) == 0
    assert json.loads(params.read_text())["format"] == "ahead-goal"
    config = tmp_path / "service.yaml"
    config.write_text("intent: {type: goal}\n")
    out = tmp_path / "report"
    argv = ["heldout", "--set", f"tiny={tiny}", "--goal", str(params), "--out", str(out), "--no-progress"]
    assert main([*argv, "--write-config", str(config)]) == 0
    assert "thresholds:" in config.read_text() and "tiny" in config.read_text()
    assert "| tiny |" in (out / "report.md").read_text()
    capsys.readouterr()
    assert main([*argv, "--families", "tiny,again", "--set", f"again={tiny}", "--min-bin-windows", "5"]) == 0
    printed = capsys.readouterr().out
    assert "tiny object: worst distance bin" in printed and "again slot: worst distance bin" in printed
    assert "### Worst family" in printed
    saved = json.loads((out / "metrics.json").read_text())
    assert saved["min_bin_windows"] == 5 and saved["worst_family"]["families"] == ["tiny", "again"]
    assert main([*argv, "--families", "nope"]) == 2
    assert main([*argv, "--primary", "nope"]) == 2
    assert main(["heldout", "--set", "oops", "--out", str(out)]) == 2
    assert "NAME=VALUE" in capsys.readouterr().err


# --- per-bin report, margins, the count rule, worst bin and worst family (hand-built metrics) ---------

# Three groups of windows: (palm distance m, time to event s, windows). Group C has fewer than 100.
GROUPS = ((0.05, 0.1, 200), (0.15, 0.4, 150), (0.25, 2.0, 50))


def _pm(correct_per_group: tuple[int, int, int]) -> PhaseMetrics:
    """Phase metrics of windows in GROUPS, ``correct_per_group`` of each group right (wrong ones first in
    each group's episode, so the flip rate is 0)."""
    correct, dist, tte, episode = [], [], [], []
    for g, ((d, t, n), k) in enumerate(zip(GROUPS, correct_per_group, strict=True)):
        correct += [False] * (n - k) + [True] * k
        dist += [d] * n
        tte += [t] * n
        episode += [g] * n
    c = np.array(correct)
    probs = np.where(c[:, None], [[1.0, 0.0]], [[0.0, 1.0]])
    centroids = np.zeros((len(c), 2, 3))
    centroids[:, 1, 0] = 1.0  # 1 m apart: neighbour-aware Top-3 equals Top-1
    return phase_metrics(
        probs,
        np.ones((len(c), 2), bool),
        np.zeros(len(c), np.int64),
        centroids,
        np.array(dist),
        np.array(tte),
        np.array(episode),
        np.arange(len(c)) * 0.1,
    )


# Per group (A, B, C) correct windows; overall Top-1 is the sum over 400.
BAD = {"nearest": (160, 135, 50), "goal": (180, 90, 25), "ahead": (190, 120, 0)}  # ahead 0.775
GOOD = {"nearest": (160, 120, 50), "goal": (180, 135, 25), "ahead": (200, 150, 40)}  # ahead 0.975


def _results(counts: dict[str, tuple[int, int, int]]) -> dict[str, dict[str, PhaseMetrics]]:
    return {m: {"object": _pm(c), "slot": _pm(c)} for m, c in counts.items()}


def test_bin_labels_and_edges() -> None:
    assert bin_labels(DIST_BINS, 2) == ["0-0.10", "0.10-0.20", "0.20-0.30", "0.30-0.45", "0.45-0.70", ">0.70"]
    assert bin_labels(TIME_BINS, 1) == ["0-0.3", "0.3-0.6", "0.6-0.9", "0.9-1.2", "1.2-1.6", ">1.6"]
    c = accuracy_curve(np.array([0.0, 0.0999, 0.10, 0.7, 5.0]), np.array([1, 0, 1, 1, 0], bool), DIST_BINS, 1)
    assert c.n.tolist() == [2, 1, 0, 0, 0, 2]  # half-open [lo, hi); the last bin has no upper end
    assert c.k.tolist() == [1, 1, 0, 0, 0, 1]


def test_bins_margins_and_the_count_rule() -> None:
    res = _results(BAD)
    assert res["ahead"]["object"].top1 == pytest.approx(310 / 400)
    rows = bin_rows(res, "object", "distance", "ahead")
    assert [r.label for r in rows] == bin_labels(DIST_BINS, 2)
    assert [r.n for r in rows] == [200, 150, 50, 0, 0, 0]
    a, b, c = rows[:3]
    assert a.top1 == pytest.approx({"nearest": 0.80, "goal": 0.90, "ahead": 0.95})
    assert (a.margin, a.cue, a.counted) == (pytest.approx(0.05), "goal", True)
    assert (b.margin, b.cue, b.counted) == (pytest.approx(-0.10), "nearest", True)
    assert (c.margin, c.cue, c.counted) == (pytest.approx(-1.0), "nearest", False)  # 50 < 100 windows
    assert all(r.margin is None and not r.counted for r in rows[3:])  # empty bins
    worst = worst_bin(rows)
    assert worst is not None and worst.label == "0.10-0.20"  # not 0.20-0.30: it has only 50 windows
    lowered = worst_bin(bin_rows(res, "object", "distance", "ahead", min_windows=50))
    assert lowered is not None and lowered.label == "0.20-0.30"
    assert worst_bin(bin_rows(res, "object", "distance", "ahead", min_windows=201)) is None
    time_rows = bin_rows(res, "object", "time", "ahead")
    assert [r.n for r in time_rows] == [200, 150, 0, 0, 0, 50]
    line = worst_bin_line("bad", "object", set_bins(res, "ahead")["object"], "ahead", 100)
    assert line == (
        "bad object: worst distance bin 0.10-0.20 m: -0.100 (ahead 0.80, best cue nearest 0.90, "
        "150 windows); worst time bin 0.3-0.6 s: -0.100 (ahead 0.80, best cue nearest 0.90, 150 windows)"
    )
    assert cue_margin({"ahead": 0.8, "nearest": 0.7, "goal": 0.75}, "ahead") == (pytest.approx(0.05), "goal")
    assert cue_margin({"ahead": 0.8, "goal": 0.75}, "ahead") == (pytest.approx(0.05), "goal")
    assert cue_margin({"ahead": 0.8}, "ahead") is None


def test_issue_22_targets() -> None:
    good = dict((t, (ok, v)) for t, ok, v in check_targets(_results(GOOD), "ahead"))
    assert all(ok for ok, _ in good.values()), good
    assert good["object Top-1 >= max(Nearest, goal) + 0.05"][1] == "+0.125 (best cue goal)"
    row = "object Top-1 >= max(Nearest, goal) -0.02 in every distance bin with >= 100 windows"
    # +0.100 in 0-0.10 and 0.10-0.20 (the nearer wins the tie); 0.20-0.30 (-0.200) is sparse
    assert good[row] == (True, "worst 0-0.10 m: +0.100 (n=200, best cue goal)")
    strict = dict(
        (t, ok) for t, ok, _ in check_targets(_results(GOOD), "ahead", bar=Targets(min_bin_windows=50))
    )
    assert not strict[row.replace(">= 100", ">= 50")]  # with the sparse bin counted it fails
    bad = dict((t, ok) for t, ok, _ in check_targets(_results(BAD), "ahead"))
    assert not bad["object Top-1 >= max(Nearest, goal) + 0.05"]  # 0.775 - 0.8625
    assert not bad[row]  # 0.10-0.20: -0.10
    assert bad["object Top-1 >= 0.76"] and not bad["slot Top-1 >= 0.8"] and not bad["Top-3 >= 0.9 (both)"]
    assert bad["Flip <= 0.3/s (both)"]
    without = _results(GOOD)
    del without["goal"]
    names = [t for t, _, _ in check_targets(without, "ahead")]
    assert names == [
        "object Top-1 >= 0.76",
        "slot Top-1 >= 0.8",
        "Top-3 >= 0.9 (both)",
        "Flip <= 0.3/s (both)",
    ]


def test_report_json_worst_bin_and_worst_family(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import ahead.eval.heldout as heldout

    worse = {"nearest": (200, 150, 50), "goal": (180, 135, 25), "ahead": (100, 75, 25)}  # ahead 0.5
    scored = {"good": _results(GOOD), "bad": _results(BAD), "worse": _results(worse)}
    monkeypatch.setattr(heldout, "score_set", lambda windows, methods: scored[windows.name])
    sets = {n: SimpleNamespace(name=n, episode=np.arange(3)) for n in scored}
    methods = {m: nearest_predictor for m in ("nearest", "goal", "ahead")}
    out = tmp_path / "out"
    data = evaluate_sets(
        sets,  # type: ignore[arg-type]
        methods,
        out,
        primary="ahead",
        families=("good", "bad"),  # "worse" is not a family
        progress=False,
    )
    saved = json.loads((out / "metrics.json").read_text())
    assert saved["primary"] == "ahead" and saved["min_bin_windows"] == 100
    bins = saved["sets"]["bad"]["bins"]["object"]["distance"]
    assert [(b["bin"], b["n"], b["counted"]) for b in bins[:3]] == [
        ("0-0.10", 200, True),
        ("0.10-0.20", 150, True),
        ("0.20-0.30", 50, False),
    ]
    assert bins[5]["hi"] is None and bins[1]["top1"]["goal"] == pytest.approx(0.6)
    worst = saved["sets"]["bad"]["worst_bins"]["object"]["distance"]
    assert worst == {
        "bin": "0.10-0.20",
        "n": 150,
        "margin": pytest.approx(-0.1),
        "primary_top1": 0.8,
        "cue": "nearest",
        "cue_top1": 0.9,
    }
    assert saved["sets"]["bad"]["cue_margin"]["slot"] == {"margin": pytest.approx(-0.0875), "cue": "nearest"}
    wf = saved["worst_family"]
    assert wf["families"] == ["good", "bad"]
    obj = wf["phases"]["object"]
    assert (obj["set"], obj["cue"], obj["margin"]) == ("bad", "nearest", pytest.approx(-0.0875))
    assert obj["methods"]["ahead"] == {"top1": pytest.approx(0.775), "top3": pytest.approx(0.775)}
    assert obj["mean"]["margin"] == pytest.approx((0.125 - 0.0875) / 2)
    assert obj["mean"]["methods"]["ahead"]["top1"] == pytest.approx((0.975 + 0.775) / 2)
    assert len(data["worst_bin_lines"]) == 6  # three sets, two phases
    report = (out / "report.md").read_text()
    summary = report.split("\n## ")[0]
    assert (
        "- bad object: worst distance bin 0.10-0.20 m: -0.100 (ahead 0.80, best cue nearest 0.90" in summary
    )
    assert "### Worst family" in summary
    assert "| object | worst: bad | 0.86/0.86 | 0.74/0.74 | 0.78/0.78 | -0.088 (nearest) |" in summary
    assert "| object | mean of 2 | 0.84/0.84 | 0.79/0.79 | 0.88/0.88 | +0.019 |" in summary
    assert "| 0.20-0.30 m | 50 | 1.00 | 0.50 | 0.00 | *-1.000 (nearest)* |" in report  # reported, not counted
    assert "| 0.10-0.20 m | 150 | 0.90 | 0.60 | 0.80 | -0.100 (nearest) |" in report
    assert (out / "bad" / "accuracy_by_bin.png").read_bytes().startswith(b"\x89PNG")
    assert (out / "bad" / "accuracy_vs_distance.png").exists()
    with pytest.raises(ValueError, match="families"):
        evaluate_sets(sets, methods, out, primary="ahead", families=("nope",), progress=False)  # type: ignore[arg-type]
