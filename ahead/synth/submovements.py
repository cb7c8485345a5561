"""Minimum-jerk sub-movements: the palm's path, and the smooth steps every other slow signal follows.

The palm is its start position plus a sum of superimposed minimum-jerk sub-movements (Flash & Hogan
1985; Flash & Henis 1991), each along a bowed path and time-warped so that its speed peaks a little
before the middle. Movement times are Fitts-like, MT = speed * (a + b * log2(D / W + 1)) (Shannon
form, MacKenzie 1992). A reach may land short or off and be corrected by a secondary sub-movement
(Meyer et al. 1988; Elliott et al. 2001/2010), or first head for a distractor and be redirected
mid-flight (the double-step paradigm); a transport is more variable, lifts the object, and may
overshoot the slot and come back. Grip aperture, finger curl, head angles and the wrist's orientation
change by the same minimum-jerk profile (``eval_steps``, ``eval_rotation``).

Every random draw comes from the caller's generator, in a fixed order: the draws of a plan depend only
on the seed and the calls before it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np

from ahead.core.geometry import FloatArray, slerp_quat
from ahead.synth._common import UP, X_AXIS, lognormal, unit
from ahead.synth.participants import Participant

REACH_A_S: Final = 0.33
REACH_B_S: Final = 0.19
TRANSPORT_A_S: Final = 0.50
TRANSPORT_B_S: Final = 0.30

Step = tuple[float, float, FloatArray]  # (start time, duration, change or target)


def min_jerk(u: FloatArray) -> FloatArray:
    """Minimum-jerk position profile 10u^3 - 15u^4 + 6u^5 on [0, 1] (Flash & Hogan 1985)."""
    u = np.clip(u, 0.0, 1.0)
    out: FloatArray = u**3 * (10 - 15 * u + 6 * u * u)
    return out


def _peak_of_warp(k: float) -> float:
    u = np.linspace(1e-4, 1.0, 4001)
    s = min_jerk(u**k)
    return float(u[np.argmax(np.diff(s))])


# Time-warp exponent k (s = mj(u^k)) against the fraction of the movement at which speed peaks.
_WARP_K: Final = np.linspace(0.6, 1.3, 71)
_WARP_PEAK: Final = np.array([_peak_of_warp(k) for k in _WARP_K])


def warp_for_peak(peak: float) -> float:
    """The time-warp exponent that puts the speed peak at fraction ``peak`` of the movement."""
    return float(np.interp(peak, _WARP_PEAK, _WARP_K))


@dataclass(frozen=True)
class Move:
    """A minimum-jerk sub-movement of the palm; the palm is the start plus the sum of these."""

    t0: float
    duration: float
    delta: FloatArray  # displacement (3,)
    bow: FloatArray | None = None  # offset of the path's middle from the chord (3,)
    lift: float = 0.0  # extra height, peaking early (the object comes up before it goes across)
    warp: float = 1.0  # time-warp exponent: < 1 moves the speed peak before the middle

    @property
    def t1(self) -> float:
        return self.t0 + self.duration


def eval_moves(t: FloatArray, origin: FloatArray, moves: Sequence[Move]) -> FloatArray:
    """Palm positions (n, 3) at times ``t``: ``origin`` plus every sub-movement so far."""
    out = np.broadcast_to(origin, (t.shape[0], 3)).copy()
    for m in moves:
        u = np.clip((t - m.t0) / m.duration, 0.0, 1.0)
        s = min_jerk(u**m.warp)
        out += s[:, None] * m.delta
        if m.bow is not None:
            out += (4 * s * (1 - s))[:, None] * m.bow
        if m.lift:
            sl = s**0.6
            out[:, 1] += m.lift * 4 * sl * (1 - sl)
    return out


def eval_steps(t: FloatArray, start: FloatArray, steps: Sequence[Step]) -> FloatArray:
    """Scalar or vector signal: ``start`` plus minimum-jerk steps (t0, duration, change)."""
    base = np.atleast_1d(start).astype(np.float64)
    out = np.broadcast_to(base, (t.shape[0], base.shape[0])).copy()
    for t0, dur, change in steps:
        out += min_jerk((t - t0) / max(dur, 1e-3))[:, None] * np.atleast_1d(change)
    return out


def eval_rotation(t: FloatArray, q0: FloatArray, steps: Sequence[Step]) -> FloatArray:
    """Orientation (n, 4): from ``q0`` through minimum-jerk SLERPs (t0, duration, target)."""
    q = np.broadcast_to(q0, (t.shape[0], 4)).copy()
    for t0, dur, target in steps:
        q = slerp_quat(q, target, min_jerk((t - t0) / max(dur, 1e-3)))
    return q


def movement_time(
    p: Participant, rng: np.random.Generator, distance: float, width: float, a: float, b: float, scale: float
) -> float:
    """Fitts-like movement time to a target of ``width`` at ``distance``, with trial-to-trial spread."""
    mt = p.speed * scale * (a + b * np.log2(distance / max(width, 1e-3) + 1.0))
    return float(mt * lognormal(rng, p.mt_variability))


def bow(rng: np.random.Generator, delta: FloatArray, size: float, concentration: float) -> FloatArray:
    """A bow of ``size`` metres perpendicular to ``delta``, its direction around the path random
    with a preference for upward (von Mises, ``concentration``)."""
    d = unit(delta)
    up = UP - (UP @ d) * d
    e1 = unit(up) if np.linalg.norm(up) > 1e-6 else unit(np.cross(d, X_AXIS))
    e2 = np.cross(d, e1)
    theta = rng.vonmises(0.0, concentration)
    out: FloatArray = size * (np.cos(theta) * e1 + np.sin(theta) * e2)
    return out


def reach_moves(
    p: Participant,
    rng: np.random.Generator,
    t_move: float,
    start: FloatArray,
    goal: FloatArray,
    width: float,
    detour: FloatArray | None,
    switch: tuple[float, float] = (0.32, 0.58),
) -> tuple[list[Move], float, float, int]:
    """Sub-movements from ``start`` to ``goal``: (moves, end time, hesitation switch time, corrections).

    ``detour``: a hesitation (or a change of mind) first aims at this point (another object's grasp)
    and is redirected at a fraction ``switch`` of the first movement; the switch time is -1 without
    one. A person with ``homing_m`` ends with a slow corrective phase (``homing``).
    """
    moves, end, t_switch, corrections = _reach_moves(p, rng, t_move, start, goal, width, detour, switch)
    if p.homing_m > 0:
        moves, end = homing(p, rng, moves, 0.0)
    return moves, end, t_switch, corrections


def _reach_moves(
    p: Participant,
    rng: np.random.Generator,
    t_move: float,
    start: FloatArray,
    goal: FloatArray,
    width: float,
    detour: FloatArray | None,
    switch: tuple[float, float],
) -> tuple[list[Move], float, float, int]:
    warp = warp_for_peak(float(np.clip(p.peak_velocity_time + rng.normal(0, 0.03), 0.36, 0.52)))
    curv = p.curvature * lognormal(rng, 0.4)
    first_goal = goal if detour is None else detour
    delta0 = first_goal - start
    dist0 = float(np.linalg.norm(delta0))
    mt = movement_time(p, rng, dist0, width, REACH_A_S, REACH_B_S, 1.0)
    correct = rng.random() < p.correction_rate
    if detour is None:
        return _direct_reach(p, rng, t_move, start, goal, warp, curv, mt, correct)
    # Hesitation: head for the distractor, then a second plan is superimposed mid-flight
    # (the double-step paradigm; Flash & Henis 1991) that carries the hand on to the target.
    moves: list[Move] = []
    t1 = mt * rng.uniform(0.9, 1.0)
    moves.append(Move(t_move, t1, detour - start, bow(rng, delta0, curv * dist0, 2.0), warp=warp))
    t_switch = t_move + t1 * rng.uniform(*switch)
    mt2 = movement_time(p, rng, float(np.linalg.norm(goal - detour)), width, REACH_A_S, REACH_B_S, 1.0)
    dur2 = max(mt2 * rng.uniform(0.8, 1.0), 0.3)
    moves.append(Move(t_switch, dur2, goal - detour, warp=warp))
    end = max(t_move + t1, t_switch + dur2)
    corrections = 0
    if correct:
        error = bow(rng, goal - detour, rng.uniform(0.01, 0.03), 0.5)
        moves[-1] = Move(t_switch, dur2, goal - detour + error, warp=warp)
        dur_c = rng.uniform(0.2, 0.34) * np.sqrt(p.speed)
        t_c = end - rng.uniform(0.03, 0.08)
        moves.append(Move(t_c, dur_c, -error))
        end = max(end, t_c + dur_c)
        corrections += 1
    return moves, end, t_switch, corrections


def _direct_reach(
    p: Participant,
    rng: np.random.Generator,
    t_move: float,
    start: FloatArray,
    goal: FloatArray,
    warp: float,
    curv: float,
    mt: float,
    correct: bool,
) -> tuple[list[Move], float, float, int]:
    """A reach without hesitation: one primary sub-movement, and a correction if ``correct``."""
    delta0 = goal - start
    dist0 = float(np.linalg.norm(delta0))
    if correct:
        # Meyer et al. (1988): the primary sub-movement lands short/off by an error that grows
        # with its speed, and a secondary sub-movement corrects it.
        error = (
            -unit(delta0) * dist0 * rng.uniform(0.04, 0.10)
            + bow(rng, delta0, abs(rng.normal(0, 0.012)), 0.0)
            + UP * rng.uniform(0.0, 0.02)
        )
    else:
        error = rng.normal(0.0, 0.002, 3)
    aim = goal + error
    t1 = mt * rng.uniform(0.86, 0.94) if correct else mt
    moves = [Move(t_move, t1, aim - start, bow(rng, delta0, curv * dist0, 2.0), warp=warp)]
    end = t_move + t1
    if not correct:
        return moves, end, -1.0, 0
    t_c = t_move + t1 * rng.uniform(0.8, 0.95)
    dur_c = rng.uniform(0.2, 0.34) * np.sqrt(p.speed)
    moves.append(Move(t_c, dur_c, goal - aim, warp=1.0))
    return moves, max(end, t_c + dur_c), -1.0, 1


def transport_moves(
    p: Participant,
    rng: np.random.Generator,
    t_lift: float,
    start: FloatArray,
    goal: FloatArray,
    radius: float,
    lift: bool,
    detour: FloatArray | None = None,
) -> tuple[list[Move], float, int]:
    """Sub-movements carrying the hand from the grasp to the slot: (moves, end time, corrections).

    ``detour``: a change of mind first carries toward this point (another slot's goal) and is
    redirected at 30-70 % of the way; ``homing_m`` adds a slow, off-centre final phase (``homing``).
    """
    if detour is not None:
        moves, end, c = _redirected_transport(p, rng, t_lift, start, goal, radius, lift, detour)
    else:
        moves, end, c = _transport_moves(p, rng, t_lift, start, goal, radius, lift)
    if p.homing_m > 0:
        moves, end = homing(p, rng, moves, 0.25)
    return moves, end, c


def _redirected_transport(
    p: Participant,
    rng: np.random.Generator,
    t_lift: float,
    start: FloatArray,
    goal: FloatArray,
    radius: float,
    lift: bool,
    detour: FloatArray,
) -> tuple[list[Move], float, int]:
    """A carry that first heads for ``detour`` and is redirected to ``goal`` mid-flight (double step)."""
    delta = detour - start
    _, mt, warp, path_bow, height = _transport_profile(p, rng, delta, radius, lift)
    t_switch = t_lift + mt * rng.uniform(0.3, 0.7)
    mt2 = movement_time(
        p,
        rng,
        float(np.linalg.norm(goal - detour)),
        2 * radius,
        TRANSPORT_A_S,
        TRANSPORT_B_S,
        p.transport_speed,
    )
    dur2 = max(mt2 * rng.uniform(0.8, 1.0), 0.3)
    moves = [Move(t_lift, mt, delta, path_bow, height, warp), Move(t_switch, dur2, goal - detour, warp=warp)]
    return moves, max(t_lift + mt, t_switch + dur2), 0


def hover_moves(
    p: Participant,
    rng: np.random.Generator,
    t0: float,
    start: FloatArray,
    between: FloatArray,
    toward: FloatArray,
    goal: FloatArray,
    width: float,
    lift: float,
) -> tuple[list[Move], float, float]:
    """Hesitation between two near candidates: go to ``between`` them, hover there drifting toward the
    other one (``toward``, a unit vector) and back, then commit to ``goal``: (moves, end, commit time).
    ``lift``: how high the first movement lifts (a carry), 0 for a reach."""
    a, b, scale = (TRANSPORT_A_S, TRANSPORT_B_S, p.transport_speed) if lift else (REACH_A_S, REACH_B_S, 1.0)
    d1 = between - start
    dist1 = float(np.linalg.norm(d1))
    mt1 = movement_time(p, rng, dist1, 2 * width, a, b, scale)
    warp = warp_for_peak(float(np.clip(p.peak_velocity_time + rng.normal(0, 0.03), 0.36, 0.52)))
    moves = [Move(t0, mt1, d1, bow(rng, d1, p.curvature * dist1, 2.0), lift, warp)]
    t_hover = t0 + 0.92 * mt1
    hold = rng.uniform(0.35, 0.9) * np.sqrt(p.speed)
    sway = toward * rng.uniform(0.01, 0.03) + rng.normal(0.0, 0.004, 3)
    moves.append(Move(t_hover, 0.5 * hold, sway))
    moves.append(Move(t_hover + 0.45 * hold, 0.55 * hold, -2.0 * sway))
    t_commit = t_hover + 0.9 * hold
    here = between - sway
    mt2 = movement_time(p, rng, float(np.linalg.norm(goal - here)), width, a, b, scale)
    dur2 = max(mt2 * rng.uniform(0.8, 1.0), 0.3)
    moves.append(Move(t_commit, dur2, goal - here, warp=warp))
    return moves, t_commit + dur2, t_commit


def homing(
    p: Participant, rng: np.random.Generator, moves: list[Move], wander: float
) -> tuple[list[Move], float]:
    """Woodworth's (1899) second component: the last ``homing_m`` (10-20 cm for real people) of the
    movement is slow and corrective. The last large sub-movement stops that far short of its end, a
    little off its line, and two slow overlapping corrective sub-movements home in, the first missing
    by a few mm; ``wander`` scales how far off the goal the hand ends (0: on it, a grasp)."""
    k = max(range(len(moves)), key=lambda i: (float(np.linalg.norm(moves[i].delta)) > 0.05, i))
    m = moves[k]
    length = float(np.linalg.norm(m.delta))
    h = min(p.homing_m * lognormal(rng, 0.3), 0.6 * length)
    if h < 0.01:
        return moves, max(mv.t1 for mv in moves)
    u = unit(m.delta)
    off = bow(rng, m.delta, h * rng.uniform(0.1, 0.3), 0.0)
    short = -u * h + off
    t1 = m.duration * (1.0 - h / max(length, 1e-6))  # less ground, quicker
    moves = [*moves[:k], Move(m.t0, t1, m.delta + short, m.bow, m.lift, m.warp), *moves[k + 1 :]]
    dur = (0.2 + 1.5 * h) * np.sqrt(p.speed) * rng.uniform(0.85, 1.2)
    t_h = m.t0 + t1 * rng.uniform(0.8, 0.92)
    miss = rng.normal(0.0, 0.004, 3)
    moves.append(Move(t_h, dur, -short + miss, warp=1.0))
    dur2 = rng.uniform(0.15, 0.3) * np.sqrt(p.speed)
    t2 = t_h + dur * rng.uniform(0.6, 0.8)
    beside = wander * bow(rng, m.delta, h * rng.uniform(0.0, 0.3), 0.0)  # where it ends, off the goal
    moves.append(Move(t2, dur2, beside - miss))
    return moves, max(mv.t1 for mv in moves)


def _transport_profile(
    p: Participant, rng: np.random.Generator, delta: FloatArray, radius: float, lift: bool
) -> tuple[float, float, float, FloatArray, float]:
    """One carry's (distance, movement time, velocity-peak warp, path bow in any direction, lift
    height) over ``delta``; the draws in a fixed order (the synthetic people stay reproducible)."""
    dist = float(np.linalg.norm(delta))
    mt = movement_time(p, rng, dist, 2 * radius, TRANSPORT_A_S, TRANSPORT_B_S, p.transport_speed)
    warp = warp_for_peak(float(np.clip(p.peak_velocity_time + rng.normal(0, 0.04), 0.34, 0.55)))
    path_bow = bow(rng, delta, p.transport_curvature * lognormal(rng, 0.5) * dist, 0.0)
    height = p.lift_m * rng.uniform(0.6, 1.4) if lift else 0.0
    return dist, mt, warp, path_bow, height


def _transport_moves(
    p: Participant,
    rng: np.random.Generator,
    t_lift: float,
    start: FloatArray,
    goal: FloatArray,
    radius: float,
    lift: bool,
) -> tuple[list[Move], float, int]:
    delta = goal - start
    dist, mt, warp, path_bow, height = _transport_profile(p, rng, delta, radius, lift)
    if rng.random() < p.overshoot_rate:
        # Overshoot the slot, then come back (more common in the less constrained transport).
        miss = unit(delta) * rng.uniform(0.03, 0.09) + bow(rng, delta, abs(rng.normal(0, 0.02)), 0.0)
        t_c = t_lift + mt * rng.uniform(0.85, 0.97)
        dur_c = rng.uniform(0.25, 0.42) * np.sqrt(p.speed)
        moves = [Move(t_lift, mt, delta + miss, path_bow, height, warp), Move(t_c, dur_c, -miss)]
        return moves, max(t_lift + mt, t_c + dur_c), 1
    if rng.random() < p.correction_rate:
        short = -unit(delta) * dist * rng.uniform(0.05, 0.12) + bow(rng, delta, rng.uniform(0, 0.03), 0.0)
        t1 = mt * rng.uniform(0.85, 0.95)
        t_c = t_lift + t1 * rng.uniform(0.8, 0.95)
        dur_c = rng.uniform(0.22, 0.38) * np.sqrt(p.speed)
        moves = [Move(t_lift, t1, delta + short, path_bow, height, warp), Move(t_c, dur_c, -short)]
        return moves, max(t_lift + t1, t_c + dur_c), 1
    return [Move(t_lift, mt, delta + rng.normal(0, 0.003, 3), path_bow, height, warp)], t_lift + mt, 0
