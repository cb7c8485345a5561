"""``report.md`` (Markdown tables) and ``report.json`` (everything) of a set of session reports."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ahead.report.pool import Group, SessionReport
from ahead.report.trials import PhaseReport, Trial

__all__ = ["jsonable", "markdown", "write_json"]

DASH = "—"


def jsonable(v: Any) -> Any:
    """``v`` with non-finite floats as None (JSON has no inf or nan) and numpy scalars as Python's."""
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [jsonable(x) for x in v]
    if hasattr(v, "item") and not isinstance(v, str):  # numpy scalar
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def write_json(path: Path, data: dict[str, Any]) -> Path:
    path.write_text(json.dumps(jsonable(data), indent=1) + "\n")
    return path


def _s(v: float | None, digits: int = 2) -> str:
    return DASH if v is None or not math.isfinite(v) else f"{v:.{digits}f}"


def _mean_sd(stats: dict[str, Any]) -> str:
    if not stats["n"]:
        return DASH
    sd = f" ± {stats['sd']:.2f}" if stats["sd"] is not None else ""
    return f"{stats['mean']:.2f}{sd} (n={stats['n']})"


def _pct(v: float | None) -> str:
    return DASH if v is None else f"{100 * v:.0f}%"


def _group_rows(groups: Sequence[Group], per_participant: bool) -> list[str]:
    head = ["participant"] if per_participant else ["participants"]
    head += [
        "condition",
        "sessions",
        "trials",
        "React_obj [s]",
        "React_slot [s]",
        "wrong commits obj",
        "wrong commits slot",
        "corrections",
        "Top-1 obj",
        "Top-1 slot",
        "frame rate [Hz]",
        "gaps",
        "tracking losses",
    ]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in groups:
        s = g.summary()
        o, sl, f = s["object"], s["slot"], s["frames"]
        who = g.participant if per_participant else str(len(s["participants"]))
        cells = [
            str(who),
            g.condition,
            str(s["sessions"]),
            f"{s['complete_trials']}/{s['trials']}",
            _mean_sd(o["react"]),
            _mean_sd(sl["react"]),
            f"{o['wrong_commits']}/{o['commits']}",
            f"{sl['wrong_commits']}/{sl['commits']}",
            str(o["corrections"] + sl["corrections"]),
            _pct(o["top1"]),
            _pct(sl["top1"]),
            _s(f["rate_hz"], 1),
            f"{f['gaps']} ({f['gap_time_s']:.2f} s)",
            f"{f['losses']} ({f['lost_time_s']:.2f} s)",
        ]
        rows.append("| " + " | ".join(cells) + " |")
    return rows


def _rel(t: float | None, t0: float) -> str:
    return DASH if t is None or not math.isfinite(t) else f"{t - t0:.2f}"


def _commit_cell(p: PhaseReport | None, t0: float) -> str:
    if p is None or p.commit is None:
        return DASH
    first = p.commits[0]
    return _rel(first["t"], t0) + ("" if first["correct"] else f" ({first['target_id']})")


def _trial_rows(trials: Sequence[Trial]) -> list[str]:
    head = [
        "#",
        "object -> slot",
        "start [s]",
        "reach onset",
        "obj preview",
        "obj commit",
        "robot moves",
        "grasp",
        "robot holds",
        "React_obj",
        "transport onset",
        "slot commit",
        "robot moves",
        "release",
        "placed",
        "React_slot",
        "wrong commits",
    ]
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for tr in trials:
        t0 = tr.t_start
        r, x = tr.reach, tr.transport
        wrong = []
        for p in (r, x):
            if p is None:
                continue
            for c in p.commits:
                if not c["correct"]:
                    wrong.append(f"{c['target_id']}@{c['t'] - t0:.2f}")
        fixed = sum(p.corrections for p in (r, x) if p is not None)
        cells = [
            str(tr.index + 1),
            f"{tr.object_id} -> {tr.slot_id}"
            + ("" if tr.slot_from in (None, "slot_entry") else f" ({tr.slot_from})"),
            f"{t0:.2f}",
            _rel(r.onset if r else None, t0),
            _rel(r.preview if r else None, t0),
            _commit_cell(r, t0),
            _rel(r.motion if r else None, t0),
            _rel(tr.t_grasp, t0),
            _rel(tr.t_robot_grasped, t0),
            _s(r.react if r else None),
            _rel(x.onset if x else None, t0),
            _commit_cell(x, t0),
            _rel(x.motion if x else None, t0),
            _rel(tr.t_release, t0),
            _rel(tr.t_placed, t0),
            _s(x.react if x else None),
            (", ".join(wrong) + (f"; {fixed} corrected" if fixed else "")) if wrong else "0",
        ]
        rows.append("| " + " | ".join(cells) + " |")
    return rows


def _session_section(r: SessionReport, figures: Sequence[Path], out: Path) -> list[str]:
    s, f = r.session, r.frames
    lines = [f"### {r.name}", ""]
    lines.append(
        f"participant **{r.participant}**, condition **{r.condition}**, client {s.client or DASH!s}, "
        f"robot {s.robot_name}; " + ("complete" if s.complete else "**cut short**") + f"; `{s.path}`"
    )
    lines.append("")
    gaps = f"{len(f.gaps)} gaps > {_s(f.gap_threshold_s, 3)} s ({f.gap_time_s:.2f} s"
    losses = f"tracking lost {len(f.losses)} times ({f.lost_time_s:.2f} s, longest {f.longest_loss_s:.2f} s"
    lines.append(
        f"Frames: {f.frames} over {f.duration_s:.1f} s, {_s(f.rate_hz, 1)} Hz "
        f"(nominal {_s(f.nominal_hz, 1)} Hz); {gaps}, longest interval {f.max_gap_s:.3f} s); "
        f"{losses}; tracked {_pct(f.tracked_fraction)} of frames)."
    )
    for note in r.notes:
        lines.append(f"\n*{note}.*")
    lines.append("")
    if r.trials:
        lines.append(
            "Times in seconds from each trial's start (the previous trial's end, or the session start):"
        )
        lines.append("")
        lines += _trial_rows(r.trials)
        lines.append("")
    for p in figures:
        lines.append(f"![timeline]({p.relative_to(out).as_posix()})")
    if figures:
        lines.append("")
    return lines


def markdown(
    reports: Sequence[SessionReport],
    by_participant: Sequence[Group],
    by_condition: Sequence[Group],
    figures: dict[str, list[Path]],
    accuracy_png: Path | None,
    out: Path,
    settings: dict[str, Any],
) -> str:
    lines = ["# Session report", ""]
    lines.append(
        f"{len(reports)} recording(s); hover height h_clear {settings['h_clear']:.3f} m "
        f"({settings['h_clear_from']}); participant rule: {settings['participant_rule']}. "
        "Definitions: docs/report.md. React is mean ± SD over trials (s)."
    )
    lines += ["", "## Per participant and condition", ""]
    lines += _group_rows(by_participant, per_participant=True)
    lines += ["", "## Per condition (trials of every participant pooled)", ""]
    lines += _group_rows(by_condition, per_participant=False)
    if accuracy_png is not None:
        lines += ["", "## Intent accuracy", "", f"![accuracy]({accuracy_png.relative_to(out).as_posix()})"]
    lines += ["", "## Sessions", ""]
    for r in reports:
        lines += _session_section(r, figures.get(r.name, []), out)
    return "\n".join(lines).rstrip() + "\n"
