"""``ahead report``'s work: read the recordings, measure, pool, write ``report.md``, ``report.json`` and the
figures into one folder."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from ahead.config import AheadConfig
from ahead.core.frames import Calibration
from ahead.errors import AheadError, RecordingError
from ahead.report.accuracy import curves, pooled
from ahead.report.pool import Group, SessionReport, analyse, group_by, participant_of, study_condition
from ahead.report.session import load_session
from ahead.report.write import markdown, write_json

__all__ = ["ReportResult", "build_report", "expand", "hover_height"]


@dataclass
class ReportResult:
    out: Path
    markdown: Path
    json: Path
    figures: list[Path]
    reports: list[SessionReport]
    by_participant: list[Group]
    by_condition: list[Group]


def expand(paths: Sequence[Path]) -> list[Path]:
    """The recordings: files as given, folders as the ``.mcap`` files inside them (sorted)."""
    out: list[Path] = []
    for p in paths:
        if p.is_dir():
            found = sorted(p.glob("*.mcap"))
            if not found:
                raise RecordingError(
                    f"{p} is a folder without .mcap recordings; pass recordings or their folder"
                )
            out += found
        else:
            out.append(p)
    return out


def hover_height(config: AheadConfig, override: float | None = None) -> tuple[float, str]:
    """The robot's hover height above a target (its motion config's ``h_clear``) and where it came from:
    ``--h-clear``, else the config's robot block, else the motion layer's default."""
    from ahead.motion.executor import MotionConfig

    if override is not None:
        if not override > 0:
            raise AheadError(f"--h-clear {override}: the hover height must be > 0 m")
        return float(override), "--h-clear"
    if config.robot is not None:
        motion = getattr(config.robot_config(), "motion", None)
        if isinstance(motion, MotionConfig):
            return float(motion.h_clear), f"robot.motion.h_clear of the {config.robot['type']} robot's config"
    return float(MotionConfig().h_clear), "the motion layer's default (robot.motion.h_clear)"


def _unique(name: str, taken: set[str]) -> str:
    out, k = name, 2
    while out in taken:
        out, k = f"{name}-{k}", k + 1
    taken.add(out)
    return out


def build_report(
    paths: Sequence[Path],
    out: Path,
    *,
    calibration: Calibration,
    h_clear: float,
    h_clear_from: str = "given",
    participants: Sequence[str] = (),
    participant_rule: str = "auto",
    figures: bool = True,
    progress: bool = True,
) -> ReportResult:
    """Read every recording, measure it and write the report into ``out`` (see docs/report.md).

    ``participants``: one name for every recording, or one per recording in order; otherwise
    ``participant_rule`` decides (:func:`ahead.report.pool.participant_of`).
    """
    if participants and len(participants) not in (1, len(paths)):
        raise AheadError(
            f"--participant given {len(participants)} times for {len(paths)} recordings: give it once "
            "(every recording) or once per recording, in order"
        )
    reports: list[SessionReport] = []
    taken: set[str] = set()
    for k, path in enumerate(tqdm(paths, desc="report", unit="recording", disable=not progress)):
        session = load_session(path)
        session.name = _unique(session.name, taken)
        who = participants[0 if len(participants) == 1 else k] if participants else None
        reports.append(
            analyse(session, calibration, h_clear, who or participant_of(session, participant_rule))
        )
    by_participant = group_by(reports, per_participant=True)
    by_condition = group_by(reports, per_participant=False)
    out.mkdir(parents=True, exist_ok=True)
    timelines: dict[str, list[Path]] = {}
    accuracy_png: Path | None = None
    written: list[Path] = []
    if figures:
        from ahead.report.figures import accuracy_figure, timeline_figures

        for r in tqdm(reports, desc="figures", unit="recording", disable=not progress or len(reports) < 2):
            timelines[r.name] = timeline_figures(r, out, calibration, h_clear)
            written += timelines[r.name]
        if any(r.trials for r in reports):
            accuracy_png = accuracy_figure(by_condition, out / "accuracy.png")
            written.append(accuracy_png)
    settings = {
        "h_clear": h_clear,
        "h_clear_from": h_clear_from,
        "calibration": {
            "translation": [float(v) for v in calibration.translation],
            "rotation": [float(v) for v in calibration.rotation],
        },
        "participant_rule": "--participant" if participants else participant_rule,
    }
    md = out / "report.md"
    md.write_text(markdown(reports, by_participant, by_condition, timelines, accuracy_png, out, settings))
    doc = _document(reports, by_participant, by_condition, settings, timelines, accuracy_png, out)
    js = write_json(out / "report.json", doc)
    return ReportResult(out, md, js, written, reports, by_participant, by_condition)


def _document(
    reports: Sequence[SessionReport],
    by_participant: Sequence[Group],
    by_condition: Sequence[Group],
    settings: dict[str, Any],
    timelines: dict[str, list[Path]],
    accuracy_png: Path | None,
    out: Path,
) -> dict[str, Any]:
    react = []
    for g in by_participant:
        s = g.summary()
        first = g.reports[0].session
        react.append(
            {
                "participant": g.participant,
                "condition": study_condition(first.interface, first.intent),
                "interface": first.interface,
                "intent": first.intent,
                "react_obj_s": s["object"]["react"]["mean"],
                "react_slot_s": s["slot"]["react"]["mean"],
                "trials": s["trials"],
            }
        )
    return {
        "settings": settings,
        # React per participant and condition (mean over trials), as `ahead study analyze --react` reads it.
        "react": react,
        "groups": [g.summary() for g in by_participant],
        "conditions": [
            {**g.summary(), "accuracy": curves(pooled([r.accuracy for r in g.reports]))} for g in by_condition
        ],
        "sessions": [
            {**r.to_json(), "figures": [p.relative_to(out).as_posix() for p in timelines.get(r.name, [])]}
            for r in reports
        ],
        "figures": {"accuracy": accuracy_png.relative_to(out).as_posix() if accuracy_png else None},
    }
