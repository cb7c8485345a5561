"""One session's report, and sessions pooled per participant and condition.

A session's **condition** is its interface and intent plugin as the service recorded them in the
metadata (``headset/ahead``, ``follow/nearest``, ...). Its **participant** comes from a rule
(:func:`participant_of`): ``auto`` takes the metadata's ``participant`` key when there is one, else the
client name of the session's hello (a simulated operator names its participant there; a real headset
app names itself, the same for everyone: then give ``--participant`` or another rule).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ahead.core.frames import Calibration
from ahead.errors import AheadError
from ahead.report.accuracy import PHASES, Samples, curves, intent_samples, pooled
from ahead.report.session import FrameStats, Session, frame_stats
from ahead.report.trials import PhaseName, Trial, find_trials

__all__ = [
    "PARTICIPANT_RULES",
    "Group",
    "SessionReport",
    "analyse",
    "check_participant_rule",
    "group_by",
    "participant_of",
    "spread",
    "study_condition",
]

PARTICIPANT_RULES = ("auto", "metadata", "client", "stem", "dir")
# The user study's condition names (ahead.study.design) by interface, as the simulated study runs them.
STUDY_CONDITIONS = {"ui": "ui", "dwell": "dwell", "follow": "nearest", "headset": "ahead"}


def study_condition(interface: str, intent: str) -> str:
    """The study's name for a session's condition (ui, dwell, nearest, ahead), else ``interface/intent``."""
    return STUDY_CONDITIONS.get(interface, f"{interface}/{intent}")


@dataclass(eq=False)
class SessionReport:
    session: Session
    participant: str
    frames: FrameStats
    trials: list[Trial]
    accuracy: dict[PhaseName, Samples]
    notes: list[str] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.session.name

    @property
    def condition(self) -> str:
        return self.session.condition

    def to_json(self) -> dict[str, Any]:
        s = self.session
        return {
            "name": s.name,
            "path": s.path,
            "complete": s.complete,
            "participant": self.participant,
            "condition": self.condition,
            "client": s.client,
            "robot": s.robot_name,
            "metadata": s.metadata,
            "messages": {
                "frames": int(s.t.shape[0]),
                "intents": len(s.intents),
                "controller": len(s.controller),
                "robot": len(s.robot),
                "events": len(s.events),
                "selects": len(s.selects),
                "errors": _error_counts(s),
            },
            "frame_stats": self.frames.to_json(),
            "trials": [t.to_json() for t in self.trials],
            "summary": summarise(self.trials, [self]),
            "accuracy": curves(self.accuracy),
            "notes": self.notes,
        }


def _error_counts(s: Session) -> dict[str, int]:
    out: dict[str, int] = {}
    for e in s.errors:
        code = str(e.get("code", "?"))
        out[code] = out.get(code, 0) + 1
    return out


def check_participant_rule(rule: str) -> None:
    """Raise AheadError unless ``rule`` is one :func:`participant_of` knows."""
    if rule in PARTICIPANT_RULES:
        return
    if rule.startswith("re:"):
        try:
            re.compile(rule[3:])
        except re.error as exc:
            raise AheadError(f"--participant-from {rule!r}: not a regular expression ({exc})") from None
        return
    raise AheadError(
        f"--participant-from {rule!r}: choose one of {', '.join(PARTICIPANT_RULES)} or re:PATTERN"
    )


def participant_of(session: Session, rule: str = "auto") -> str:
    """The session's participant by ``rule``: auto, metadata, client, stem, dir, or ``re:PATTERN``
    (searched in the recording's path; its first group, else the whole match)."""
    path = Path(session.path) if session.path else Path(session.name)
    if rule == "auto":
        return session.metadata.get("participant") or session.client or "?"
    if rule == "metadata":
        return session.metadata.get("participant") or "?"
    if rule == "client":
        return session.client or "?"
    if rule == "stem":
        return path.stem
    if rule == "dir":
        return path.parent.name or "?"
    check_participant_rule(rule)
    match = re.search(rule[3:], str(path))
    if match is None:
        return "?"
    return str(match.group(1) if match.groups() else match.group(0))


def analyse(session: Session, calibration: Calibration, h_clear: float, participant: str) -> SessionReport:
    """Everything the report says about one session."""
    trials = find_trials(session, calibration, h_clear)
    notes = []
    if not trials:
        notes.append("no trials: the recording has no grasp (event or UI execute)")
    if not session.robot:
        notes.append("no robot states: no robot timings and no React")
    if not session.complete:
        notes.append("the recording was cut short: read up to the cut")
    incomplete = [t.index + 1 for t in trials if not t.complete]
    if incomplete:
        notes.append(f"trial {', '.join(map(str, incomplete))}: the object was still held at the end")
    return SessionReport(
        session=session,
        participant=participant,
        frames=frame_stats(session),
        trials=trials,
        accuracy=intent_samples(session, trials),
        notes=notes,
    )


# --------------------------------------------------------------------------------------- summaries


def spread(values: Sequence[float]) -> dict[str, Any]:
    """n, mean, SD (n-1; None below two values), median, min and max."""
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=np.float64)
    if v.size == 0:
        return {"n": 0, "mean": None, "sd": None, "median": None, "min": None, "max": None}
    return {
        "n": int(v.size),
        "mean": float(v.mean()),
        "sd": float(v.std(ddof=1)) if v.size > 1 else None,
        "median": float(np.median(v)),
        "min": float(v.min()),
        "max": float(v.max()),
    }


