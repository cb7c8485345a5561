"""Table II, the crossing-bin reliability table, accuracy curves and policy thresholds from metrics.

``results[method][phase]`` holds one :class:`~ahead.eval.metrics.PhaseMetrics` per method and phase
(``"object"`` or ``"slot"``); :func:`plot_bins` draws the coarse bins of the per-bin report. Plots
use matplotlib's object-oriented Agg API, so they never need a display and leave pyplot's global
state alone.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ahead.eval.metrics import Crossing, Curve, PhaseMetrics, bin_labels

Results = Mapping[str, Mapping[str, PhaseMetrics]]

PHASES: tuple[tuple[str, str], ...] = (("object", "Obj"), ("slot", "Slot"))
DASH = "—"


def _num(v: float | None, digits: int = 2) -> str:
    return DASH if v is None or not math.isfinite(v) else f"{v:.{digits}f}"


def _pair(a: float | None, b: float | None) -> str:
    return DASH if a is None and b is None else f"{_num(a)}/{_num(b)}"


def _cross_value(c: Crossing | None) -> float | None:
    return None if c is None else c.value


def _phase_cells(m: PhaseMetrics | None) -> list[str]:
    if m is None:
        return [DASH] * 5
    return [
        _pair(m.top1, m.top3),
        _pair(_cross_value(m.t1_cross_time), _cross_value(m.t1_cross_dist)),
        _pair(_cross_value(m.t3_cross_time), _cross_value(m.t3_cross_dist)),
        _pair(m.lead.lead_time_median, m.lead.lead_distance_median),
        _num(m.lead.flip_rate),
    ]


def _ci_cell(c: Crossing | None) -> str:
    if c is None:
        return DASH
    lo, hi = c.ci
    return f"{c.p_hat:.3f} [{lo:.3f}, {hi:.3f}] (n={c.n})"


def _row(cells: list[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def table_markdown(results: Results) -> str:
    """Table II as markdown, then the crossing-bin accuracies with Wilson 95% CIs (distance-based).

    Cross cells read ``time/distance`` (s/m) and Lead cells ``time/distance`` like the paper; a missing
    crossing or an undefined value is shown as an em dash.
    """
    metric_names = ["Acc (T1/T3)", "T1 Cross (s/m)", "T3 Cross (s/m)", "Lead50 (s/m)", "Flip (/s)"]
    header = ["Method"] + [f"{label} {name}" for _, label in PHASES for name in metric_names]
    lines = [_row(header), _row(["---"] + [":---:"] * (len(header) - 1))]
    for method, phases in results.items():
        lines.append(_row([method] + [c for phase, _ in PHASES for c in _phase_cells(phases.get(phase))]))
    lines += ["", "Crossing-bin accuracy (distance-based), Wilson 95% CI:", ""]
    lines += [_row(["Method", "Phase", "T1 p̂ [lo, hi] (n)", "T3 p̂ [lo, hi] (n)"]), _row(["---"] * 4)]
    for method, phases in results.items():
        for phase, _ in PHASES:
            m = phases.get(phase)
            if m is not None:
                lines.append(_row([method, phase, _ci_cell(m.t1_cross_dist), _ci_cell(m.t3_cross_dist)]))
    return "\n".join(lines) + "\n"


def thresholds(phases: Mapping[str, PhaseMetrics]) -> dict[str, dict[str, float | None]]:
    """The controller's ``d^Top1_acc=0.8`` and ``d^Top3_acc=0.8`` per phase, from distance crossings."""
    return {
        phase: {"d_top1": _cross_value(m.t1_cross_dist), "d_top3": _cross_value(m.t3_cross_dist)}
        for phase, m in phases.items()
    }


def _draw(ax: Axes, curve: Curve, cross: Crossing | None, color: str, label: str, threshold: float) -> None:
    ax.plot(curve.centres, curve.smoothed, color=color, lw=1.6, label=label)
    ax.plot(curve.centres, curve.acc, "o", color=color, ms=3, alpha=0.3)
    if cross is not None:
        ax.axvline(cross.value, color=color, ls=":", lw=1.2)
        ax.plot([cross.value], [threshold], marker="v", color=color, ms=6)


