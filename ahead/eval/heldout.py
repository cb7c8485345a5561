"""Evaluation of fixed predictors on held-out sets: Table II per set, a summary across sets, the targets.

Beside leave-one-subject-out (loso.py), which retrains per fold, this scores predictors that are
already trained (the shipped weights, the ``goal`` baseline with its fitted parameters, Nearest) on
datasets none of them saw: participants from seeds never used in training or tuning, other tracking
rates, dense slot layouts, rigid hands. Every set is scored exactly as LOSO scores a fold.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from tqdm import tqdm

from ahead.data.windows import WindowSet
from ahead.eval.loso import TARGETS, nearest_probs, score
from ahead.eval.metrics import PhaseMetrics
from ahead.eval.report import plot_curves, summary, table_markdown, thresholds

Predictor = Callable[[WindowSet, str, npt.NDArray[np.bool_]], npt.NDArray[np.float32]]


@dataclass(frozen=True)
class Targets:
    """Issue 11's bar for the learned model on every held-out set."""

    object_top1: float = 0.76
    over_nearest: float = 0.20
    over_goal: float = 0.05
    slot_top1: float = 0.80
    top3: float = 0.90
    flip: float = 0.3
    object_d_top1: float = 0.10


def learned_predictor(checkpoints: Mapping[str, Path], smooth_s: float = 0.0) -> Predictor:
    """Torch checkpoints per target (``{"object": a.pt, "slot": b.pt}``) as a predictor, with the
    serving plugin's average of log-probabilities over frames (``intent.smooth_s``) when > 0."""
    from ahead.eval.goalfit import filtered
    from ahead.model.checkpoint import load_checkpoint
    from ahead.model.train import predict

    nets = {t: load_checkpoint(Path(p))[0] for t, p in checkpoints.items()}

    def run(windows: WindowSet, target: str, rows: npt.NDArray[np.bool_]) -> npt.NDArray[np.float32]:
        probs = predict(nets[target], windows, target, rows, batch=500)  # type: ignore[arg-type]
        if smooth_s <= 0:
            return probs
        idx = np.flatnonzero(rows)
        _, mask, _ = windows.candidates(target)
        logp = np.log(np.maximum(probs, 1e-12)).astype(np.float64)
        return filtered(logp, mask[idx], windows.episode[idx], windows.t_end[idx], smooth_s).astype(
            np.float32
        )

    return run


def goal_predictor(path: Path) -> Predictor:
    from ahead.core.goal import GoalModel
    from ahead.eval.goalfit import goal_probs

    model = GoalModel.load(path)

    def run(windows: WindowSet, target: str, rows: npt.NDArray[np.bool_]) -> npt.NDArray[np.float32]:
        return goal_probs(windows, target, rows, model)

    return run


def nearest_predictor(
    windows: WindowSet, target: str, rows: npt.NDArray[np.bool_]
) -> npt.NDArray[np.float32]:
    return nearest_probs(windows, target, rows)  # type: ignore[arg-type]


def score_set(windows: WindowSet, methods: Mapping[str, Predictor]) -> dict[str, dict[str, PhaseMetrics]]:
    from ahead.model.train import phase_rows, window_rank

    rank = window_rank(windows)
    out: dict[str, dict[str, PhaseMetrics]] = {}
    for name, predictor in methods.items():
        out[name] = {}
        for t in TARGETS:
            rows = phase_rows(windows, t)
            out[name][t] = score(windows, t, rows, predictor(windows, t, rows), rank)
    return out


