"""Random scene generation (III-B.1) and the fixed user-study layout (IV-B) against their constraints.

Overlap is checked independently of the generator: footprints come from ``Cuboid.corners()`` and their
separation is the exact Euclidean distance between the two convex quadrilaterals.
"""

from __future__ import annotations

import itertools
from collections import Counter
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ahead.core.geometry import FloatArray, rotate
from ahead.core.scene import MAX_ENTITIES, Cuboid, Scene
from ahead.synth.scenes import DEFAULT_RANGES, STUDY_SLOT_RADIUS, SceneRanges, generate_scene, study_layout

R = DEFAULT_RANGES
TOL = 1e-9
seeds = st.integers(min_value=0, max_value=2**32 - 1)


# --- independent geometry ------------------------------------------------------------------------------


def footprint(box: Cuboid) -> FloatArray:
    """The box's footprint as 4 (x, z) vertices in counter-clockwise order around its centre."""
    corners = box.corners()
    bottom = corners[corners[:, 1] < box.position[1]][:, [0, 2]]
    assert bottom.shape == (4, 2)
    centre = bottom.mean(axis=0)
    order = np.argsort(np.arctan2(bottom[:, 1] - centre[1], bottom[:, 0] - centre[0]))
    out: FloatArray = bottom[order]
    return out


def _point_segment(p: FloatArray, a: FloatArray, b: FloatArray) -> float:
    ab = b - a
    u = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + u * ab)))


def _cross(o: FloatArray, a: FloatArray, b: FloatArray) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def _inside(p: FloatArray, poly: FloatArray) -> bool:
    return all(_cross(poly[k], poly[(k + 1) % 4], p) >= 0 for k in range(4))


