"""Gaze and head motion: where the operator looks, and how the head (and trunk) carry the eyes there.

The head turns toward each target before the hand moves, by a noisy lead and rarely after it (Land &
Hayhoe 2001; Pelz et al. 2001), and moves on to the slot around the grasp (Johansson et al. 2001). It
takes only part of each gaze shift, less of vertical ones, the eyes doing the rest, with a movement
time that grows with the amplitude (Freedman & Sparks 1997). At the start signal the operator need
not be looking anywhere useful, and sometimes first glances at another object. The trunk leans toward
a hand that is beyond comfortable reach; the head sways and wanders a little. This module also holds
the body layout the head moves in: the eyes, the neck pivot and the right shoulder.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final

import numpy as np

from ahead.core.geometry import FloatArray, quat_from_axis_angle, quat_multiply, rotate
from ahead.core.scene import Scene
from ahead.synth._common import UP, X_AXIS, Z_AXIS, lognormal, sinusoids, wrap
from ahead.synth.participants import Participant
from ahead.synth.submovements import Step, eval_steps
from ahead.synth.tracking import head_position_noise, noisy_head_rotation

NEUTRAL_PITCH: Final = float(np.radians(32.0))  # a head looking at a table rests pitched down
_NECK_TO_EYES: Final = np.array([0.0, 0.09, 0.08])  # head frame: eyes above and in front of the pivot
_PIVOT_TO_SHOULDER: Final = np.array([0.17, -0.13, 0.02])  # the right shoulder, world, from the neck pivot

Fixation = tuple[float, FloatArray]  # (time the head starts turning, fixation point)


def head_rotation(yaw: FloatArray, pitch: FloatArray, roll: FloatArray) -> FloatArray:
    """Head orientation from heading (toward +x), pitch (> 0 looks down) and roll."""
    q = quat_multiply(quat_from_axis_angle(UP, yaw), quat_from_axis_angle(X_AXIS, pitch))
    out: FloatArray = quat_multiply(q, quat_from_axis_angle(Z_AXIS, roll))
    return out


def gaze_angles(eye: FloatArray, point: FloatArray) -> FloatArray:
    """(heading, pitch down) of the line of sight from ``eye`` to ``point``."""
    d = point - eye
    return np.array([np.arctan2(d[0], d[2]), np.arctan2(-d[1], np.hypot(d[0], d[2]))])


def body(p: Participant, rng: np.random.Generator) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(eyes at the neutral posture, neck pivot, right shoulder) for one trial."""
    eye = np.array(
        [rng.normal(0.0, 0.02), p.eye_height_m + rng.normal(0.0, 0.01), p.seat_z_m + rng.normal(0, 0.015)]
    )
    neutral = head_rotation(np.zeros(1), np.full(1, NEUTRAL_PITCH), np.zeros(1))[0]
    pivot = eye - rotate(neutral, _NECK_TO_EYES)
    return eye, pivot, pivot + _PIVOT_TO_SHOULDER


def initial_gaze(
    rng: np.random.Generator, scene: Scene, target: FloatArray, eye: FloatArray, last: FloatArray | None
) -> FloatArray:
    """Where the operator looks at the start signal: not necessarily anywhere useful. ``last``: where
    the previous trial or rest ended looking, if any."""
    r = rng.random()
    if last is not None and r < 0.3:
        return last + rng.normal(0.0, 0.03, 3)
    if r < 0.5 and scene.slots:
        return scene.slots[rng.integers(len(scene.slots))].centre + rng.normal(0.0, 0.03, 3)
    if r < 0.65:  # already on the cued target (it was highlighted before the start pinch)
        return target + rng.normal(0.0, 0.04, 3)
    if r < 0.75:  # the left hand that just pinched to start
        hand: FloatArray = np.array([-0.25, 0.12, eye[2] + 0.25]) + rng.normal(0.0, 0.04, 3)
        return hand
    ahead: FloatArray = np.array([0.0, 0.0, -0.02]) + rng.normal(0.0, [0.15, 0.02, 0.1])
    return ahead