def check_targets(
    results: Mapping[str, Mapping[str, PhaseMetrics]], method: str, dense: bool, bar: Targets = Targets()
) -> list[tuple[str, bool, str]]:
    """(target, met, measured) rows for ``method`` against Nearest and goal in the same set."""
    m = results[method]
    near, goal = results.get("nearest"), results.get("goal")
    o, s = m["object"], m["slot"]
    d1 = o.t1_cross_dist.value if o.t1_cross_dist is not None else None
    rows = [
        (f"object Top-1 >= {bar.object_top1}", o.top1 >= bar.object_top1, f"{o.top1:.3f}"),
        (f"slot Top-1 >= {bar.slot_top1}", s.top1 >= bar.slot_top1, f"{s.top1:.3f}"),
        (f"Top-3 >= {bar.top3} (both)", min(o.top3, s.top3) >= bar.top3, f"{o.top3:.3f}/{s.top3:.3f}"),
        (
            f"Flip <= {bar.flip}/s (both)",
            max(o.lead.flip_rate, s.lead.flip_rate) <= bar.flip,
            f"{o.lead.flip_rate:.2f}/{s.lead.flip_rate:.2f}",
        ),
        (
            f"object d_top1 >= {bar.object_d_top1} m",
            d1 is not None and d1 >= bar.object_d_top1,
            "none" if d1 is None else f"{d1:.3f}",
        ),
    ]
    if near is not None:
        gap = o.top1 - near["object"].top1
        rows.append((f"object Top-1 >= Nearest + {bar.over_nearest}", gap >= bar.over_nearest, f"{gap:+.3f}"))
        if dense:
            sg = s.top1 - near["slot"].top1
            rows.append(("dense: slot Top-1 >= Nearest", sg >= 0, f"{sg:+.3f}"))
    if goal is not None:
        gap = o.top1 - goal["object"].top1
        rows.append((f"object Top-1 >= goal + {bar.over_goal}", gap >= bar.over_goal, f"{gap:+.3f}"))
    return rows


def evaluate_sets(
    sets: Mapping[str, WindowSet],
    methods: Mapping[str, Predictor],
    out: Path,
    *,
    primary: str | None = None,
    dense: tuple[str, ...] = (),
    progress: bool = True,
) -> dict[str, Any]:
    """Score every method on every set; write ``report.md``, ``metrics.json`` and plots under ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    all_results: dict[str, dict[str, dict[str, PhaseMetrics]]] = {}
    for name, windows in tqdm(sets.items(), desc="sets", unit="set", disable=not progress):
        all_results[name] = score_set(windows, methods)
    lines = ["# Held-out evaluation", ""]
    lines += _summary_lines(all_results, sets)
    data: dict[str, Any] = {"sets": {}}
    for name, results in all_results.items():
        lines += ["", f"## {name}", "", table_markdown(results)]
        (out / name).mkdir(exist_ok=True)
        plots = plot_curves(results, out / name)
        lines += [f"![{name} {p.stem}]({name}/{p.name})" for p in plots]
        entry = summary(results)
        if primary is not None and primary in results:
            checks = check_targets(results, primary, name in dense)
            entry["targets"] = [{"target": t, "met": ok, "measured": v} for t, ok, v in checks]
            entry["thresholds"] = thresholds(results[primary])
            lines += ["", f"Targets ({primary}):", "", "| target | met | measured |", "|---|---|---|"]
            lines += [f"| {t} | {'yes' if ok else '**no**'} | {v} |" for t, ok, v in checks]
        data["sets"][name] = entry
    (out / "metrics.json").write_text(json.dumps(data, indent=1))
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return data


def _summary_lines(
    all_results: Mapping[str, Mapping[str, Mapping[str, PhaseMetrics]]], sets: Mapping[str, WindowSet]
) -> list[str]:
    methods = list(next(iter(all_results.values())).keys())
    head = ["set", "episodes", *[f"{m} obj T1/T3" for m in methods], *[f"{m} slot T1/T3" for m in methods]]
    lines = [
        "Top-1/Top-3 on each held-out set (stride-5 windows; neighbour-aware Top-3).",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for name, results in all_results.items():
        cells = [name, str(len(np.unique(sets[name].episode)))]
        for phase in ("object", "slot"):
            cells += [f"{results[m][phase].top1:.2f}/{results[m][phase].top3:.2f}" for m in methods]
        lines.append("| " + " | ".join(cells) + " |")
    return lines
