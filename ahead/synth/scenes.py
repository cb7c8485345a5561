"""Random tabletop scenes for the intent dataset (III-B.1) and the fixed user-study layout (IV-B).

Frame: the headset world (Unity, left-handed: x right, y up, z forward, metres). The table top is
y = 0 and the operator sits at the near edge z = z_min facing +z. Objects are cuboids resting on the
table with a random yaw; slots are spheres whose centres lie on the left, far and right edges of the
workspace (never the near edge, so that slots do not occlude the objects from the operator's view).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray, quat_from_axis_angle, quat_to_matrix
from ahead.core.scene import MAX_ENTITIES, Cuboid, Scene, Sphere

# Rejection-sampling budget. Object centres are drawn in batches; the first candidate that clears all
# objects placed so far is taken, which is rejection sampling, so each centre is uniform over the part
# of B_obj still free. A slot gets one batch of candidate positions; if none fits, the scene's slots
# restart (first with the same radii, so that the radii stay close to uniform, then with new ones).
_OBJECT_BATCH: Final = 64
_OBJECT_BATCHES: Final = 8  # 512 candidate centres per object before the objects restart
_OBJECT_RESTARTS: Final = 50
_SLOT_CANDIDATES: Final = 200
_SLOT_RESTARTS_PER_RADII: Final = 8
_SLOT_RESTARTS: Final = 400
_FIRST_LOOK: Final = 8  # candidates tested before the rest of a batch

Range = tuple[float, float]
Mask = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class SceneRanges:
    """Sampling ranges for :func:`generate_scene`; the defaults are the paper's (III-B.1).

    All intervals are closed ``(low, high)`` pairs in metres, counts are inclusive. The paper gives no
    numbers for the slot heights and the object clearance; the defaults here are this module's choice.
    """

    n_objects: tuple[int, int] = (5, 10)  # N uniform in 5..10
    n_slots: tuple[int, int] = (5, 10)  # M uniform in 5..10
    work_x: Range = (-0.75, 0.75)  # B_work: slot centres lie on its left, far and right edges
    work_z: Range = (-0.375, 0.375)
    object_x: Range = (-0.40, 0.40)  # B_obj: object centres
    object_z: Range = (-0.35, 0.30)
    object_width: Range = (0.040, 0.065)  # width and length (x and z extents), each drawn independently
    object_height: Range = (0.05, 0.13)  # y extent; the box rests on the table, centre y = height / 2
    slot_radius: Range = (0.10, 0.20)  # data collection; the user study fixes 0.15
    # Slot-centre height above the table ("varying heights +y"): from just above the table (a 0.10 m
    # slot at 0.05 still reaches above the tallest object, 0.13 m) to 0.35 m, below a seated
    # operator's eyes (~0.45 m) and within reach; this range also leaves room for 10 slots of up to
    # 0.20 m along the 3 m of usable edge (10 x 0.40 m of diameter do not fit at one height).
    slot_height: Range = (0.05, 0.35)
    # Minimum gap between object footprints: about a finger's width (~2 cm) plus tracking slack, so a
    # hand or gripper finger fits between neighbours.
    object_gap: float = 0.03

    def __post_init__(self) -> None:
        for name in ("n_objects", "n_slots"):
            lo, hi = getattr(self, name)
            if not 0 <= lo <= hi <= MAX_ENTITIES:
                raise ValueError(f"{name} must satisfy 0 <= low <= high <= {MAX_ENTITIES}, got {(lo, hi)}")
        for name in (
            "work_x",
            "work_z",
            "object_x",
            "object_z",
            "object_width",
            "object_height",
            "slot_radius",
            "slot_height",
        ):
            lo, hi = getattr(self, name)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise ValueError(f"{name} must be a finite (low, high) with low <= high, got {(lo, hi)}")
        for name in ("object_width", "object_height", "slot_radius"):
            if getattr(self, name)[0] <= 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        if self.work_x[0] == self.work_x[1] or self.work_z[0] == self.work_z[1]:
            raise ValueError(f"the workspace must have an area, got x {self.work_x}, z {self.work_z}")
        if not (math.isfinite(self.object_gap) and self.object_gap >= 0):
            raise ValueError(f"object_gap must be >= 0, got {self.object_gap}")

    @property
    def slot_perimeter(self) -> float:
        """Length of the U-shaped slot edge: left + far + right (3.0 m for the paper's workspace)."""
        return 2 * (self.work_z[1] - self.work_z[0]) + (self.work_x[1] - self.work_x[0])


DEFAULT_RANGES: Final = SceneRanges()


def generate_scene(
    rng: np.random.Generator,
    ranges: SceneRanges = DEFAULT_RANGES,
    *,
    n_objects: int | None = None,
    n_slots: int | None = None,
) -> Scene:
    """A random scene per III-B.1: N cuboids in B_obj and M slots on the left/far/right edges.

    ``n_objects``/``n_slots`` override the drawn counts (0..MAX_ENTITIES). Objects: width and length
    uniform in ``object_width``, height in ``object_height``, yaw uniform in [-pi, pi) about +y, centre
    uniform in B_obj, resting on the table; footprints keep ``object_gap`` apart by a separating-axis
    test on the exact rotated rectangles, which guarantees a Euclidean gap of at least ``object_gap``
    (it rejects a few diagonal corner-to-corner placements that would just clear it). Slots: centre
    uniform along the U-shaped edge, height uniform in ``slot_height``, radius uniform in
    ``slot_radius``; no two overlap in 3-D (centre distance >= r_i + r_j), and no slot sphere touches an
    object's box (B_obj is tighter "to prevent object-slot collisions", but a large, low slot on the far
    edge still reaches back over it, so this is checked). Ids are ``obj_i`` and
    ``slot_i`` in generation order. The same generator state gives the same scene.

    Raises ValueError if a count is out of range or the slots or objects cannot be placed after many
    restarts (e.g. ten 0.5 m slots).
    """
    n_obj = _count(rng, ranges.n_objects, n_objects, "n_objects")
    n_slot = _count(rng, ranges.n_slots, n_slots, "n_slots")
    objects = _sample_objects(rng, ranges, n_obj)
    return Scene(objects=objects, slots=_sample_slots(rng, ranges, n_slot, objects))


def _count(rng: np.random.Generator, bounds: tuple[int, int], given: int | None, name: str) -> int:
    if given is None:
        return int(rng.integers(bounds[0], bounds[1], endpoint=True))
    if not 0 <= given <= MAX_ENTITIES:
        raise ValueError(f"{name} must be in 0..{MAX_ENTITIES}, got {given}")
    return given


def _yaw_quat(yaw: FloatArray) -> FloatArray:
    """(x, y, z, w) quaternions of rotations by ``yaw`` about +y, shape (n, 4)."""
    zero = np.zeros_like(yaw)
    return np.stack([zero, np.sin(0.5 * yaw), zero, np.cos(0.5 * yaw)], axis=-1)


def _sample_objects(rng: np.random.Generator, r: SceneRanges, n: int) -> tuple[Cuboid, ...]:
    for _ in range(_OBJECT_RESTARTS):
        width = rng.uniform(*r.object_width, n)
        length = rng.uniform(*r.object_width, n)
        height = rng.uniform(*r.object_height, n)
        yaw = rng.uniform(-math.pi, math.pi, n)
        # The yaw takes the box's local x to (cos, -sin) and local z to (sin, cos) in world (x, z).
        c, s = np.cos(yaw), np.sin(yaw)
        axes = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], axis=1)  # (n, 2 axes, xz)
        half = 0.5 * np.stack([width, length], axis=-1)  # (n, 2)
        centres = _place_footprints(rng, r, axes, half)
        if centres is None:
            continue
        quats = _yaw_quat(yaw)
        return tuple(
            Scene.cuboid(
                f"obj_{i}",
                (centres[i, 0], 0.5 * height[i], centres[i, 1]),
                (width[i], height[i], length[i]),
                quats[i],
            )
            for i in range(n)
        )
    raise ValueError(
        f"cannot place {n} non-overlapping objects of width {r.object_width} m with gap {r.object_gap} m "
        f"in B_obj x {r.object_x}, z {r.object_z} after {_OBJECT_RESTARTS} restarts"
    )