def summarise(trials: Sequence[Trial], reports: Sequence[SessionReport]) -> dict[str, Any]:
    """React per phase, commits, the intent's Top-1 and the frames of a set of trials and sessions."""
    out: dict[str, Any] = {"sessions": len(reports), "trials": len(trials)}
    out["complete_trials"] = sum(t.complete for t in trials)
    for name in PHASES:
        phases = [p for t in trials if (p := t.phase(name)) is not None]
        commits = sum(len(p.commits) for p in phases)
        wrong = sum(p.wrong_commits for p in phases)
        out[name] = {
            "react": spread([p.react for p in phases if p.react is not None]),
            "no_motion": sum(p.onset is not None and p.react is None for p in phases),
            "no_onset": sum(p.onset is None for p in phases),
            "commits": commits,
            "wrong_commits": wrong,
            "wrong_rate": wrong / commits if commits else None,
            "corrections": sum(p.corrections for p in phases),
            "correction_s": spread([s for p in phases for s in p.correction_s]),
            "trials_with_wrong_commit": sum(p.wrong_commits > 0 for p in phases),
        }
    acc = pooled([r.accuracy for r in reports])
    for name in PHASES:
        out[name]["top1"] = acc[name].top1
        out[name]["intents"] = len(acc[name].correct)
    frames = [r.frames for r in reports]
    duration = sum(f.duration_s for f in frames)
    out["frames"] = {
        "frames": sum(f.frames for f in frames),
        "duration_s": duration,
        "rate_hz": sum(max(f.frames - 1, 0) for f in frames) / duration if duration > 0 else None,
        "gaps": sum(len(f.gaps) for f in frames),
        "gap_time_s": sum(f.gap_time_s for f in frames),
        "losses": sum(len(f.losses) for f in frames),
        "lost_time_s": sum(f.lost_time_s for f in frames),
    }
    return out


@dataclass(eq=False)
class Group:
    """Sessions that share a participant and a condition (or a condition, pooled over participants)."""

    participant: str | None  # None: every participant
    condition: str
    reports: list[SessionReport]

    @property
    def trials(self) -> list[Trial]:
        return [t for r in self.reports for t in r.trials]

    def summary(self) -> dict[str, Any]:
        out = summarise(self.trials, self.reports)
        participants = sorted({r.participant for r in self.reports})
        return {
            "participant": self.participant,
            "condition": self.condition,
            "participants": participants,
            **out,
        }


def group_by(reports: Sequence[SessionReport], *, per_participant: bool) -> list[Group]:
    """Groups in first-seen order: per (participant, condition), or per condition."""
    groups: dict[tuple[str | None, str], Group] = {}
    for r in reports:
        key = (r.participant if per_participant else None, r.condition)
        if key not in groups:
            groups[key] = Group(key[0], key[1], [])
        groups[key].reports.append(r)
    return list(groups.values())
