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

_NUM_JOINTS21 = len(JOINTS21)
# JOINTS21 in three runs of OpenXR joints: palm and wrist; the thumb past its metacarpal; the four
# fingers, five joints each, of which all but the first (the metacarpal) are kept.
_PALM_WRIST = slice(0, 2)
_THUMB = slice(3, 6)
_FINGERS = slice(6, 26)
_RUNS = (*range(2), *range(3, 6), *(j for f in range(6, 26, 5) for j in range(f + 1, f + 5)))
assert _RUNS == JOINTS21, "hand.JOINTS21 no longer matches the runs above"
_POINTS_PER_OBJECT = OBJECT_DIM // 3  # centroid + 8 corners


@dataclass(frozen=True, eq=False)
class Features:
    """Model input for one window: float32, head-centric, entities zero-padded to MAX_ENTITIES.

    Every call of :class:`HeadCentric` returns arrays of its own (views of one fresh block), so
    features stay valid when later windows are transformed.
    """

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

    def candidates(self, target: str) -> tuple[Float32Array, BoolArray]:
        """``(descriptors, mask)`` of the ``"object"`` or ``"slot"`` candidates (a Phase is such a str)."""
        if target == "object":
            return self.objects, self.object_mask
        return self.slots, self.slot_mask


def head_anchor(window: Window) -> tuple[FloatArray, FloatArray]:
    """``(R (3, 3), t (3,))``: the world pose of the window's first head frame."""
    return np.array(_matrix(window.head_rotation[0].tolist())), window.head_position[0].copy()


_Matrix = tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]


def _matrix(q: list[float]) -> _Matrix:
    """geometry.quat_to_matrix for one quaternion, in scalar maths: a quarter of the cost per window."""
    x, y, z, w = q
    n = x * x + y * y + z * z + w * w
    s = 2.0 / n  # normalises on the fly
    return (
        (1 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w)),
        (s * (x * y + z * w), 1 - s * (x * x + z * z), s * (y * z - x * w)),
        (s * (x * z - y * w), s * (y * z + x * w), 1 - s * (x * x + y * y)),
    )


class _Layout:
    """One scene and window length, laid out for the per-window transform.

    Every point and direction of a window goes through one matmul: ``points`` (rows, 4) holds them in
    homogeneous coordinates (w = 1 for points, 0 for directions), so ``points @ A`` with ``A`` the
    (4, 3) stack of ``R^T`` (as a right-multiplication) over ``-t R`` applies ``R^T (x - t)`` to the
    points and ``R^T d`` to the directions. The rows come in the order of the output:

    * ``T * 21`` hand joints, then ``T`` pairs of head position and forward ray (the (T, 6) head),
    * ``9 n`` object points (the first ``n`` rows of the (MAX_ENTITIES, 27) objects), then
    * ``m`` slot centres.

    The scene's rows are filled here once; the window's rows are overwritten on every call.
    """

    def __init__(self, scene: Scene, frames: int) -> None:
        self.scene = scene  # held so that the identity check below cannot be fooled by id reuse
        self.frames = frames
        n, m = len(scene.objects), len(scene.slots)
        self.m = m
        hand_rows = frames * _NUM_JOINTS21
        self.head_end = hand_rows + 2 * frames
        self.objects_end = self.head_end + n * _POINTS_PER_OBJECT
        points = np.zeros((self.objects_end + m, 4))
        points[:hand_rows, 3] = 1.0
        points[hand_rows : self.head_end : 2, 3] = 1.0  # positions; forward rays keep w = 0
        points[self.head_end : self.objects_end, :3] = scene.object_descriptors.reshape(-1, 3)
        points[self.objects_end :, :3] = scene.slot_descriptors[:, :3]
        points[self.head_end :, 3] = 1.0
        self.points = points
        # The hand rows as three blocks, each filled by one strided copy (no fancy indexing): palm and
        # wrist, the thumb without its metacarpal, and the four fingers without theirs.
        hand = points[:hand_rows].reshape(frames, _NUM_JOINTS21, 4)
        self.palm_wrist = hand[:, 0:2, :3]
        self.thumb = hand[:, 2:5, :3]
        self.fingers = hand[:, 5:, :3].reshape(frames, 4, 4, 3)
        # The transform as a right-multiplication, (4, 3), written in place by each call.
        self.a = np.empty((4, 3))
        self.a_flat = self.a.reshape(-1).data.cast("B").cast("d")  # plain float stores, no numpy call
        self.head_position = points[hand_rows : self.head_end : 2, :3]
        self.head_forward = points[hand_rows + 1 : self.head_end : 2, :3]
        # The output block, float32: rows of 3 (hand, head, objects with their padding), then the slots.
        # A template copy gives zero padding and the slot radii (lengths: invariant under rigid motion
        # and mirroring) in one step.
        self.rows = self.head_end + MAX_ENTITIES * _POINTS_PER_OBJECT
        self.size3 = 3 * self.rows
        template = np.zeros(self.size3 + MAX_ENTITIES * SLOT_DIM, dtype=np.float32)
        template[self.size3 :].reshape(MAX_ENTITIES, SLOT_DIM)[:m, 3] = scene.slot_descriptors[:, 3]
        self.template = template
        # Masks depend only on the scene: share one read-only copy between all windows.
        self.object_mask = np.arange(MAX_ENTITIES) < n
        self.slot_mask = np.arange(MAX_ENTITIES) < m
        self.object_mask.flags.writeable = False
        self.slot_mask.flags.writeable = False