def _place_footprints(
    rng: np.random.Generator, r: SceneRanges, axes: FloatArray, half: FloatArray
) -> FloatArray | None:
    """Centres (n, 2) in world (x, z) for rectangles with unit ``axes`` and ``half`` extents, or None.

    Two rectangles clear each other by ``gap`` if, on one of their four edge normals, the distance
    between their centres' projections exceeds the sum of their projected half-widths by ``gap``.
    """
    n = len(half)
    lo = np.array([r.object_x[0], r.object_z[0]])
    span = np.array([r.object_x[1], r.object_z[1]]) - lo
    first = lo + span * rng.random((n, _OBJECT_BATCH, 2))  # one batch per object, drawn at once
    centres = np.empty((n, 2))
    for i in range(n):
        if not i:
            centres[0] = first[0, 0]
            continue
        # The 4 candidate separating axes per placed rectangle j: i's two and j's two, (i, 4, 2).
        normals = np.concatenate([np.broadcast_to(axes[i], (i, 2, 2)), axes[:i]], axis=1)
        rad_i = np.abs(np.einsum("ed,jad->jae", axes[i], normals)) @ half[i]
        rad_j = np.einsum("jae,je->ja", np.abs(np.einsum("jed,jad->jae", axes[:i], normals)), half[:i])
        need = rad_i + rad_j + r.object_gap  # (i, 4)

        def clear(
            cand: FloatArray, i: int = i, normals: FloatArray = normals, need: FloatArray = need
        ) -> Mask:
            sep = np.abs(np.einsum("kjd,jad->kja", cand[:, None, :] - centres[None, :i], normals))
            out: Mask = (sep >= need).any(axis=-1).all(axis=-1)
            return out

        found = _first_fit(first[i], clear)
        for _ in range(_OBJECT_BATCHES - 1):
            if found is not None:
                break
            found = _first_fit(lo + span * rng.random((_OBJECT_BATCH, 2)), clear)
        if found is None:
            return None
        centres[i] = found
    return centres


