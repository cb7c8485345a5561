"""Table III (mean±SD, Friedman, Kendall's W), its Holm-corrected post-hoc tests, and box plots.

``measures`` maps a row label with its unit (e.g. ``"React_obj [s]"``) to an ``(N participants x k
conditions)`` array whose columns follow ``conditions``. Plots use matplotlib's object-oriented Agg API, so
they never need a display and leave pyplot's global state alone.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ahead.study.stats import describe, friedman, posthoc_wilcoxon

Measures = Mapping[str, np.ndarray]

CHECK = "✓"
DASH = "–"


def _row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def _p(p: float) -> str:
    """Scientific notation below 1e-3 so tiny p-values keep their magnitude (the paper's ``1.04e-08``)."""
    if not math.isfinite(p):
        return DASH
    return f"{p:.2e}" if p < 1e-3 else f"{p:.3f}"


def _num(v: float, digits: int = 2) -> str:
    return f"{v:.{digits}f}" if math.isfinite(v) else DASH


def _checked(measures: Measures, conditions: Sequence[str]) -> None:
    if not measures:
        raise ValueError("no measures given")
    for label, data in measures.items():
        shape = np.shape(data)
        if len(shape) != 2 or shape[1] != len(conditions):
            raise ValueError(f"{label}: expected (N, {len(conditions)}) for {list(conditions)}, got {shape}")


def react_table(
    measures: Measures, conditions: Sequence[str], *, higher_is_better: Collection[str] = ()
) -> str:
    """Table III's rows as markdown: mean±SD per condition, then Friedman chi2, p, Kendall's W and Sig.

    The best mean is bolded like the paper's: the smallest, since the React measures are times, or the
    largest for the labels in ``higher_is_better``. Significance is at alpha = 0.05.
    """
    _checked(measures, conditions)
    header = ["Measure", *(f"B{j + 1} ({name})" for j, name in enumerate(conditions)), "χ²", "p", "W", "Sig."]
    lines = [_row(header), _row(["---", *[":---:"] * (len(header) - 1)])]
    for label, data in measures.items():
        stats = [describe(col) for col in np.asarray(data, dtype=float).T]
        means = np.array([m for m, _ in stats])
        finite = means[np.isfinite(means)]
        best = (finite.max() if label in higher_is_better else finite.min()) if finite.size else math.nan
        cells = []
        for mean, sd in stats:
            cell = f"{_num(mean)}±{_num(sd)}"
            cells.append(f"**{cell}**" if mean == best else cell)
        f = friedman(data)
        lines.append(
            _row([label, *cells, _num(f.chi2), _p(f.p), _num(f.w), CHECK if f.significant else DASH])
        )
    return "\n".join(lines) + "\n"


def friedman_table(measures: Measures, conditions: Sequence[str]) -> str:
    """Each measure's omnibus test in full: participants N, conditions k, df = k - 1, chi2, p, Kendall's W."""
    _checked(measures, conditions)
    lines = [_row(["Measure", "N", "k", "df", "χ²", "p", "W", "Sig."]), _row(["---", *[":---:"] * 7])]
    for label, data in measures.items():
        f = friedman(data)
        row = [label, str(f.n), str(f.k), str(f.k - 1), _num(f.chi2), _p(f.p), _num(f.w)]
        lines.append(_row([*row, CHECK if f.significant else DASH]))
    return "\n".join(lines) + "\n"


def posthoc_table(measures: Measures, conditions: Sequence[str]) -> str:
    """Holm-corrected Wilcoxon signed-rank tests for every measure whose Friedman test is significant.

    ``T`` is the signed-rank statistic and ``Δ median`` the median of the paired differences ``a - b``, so its
    sign says which condition was lower.
    """
    _checked(measures, conditions)
    sections: list[str] = []
    for label, data in measures.items():
        f = friedman(data)
        if not f.significant:
            continue
        head = f"**{label}** (Friedman χ²({f.k - 1}) = {f.chi2:.2f}, p = {_p(f.p)}, W = {f.w:.2f}, N = {f.n})"
        rows = [_row(["Pair", "T", "Δ median", "p", "p (Holm)", "Sig."]), _row(["---", *[":---:"] * 5])]
        for t in posthoc_wilcoxon(data, conditions):
            rows.append(
                _row(
                    [
                        f"{t.a} vs {t.b}",
                        _num(t.statistic, 1),
                        _num(t.median_diff),
                        _p(t.p),
                        _p(t.p_holm),
                        CHECK if t.significant else DASH,
                    ]
                )
            )
        sections.append("\n".join([head, "", *rows]))
    if not sections:
        return "No significant omnibus effect (Friedman, alpha = 0.05): no post-hoc tests.\n"
    return "\n\n".join(sections) + "\n"


def box_plots(
    measures: Measures,
    conditions: Sequence[str],
    path: Path,
    *,
    paper: Mapping[str, Sequence[float]] | None = None,
    columns: int | None = None,
    title: str = "User study: per-participant measures by condition",
) -> Path:
    """One panel per measure: a box per condition, each participant as a jittered point, and, where ``paper``
    gives that measure's published means (in ``conditions`` order), red diamonds to compare against.

    Panels sit in one row, or in a grid of ``columns`` panels a row (for many measures).
    """
    _checked(measures, conditions)
    n = len(measures)
    wide = n if columns is None else max(1, min(columns, n))
    rows = math.ceil(n / wide)
    fig = Figure(figsize=(4.2 * wide, 4.0 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.subplots(rows, wide, squeeze=False).ravel()
    for spare in grid[n:]:
        spare.set_visible(False)
    axes = grid[:n]
    rng = np.random.default_rng(0)  # fixed jitter: the same data always draws the same figure
    xs = np.arange(1, len(conditions) + 1)
    for ax, (label, data) in zip(axes, measures.items(), strict=True):
        cols = [col[np.isfinite(col)] for col in np.asarray(data, dtype=float).T]
        ax.boxplot(cols, positions=xs, tick_labels=list(conditions), widths=0.5, showfliers=False)
        for x, col in zip(xs, cols, strict=True):
            jitter = rng.uniform(-0.12, 0.12, col.size)
            ax.scatter(x + jitter, col, s=14, alpha=0.6, color="tab:blue", zorder=3)
        ref = None if paper is None else paper.get(label)
        if ref is not None:
            if len(ref) != len(conditions):
                raise ValueError(f"{label}: {len(ref)} paper means for {len(conditions)} conditions")
            ax.scatter(xs, ref, marker="D", s=45, color="red", zorder=4, label="paper mean")
            ax.legend(loc="best", fontsize="small")
        ax.set_title(label.split(" [")[0])
        ax.set_xlabel("Condition")
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(title)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path