def _segments_cross(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> bool:
    return _cross(a, b, c) * _cross(a, b, d) < 0 and _cross(c, d, a) * _cross(c, d, b) < 0


def polygon_distance(p: FloatArray, q: FloatArray) -> float:
    """Exact distance between two convex quadrilaterals (0 if they touch or overlap)."""
    if any(_inside(v, q) for v in p) or any(_inside(v, p) for v in q):
        return 0.0
    edges_p = [(p[k], p[(k + 1) % 4]) for k in range(4)]
    edges_q = [(q[k], q[(k + 1) % 4]) for k in range(4)]
    if any(_segments_cross(a, b, c, d) for (a, b), (c, d) in itertools.product(edges_p, edges_q)):
        return 0.0
    return min(
        *(_point_segment(v, a, b) for v in p for a, b in edges_q),
        *(_point_segment(v, a, b) for v in q for a, b in edges_p),
    )


def within(value: float, bounds: tuple[float, float]) -> bool:
    return bounds[0] - TOL <= value <= bounds[1] + TOL


def edge_of(centre: FloatArray, r: SceneRanges = R) -> str | None:
    """Which allowed edge (left, far, right) a slot centre lies on, or None."""
    x, _, z = centre
    (x0, x1), (z0, z1) = r.work_x, r.work_z
    if z <= z0:  # the near edge, corners included, is never allowed
        return None
    if abs(x - x0) <= TOL and z <= z1 + TOL:
        return "left"
    if abs(x - x1) <= TOL and z <= z1 + TOL:
        return "right"
    if abs(z - z1) <= TOL and x0 - TOL <= x <= x1 + TOL:
        return "far"
    return None


def signature(scene: Scene) -> tuple[tuple[str, ...], tuple[str, ...], bytes, bytes]:
    objects, slots = scene.object_descriptors.tobytes(), scene.slot_descriptors.tobytes()
    return scene.object_ids, scene.slot_ids, objects, slots


# --- constraint checks shared by generated scenes and the study layout ----------------------------------


def check_objects(scene: Scene, r: SceneRanges = R) -> None:
    assert scene.object_ids == tuple(f"obj_{i}" for i in range(len(scene.objects)))
    for box in scene.objects:
        x, y, z = box.position
        assert within(x, r.object_x) and within(z, r.object_z), box
        w, h, length = box.size
        assert within(w, r.object_width) and within(length, r.object_width) and within(h, r.object_height)
        # Resting on the table: centre at half height, bottom face at y = 0.
        assert y == pytest.approx(h / 2, abs=1e-12)
        assert box.corners()[:, 1].min() == pytest.approx(0.0, abs=1e-12)
        # Yaw only: a unit quaternion about y that keeps the box's up axis vertical.
        q = box.rotation
        assert abs(q[0]) <= 1e-12 and abs(q[2]) <= 1e-12
        assert np.linalg.norm(q) == pytest.approx(1.0)
        np.testing.assert_allclose(rotate(q, (0.0, 1.0, 0.0)), (0.0, 1.0, 0.0), atol=1e-12)
    prints = [footprint(b) for b in scene.objects]
    for (i, p), (j, q) in itertools.combinations(enumerate(prints), 2):
        assert polygon_distance(p, q) >= r.object_gap - TOL, (i, j, polygon_distance(p, q))


def check_slots(scene: Scene, r: SceneRanges = R) -> None:
    assert scene.slot_ids == tuple(f"slot_{i}" for i in range(len(scene.slots)))
    for slot in scene.slots:
        assert edge_of(slot.centre, r) is not None, slot
        assert within(slot.centre[1], r.slot_height), slot
        assert within(slot.radius, r.slot_radius), slot
    for a, b in itertools.combinations(scene.slots, 2):
        assert np.linalg.norm(a.centre - b.centre) >= a.radius + b.radius - TOL, (a, b)
    for slot in scene.slots:
        for obj in scene.objects:
            assert box_distance(slot.centre, obj) >= slot.radius - TOL, (slot, obj)


def box_distance(p: np.ndarray, obj: Any) -> float:
    """Distance from a point to a cuboid, with the box frame read off its corners."""
    c = obj.corners()
    origin = c[0]
    axes = [c[4] - c[0], c[2] - c[0], c[1] - c[0]]  # x, y, z edges (corner order: z fastest)
    local = [float(np.dot(p - origin, a) / np.dot(a, a)) for a in axes]  # 0..1 inside along each edge
    outside = sum((max(0.0, -u, u - 1.0) * np.linalg.norm(a)) ** 2 for u, a in zip(local, axes, strict=True))
    return float(np.sqrt(outside))


# --- generate_scene -------------------------------------------------------------------------------------


def test_default_ranges_are_the_papers() -> None:
    assert (R.n_objects, R.n_slots) == ((5, 10), (5, 10))
    assert (R.work_x, R.work_z) == ((-0.75, 0.75), (-0.375, 0.375))
    assert (R.object_x, R.object_z) == ((-0.40, 0.40), (-0.35, 0.30))
    assert (R.object_width, R.object_height, R.slot_radius) == ((0.040, 0.065), (0.05, 0.13), (0.10, 0.20))
    assert R.slot_perimeter == pytest.approx(3.0)


@settings(max_examples=300, deadline=None)
@given(seed=seeds)
def test_generated_scene_meets_every_constraint(seed: int) -> None:
    scene = generate_scene(np.random.default_rng(seed))
    assert R.n_objects[0] <= len(scene.objects) <= R.n_objects[1]
    assert R.n_slots[0] <= len(scene.slots) <= R.n_slots[1]
    check_objects(scene)
    check_slots(scene)


@settings(max_examples=100, deadline=None)
@given(seed=seeds, n_objects=st.integers(0, MAX_ENTITIES), n_slots=st.integers(0, MAX_ENTITIES))
def test_explicit_counts_are_honoured(seed: int, n_objects: int, n_slots: int) -> None:
    scene = generate_scene(np.random.default_rng(seed), n_objects=n_objects, n_slots=n_slots)
    assert (len(scene.objects), len(scene.slots)) == (n_objects, n_slots)
    check_objects(scene)
    check_slots(scene)


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_same_seed_same_scenes(seed: int) -> None:
    a, b = np.random.default_rng(seed), np.random.default_rng(seed)
    for _ in range(3):  # also mid-stream: the same generator state gives the same scene
        assert signature(generate_scene(a)) == signature(generate_scene(b))


@settings(max_examples=50, deadline=None)
@given(a=seeds, b=seeds)
def test_different_seeds_give_different_scenes(a: int, b: int) -> None:
    if a != b:
        assert signature(generate_scene(np.random.default_rng(a))) != signature(
            generate_scene(np.random.default_rng(b))
        )


def test_distributions_over_many_seeds() -> None:
    scenes = [generate_scene(np.random.default_rng(seed)) for seed in range(1200)]
    # Counts uniform over 5..10: expected 200 each (sd ~13).
    for counts in (Counter(len(s.objects) for s in scenes), Counter(len(s.slots) for s in scenes)):
        assert set(counts) == set(range(5, 11))
        assert all(140 <= c <= 260 for c in counts.values()), counts
    # Object centres spread over B_obj; sizes and yaws spread over their ranges.
    pos = np.array([b.position for s in scenes for b in s.objects])
    assert pos[:, 0].mean() == pytest.approx(0.0, abs=0.02)
    assert pos[:, 2].mean() == pytest.approx(-0.025, abs=0.02)
    assert pos[:, 0].min() < -0.38 and pos[:, 0].max() > 0.38
    assert pos[:, 2].min() < -0.33 and pos[:, 2].max() > 0.28
    size = np.array([b.size for s in scenes for b in s.objects])
    np.testing.assert_allclose(size.mean(axis=0), (0.0525, 0.09, 0.0525), atol=0.003)
    yaw = np.array([2 * np.arctan2(b.rotation[1], b.rotation[3]) for s in scenes for b in s.objects])
    assert np.histogram(np.mod(yaw, 2 * np.pi), bins=4, range=(0, 2 * np.pi))[0].min() > 0.2 * len(yaw)
    # Slots: radii near uniform in [0.10, 0.20] despite rejection, edges in proportion to their length
    # (left 0.75 m, far 1.5 m, right 0.75 m of 3 m), heights spread over the range.
    slots = [sl for s in scenes for sl in s.slots]
    radii = np.array([sl.radius for sl in slots])
    assert radii.mean() == pytest.approx(0.15, abs=0.005)
    assert radii.min() < 0.102 and radii.max() > 0.198
    edges = Counter(edge_of(sl.centre) for sl in slots)
    assert set(edges) == {"left", "far", "right"}
    for edge, share in (("left", 0.25), ("far", 0.5), ("right", 0.25)):
        assert edges[edge] / len(slots) == pytest.approx(share, abs=0.06), edges
    heights = np.array([sl.centre[1] for sl in slots])
    assert heights.min() < 0.06 and heights.max() > 0.34


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_custom_ranges_are_respected(seed: int) -> None:
    # Study-sized slots, a crowded table, wider gap.
    r = SceneRanges(n_objects=(10, 10), n_slots=(10, 10), slot_radius=(0.15, 0.15), object_gap=0.05)
    scene = generate_scene(np.random.default_rng(seed), r)
    assert (len(scene.objects), len(scene.slots)) == (10, 10)
    check_objects(scene, r)
    check_slots(scene, r)


def test_impossible_slots_raise() -> None:
    r = SceneRanges(slot_radius=(0.5, 0.5))
    with pytest.raises(ValueError, match="cannot place 10 non-overlapping slots"):
        generate_scene(np.random.default_rng(0), r, n_slots=10)


def test_impossible_objects_raise() -> None:
    r = SceneRanges(object_x=(0.0, 0.01), object_z=(0.0, 0.01))
    with pytest.raises(ValueError, match="cannot place 10 non-overlapping objects"):
        generate_scene(np.random.default_rng(0), r, n_objects=10)


@pytest.mark.parametrize("count", [-1, MAX_ENTITIES + 1])
def test_bad_counts_raise(count: int) -> None:
    with pytest.raises(ValueError, match="n_objects"):
        generate_scene(np.random.default_rng(0), n_objects=count)
    with pytest.raises(ValueError, match="n_slots"):
        generate_scene(np.random.default_rng(0), n_slots=count)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"n_objects": (6, 5)},
        {"n_slots": (5, 11)},
        {"object_width": (0.065, 0.040)},
        {"slot_radius": (0.0, 0.1)},
        {"work_z": (0.1, 0.1)},
        {"object_gap": -0.01},
        {"slot_height": (0.0, float("nan"))},
    ],
)
def test_bad_ranges_raise(kwargs: dict[str, object]) -> None:
    with pytest.raises(ValueError):
        SceneRanges(**kwargs)  # type: ignore[arg-type]


