"""Evaluation of fixed predictors on held-out sets: Table II per set, a summary across sets, the targets.

Beside leave-one-subject-out (loso.py), which retrains per fold, this scores predictors that are
already trained (the shipped weights, the ``goal`` baseline with its fitted parameters, Nearest) on
datasets none of them saw: participants from seeds never used in training or tuning, other tracking
rates, dense slot layouts, rigid hands. Every set is scored exactly as LOSO scores a fold.

Per set and phase it also reports Top-1 per coarse bin of palm-to-target distance and of time to the
event (:data:`~ahead.eval.metrics.DIST_BINS`, :data:`~ahead.eval.metrics.TIME_BINS`), and the margin of
the primary method over the best *cue*, ``max(Nearest, goal)``, overall and per bin: the worst bin
among those with at least ``min_bin_windows`` windows (sparser bins are reported, never counted), and
over a group of sets (``families``) the worst family. A method is any :data:`Predictor`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from tqdm import tqdm

from ahead.data.windows import WindowSet
from ahead.eval.loso import TARGETS, nearest_probs, score
from ahead.eval.metrics import Curve, PhaseMetrics, bin_labels
from ahead.eval.report import plot_bins, plot_curves, summary, table_markdown, thresholds

Predictor = Callable[[WindowSet, str, npt.NDArray[np.bool_]], npt.NDArray[np.float32]]
"""A method: (windows, target, rows) -> probabilities (rows.sum(), candidates)."""
Results = Mapping[str, Mapping[str, PhaseMetrics]]

CUES = ("nearest", "goal")  # the training-free cues a learned model has to beat
AXES: tuple[tuple[str, str, int], ...] = (("distance", "m", 2), ("time", "s", 1))  # axis, unit, digits
MIN_BIN_WINDOWS = 100
_EPS = 1e-9  # margins are differences of fractions: 0.85 - 0.80 must meet a bar of 0.05
_EVENT = {
    "object": ("PreGrasp", "target object", "grasp"),
    "slot": ("CrossOver+PostGrasp", "target slot", "release"),
}


@dataclass(frozen=True)
class Targets:
    """Issue 22's bar for the primary method on every held-out set (cues: Nearest and goal)."""

    over_cues: float = 0.05  # overall Top-1 over max(Nearest, goal), each phase
    bin_over_cues: float = -0.02  # Top-1 over max(Nearest, goal) in every counted distance bin
    min_bin_windows: int = MIN_BIN_WINDOWS  # a distance bin counts with at least this many windows
    object_top1: float = 0.76
    slot_top1: float = 0.80
    top3: float = 0.90  # both phases
    flip: float = 0.3  # /s, both phases


@dataclass(frozen=True)
class BinRow:
    """One coarse bin of one phase: every method's Top-1 and the primary's margin over the best cue."""

    axis: str  # "distance" or "time"
    label: str  # "0.10-0.20", ">0.70"
    lo: float
    hi: float  # inf for the last bin
    n: int  # windows in the bin (the same rows for every method)
    top1: dict[str, float]  # method -> Top-1, nan where the bin is empty
    margin: float | None  # Top-1(primary) - Top-1(cue); None without primary, cue or windows
    cue: str | None  # the best cue in this bin
    counted: bool  # n >= min_windows and a margin: it may be the worst bin

    @property
    def unit(self) -> str:
        return "m" if self.axis == "distance" else "s"

    def to_dict(self) -> dict[str, Any]:
        return {
            "bin": self.label,
            "lo": self.lo,
            "hi": None if math.isinf(self.hi) else self.hi,
            "n": self.n,
            "top1": {m: _json(v) for m, v in self.top1.items()},
            "margin": self.margin,
            "cue": self.cue,
            "counted": self.counted,
        }


