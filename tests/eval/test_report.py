"""Table II markdown, policy thresholds and accuracy plots from hand-built metrics."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ahead.eval.metrics import (
    DIST_EDGES,
    TIME_EDGES,
    Crossing,
    Curve,
    LeadStats,
    PhaseMetrics,
    accuracy_curve,
    wilson,
)
from ahead.eval.report import plot_curves, table_markdown, thresholds


def _curve(edges: np.ndarray, reach: float, rng: np.random.Generator) -> Curve:
    x = rng.uniform(0, edges[-1], 2000)
    return accuracy_curve(x, rng.random(x.size) < np.clip(1.2 - x / reach, 0, 1), edges)


def _cross(value: float, k: int, n: int) -> Crossing:
    return Crossing(value=value, p_hat=k / n, n=n, k=k, ci=wilson(k, n))


def _metrics(
    top1: float, top3: float, t1: tuple[float, float] | None, t3: tuple[float, float], seed: int
) -> PhaseMetrics:
    rng = np.random.default_rng(seed)
    return PhaseMetrics(
        top1=top1,
        top3=top3,
        t1_cross_time=None if t1 is None else _cross(t1[0], 81, 100),
        t1_cross_dist=None if t1 is None else _cross(t1[1], 815, 1000),
        t3_cross_time=_cross(t3[0], 90, 100),
        t3_cross_dist=_cross(t3[1], 813, 1000),
        lead=LeadStats(0.9, 0.512, 0.0612, 10, 9),
        n_windows=1000,
        top1_vs_distance=_curve(DIST_EDGES, 0.5, rng),
        top3_vs_distance=_curve(DIST_EDGES, 0.9, rng),
        top1_vs_time=_curve(TIME_EDGES, 1.0, rng),
        top3_vs_time=_curve(TIME_EDGES, 1.8, rng),
    )


def _results() -> dict[str, dict[str, PhaseMetrics]]:
    return {
        "Nearest": {
            "object": _metrics(0.521, 0.704, None, (0.49, 0.26), 0),
            "slot": _metrics(0.63, 0.74, (0.92, 0.24), (1.12, 0.40), 1),
        },
        "Decoupled": {
            "object": _metrics(0.7612, 0.9049, (0.59, 0.30), (1.04, 0.62), 2),
            "slot": _metrics(0.76, 0.91, (1.05, 0.3), (1.62, 0.68), 3),
        },
    }


def test_table_markdown_rows_and_formatting() -> None:
    md = table_markdown(_results())
    lines = md.splitlines()
    assert lines[0].startswith("| Method | Obj Acc (T1/T3) | Obj T1 Cross (s/m) |")
    assert "Slot Flip (/s)" in lines[0]
    nearest = next(line for line in lines if line.startswith("| Nearest | 0.52"))
    cells = [c.strip() for c in nearest.strip("|").split("|")]
    assert cells == [
        "Nearest",
        *("0.52/0.70", "—", "0.49/0.26", "0.90/0.51", "0.06"),
        *("0.63/0.74", "0.92/0.24", "1.12/0.40", "0.90/0.51", "0.06"),
    ]
    assert "| Decoupled | 0.76/0.90 | 0.59/0.30 | 1.04/0.62 |" in md
    lo, hi = wilson(815, 1000)
    assert f"| Decoupled | object | 0.815 [{lo:.3f}, {hi:.3f}] (n=1000) | 0.813 [" in md
    assert "| Nearest | object | — | 0.813 [" in md


def test_thresholds_from_distance_crossings() -> None:
    res = _results()
    assert thresholds(res["Decoupled"]) == {
        "object": {"d_top1": 0.30, "d_top3": 0.62},
        "slot": {"d_top1": 0.3, "d_top3": 0.68},
    }
    assert thresholds(res["Nearest"])["object"] == {"d_top1": None, "d_top3": 0.26}


def test_plot_curves_writes_pngs(tmp_path: Path) -> None:
    res = _results()
    del res["Nearest"]["slot"]  # a method may lack a phase
    paths = plot_curves(res, tmp_path / "plots")
    assert [p.name for p in paths] == ["accuracy_vs_distance.png", "accuracy_vs_time.png"]
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 10_000
