"""The head-centric model input (III-A.3).

Each window is expressed in the frame of its *first* head pose ``(R, t)``: a world point ``x`` becomes
``R^T (x - t)``, a direction ``d`` becomes ``R^T d``, and a radius is unchanged. The model then sees
head-to-hand and hand-to-entity geometry rather than where the workspace happens to sit in the world.

Left-handed operators: with ``mirror=True`` every head-centric point and direction has its x coordinate
negated (a reflection in the sagittal plane of the anchor head pose), so a left hand reads as a right
hand and the right-hand model applies unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray
from ahead.core.hand import JOINTS21, PALM21
from ahead.core.resampler import Window
from ahead.core.scene import MAX_ENTITIES, OBJECT_DIM, SLOT_DIM, Scene

Float32Array = npt.NDArray[np.float32]
BoolArray = npt.NDArray[np.bool_]

_JOINTS21 = np.array(JOINTS21, dtype=np.intp)
_POINTS_PER_OBJECT = OBJECT_DIM // 3  # centroid + 8 corners


@dataclass(frozen=True, eq=False)
class Features:
    """Model input for one window: float32, head-centric, entities zero-padded to MAX_ENTITIES."""

    t: float  # window end time
    hand: Float32Array  # (T, 21, 3) the 21-joint subset, model order (hand.JOINTS21)
    head: Float32Array  # (T, 6) head position and unit forward ray
    objects: Float32Array  # (MAX_ENTITIES, 27) centroid + 8 corners, zero padded
    object_mask: BoolArray  # (MAX_ENTITIES,)
    slots: Float32Array  # (MAX_ENTITIES, 4) centre + radius, zero padded
    slot_mask: BoolArray  # (MAX_ENTITIES,)

    @property
    def palm(self) -> Float32Array:
        """The palm at the newest frame, head-centric, (3,)."""
        palm: Float32Array = self.hand[-1, PALM21]
        return palm


def head_anchor(window: Window) -> tuple[FloatArray, FloatArray]:
    """``(R (3, 3), t (3,))``: the world pose of the window's first head frame."""
    return _matrix(window.head_rotation[0]), window.head_position[0].copy()


def _matrix(q: FloatArray) -> FloatArray:
    """geometry.quat_to_matrix for one quaternion, in scalar maths: a quarter of the cost per window."""
    x, y, z, w = (float(c) for c in q)
    n = x * x + y * y + z * z + w * w
    s = 2.0 / n  # normalises on the fly
    return np.array(
        (
            (1 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w)),
            (s * (x * y + z * w), 1 - s * (x * x + z * z), s * (y * z - x * w)),
            (s * (x * z - y * w), s * (y * z + x * w), 1 - s * (x * x + y * y)),
        )
    )


class _SceneCache:
    """World-frame geometry of one scene, laid out for the per-window transform."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene  # held so that the identity check below cannot be fooled by id reuse
        self.n = len(scene.objects)
        self.m = len(scene.slots)
        self.object_points = scene.object_descriptors.reshape(self.n * _POINTS_PER_OBJECT, 3)
        self.slot_centres = scene.slot_descriptors[:, :3]
        self.slot_radii = scene.slot_descriptors[:, 3].astype(np.float32)
        # Masks depend only on the scene: share one read-only copy between all windows.
        self.object_mask = np.arange(MAX_ENTITIES) < self.n
        self.slot_mask = np.arange(MAX_ENTITIES) < self.m
        self.object_mask.flags.writeable = False
        self.slot_mask.flags.writeable = False


class HeadCentric:
    """Window + scene -> :class:`Features`, anchored at the window's first head pose."""

    def __init__(self, mirror: bool = False) -> None:
        self.mirror = mirror
        # Column scale applied to R: with row vectors, (x - t) @ R == R^T (x - t), and negating the
        # first column negates the head-centric x of everything transformed with it.
        self._flip = np.array([-1.0 if mirror else 1.0, 1.0, 1.0])
        self._cache: _SceneCache | None = None

    def _scene(self, scene: Scene) -> _SceneCache:
        if self._cache is None or self._cache.scene is not scene:
            self._cache = _SceneCache(scene)
        return self._cache

    def __call__(self, window: Window, scene: Scene) -> Features:
        r, t = head_anchor(window)
        a = r * self._flip  # R^T (and the mirror) as a right-multiplication on row vectors
        b = t @ a  # points: (x - t) @ a == x @ a - b
        c = self._scene(scene)

        hand = (window.joints[:, _JOINTS21] @ a - b).astype(np.float32)
        frames = window.times.shape[0]
        head = np.empty((frames, 6), dtype=np.float32)
        head[:, :3] = window.head_position @ a - b
        head[:, 3:] = window.head_forward @ a  # a direction: rotation only

        objects = np.zeros((MAX_ENTITIES, OBJECT_DIM), dtype=np.float32)
        if c.n:
            objects[: c.n] = (c.object_points @ a - b).reshape(c.n, OBJECT_DIM)
        slots = np.zeros((MAX_ENTITIES, SLOT_DIM), dtype=np.float32)
        if c.m:
            slots[: c.m, :3] = c.slot_centres @ a - b
            slots[: c.m, 3] = c.slot_radii  # a length: invariant under rigid motion and mirroring
        return Features(
            t=window.t_end,
            hand=hand,
            head=head,
            objects=objects,
            object_mask=c.object_mask,
            slot_mask=c.slot_mask,
            slots=slots,
        )