def learned_predictor(checkpoints: Mapping[str, Path]) -> Predictor:
    """Torch checkpoints per target (``{"object": a.pt, "slot": b.pt}``) as a predictor of their raw
    probabilities (``ahead.eval.fusefit.smoothed`` adds the plugin's ``intent.smooth_s`` average)."""
    from ahead.model.checkpoint import load_checkpoint
    from ahead.model.inference import predict

    nets = {t: load_checkpoint(Path(p))[0] for t, p in checkpoints.items()}

    def run(windows: WindowSet, target: str, rows: npt.NDArray[np.bool_]) -> npt.NDArray[np.float32]:
        return predict(nets[target], windows, target, rows, batch=500)  # type: ignore[arg-type]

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
    from ahead.model.rows import phase_rows, window_rank

    rank = window_rank(windows)
    out: dict[str, dict[str, PhaseMetrics]] = {}
    for name, predictor in methods.items():
        out[name] = {}
        for t in TARGETS:
            rows = phase_rows(windows, t)
            out[name][t] = score(windows, t, rows, predictor(windows, t, rows), rank)
    return out


def cue_margin(top1: Mapping[str, float], primary: str) -> tuple[float, str] | None:
    """``top1[primary] - max(top1[cue])`` over the cues (Nearest, goal) present other than ``primary``,
    with the best cue's name (Nearest on a tie); None when ``primary`` or every cue is missing or nan."""
    p = top1.get(primary, math.nan)
    cues = [(top1[c], c) for c in CUES if c != primary and c in top1 and math.isfinite(top1[c])]
    if not math.isfinite(p) or not cues:
        return None
    best, cue = cues[0]
    for v, c in cues[1:]:
        if v > best:
            best, cue = v, c
    return p - best, cue


def _bin_curve(m: PhaseMetrics, axis: str) -> Curve | None:
    return m.top1_by_distance_bin if axis == "distance" else m.top1_by_time_bin


def bin_rows(
    results: Results, phase: str, axis: str, primary: str | None, min_windows: int = MIN_BIN_WINDOWS
) -> list[BinRow]:
    """Every coarse bin of ``axis`` ("distance" or "time") in ``phase``, with each method's Top-1 and
    the primary's margin over the best cue; a bin counts toward the worst only with ``min_windows``."""
    curves = {}
    for method, phases in results.items():
        curve = _bin_curve(phases[phase], axis) if phase in phases else None
        if curve is not None:
            curves[method] = curve
    if not curves:
        return []
    ref = curves[primary] if primary in curves else next(iter(curves.values()))
    digits = dict((a, d) for a, _, d in AXES)[axis]
    rows = []
    for i, label in enumerate(bin_labels(ref.edges, digits)):
        top1 = {m: float(c.acc[i]) for m, c in curves.items()}
        n = int(ref.n[i])
        cm = cue_margin(top1, primary) if primary is not None and n > 0 else None
        rows.append(
            BinRow(
                axis=axis,
                label=label,
                lo=float(ref.edges[i]),
                hi=float(ref.edges[i + 1]),
                n=n,
                top1=top1,
                margin=None if cm is None else cm[0],
                cue=None if cm is None else cm[1],
                counted=cm is not None and n >= min_windows,
            )
        )
    return rows


def worst_bin(rows: Sequence[BinRow]) -> BinRow | None:
    """The counted bin with the smallest margin (the nearer one on a tie); None if no bin counts."""
    counted = [r for r in rows if r.counted and r.margin is not None]
    return min(counted, key=lambda r: r.margin if r.margin is not None else math.inf) if counted else None