# --- study_layout ---------------------------------------------------------------------------------------


def test_study_layout() -> None:
    scene = study_layout()
    assert scene.object_ids == tuple(f"obj_{i}" for i in range(6))
    assert scene.slot_ids == tuple(f"slot_{i}" for i in range(6))
    assert all(s.radius == STUDY_SLOT_RADIUS == 0.15 for s in scene.slots)
    check_objects(scene)
    check_slots(scene)
    assert {edge_of(s.centre) for s in scene.slots} == {"left", "far", "right"}
    # No object starts inside a slot: the sphere clears every box (closest point in the box frame).
    for box, slot in itertools.product(scene.objects, scene.slots):
        local = rotate(box.rotation * np.array([-1, -1, -1, 1]), slot.centre - box.position)
        closest = np.clip(local, -box.size / 2, box.size / 2)
        assert np.linalg.norm(local - closest) > slot.radius, (box.id, slot.id)


def test_study_layout_is_fixed_and_not_a_generated_scene() -> None:
    study = signature(study_layout())
    assert signature(study_layout()) == study
    rngs = (np.random.default_rng(seed) for seed in range(20))
    assert all(signature(generate_scene(rng, n_objects=6, n_slots=6)) != study for rng in rngs)


def test_the_independent_checks_can_fail() -> None:
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert polygon_distance(square, square + np.array([3.0, 0.0])) == pytest.approx(2.0)
    corner_to_corner = polygon_distance(square, square + np.array([2.0, 2.0]))
    assert corner_to_corner == pytest.approx(np.sqrt(2.0))
    assert polygon_distance(square, square + np.array([0.5, 0.5])) == 0.0
    diamond = np.array([[0.5, -0.2], [1.2, 0.5], [0.5, 1.2], [-0.2, 0.5]])  # crosses, no vertex inside
    assert polygon_distance(square, diamond) == 0.0
    assert edge_of(np.array([-0.75, 0.2, -0.375])) is None  # a near corner
    assert edge_of(np.array([0.0, 0.2, -0.375])) is None  # the near edge
    assert edge_of(np.array([0.0, 0.2, 0.0])) is None  # the middle of the table
    assert edge_of(np.array([0.75, 0.2, 0.375])) == "right"
    tilted = Scene.cuboid("obj_0", (0.0, 0.05, 0.0), (0.05, 0.1, 0.05), (0.0, 0.0, 0.2588, 0.9659))
    with pytest.raises(AssertionError):
        check_objects(Scene(objects=(tilted,)))
    close = [Scene.cuboid(f"obj_{i}", (0.06 * i, 0.05, 0.0), (0.05, 0.1, 0.05)) for i in range(2)]
    with pytest.raises(AssertionError):  # 0.01 m apart, under the 0.03 m gap
        check_objects(Scene(objects=tuple(close)))
