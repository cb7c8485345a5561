"""A session's trials and what happened in each: onsets, the controller's marks, the robot's timings,
React per phase, wrong commits and corrections (docs/report.md has the definitions).

A trial is one object's grasp ... release: the headset's ``grasp`` and ``release`` events, or the UI's
``execute`` selections (an object's grasps it, a slot's releases into it). Its truth is the grasped
object and the slot of the last ``slot_entry`` before the release (else the slot the release names,
else the robot's ``place`` target). Nothing here knows a simulation: everything comes from the
recorded messages.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, Final, Literal

import numpy as np

from ahead.core.frames import Calibration
from ahead.core.geometry import FloatArray
from ahead.report.reaction import first_motion, hover_point, placed_at
from ahead.report.session import Session

__all__ = ["ONSET_RADIUS_M", "REST_M", "REST_S", "PhaseReport", "Trial", "find_trials", "reach_onset"]

ONSET_RADIUS_M: Final = 0.10  # the paper's onset: the palm leaves this sphere around its start (IV-B)
REST_S: Final = 0.1  # the palm is at rest when it stayed within REST_M of where it is over this long
REST_M: Final = 0.005

PhaseName = Literal["object", "slot"]


@dataclass
class PhaseReport:
    """One phase of a trial: the reach to the object or the transport to the slot."""

    phase: PhaseName
    target: str | None  # the truth: the grasped object, or the slot it went into
    onset: float | None  # the palm left 0.1 m around its start position (headset time)
    preview: float | None = None  # the controller's first preview in the phase (any candidates)
    commit: float | None = None  # its first commit (any target)
    correct_commit: float | None = None  # its first commit to the target
    motion: float | None = None  # the robot's first motion toward the target, at or after the onset
    react: float | None = None  # motion - onset (s), the paper's React
    commits: list[dict[str, Any]] = field(default_factory=list)  # {"t", "target_id", "correct"}
    wrong_commits: int = 0
    corrections: int = 0  # wrong commits followed, later in the phase, by a commit to the target
    correction_s: list[float] = field(default_factory=list)  # from each corrected wrong commit to it


@dataclass
class Trial:
    index: int
    object_id: str | None
    slot_id: str | None
    slot_from: str | None  # "slot_entry", "release" (the event or UI select names it), "place" or None
    t_start: float  # the end of the previous trial (its place, else its release) or the session start
    t_grasp: float
    t_release: float | None  # None: the session ended with the object still held
    t_end: float  # the trial's span for the controller and robot: to the robot's place, else on
    t_slot_entry: float | None = None
    t_robot_grasped: float | None = None  # the robot state first holds the object
    t_place: float | None = None  # the controller's place transition
    t_let_go: float | None = None  # the robot state holds nothing again
    t_placed: float | None = None  # the robot finished its place sequence
    reach: PhaseReport | None = None
    transport: PhaseReport | None = None

    @property
    def complete(self) -> bool:
        return self.t_release is not None

    def phase(self, name: PhaseName) -> PhaseReport | None:
        return self.reach if name == "object" else self.transport

    def to_json(self) -> dict[str, Any]:
        return {**asdict(self), "complete": self.complete}


# --------------------------------------------------------------------------------------- onsets


def _at_rest(t: FloatArray, palm: FloatArray) -> np.ndarray[Any, np.dtype[np.bool_]]:
    """Per frame: the palm stayed within REST_M of its position here over the last REST_S."""
    n = t.shape[0]
    out = np.zeros(n, dtype=bool)
    j = 0
    for k in range(n):
        while t[j] < t[k] - REST_S:
            j += 1
        if k - j >= 2 and t[j] <= t[k] - REST_S / 2:
            out[k] = float(np.max(np.linalg.norm(palm[j : k + 1] - palm[k], axis=1))) < REST_M
    return out


def reach_onset(
    t: FloatArray, palm: FloatArray, rest: np.ndarray[Any, np.dtype[np.bool_]], target: FloatArray | None
) -> float | None:
    """The reach onset among tracked frames ``t``/``palm`` (from the trial's start to the grasp).

    The start position is where the palm is at the trial's start, moved to wherever the palm comes to
    rest before it leaves (after the previous release the hand goes back to rest; a resting hand
    drifts). The palm leaving 0.1 m around it is a departure; the onset is the last departure that
    brings the palm at least 0.1 m nearer the ``target`` before the grasp, so a return to rest or a
    move next to the object (opening a UI panel) does not count. Without a target: the first departure.
    """
    departures: list[tuple[int, FloatArray]] = []
    if t.shape[0] == 0:
        return None
    ref = palm[0]
    inside = True
    for k in range(t.shape[0]):
        if inside:
            if float(np.linalg.norm(palm[k] - ref)) > ONSET_RADIUS_M:
                departures.append((k, ref))
                inside = False
            elif rest[k]:
                ref = palm[k]
        elif rest[k]:
            ref, inside = palm[k], True
    if not departures:
        return None
    if target is None:
        return float(t[departures[0][0]])
    dist = np.linalg.norm(palm - target, axis=1)
    nearer = [
        k for k, r in departures if dist[k:].min() <= float(np.linalg.norm(r - target)) - ONSET_RADIUS_M
    ]
    return float(t[nearer[-1] if nearer else departures[-1][0]])


def transport_onset(t: FloatArray, palm: FloatArray, start: FloatArray | None) -> float | None:
    """The first tracked frame after the grasp with the palm more than 0.1 m from where it grasped."""
    if start is None:
        return None
    moved = np.flatnonzero(np.linalg.norm(palm - start, axis=1) > ONSET_RADIUS_M)
    return float(t[moved[0]]) if moved.size else None


# --------------------------------------------------------------------------------------- trials


def _interactions(session: Session) -> list[tuple[float, str, dict[str, Any]]]:
    """Grasps, releases and slot entries in time order: the headset's events and the UI's executes."""
    out: list[tuple[float, str, dict[str, Any]]] = []
    for e in session.events:
        if e.get("kind") in ("grasp", "release", "slot_entry"):
            out.append((float(e["t"]), str(e["kind"]), e))
    for s in session.selects:
        if s.get("action") == "execute":
            out.append((float(s["t"]), "grasp" if s.get("target") == "object" else "release", s))
    out.sort(key=lambda x: x[0])
    return out


def _spans(session: Session) -> list[dict[str, Any]]:
    """grasp ... release pairs, with the slot truth where the interactions give it."""
    spans: list[dict[str, Any]] = []
    open_: dict[str, Any] | None = None
    for t, kind, m in _interactions(session):
        if kind == "grasp" and open_ is None:
            obj = m.get("object_id") if m.get("type") != "select" else m.get("id")
            open_ = {"object_id": obj, "t_grasp": t, "slot_id": None, "slot_from": None, "t_slot_entry": None}
        elif kind == "slot_entry" and open_ is not None and m.get("slot_id"):
            open_.update(slot_id=m["slot_id"], slot_from="slot_entry", t_slot_entry=t)
        elif kind == "release" and open_ is not None:
            named = m.get("id") if m.get("type") == "select" else m.get("slot_id")
            if open_["slot_id"] is None and named:
                open_.update(slot_id=named, slot_from="release")
            open_["t_release"] = t
            spans.append(open_)
            open_ = None
    if open_ is not None:
        open_["t_release"] = None
        spans.append(open_)
    return spans


def _positions(session: Session, t: float) -> tuple[dict[str, FloatArray], dict[str, FloatArray]]:
    scene = session.scene_at(t) or {}
    objects = {str(o["id"]): np.array(o["position"], dtype=np.float64) for o in scene.get("objects", [])}
    slots = {str(s["id"]): np.array(s["centre"], dtype=np.float64) for s in scene.get("slots", [])}
    return objects, slots


def find_trials(session: Session, calibration: Calibration, h_clear: float) -> list[Trial]:
    """The session's trials, measured (see the module docstring and docs/report.md)."""
    keep = session.tracked
    ft, fp = session.t[keep], session.palm[keep]
    rest = _at_rest(ft, fp)
    robot = session.robot
    trials: list[Trial] = []
    spans = _spans(session)
    session_start = float(session.t[0]) if session.t.size else (spans[0]["t_grasp"] if spans else 0.0)
    previous_release: float | None = None
    previous_end = session_start
    for k, s in enumerate(spans):
        t_grasp = float(s["t_grasp"])
        objects, slots = _positions(session, t_grasp)
        next_grasp = float(spans[k + 1]["t_grasp"]) if k + 1 < len(spans) else math.inf
        trial = Trial(
            index=k,
            object_id=s["object_id"],
            slot_id=s["slot_id"],
            slot_from=s["slot_from"],
            t_start=previous_end,
            t_grasp=t_grasp,
            t_release=s["t_release"],
            t_end=math.inf,
            t_slot_entry=s["t_slot_entry"],
        )
        # The reach: from the previous release (the session start) to the grasp.
        lo = session_start if previous_release is None else previous_release
        i0, ig = np.searchsorted(ft, lo, side="left"), np.searchsorted(ft, t_grasp, side="right")
        if trial.object_id is None:  # a grasp event that names no object: the controller's grasp target
            trial.object_id = next(
                (c["target_id"] for c in session.controller if c["state"] == "grasp" and c["t"] >= t_grasp),
                None,
            )
        target = objects.get(trial.object_id) if trial.object_id else None
        onset = reach_onset(ft[i0:ig], fp[i0:ig], rest[i0:ig], target)
        if onset is not None:
            trial.t_start = min(trial.t_start, onset)
        # The robot: holding the object, the place, letting go, finished.
        release = trial.t_release
        trial.t_robot_grasped = next(
            (float(m["t"]) for m in robot if m["t"] >= t_grasp and m.get("holding_id") == trial.object_id),
            None,
        )
        if release is not None:
            trial.t_placed = placed_at(robot, release)
            trial.t_let_go = next(
                (float(m["t"]) for m in robot if m["t"] >= release and m.get("holding_id") is None), None
            )
        trial.t_end = trial.t_placed if trial.t_placed is not None else next_grasp
        window = [c for c in session.controller if trial.t_start <= c["t"] <= trial.t_end]
        grasp_t = next((float(c["t"]) for c in window if c["state"] == "grasp"), t_grasp)
        trial.t_place = next(
            (float(c["t"]) for c in window if c["state"] == "place" and c["phase"] == "slot"), None
        )
        if trial.slot_id is None and trial.t_place is not None:
            trial.slot_id = next(c["target_id"] for c in window if c["state"] == "place")
            trial.slot_from = "place"
        obj_phase = [c for c in window if c["phase"] == "object" and c["t"] <= grasp_t]
        slot_phase = [c for c in window if c["phase"] == "slot" and c["t"] >= grasp_t]
        span_robot = [m for m in robot if trial.t_start <= m["t"] <= trial.t_end]
        trial.reach = _phase(
            "object",
            trial.object_id,
            onset,
            trial.t_start,
            obj_phase,
            span_robot,
            objects,
            calibration,
            h_clear,
        )
        # The transport: from where the palm grasped to the release.
        ir = np.searchsorted(ft, release, side="right") if release is not None else ft.shape[0]
        start = fp[ig - 1] if ig > 0 else None
        t_onset = transport_onset(ft[ig:ir], fp[ig:ir], start)
        trial.transport = _phase(
            "slot", trial.slot_id, t_onset, grasp_t, slot_phase, span_robot, slots, calibration, h_clear
        )
        trials.append(trial)
        previous_release = release if release is not None else t_grasp
        previous_end = trial.t_placed if trial.t_placed is not None else previous_release
    return trials


def _phase(
    name: PhaseName,
    target: str | None,
    onset: float | None,
    begin: float,
    transitions: list[dict[str, Any]],
    robot: list[dict[str, Any]],
    positions: dict[str, FloatArray],
    calibration: Calibration,
    h_clear: float,
) -> PhaseReport:
    out = PhaseReport(name, target, onset)
    out.preview = next((float(c["t"]) for c in transitions if c["state"] == "preview"), None)
    # A commit resumed after a tracking hold is the same commit, not a new one (as the study counts).
    commits = [c for c in transitions if c["state"] == "commit" and c.get("previous") != "hold"]
    out.commits = [
        {"t": float(c["t"]), "target_id": c["target_id"], "correct": c["target_id"] == target}
        for c in commits
    ]
    out.commit = out.commits[0]["t"] if out.commits else None
    out.correct_commit = next((c["t"] for c in out.commits if c["correct"]), None)
    for i, c in enumerate(out.commits):
        if c["correct"]:
            continue
        out.wrong_commits += 1
        fix = next((d["t"] for d in out.commits[i + 1 :] if d["correct"]), None)
        if fix is not None:
            out.corrections += 1
            out.correction_s.append(fix - c["t"])
    if target is not None and target in positions and robot:
        hover = hover_point(calibration.point_to_robot(positions[target]), h_clear)
        since = onset if onset is not None else begin  # no onset: from the phase's start
        out.motion = first_motion(robot, transitions, target, hover, since, calibration)
        if onset is not None and out.motion is not None:
            out.react = max(0.0, out.motion - onset)
    return out