def check_targets(
    results: Results, method: str, dense: bool = False, bar: Targets = Targets()
) -> list[tuple[str, bool, str]]:
    """(target, met, measured) rows for ``method`` against Nearest and goal in the same set (issue 22).

    Rows that need the cues are skipped when Nearest or goal is missing; ``dense`` adds the dense
    layout's check (slot Top-1 at least Nearest's).
    """
    m = results[method]
    o, s = m["object"], m["slot"]
    cues = [c for c in CUES if c != method]
    have_cues = all(c in results for c in cues)
    rows: list[tuple[str, bool, str]] = []
    for phase in TARGETS if have_cues else ():
        cm = cue_margin({k: v[phase].top1 for k, v in results.items() if phase in v}, method)
        if cm is not None:
            rows.append(
                (
                    f"{phase} Top-1 >= max(Nearest, goal) + {bar.over_cues}",
                    cm[0] >= bar.over_cues - _EPS,
                    f"{cm[0]:+.3f} (best cue {cm[1]})",
                )
            )
        brows = bin_rows(results, phase, "distance", method, bar.min_bin_windows)
        if brows:
            worst = worst_bin(brows)
            name = (
                f"{phase} Top-1 >= max(Nearest, goal) {bar.bin_over_cues:+g} in every distance bin "
                f"with >= {bar.min_bin_windows} windows"
            )
            if worst is None or worst.margin is None:
                rows.append((name, True, f"no bin with >= {bar.min_bin_windows} windows"))
            else:
                rows.append(
                    (
                        name,
                        worst.margin >= bar.bin_over_cues - _EPS,
                        f"worst {worst.label} m: {worst.margin:+.3f} (n={worst.n}, best cue {worst.cue})",
                    )
                )
    rows += [
        (f"object Top-1 >= {bar.object_top1}", o.top1 >= bar.object_top1, f"{o.top1:.3f}"),
        (f"slot Top-1 >= {bar.slot_top1}", s.top1 >= bar.slot_top1, f"{s.top1:.3f}"),
        (f"Top-3 >= {bar.top3} (both)", min(o.top3, s.top3) >= bar.top3, f"{o.top3:.3f}/{s.top3:.3f}"),
        (
            f"Flip <= {bar.flip}/s (both)",
            all(math.isfinite(f) and f <= bar.flip for f in (o.lead.flip_rate, s.lead.flip_rate)),
            f"{o.lead.flip_rate:.2f}/{s.lead.flip_rate:.2f}",
        ),
    ]
    near = results.get("nearest")
    if dense and near is not None and method != "nearest":
        sg = s.top1 - near["slot"].top1
        rows.append(("dense: slot Top-1 >= Nearest", sg >= -_EPS, f"{sg:+.3f}"))
    return rows


def set_bins(
    results: Results, primary: str | None, min_windows: int = MIN_BIN_WINDOWS
) -> dict[str, dict[str, list[BinRow]]]:
    """phase -> axis -> the bin rows of one set."""
    return {
        phase: {axis: bin_rows(results, phase, axis, primary, min_windows) for axis, _, _ in AXES}
        for phase in TARGETS
    }


def worst_bin_line(
    name: str, phase: str, bins: Mapping[str, Sequence[BinRow]], primary: str, min_windows: int
) -> str:
    """``others object: worst distance bin 0.10-0.20 m: -0.081 (ahead 0.82, best cue goal 0.90, 512
    windows); worst time bin ...``: the line ``ahead heldout`` prints per set and phase."""
    parts = []
    for axis, unit, _ in AXES:
        rows = bins.get(axis, [])
        w = worst_bin(rows)
        if w is None or w.margin is None or w.cue is None:
            why = (
                f"none with >= {min_windows} windows" if any(r.margin is not None for r in rows) else "no cue"
            )
            parts.append(f"worst {axis} bin: {why}")
        else:
            parts.append(
                f"worst {axis} bin {w.label} {unit}: {w.margin:+.3f} ({primary} {w.top1[primary]:.2f}, "
                f"best cue {w.cue} {w.top1[w.cue]:.2f}, {w.n} windows)"
            )
    return f"{name} {phase}: " + "; ".join(parts)


def _worst_dict(rows: Sequence[BinRow], primary: str) -> dict[str, Any] | None:
    w = worst_bin(rows)
    if w is None or w.cue is None:
        return None
    return {
        "bin": w.label,
        "n": w.n,
        "margin": w.margin,
        "primary_top1": _json(w.top1[primary]),
        "cue": w.cue,
        "cue_top1": _json(w.top1[w.cue]),
    }