class HeadCentric:
    """Window + scene -> :class:`Features`, anchored at the window's first head pose.

    An instance keeps scratch buffers between calls (the returned features are fresh): use one
    instance per thread.
    """

    def __init__(self, mirror: bool = False) -> None:
        self.mirror = mirror
        # Column scale applied to R: with row vectors, (x - t) @ R == R^T (x - t), and negating the
        # first column negates the head-centric x of everything transformed with it.
        self._flip = -1.0 if mirror else 1.0
        self._layout: _Layout | None = None

    def _prepare(self, scene: Scene, frames: int) -> _Layout:
        layout = self._layout
        if layout is None or layout.scene is not scene or layout.frames != frames:
            layout = self._layout = _Layout(scene, frames)
        return layout

    def __call__(self, window: Window, scene: Scene) -> Features:
        c = self._prepare(scene, window.joints.shape[0])
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = _matrix(window.head_rotation[0].tolist())
        tx, ty, tz = window.head_position[0].tolist()
        f = self._flip
        r00, r10, r20 = f * r00, f * r10, f * r20
        a = c.a_flat
        a[0], a[1], a[2] = r00, r01, r02
        a[3], a[4], a[5] = r10, r11, r12
        a[6], a[7], a[8] = r20, r21, r22
        a[9] = -(tx * r00 + ty * r10 + tz * r20)
        a[10] = -(tx * r01 + ty * r11 + tz * r21)
        a[11] = -(tx * r02 + ty * r12 + tz * r22)
        joints = window.joints
        c.palm_wrist[...] = joints[:, _PALM_WRIST]
        c.thumb[...] = joints[:, _THUMB]
        c.fingers[...] = joints[:, _FINGERS].reshape(c.frames, 4, 5, 3)[:, :, 1:]
        c.head_position[...] = window.head_position
        c.head_forward[...] = window.head_forward
        moved = c.points.dot(c.a)  # ndarray.dot: the BLAS call of @ through far less of numpy

        block = c.template.copy()
        rows = block[: c.size3].reshape(c.rows, 3)
        rows[: c.objects_end] = moved[: c.objects_end]
        slots = block[c.size3 :].reshape(MAX_ENTITIES, SLOT_DIM)
        if c.m:
            slots[: c.m, :3] = moved[c.objects_end :]
        head_start = c.head_end - 2 * c.frames
        return Features(
            t=window.t_end,
            hand=rows[:head_start].reshape(c.frames, _NUM_JOINTS21, 3),
            head=rows[head_start : c.head_end].reshape(c.frames, 6),
            objects=rows[c.head_end :].reshape(MAX_ENTITIES, OBJECT_DIM),
            object_mask=c.object_mask,
            slot_mask=c.slot_mask,
            slots=slots,
        )
