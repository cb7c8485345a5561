"""The report's figures (matplotlib's object-oriented Agg API: no display, no pyplot state).

* a per-trial timeline like the paper's Fig. 1: the palm's distance to the true target over time (the
  object until the grasp, the slot after it), the robot TCP's distance to that target's hover point,
  the reach and transport onsets, the controller's preview / commit / grasp / place, the grasp and
  release, and the robot's first motion toward the target (stars), React as an arrow;
* accuracy curves: the intent's Top-1 against the time to the event and the palm distance, per phase,
  one line per condition.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ahead.core.frames import Calibration
from ahead.report.accuracy import PHASES, curves, pooled
from ahead.report.pool import Group, SessionReport
from ahead.report.reaction import hover_point
from ahead.report.trials import Trial

__all__ = ["TRIALS_PER_FIGURE", "accuracy_figure", "timeline_figures"]

TRIALS_PER_FIGURE = 3
_STATE_COLOURS = {"preview": "#f0a030", "grasp": "#3070d0", "place": "#3070d0", "hold": "#888888"}


def _save(fig: Figure, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=110)
    return path


def timeline_figures(
    report: SessionReport, out: Path, calibration: Calibration, h_clear: float, *, stem: str | None = None
) -> list[Path]:
    """One PNG per ``TRIALS_PER_FIGURE`` trials of the session; returns the paths written."""
    paths = []
    trials = report.trials
    stem = stem or report.name
    for first in range(0, len(trials), TRIALS_PER_FIGURE):
        chunk = trials[first : first + TRIALS_PER_FIGURE]
        fig = Figure(figsize=(10, 2.6 * len(chunk) + 0.6))
        axes = fig.subplots(len(chunk), 1, squeeze=False)[:, 0]
        for ax, trial in zip(axes, chunk, strict=True):
            _timeline(ax, report, trial, calibration, h_clear)
        axes[-1].set_xlabel("time from the trial's start [s]")
        axes[0].plot([], [], color="black", ls="--", lw=1.0, label="onset (reach, transport)")
        axes[0].plot(
            [], [], marker="*", ms=9, color="#e9c46a", mec="black", ls="", label="robot moves to target"
        )
        axes[0].plot([], [], color="#2ca02c", ls=":", label="commit (red: wrong)")
        axes[0].legend(loc="upper right", fontsize=7, ncol=3)
        fig.suptitle(f"{report.name} ({report.participant}, {report.condition})", fontsize=9)
        fig.tight_layout()
        n = first // TRIALS_PER_FIGURE + 1
        paths.append(_save(fig, out / f"timeline-{stem}-{n}.png"))
    return paths


def _timeline(
    ax: Axes, report: SessionReport, trial: Trial, calibration: Calibration, h_clear: float
) -> None:
    s = report.session
    t0 = trial.t_start
    t1 = trial.t_end if math.isfinite(trial.t_end) else (trial.t_release or trial.t_grasp) + 1.0
    scene = s.scene_at(trial.t_grasp) or {}
    obj = next((o for o in scene.get("objects", []) if o["id"] == trial.object_id), None)
    slot = next((x for x in scene.get("slots", []) if x["id"] == trial.slot_id), None)
    keep = s.tracked & (s.t >= t0) & (s.t <= t1)
    t, palm = s.t[keep], s.palm[keep]
    release = trial.t_release if trial.t_release is not None else math.inf
    for where, key, lo, hi, label, colour in (
        (obj, "position", t0, trial.t_grasp, f"palm to {trial.object_id}", "#2a9d8f"),
        (slot, "centre", trial.t_grasp, release, f"palm to {trial.slot_id}", "#8e44ad"),
    ):
        if where is None:
            continue
        sel = (t >= lo) & (t <= hi)
        ax.plot(
            t[sel] - t0, np.linalg.norm(palm[sel] - np.array(where[key]), axis=1), color=colour, label=label
        )
    # The robot: the TCP's distance to the phase target's hover point.
    for where, key, lo, hi in ((obj, "position", t0, trial.t_grasp), (slot, "centre", trial.t_grasp, t1)):
        if where is None or not s.robot:
            continue
        hover = hover_point(calibration.point_to_robot(np.array(where[key])), h_clear)
        rt = np.array([m["t"] for m in s.robot if lo <= m["t"] <= hi])
        if rt.size == 0:
            continue
        tcp = calibration.point_to_robot(
            np.array([m["tcp"]["position"] for m in s.robot if lo <= m["t"] <= hi])
        )
        ax.plot(
            rt - t0,
            np.linalg.norm(tcp - hover, axis=1),
            color="#999999",
            lw=1.0,
            label="TCP to hover point" if key == "position" else None,
        )
    top = ax.get_ylim()[1]
    for c in s.controller:
        if not t0 <= c["t"] <= t1 or c["state"] == "idle":
            continue
        phase = trial.phase(c["phase"])
        target = phase.target if phase is not None else None
        colour = _STATE_COLOURS.get(c["state"], "#2ca02c" if c.get("target_id") == target else "#d62728")
        ax.axvline(c["t"] - t0, color=colour, lw=0.8, ls=":")
        ax.text(c["t"] - t0, top, c["state"], rotation=90, fontsize=6, va="top", ha="right", color=colour)
    for when, label in ((trial.t_grasp, "grasp"), (trial.t_release, "release"), (trial.t_placed, "placed")):
        if when is not None:
            ax.axvline(when - t0, color="black", lw=1.0, alpha=0.6)
            ax.text(when - t0, 0.0, label, rotation=90, fontsize=6, va="bottom", ha="left")
    for phase in (trial.reach, trial.transport):
        if phase is None or phase.onset is None:
            continue
        ax.axvline(phase.onset - t0, color="black", lw=1.0, ls="--")
        if phase.motion is not None:
            y = 0.85 * top if phase.phase == "object" else 0.7 * top
            ax.plot([phase.motion - t0], [y], marker="*", ms=12, color="#e9c46a", mec="black", ls="")
            ax.annotate(
                "",
                xy=(phase.motion - t0, y),
                xytext=(phase.onset - t0, y),
                arrowprops={"arrowstyle": "->", "lw": 1.0},
            )
            react = f"React {phase.react:.2f} s" if phase.react is not None else ""
            mid = 0.5 * (phase.onset + phase.motion) - t0
            ax.text(mid, y + 0.03 * top, react, fontsize=7, va="bottom", ha="center")
    ax.set_ylabel("distance [m]")
    ax.set_xlim(0.0, t1 - t0)
    ax.set_title(f"trial {trial.index + 1}: {trial.object_id} -> {trial.slot_id}", fontsize=8, loc="left")


def accuracy_figure(groups: Sequence[Group], path: Path) -> Path:
    """Top-1 against the time to the event and the palm distance, per phase, a line per condition."""
    fig = Figure(figsize=(10, 6.5))
    axes = fig.subplots(2, 2, squeeze=False)
    for g in groups:
        acc: dict[str, Any] = curves(pooled([r.accuracy for r in g.reports]))
        for row, phase in enumerate(PHASES):
            for col, key in enumerate(("vs_time", "vs_distance")):
                c = acc[phase][key]
                x = np.array(c["centres"], dtype=float)
                y = np.array([np.nan if v is None else v for v in c["smoothed"]], dtype=float)
                axes[row, col].plot(x, y, marker=".", label=f"{g.condition} (n={acc[phase]['n']})")
    event = {"object": "grasp", "slot": "release"}
    for row, phase in enumerate(PHASES):
        for col, xlabel in enumerate((f"time to the {event[phase]} [s]", "palm to the true target [m]")):
            ax = axes[row, col]
            ax.set_ylim(-0.02, 1.02)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(f"Top-1 ({phase})")
            ax.invert_xaxis()  # read along the approach: far on the left, the event on the right
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)
