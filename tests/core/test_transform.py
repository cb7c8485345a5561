"""Head-centric features: known values, rigid invariance, points vs directions, mirroring, padding."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ahead.core.geometry import (
    FORWARD,
    FloatArray,
    quat_from_axis_angle,
    quat_multiply,
    quat_normalize,
    quat_to_matrix,
    rotate,
)
from ahead.core.hand import JOINTS21, PALM, PALM21
from ahead.core.resampler import Resampler, Sample, Window
from ahead.core.scene import MAX_ENTITIES, Cuboid, Scene, Sphere
from ahead.core.transform import Features, HeadCentric, head_anchor

T = 30


def make_window(rng: np.random.Generator, frames: int = T) -> Window:
    times = 3.0 + np.arange(frames) / 60
    head_rot = np.array([quat_from_axis_angle(rng.normal(size=3), 0.3 + 0.01 * k) for k in range(frames)])
    return Window(
        times=times,
        joints=rng.normal(size=(frames, 26, 3)) + np.array([0.2, 1.2, 0.4]),
        head_position=rng.normal(size=(frames, 3)) * 0.05 + np.array([0.0, 1.6, 0.0]),
        head_rotation=head_rot,
        head_forward=rotate(head_rot, FORWARD),
    )


def make_scene(rng: np.random.Generator, n: int = 4, m: int = 3) -> Scene:
    objects = tuple(
        Scene.cuboid(
            f"o{i}", rng.normal(size=3), rng.uniform(0.05, 0.3, 3), quat_normalize(rng.normal(size=4))
        )
        for i in range(n)
    )
    slots = tuple(Scene.sphere(f"s{i}", rng.normal(size=3), float(rng.uniform(0.05, 0.2))) for i in range(m))
    return Scene(objects=objects, slots=slots)


def transform_world(window: Window, scene: Scene, q: FloatArray, t: FloatArray) -> tuple[Window, Scene]:
    """Apply the rigid motion x -> R x + t to head, hand and scene together."""
    r = quat_to_matrix(q)
    w = Window(
        times=window.times,
        joints=window.joints @ r.T + t,
        head_position=window.head_position @ r.T + t,
        head_rotation=quat_multiply(q, window.head_rotation),
        head_forward=window.head_forward @ r.T,
    )
    s = Scene(
        objects=tuple(
            Cuboid(o.id, r @ o.position + t, quat_multiply(q, o.rotation), o.size) for o in scene.objects
        ),
        slots=tuple(Sphere(s.id, r @ s.centre + t, s.radius) for s in scene.slots),
    )
    return w, s


def assert_features_close(a: Features, b: Features, atol: float = 1e-5) -> None:
    assert a.t == b.t
    for name in ("hand", "head", "objects", "slots"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=atol, err_msg=name)
    np.testing.assert_array_equal(a.object_mask, b.object_mask)
    np.testing.assert_array_equal(a.slot_mask, b.slot_mask)


def test_shapes_dtypes_masks_and_padding() -> None:
    rng = np.random.default_rng(0)
    f = HeadCentric()(make_window(rng), make_scene(rng, n=4, m=3))
    assert f.hand.shape == (T, 21, 3) and f.hand.dtype == np.float32
    assert f.head.shape == (T, 6) and f.head.dtype == np.float32
    assert f.objects.shape == (MAX_ENTITIES, 27) and f.objects.dtype == np.float32
    assert f.slots.shape == (MAX_ENTITIES, 4) and f.slots.dtype == np.float32
    assert f.object_mask.dtype == np.bool_ and f.slot_mask.dtype == np.bool_
    np.testing.assert_array_equal(f.object_mask, [True] * 4 + [False] * 6)
    np.testing.assert_array_equal(f.slot_mask, [True] * 3 + [False] * 7)
    assert np.all(f.objects[4:] == 0) and np.all(f.objects[:4] != 0)
    assert np.all(f.slots[3:] == 0) and np.all(f.slots[:3, 3] > 0)
    assert f.t == 3.0 + (T - 1) / 60


def test_empty_and_full_scenes() -> None:
    rng = np.random.default_rng(1)
    window = make_window(rng)
    f = HeadCentric()(window, Scene())
    assert not f.object_mask.any() and not f.slot_mask.any()
    assert np.all(f.objects == 0) and np.all(f.slots == 0)
    full = HeadCentric()(window, make_scene(rng, n=MAX_ENTITIES, m=MAX_ENTITIES))
    assert full.object_mask.all() and full.slot_mask.all()


def test_known_values_point_versus_direction() -> None:
    """Head at (1, 2, 3) yawed +90 deg about y: R maps head +z to world +x."""
    q = quat_from_axis_angle([0, 1, 0], np.pi / 2)
    window = Window(
        times=np.arange(T) / 60,
        joints=np.broadcast_to([2.0, 2.0, 3.0], (T, 26, 3)).copy(),  # 1 m along world +x from the head
        head_position=np.broadcast_to([1.0, 2.0, 3.0], (T, 3)).copy(),
        head_rotation=np.broadcast_to(q, (T, 4)).copy(),
        head_forward=np.broadcast_to(rotate(q, FORWARD), (T, 3)).copy(),
    )
    scene = Scene(slots=(Scene.sphere("s", [1.0, 2.0, 5.0], 0.25),))
    f = HeadCentric()(window, scene)
    np.testing.assert_allclose(f.hand[:, :, :], np.broadcast_to([0, 0, 1], (T, 21, 3)), atol=1e-6)
    np.testing.assert_allclose(f.head[:, :3], 0.0, atol=1e-6)  # the anchor head is the origin
    # A direction: rotated only. The world forward (1, 0, 0) is head +z; translating it would give junk.
    np.testing.assert_allclose(f.head[:, 3:], np.broadcast_to([0, 0, 1], (T, 3)), atol=1e-6)
    # World +z of 2 m is head -x (x right of a head that faces world +x is world -z).
    np.testing.assert_allclose(f.slots[0], [-2.0, 0.0, 0.0, 0.25], atol=1e-6)


def test_anchor_is_the_first_head_pose_and_later_poses_are_relative_to_it() -> None:
    rng = np.random.default_rng(2)
    window = make_window(rng)
    r, t = head_anchor(window)
    np.testing.assert_allclose(r, quat_to_matrix(window.head_rotation[0]), atol=1e-15)
    np.testing.assert_allclose(t, window.head_position[0], atol=1e-15)
    # A quaternion that is not quite unit (or of either sign) gives the same anchor rotation.
    scaled = Window(
        window.times, window.joints, window.head_position, -1.01 * window.head_rotation, window.head_forward
    )
    np.testing.assert_allclose(head_anchor(scaled)[0], r, atol=1e-15)
    f = HeadCentric()(window, make_scene(rng))
    np.testing.assert_allclose(f.head[0, :3], 0.0, atol=1e-6)
    np.testing.assert_allclose(f.head[0, 3:], [0.0, 0.0, 1.0], atol=1e-6)
    expected = (window.head_position - t) @ r  # R^T (x - t) row-wise
    np.testing.assert_allclose(f.head[:, :3], expected, atol=1e-6)
    np.testing.assert_allclose(f.head[:, 3:], window.head_forward @ r, atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(f.head[:, 3:], axis=-1), 1.0, atol=1e-6)
    assert np.abs(f.head[1:, 3:] - [0.0, 0.0, 1.0]).max() > 0.01  # the head does turn later


def test_hand_is_the_21_joint_subset_in_model_order_and_palm_is_the_newest_palm() -> None:
    rng = np.random.default_rng(3)
    window = make_window(rng)
    r, t = head_anchor(window)
    f = HeadCentric()(window, Scene())
    np.testing.assert_allclose(f.hand, (window.joints[:, list(JOINTS21)] - t) @ r, atol=1e-5)
    np.testing.assert_allclose(f.palm, (window.joints[-1, PALM] - t) @ r, atol=1e-5)
    assert f.palm.shape == (3,)
    np.testing.assert_array_equal(f.palm, f.hand[-1, PALM21])


def test_objects_are_centroid_and_corners_as_points_and_radius_is_unchanged() -> None:
    rng = np.random.default_rng(4)
    window = make_window(rng)
    scene = make_scene(rng, n=3, m=2)
    r, t = head_anchor(window)
    f = HeadCentric()(window, scene)
    for i, o in enumerate(scene.objects):
        pts = np.vstack([o.position, o.corners()])
        np.testing.assert_allclose(f.objects[i].reshape(9, 3), (pts - t) @ r, atol=1e-5)
        # Rigid: edge lengths of the box survive the transform.
        c = f.objects[i].reshape(9, 3)[1:]
        np.testing.assert_allclose(np.linalg.norm(c[0] - c[7]), np.linalg.norm(o.size), atol=1e-5)
    for j, s in enumerate(scene.slots):
        np.testing.assert_allclose(f.slots[j, :3], (s.centre - t) @ r, atol=1e-5)
        assert f.slots[j, 3] == np.float32(s.radius)


def test_invariant_to_one_rigid_motion_of_head_hand_and_scene() -> None:
    rng = np.random.default_rng(5)
    window, scene = make_window(rng), make_scene(rng)
    base = HeadCentric()(window, scene)
    for _ in range(10):
        q = quat_normalize(rng.normal(size=4))
        t = rng.uniform(-5, 5, 3)
        moved = HeadCentric()(*transform_world(window, scene, q, t))
        assert_features_close(moved, base)
    # And the test can fail: moving the scene alone changes the features.
    _, s2 = transform_world(window, scene, quat_from_axis_angle([0, 1, 0], 0.5), np.array([1.0, 0, 0]))
    other = HeadCentric()(window, s2)
    assert np.abs(other.objects - base.objects).max() > 0.1


@settings(max_examples=50, deadline=None)
@given(
    q=st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda x: float(np.linalg.norm(x)) > 0.1),
    t=st.lists(st.floats(-10, 10), min_size=3, max_size=3),
    seed=st.integers(0, 2**16),
    mirror=st.booleans(),
)
def test_property_rigid_invariance(q: list[float], t: list[float], seed: int, mirror: bool) -> None:
    rng = np.random.default_rng(seed)
    window, scene = make_window(rng), make_scene(rng, n=int(rng.integers(0, 11)), m=int(rng.integers(0, 11)))
    hc = HeadCentric(mirror=mirror)
    base = hc(window, scene)
    moved = hc(*transform_world(window, scene, quat_normalize(q), np.array(t)))
    assert_features_close(moved, base)


def test_mirror_negates_head_centric_x_of_points_and_directions_only() -> None:
    rng = np.random.default_rng(6)
    window, scene = make_window(rng), make_scene(rng)
    plain = HeadCentric()(window, scene)
    mirrored = HeadCentric(mirror=True)(window, scene)
    np.testing.assert_allclose(mirrored.hand, plain.hand * [-1, 1, 1], atol=1e-6)
    np.testing.assert_allclose(mirrored.head, plain.head * [-1, 1, 1, -1, 1, 1], atol=1e-6)
    np.testing.assert_allclose(mirrored.objects, plain.objects * np.tile([-1, 1, 1], 9), atol=1e-6)
    np.testing.assert_allclose(mirrored.slots, plain.slots * [-1, 1, 1, 1], atol=1e-6)  # radius kept


def mirror_world(window: Window, scene: Scene) -> tuple[Window, Scene]:
    """The same world seen in a mirror x -> -x: points and directions negate x, and a rotation R
    becomes M R M, which for (x, y, z, w) quaternions is (x, -y, -z, w)."""
    m = np.array([-1.0, 1.0, 1.0])
    mq = np.array([1.0, -1.0, -1.0, 1.0])
    w = Window(
        times=window.times,
        joints=window.joints * m,
        head_position=window.head_position * m,
        head_rotation=window.head_rotation * mq,
        head_forward=window.head_forward * m,
    )
    s = Scene(
        objects=tuple(Cuboid(o.id, o.position * m, o.rotation * mq, o.size) for o in scene.objects),
        slots=tuple(Sphere(s.id, s.centre * m, s.radius) for s in scene.slots),
    )
    return w, s


def test_mirrored_window_of_a_mirrored_world_equals_the_original() -> None:
    rng = np.random.default_rng(7)
    window, scene = make_window(rng), make_scene(rng, n=5, m=4)
    original = HeadCentric()(window, scene)
    mw, ms = mirror_world(window, scene)
    # Sanity: the mirrored world is what a mirror shows (corners of the box are mirrored as a set).
    for o, om in zip(scene.objects, ms.objects, strict=True):
        a = np.sort((o.corners() * [-1, 1, 1]).round(9), axis=0)
        np.testing.assert_allclose(np.sort(om.corners().round(9), axis=0), a, atol=1e-9)
    back = HeadCentric(mirror=True)(mw, ms)
    np.testing.assert_allclose(back.hand, original.hand, atol=1e-5)
    np.testing.assert_allclose(back.head, original.head, atol=1e-5)
    np.testing.assert_allclose(back.slots, original.slots, atol=1e-5)
    # A mirrored box lists the same corners with its local x sign swapped: corner k <-> k ^ 4
    # (scene orders corners by (sx, sy, sz) signs with sx slowest).
    perm = [k ^ 4 for k in range(8)]
    for i in range(5):
        got = back.objects[i].reshape(9, 3)
        want = original.objects[i].reshape(9, 3)
        np.testing.assert_allclose(got[0], want[0], atol=1e-5)
        np.testing.assert_allclose(got[1:][perm], want[1:], atol=1e-5)
    # Without the mirror flag the mirrored world reads differently (a left hand is not a right hand).
    plain = HeadCentric()(mw, ms)
    assert np.abs(plain.hand - original.hand).max() > 0.1


def test_scene_changes_are_picked_up() -> None:
    rng = np.random.default_rng(8)
    window = make_window(rng)
    hc = HeadCentric()
    a = hc(window, make_scene(rng, n=2, m=1))
    b = hc(window, make_scene(rng, n=5, m=6))
    assert a.object_mask.sum() == 2 and b.object_mask.sum() == 5
    assert b.slot_mask.sum() == 6
    assert np.abs(a.objects[:2] - b.objects[:2]).max() > 0.01


def test_features_from_a_resampled_stream() -> None:
    """End to end: a still hand and a still, turned head give a constant head-centric hand."""
    r = Resampler()
    q = quat_from_axis_angle([0, 1, 0], 0.4)
    joints = np.random.default_rng(9).normal(size=(26, 3))
    w = None
    for k in range(40):
        res = r.push(Sample(k / 60, joints, True, np.array([0.0, 1.6, 0.0]), q))
        if isinstance(res, Window):
            w = res
    assert w is not None
    f = HeadCentric()(w, Scene())
    np.testing.assert_allclose(f.hand[0], f.hand[-1], atol=1e-6)
    expected = (joints[PALM] - [0.0, 1.6, 0.0]) @ quat_to_matrix(q)
    np.testing.assert_allclose(f.palm, expected, atol=1e-5)


def test_masks_are_read_only() -> None:
    rng = np.random.default_rng(10)
    f = HeadCentric()(make_window(rng), make_scene(rng))
    with pytest.raises(ValueError):
        f.object_mask[0] = False