def bins_markdown(
    results: Results,
    bins: Mapping[str, Mapping[str, Sequence[BinRow]]],
    primary: str | None,
    min_windows: int,
) -> list[str]:
    """A table per phase: every method's Top-1 in each distance and time bin, the windows, the margin."""
    methods = list(results)
    lines: list[str] = []
    for phase in TARGETS:
        windows, target, event = _EVENT[phase]
        head = ["bin", "windows", *methods]
        if primary is not None:
            head.append(f"{primary} - best cue")
        lines += [
            "",
            f"Top-1 per bin, {phase} ({windows} windows): distance palm to {target} (m) and time to "
            f"{event} (s). Margins in italics come from fewer than {min_windows} windows and are not "
            "counted toward the worst bin.",
            "",
            "| " + " | ".join(head) + " |",
            "|" + "---|" * len(head),
        ]
        for axis, unit, _ in AXES:
            for r in bins[phase][axis]:
                cells = [f"{r.label} {unit}", str(r.n), *[_cell(r.top1.get(m, math.nan)) for m in methods]]
                if primary is not None:
                    if r.margin is None:
                        cells.append("—")
                    else:
                        v = f"{r.margin:+.3f} ({r.cue})"
                        cells.append(v if r.counted else f"*{v}*")
                lines.append("| " + " | ".join(cells) + " |")
    return lines


def worst_family(all_results: Mapping[str, Results], families: Sequence[str], primary: str) -> dict[str, Any]:
    """Per phase: the family (set) with the smallest overall margin of ``primary`` over the best cue,
    its Top-1/Top-3 per method, and the mean over the families (margins over those that have one)."""
    unknown = [f for f in families if f not in all_results]
    if unknown:
        raise ValueError(f"families {unknown} are not among the sets ({', '.join(all_results)})")
    methods = list(next(iter(all_results.values())))
    out: dict[str, Any] = {"families": list(families), "primary": primary, "phases": {}}
    for phase in TARGETS:
        margins = {}
        for f in families:
            cm = cue_margin({m: r[phase].top1 for m, r in all_results[f].items() if phase in r}, primary)
            if cm is not None:
                margins[f] = cm
        mean = {
            m: {
                k: _mean([getattr(all_results[f][m][phase], k) for f in families if m in all_results[f]])
                for k in ("top1", "top3")
            }
            for m in methods
        }
        entry: dict[str, Any] = {
            "set": None,
            "margin": None,
            "cue": None,
            "methods": None,
            "mean": {"margin": _mean([v for v, _ in margins.values()]), "methods": mean},
        }
        if margins:
            worst = min(margins, key=lambda f: margins[f][0])
            entry.update(
                set=worst,
                margin=margins[worst][0],
                cue=margins[worst][1],
                methods={
                    m: {"top1": _json(r[phase].top1), "top3": _json(r[phase].top3)}
                    for m, r in all_results[worst].items()
                },
            )
        out["phases"][phase] = entry
    return out


