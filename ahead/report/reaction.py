"""The reaction rule of the paper's IV-B, shared by the simulated study (``ahead study``, ``ahead demo``)
and the session report (``ahead report``).

React is the time from the operator's onset (the palm leaving a 0.1 m sphere around its start position)
to the robot's first motion toward the correct target. "Motion toward the correct target" is read from
the robot's own state messages, not from the controller: the TCP approaches the target's hover point
(the target's centre ``h_clear`` above it, in the robot base frame, where the motion primitives hover)
at >= ``APPROACH_SPEED_M_S``, or is already within ``ARRIVED_M`` of it, while the controller's goal is
that target: a commit (or the grasp or place that follows), or a preview whose neighbourhood holds it.

Everything here works on the protocol's JSON dicts (``robot`` and ``controller`` messages), as a client
receives them and as a recording holds them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Final

import numpy as np

from ahead.core.frames import Calibration
from ahead.core.geometry import FloatArray

__all__ = [
    "APPROACH_SPEED_M_S",
    "ARRIVED_M",
    "ROBOT_BUSY",
    "first_motion",
    "hover_point",
    "placed_at",
    "react",
]

APPROACH_SPEED_M_S: Final = 0.05  # TCP speed toward the target that counts as moving toward it
ARRIVED_M: Final = 0.02  # already at the target's hover point
# Robot states (RobotMsg.state) of a grasp or place sequence in progress.
ROBOT_BUSY: Final = frozenset({"descend", "close", "lift", "open", "retreat"})


def hover_point(centre: FloatArray, h_clear: float) -> FloatArray:
    """Where the robot hovers over a target whose centre (robot base frame) is ``centre``."""
    out: FloatArray = np.asarray(centre, dtype=np.float64) + np.array([0.0, 0.0, h_clear])
    return out


def _aims_at(transitions: Sequence[dict[str, Any]], target: str, t: float) -> bool:
    """Whether the controller's goal at ``t`` (its latest transition by then) is ``target``."""
    latest = None
    for c in transitions:
        if c["t"] <= t:
            latest = c
    if latest is None:
        return False
    if latest["state"] in ("commit", "grasp", "place"):
        return bool(latest["target_id"] == target)
    return latest["state"] == "preview" and target in (latest.get("candidates") or [])


def first_motion(
    robot: Sequence[dict[str, Any]],
    transitions: Sequence[dict[str, Any]],
    target: str,
    hover: FloatArray,
    since: float,
    cal: Calibration,
) -> float | None:
    """Headset time of the robot's first motion toward ``target`` at or after ``since``, if any.

    ``robot``: robot messages (``t``, ``tcp.position`` in the headset world frame), in time order;
    ``transitions``: the phase's controller transitions; ``hover``: the target's hover point in the
    robot base frame; ``cal``: the headset-to-robot calibration the TCP is converted with.
    """
    prev: tuple[float, float] | None = None
    for m in robot:
        p = cal.point_to_robot(m["tcp"]["position"])
        d = float(np.linalg.norm(p - hover))
        t = float(m["t"])
        if t >= since and _aims_at(transitions, target, t):
            if d <= ARRIVED_M:
                return t
            if prev is not None and t > prev[0] and (prev[1] - d) / (t - prev[0]) >= APPROACH_SPEED_M_S:
                return t
        prev = (t, d)
    return None


def react(
    robot: Sequence[dict[str, Any]],
    transitions: Sequence[dict[str, Any]],
    target: str,
    hover: FloatArray,
    onset: float,
    cal: Calibration,
) -> float | None:
    """React (s): from ``onset`` to :func:`first_motion` toward ``target``; None if the robot never moved."""
    t = first_motion(robot, transitions, target, hover, onset, cal)
    return None if t is None else max(0.0, t - onset)


def placed_at(robot: Sequence[dict[str, Any]], since: float) -> float | None:
    """When the robot, having let go of its object after ``since``, finished its place sequence: the
    first state holding nothing after one that held nothing while still busy (opening, retreating)."""
    let_go = False
    for m in robot:
        if m["t"] < since:
            continue
        if m["holding_id"] is None and m["state"] in ROBOT_BUSY:
            let_go = True
        elif let_go and m["holding_id"] is None:
            return float(m["t"])
    return None