def scan(rng: np.random.Generator, scene: Scene, exclude: str) -> FloatArray | None:
    """Another object to glance at first (visual search), or None if there is none."""
    others = [o for o in scene.objects if o.id != exclude]
    if not others:
        return None
    out: FloatArray = others[rng.integers(len(others))].position.copy()
    return out


def head_turn_time(p: Participant, rng: np.random.Generator, t_move: float) -> float:
    """When the head starts toward the target: ahead of the hand by a noisy lead, rarely after it."""
    lead = p.head_lead_s * lognormal(rng, 0.35) + rng.normal(0.0, 0.07)
    return max(t_move - lead, 0.12 + rng.uniform(0.0, 0.08))


def head_motion(
    p: Participant,
    rng: np.random.Generator,
    rel: FloatArray,
    gaze0: FloatArray,
    gaze: Sequence[Fixation],
    eye: FloatArray,
    pivot: FloatArray,
    shoulder: FloatArray,
    palm: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Head position and rotation (n, 3), (n, 4).

    The head takes ``head_gain`` of each gaze shift away from its neutral posture (the eyes take the
    rest), starting at the times in ``gaze``; its movement time grows with the amplitude. The trunk
    leans toward a hand that is beyond comfortable reach; the head sways and wanders a little.
    """
    n = rel.shape[0]
    neutral = np.array([np.radians(rng.normal(0.0, 3.0)), NEUTRAL_PITCH + np.radians(rng.normal(0, 3))])
    gain = float(np.clip(p.head_gain + rng.normal(0.0, 0.07), 0.1, 0.95))
    gains = np.array([gain, 0.8 * gain])  # the head takes less of vertical gaze shifts
    if p.head_aim > 0:  # and real people's head points (nearly) at the target: FACTS.md
        gains = gains + p.head_aim * (1.0 - gains)

    def head_angles(point: FloatArray) -> FloatArray:
        g = gaze_angles(eye, point)
        g[0] = neutral[0] + wrap(float(g[0] - neutral[0]))
        out: FloatArray = neutral + gains * (g - neutral) + np.radians(rng.normal(0.0, 1.5, 2))
        return out

    current = head_angles(gaze0)
    steps: list[Step] = []
    for t_shift, point in gaze:
        target = head_angles(point)
        amplitude = float(np.degrees(np.linalg.norm(target - current)))
        duration = (0.2 + 0.0055 * amplitude) * rng.uniform(0.85, 1.25)
        steps.append((t_shift, duration, target - current))
        current = target
    angles = eval_steps(rel, head_angles(gaze0), steps)
    angles += np.radians(1.0) * sinusoids(rng, rel, 2, 1.0, 0.1, 0.6)
    roll = np.radians(rng.normal(0.0, 2.0)) + np.radians(0.7) * sinusoids(rng, rel, 1, 1.0, 0.1, 0.5)[:, 0]
    q = noisy_head_rotation(rng, head_rotation(angles[:, 0], angles[:, 1], roll))
    sway = sinusoids(rng, rel, 3, 0.004, 0.08, 0.5)
    lean = _trunk_lean(p, palm, shoulder)
    position = pivot + lean + sway + rotate(q, _NECK_TO_EYES) + head_position_noise(rng, n)
    return position, q


def _trunk_lean(p: Participant, palm: FloatArray, shoulder: FloatArray) -> FloatArray:
    """Trunk lean (n, 3) toward the hand when it is beyond comfortable reach (arm length ~ hand size)."""
    n = palm.shape[0]
    d = palm - shoulder
    horizontal = np.hypot(d[:, 0], d[:, 2])
    excess = _softplus(horizontal - 0.52 * p.hand_scale, 0.03)
    direction = np.stack([d[:, 0], np.zeros(n), d[:, 2]], axis=-1) / np.maximum(horizontal, 1e-6)[:, None]
    out: FloatArray = p.lean_gain * excess[:, None] * (direction - 0.3 * UP)
    return out


def _softplus(x: FloatArray, width: float) -> FloatArray:
    out: FloatArray = width * np.logaddexp(0.0, x / width)
    return out
