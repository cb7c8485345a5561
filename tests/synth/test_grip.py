"""Hand shaping: hand orientation conventions, the grasp pose, grip opening and closure, table clearance."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ahead.core.geometry import quat_from_axis_angle, rotate
from ahead.core.scene import Scene
from ahead.scene_io import load_scene
from ahead.synth.grip import (
    INDEX_TIP,
    RIGID_APERTURE,
    RIGID_CURL,
    TABLE_CLEARANCE_M,
    clear_table,
    grasp_pose,
    grip_steps,
    hand_rotation,
    reach_grip,
    rigid_shape,
)
from ahead.synth.hand_model import aperture_range, hand_joints
from ahead.synth.participants import PARTICIPANTS, participant
from ahead.synth.submovements import eval_steps

ROOT = Path(__file__).resolve().parents[2]
X, Y, Z = np.eye(3)


@pytest.fixture(scope="module")
def scene() -> Scene:
    return load_scene(ROOT / "configs" / "scenes" / "tabletop.yaml")


def test_hand_rotation_conventions() -> None:
    np.testing.assert_allclose(hand_rotation(0.0, 0.0, 0.0), [0, 0, 0, 1.0])
    np.testing.assert_allclose(rotate(hand_rotation(np.pi / 2, 0.0, 0.0), Z), X, atol=1e-12)  # yaw: +z to +x
    assert rotate(hand_rotation(0.0, 0.3, 0.0), Z)[1] < 0  # pitch > 0: fingers point down
    assert rotate(hand_rotation(0.0, 0.0, 0.3), -X)[1] > 0  # supination > 0: the thumb (-x) comes up
    yaw, pitch = np.linspace(-1, 1, 5), np.linspace(0, 0.5, 5)
    batched = hand_rotation(yaw, pitch, 0.1)
    for i in range(5):
        np.testing.assert_array_equal(batched[i], hand_rotation(yaw[i], pitch[i], 0.1))


def test_grasp_pose_spans_the_object_above_the_table(scene: Scene) -> None:
    rng = np.random.default_rng(0)
    shoulder = np.array([0.17, 0.35, -0.6])
    for pid in PARTICIPANTS:
        p = participant(pid)
        lo, hi = aperture_range(p.hand_scale)
        for obj in scene.objects:
            g = grasp_pose(p, rng, obj, shoulder)
            assert lo <= g.aperture <= hi
            assert g.aperture == pytest.approx(min(g.width, hi), rel=0.1, abs=0.004)
            joints = hand_joints(g.palm, g.rotation, g.aperture, p.hand_scale, g.curl)
            assert joints[:, 1].min() >= TABLE_CLEARANCE_M - 1e-9
            assert joints[INDEX_TIP, 1] < obj.position[1] + 0.5 * obj.size[1]  # fingertips down its faces
            assert 0.04 < np.linalg.norm(g.palm - obj.position) < 0.16


def test_the_grip_opens_past_the_object_and_closes_on_it(scene: Scene) -> None:
    p = participant("p2")
    rng = np.random.default_rng(1)
    g = grasp_pose(p, rng, scene.objects[0], np.array([0.17, 0.35, -0.6]))
    shape = reach_grip(p, rng, g)
    assert shape.max_aperture >= g.aperture and shape.reach_curl <= shape.rest_curl
    t_move, span = 0.4, 0.9
    t_contact = t_move + span
    ap_steps, curl_steps = grip_steps(p, rng, g, shape, t_move, span, t_contact, dwell=False)
    t = np.linspace(0.0, 3.0, 3001)
    ap = eval_steps(t, np.array([shape.rest_aperture]), ap_steps)[:, 0]
    curl = eval_steps(t, np.array([shape.rest_curl]), curl_steps)[:, 0]
    assert ap[0] == shape.rest_aperture
    assert ap.max() == pytest.approx(shape.max_aperture, abs=1e-3)
    t_peak = t[int(np.argmax(ap))]
    assert t_move + 0.5 * span - 0.01 <= t_peak <= t_move + 0.85 * span + 0.01  # peak at 50-85% of it
    assert np.interp(t_contact, t, ap) == pytest.approx(g.aperture, abs=1e-6)
    assert 0.9 * g.aperture <= ap[-1] <= 0.97 * g.aperture  # the fingers press in a little
    assert curl[-1] == pytest.approx(g.curl)


def test_rigid_shape_is_constant_and_in_range() -> None:
    for scale in (0.8, 1.0, 1.2):
        ap, curl = rigid_shape(scale, 7)
        lo, hi = aperture_range(scale)
        assert np.all(ap == np.clip(RIGID_APERTURE * scale, lo, hi)) and np.all(curl == RIGID_CURL)


def test_clear_table_lifts_only_what_goes_through_the_table() -> None:
    n, rate = 200, 60.0
    t = np.arange(n) / rate
    palm = np.stack([np.zeros(n), 0.12 - 0.1 * np.exp(-(((t - 1.6) / 0.3) ** 2)), 0.1 * t], axis=-1)
    rot = np.broadcast_to(quat_from_axis_angle(X, 0.6), (n, 4))
    ap, curl = np.full(n, 0.08), np.full(n, 0.3)
    lifted = clear_table(palm, rot, ap, curl, 1.0, rate)
    low = hand_joints(palm, rot, ap, 1.0, curl)[:, :, 1].min(axis=1)
    assert low.min() < 0  # the path did go through the table
    after = hand_joints(lifted, rot, ap, 1.0, curl)[:, :, 1].min(axis=1)
    assert after.min() >= TABLE_CLEARANCE_M - 1e-12
    np.testing.assert_array_equal(lifted[:, [0, 2]], palm[:, [0, 2]])  # only lifted
    far = np.abs(t - 1.6) > 1.2
    np.testing.assert_array_equal(lifted[far], palm[far])  # and only locally
    high = palm + np.array([0.0, 0.2, 0.0])
    assert clear_table(high, rot, ap, curl, 1.0, rate) is high