def _first_fit(cand: FloatArray, ok: Callable[[FloatArray], Mask]) -> FloatArray | None:
    """The first row of ``cand`` that passes ``ok``: a few rows first, as most draws fit at once."""
    for chunk in (cand[:_FIRST_LOOK], cand[_FIRST_LOOK:]):
        idx = np.flatnonzero(ok(chunk))
        if idx.size:
            row: FloatArray = chunk[idx[0]]
            return row
    return None


def _edge_points(r: SceneRanges, s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """World (x, z) of arc length ``s`` along the U: up the left edge, along the far, down the right."""
    (x0, x1), (z0, z1) = r.work_x, r.work_z
    side, far = z1 - z0, x1 - x0
    x = np.where(s < side, x0, np.where(s < side + far, x0 + (s - side), x1))
    z = np.where(s < side, z0 + s, np.where(s < side + far, z1, z1 - (s - side - far)))
    return x, z


def _sample_slots(
    rng: np.random.Generator, r: SceneRanges, m: int, objects: tuple[Cuboid, ...] = ()
) -> tuple[Sphere, ...]:
    radii = np.empty(0)
    boxes = [(o.position, quat_to_matrix(o.rotation), o.size / 2) for o in objects]
    for attempt in range(_SLOT_RESTARTS):
        if attempt % _SLOT_RESTARTS_PER_RADII == 0:
            radii = rng.uniform(*r.slot_radius, m)
        centres = _place_slots(rng, r, radii, boxes)
        if centres is not None:
            return tuple(Scene.sphere(f"slot_{i}", centres[i], radii[i]) for i in range(m))
    raise ValueError(
        f"cannot place {m} non-overlapping slots of radius {r.slot_radius} m at heights {r.slot_height} m "
        f"along the {r.slot_perimeter:.3g} m of left, far and right workspace edges after "
        f"{_SLOT_RESTARTS} restarts"
    )


def _box_distance(points: FloatArray, box: tuple[FloatArray, FloatArray, FloatArray]) -> FloatArray:
    """Distance from each point (K, 3) to a rotated box (centre, rotation matrix, half extents)."""
    centre, rot, half = box
    local = (points - centre) @ rot  # R^T (x - c) with row vectors
    outside = local - np.clip(local, -half, half)
    distance: FloatArray = np.sqrt(np.sum(outside * outside, axis=-1))
    return distance


def _place_slots(
    rng: np.random.Generator,
    r: SceneRanges,
    radii: FloatArray,
    boxes: Sequence[tuple[FloatArray, FloatArray, FloatArray]] = (),
) -> FloatArray | None:
    m = len(radii)
    x, z = _edge_points(r, rng.uniform(0.0, r.slot_perimeter, (m, _SLOT_CANDIDATES)))
    y = rng.uniform(*r.slot_height, (m, _SLOT_CANDIDATES))
    cand = np.stack([x, y, z], axis=-1)  # (m, K, 3): every slot's candidates, drawn at once
    centres = np.empty((m, 3))
    for i in range(m):

        def clear(c: FloatArray, i: int = i) -> Mask:
            ok: Mask = c[:, 2] > r.work_z[0]  # the two ends of the U touch the near edge; never use them
            if i:
                d2 = np.sum((c[:, None, :] - centres[None, :i]) ** 2, axis=-1)
                ok &= (d2 >= (radii[i] + radii[:i]) ** 2).all(axis=-1)
            for box in boxes:
                ok &= _box_distance(c, box) >= radii[i]
            return ok

        found = _first_fit(cand[i], clear)
        if found is None:
            return None
        centres[i] = found
    return centres


# The user-study layout (IV-B): six objects in two loose rows in the middle of the table and six 0.15 m
# slots on the left, far and right edges. Object i goes to slot i; the pairs cross the table, so the
# target slot is rarely the one nearest its object. Rows: (x, z, width, height, length, yaw in degrees).
_STUDY_OBJECTS: Final = (
    (-0.25, -0.15, 0.050, 0.080, 0.050, 0.0),
    (0.00, -0.18, 0.045, 0.110, 0.060, 30.0),
    (0.25, -0.14, 0.060, 0.060, 0.060, -20.0),
    (-0.18, 0.08, 0.040, 0.130, 0.045, 45.0),
    (0.07, 0.10, 0.065, 0.070, 0.040, -35.0),
    (0.30, 0.06, 0.055, 0.090, 0.050, 15.0),
)
_STUDY_SLOTS: Final = (  # centres (x, y, z); right, far, left, far, right, left
    (0.75, 0.15, 0.20),
    (-0.25, 0.25, 0.375),
    (-0.75, 0.10, -0.05),
    (0.25, 0.20, 0.375),
    (0.75, 0.10, -0.15),
    (-0.75, 0.25, 0.25),
)
STUDY_SLOT_RADIUS: Final = 0.15  # fixed in the user study to match the real slots (III-B.1)


def study_layout() -> Scene:
    """The fixed user-study scene (IV-B): ``obj_i`` -> ``slot_i`` for i in 0..5, slots of 0.15 m.

    Hand-designed within the data-collection ranges (object centres in B_obj, sizes in range, slot
    centres on the left, far and right edges), but not drawn from :func:`generate_scene`: the paper's
    study layout differs from the data-collection scenes.
    """
    objects = tuple(
        Scene.cuboid(
            f"obj_{i}",
            (x, 0.5 * h, z),
            (w, h, length),
            quat_from_axis_angle((0.0, 1.0, 0.0), math.radians(yaw)),
        )
        for i, (x, z, w, h, length, yaw) in enumerate(_STUDY_OBJECTS)
    )
    slots = tuple(Scene.sphere(f"slot_{i}", c, STUDY_SLOT_RADIUS) for i, c in enumerate(_STUDY_SLOTS))
    return Scene(objects=objects, slots=slots)


__all__ = ["DEFAULT_RANGES", "STUDY_SLOT_RADIUS", "SceneRanges", "generate_scene", "study_layout"]