def _worst_family_lines(wf: Mapping[str, Any], methods: Sequence[str]) -> list[str]:
    primary, families = wf["primary"], wf["families"]
    head = ["phase", "row", *[f"{m} T1/T3" for m in methods], f"{primary} - best cue"]
    lines = [
        "",
        "### Worst family",
        "",
        f"Families: {', '.join(families)}. Per phase the family with the smallest overall margin of "
        f"{primary} over max(Nearest, goal), and the mean over the {len(families)} families.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for phase, e in wf["phases"].items():
        if e["set"] is not None:
            cells = [phase, f"worst: {e['set']}"]
            cells += [f"{_cell(e['methods'][m]['top1'])}/{_cell(e['methods'][m]['top3'])}" for m in methods]
            cells.append(f"{e['margin']:+.3f} ({e['cue']})")
            lines.append("| " + " | ".join(cells) + " |")
        mean, mm = e["mean"]["methods"], e["mean"]["margin"]
        cells = [phase, f"mean of {len(families)}"]
        cells += [f"{_cell(mean[m]['top1'])}/{_cell(mean[m]['top3'])}" for m in methods]
        cells.append("—" if mm is None else f"{mm:+.3f}")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def evaluate_sets(
    sets: Mapping[str, WindowSet],
    methods: Mapping[str, Predictor],
    out: Path,
    *,
    primary: str | None = None,
    dense: tuple[str, ...] = (),
    families: Sequence[str] = (),
    min_bin_windows: int = MIN_BIN_WINDOWS,
    progress: bool = True,
) -> dict[str, Any]:
    """Score every method on every set; write ``report.md``, ``metrics.json`` and plots under ``out``.

    With ``primary``: the targets, the margins over the best cue per bin and the worst bin per set and
    phase (``data["worst_bin_lines"]``, what ``ahead heldout`` prints), and with ``families`` the worst
    family among those sets.
    """
    unknown = [f for f in families if f not in sets]
    if unknown:
        raise ValueError(f"families {unknown} are not among the sets ({', '.join(sets)})")
    out.mkdir(parents=True, exist_ok=True)
    all_results: dict[str, dict[str, dict[str, PhaseMetrics]]] = {}
    for name, windows in tqdm(sets.items(), desc="sets", unit="set", disable=not progress):
        all_results[name] = score_set(windows, methods)
    if primary is not None and primary not in methods:
        primary = None
    bar = Targets(min_bin_windows=min_bin_windows)
    data: dict[str, Any] = {"primary": primary, "min_bin_windows": min_bin_windows, "sets": {}}
    sections: list[str] = []
    worst_lines: list[str] = []
    for name, results in all_results.items():
        sections += ["", f"## {name}", "", table_markdown(results)]
        (out / name).mkdir(exist_ok=True)
        plots = plot_curves(results, out / name)
        bins = set_bins(results, primary, min_bin_windows)
        sections += bins_markdown(results, bins, primary, min_bin_windows)
        binplot = plot_bins(results, out / name, min_bin_windows)
        plots += [binplot] if binplot is not None else []
        sections += [""] + [f"![{name} {p.stem}]({name}/{p.name})" for p in plots]
        entry = summary(results)
        entry["bins"] = {
            ph: {ax: [r.to_dict() for r in rs] for ax, rs in b.items()} for ph, b in bins.items()
        }
        if primary is not None:
            entry["cue_margin"] = {}
            entry["worst_bins"] = {}
            for phase in TARGETS:
                cm = cue_margin({m: r[phase].top1 for m, r in results.items()}, primary)
                entry["cue_margin"][phase] = None if cm is None else {"margin": cm[0], "cue": cm[1]}
                entry["worst_bins"][phase] = {ax: _worst_dict(rs, primary) for ax, rs in bins[phase].items()}
                worst_lines.append(worst_bin_line(name, phase, bins[phase], primary, min_bin_windows))
            checks = check_targets(results, primary, name in dense, bar)
            entry["targets"] = [{"target": t, "met": ok, "measured": v} for t, ok, v in checks]
            entry["thresholds"] = thresholds(results[primary])
            sections += ["", f"Targets ({primary}):", "", "| target | met | measured |", "|---|---|---|"]
            sections += [f"| {t} | {'yes' if ok else '**no**'} | {v} |" for t, ok, v in checks]
        data["sets"][name] = entry
    data["worst_bin_lines"] = worst_lines
    lines = ["# Held-out evaluation", ""]
    lines += _summary_lines(all_results, sets)
    if worst_lines:
        lines += [
            "",
            f"Worst bin per set and phase: {primary}'s Top-1 minus the best of Nearest and goal, over the "
            f"bins with at least {min_bin_windows} windows.",
            "",
            *[f"- {line}" for line in worst_lines],
        ]
    if families and primary is not None:
        data["worst_family"] = worst_family(all_results, families, primary)
        lines += _worst_family_lines(data["worst_family"], list(methods))
    lines += sections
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


def _cell(v: float | None) -> str:
    return "—" if v is None or not math.isfinite(v) else f"{v:.2f}"


def _mean(values: Sequence[float]) -> float | None:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.mean(finite)) if finite else None


def _json(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None
