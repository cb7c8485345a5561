"""Gaze and head motion: angle conventions, the body layout, head lead, and the head following fixations."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from ahead.core.geometry import FORWARD, rotate
from ahead.synth.gaze import NEUTRAL_PITCH, body, gaze_angles, head_motion, head_rotation, head_turn_time
from ahead.synth.participants import participant


def test_head_rotation_and_gaze_angles_agree() -> None:
    yaw, pitch = np.array([-0.7, 0.0, 0.4]), np.array([0.1, 0.5, -0.2])
    q = head_rotation(yaw, pitch, np.zeros(3))
    eye = np.array([0.0, 0.45, -0.65])
    for i in range(3):
        np.testing.assert_allclose(
            gaze_angles(eye, eye + rotate(q[i], FORWARD)), [yaw[i], pitch[i]], atol=1e-12
        )


def test_body_layout() -> None:
    p = participant("p1")
    eye, pivot, shoulder = body(p, np.random.default_rng(0))
    neutral = head_rotation(np.zeros(1), np.full(1, NEUTRAL_PITCH), np.zeros(1))[0]
    np.testing.assert_allclose(pivot + rotate(neutral, [0.0, 0.09, 0.08]), eye, atol=1e-12)
    assert eye[1] == pytest.approx(p.eye_height_m, abs=0.05)
    assert shoulder[0] > pivot[0] and shoulder[1] < pivot[1]  # the right shoulder, below the neck


def test_the_head_usually_leads_the_hand() -> None:
    p = participant("p3")
    rng = np.random.default_rng(1)
    t_move = 0.6
    turns = np.array([head_turn_time(p, rng, t_move) for _ in range(500)])
    assert turns.min() >= 0.12
    assert np.mean(turns < t_move) > 0.8


def test_the_head_turns_partway_toward_a_fixation() -> None:
    p = replace(participant("p2"), lean_gain=0.0)
    rng = np.random.default_rng(2)
    eye, pivot, shoulder = body(p, rng)
    rel = np.arange(0.0, 3.0, 1 / 60)
    palm = np.broadcast_to([0.1, 0.2, -0.4], (rel.shape[0], 3))
    gaze0 = np.array([0.0, 0.0, 0.0])
    target = np.array([0.45, 0.05, 0.1])  # far to the right
    position, q = head_motion(p, rng, rel, gaze0, [(0.5, target)], eye, pivot, shoulder, palm)
    assert position.shape == (rel.shape[0], 3) and q.shape == (rel.shape[0], 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    heading = np.arctan2(*rotate(q, FORWARD)[:, [0, 2]].T)
    wanted = gaze_angles(eye, target)[0] - gaze_angles(eye, gaze0)[0]
    turned = heading[-30:].mean() - heading[:20].mean()
    assert 0.3 * wanted < turned < wanted  # the head takes part of the shift, the eyes the rest
    assert np.abs(position - position.mean(axis=0)).max() < 0.1