def _figure(results: Results, axis: str, threshold: float) -> Figure:
    """A 2x2 grid (rows object/slot, columns Top-1/Top-3) of accuracy against ``axis``."""
    fig = Figure(figsize=(10, 7), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2, sharey=True)
    colors = [f"C{i}" for i in range(10)]
    by_distance = axis == "distance"
    xlabel = "distance to target (m)" if by_distance else "time to event (s)"
    x_max = 0.0
    for r, (phase, label) in enumerate(PHASES):
        for c, top in enumerate(("Top-1", "Top-3")):
            ax = axes[r][c]
            for i, (method, phases) in enumerate(results.items()):
                m = phases.get(phase)
                if m is None:
                    continue
                if by_distance:
                    curve, cross = (
                        (m.top1_vs_distance, m.t1_cross_dist)
                        if c == 0
                        else (m.top3_vs_distance, m.t3_cross_dist)
                    )
                else:
                    curve, cross = (
                        (m.top1_vs_time, m.t1_cross_time) if c == 0 else (m.top3_vs_time, m.t3_cross_time)
                    )
                x_max = max(x_max, float(curve.edges[-1]))
                _draw(ax, curve, cross, colors[i % len(colors)], method, threshold)
            ax.axhline(threshold, color="k", ls="--", lw=1.0, label=f"acc = {threshold:g}")
            ax.set_title(f"{label}: {top} accuracy")
            ax.set_xlabel(xlabel)
            ax.set_ylabel("accuracy (smoothed; dots raw)")
            ax.set_ylim(0.0, 1.02)
            ax.grid(alpha=0.3)
    for row in axes:
        for ax in row:
            ax.set_xlim(
                x_max if x_max > 0 else 1.0, 0.0
            )  # target on the right: the approach reads left to right
    axes[0][0].legend(loc="lower right", fontsize="small")
    what = "distance to target" if by_distance else "time to event"
    fig.suptitle(f"Intent accuracy vs {what} (vertical lines: crossings)")
    return fig


def plot_curves(results: Results, out_dir: Path, threshold: float = 0.8) -> list[Path]:
    """Write ``accuracy_vs_distance.png`` and ``accuracy_vs_time.png`` into ``out_dir``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    for axis, name in (("distance", "accuracy_vs_distance.png"), ("time", "accuracy_vs_time.png")):
        fig = _figure(results, axis, threshold)
        path = out_dir / name
        fig.savefig(path, dpi=120)
        paths.append(path)
    return paths


def _bin_curve(m: PhaseMetrics, axis: str) -> Curve | None:
    return m.top1_by_distance_bin if axis == "distance" else m.top1_by_time_bin


def plot_bins(results: Results, out_dir: Path, min_windows: int = 100) -> Path | None:
    """Write ``accuracy_by_bin.png``: Top-1 per coarse distance bin and per time-to-event bin, one line
    per method (rows object/slot); the window count is under each bin's label, and bins with fewer
    than ``min_windows`` windows are shaded. None when no metrics carry the coarse bins."""
    if not any(_bin_curve(m, "distance") is not None for phases in results.values() for m in phases.values()):
        return None
    out_dir.mkdir(parents=True, exist_ok=True)
    fig = Figure(figsize=(11, 7), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2, sharey=True)
    for r, (phase, label) in enumerate(PHASES):
        for c, (axis, unit, digits) in enumerate((("distance", "m", 2), ("time", "s", 1))):
            ax = axes[r][c]
            ref: Curve | None = None
            for i, (method, phases) in enumerate(results.items()):
                m = phases.get(phase)
                curve = None if m is None else _bin_curve(m, axis)
                if curve is None:
                    continue
                ref = ref or curve
                x = range(len(curve.n))
                ax.plot(x, curve.acc, "o-", color=f"C{i % 10}", lw=1.6, ms=5, label=method)
            if ref is not None:
                ticks = [f"{b}\nn={n}" for b, n in zip(bin_labels(ref.edges, digits), ref.n, strict=True)]
                ax.set_xticks(range(len(ticks)), ticks, fontsize="small")
                for j, n in enumerate(ref.n):
                    if n < min_windows:
                        ax.axvspan(j - 0.5, j + 0.5, color="0.85", zorder=0)
            what = "distance to target" if axis == "distance" else "time to event"
            ax.set_title(f"{label}: Top-1 by {what} ({unit})")
            ax.set_ylim(0.0, 1.02)
            ax.grid(alpha=0.3)
            ax.set_ylabel("Top-1")
    axes[0][0].legend(loc="lower left", fontsize="small")
    fig.suptitle(f"Top-1 per bin (shaded: fewer than {min_windows} windows)")
    path = out_dir / "accuracy_by_bin.png"
    fig.savefig(path, dpi=120)
    return path


def summary(results: Results) -> dict[str, Any]:
    """``results`` as JSON-serialisable dicts, with the derived thresholds alongside."""
    return {
        method: {"phases": {p: m.to_dict() for p, m in phases.items()}, "thresholds": thresholds(phases)}
        for method, phases in results.items()
    }
