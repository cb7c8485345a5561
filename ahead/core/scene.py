"""The scene the operator works in: objects as cuboids and slots as spheres (III-A.2).

Everything is in the headset's world frame (Unity: left-handed, y up, metres, operator facing +z).
The intent model handles at most ``MAX_ENTITIES`` of each.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product
from typing import Final

import numpy as np

from ahead.core.geometry import FloatArray, quat_normalize, rotate

MAX_ENTITIES: Final = 10  # N_max = M_max = 10 (III-A)
OBJECT_DIM: Final = 27  # centroid + 8 corners
SLOT_DIM: Final = 4  # centre + radius

# The eight corners of a unit cube centred on the origin, in a fixed order (x fastest... z slowest is
# irrelevant to the model, but fixing it keeps descriptors reproducible).
_CORNER_SIGNS: Final = np.array(list(product((-1.0, 1.0), repeat=3)))


@dataclass(frozen=True)
class Cuboid:
    """A graspable object: a box with ``size`` = (x, y, z) extents in its own frame, in metres.

    ``position`` is the box centre; ``rotation`` the (x, y, z, w) orientation of its frame in world.
    """

    id: str
    position: FloatArray
    rotation: FloatArray
    size: FloatArray

    def corners(self) -> FloatArray:
        """The 8 corners in world coordinates, shape (8, 3)."""
        local = 0.5 * _CORNER_SIGNS * self.size
        return self.position + rotate(self.rotation, local)

    def descriptor(self) -> FloatArray:
        """The 27-D world-frame descriptor: centroid then the 8 corners."""
        return np.concatenate([self.position, self.corners().ravel()])


@dataclass(frozen=True)
class Sphere:
    """A placement slot: a sphere with ``centre`` and ``radius`` in metres."""

    id: str
    centre: FloatArray
    radius: float

    def descriptor(self) -> FloatArray:
        return np.array([*self.centre, self.radius])


@dataclass(frozen=True)
class Scene:
    objects: tuple[Cuboid, ...] = ()
    slots: tuple[Sphere, ...] = ()
    # Pre-computed world-frame descriptors, (N, 27) and (M, 4): the transform uses them every frame.
    object_descriptors: FloatArray = field(init=False, repr=False, compare=False)
    slot_descriptors: FloatArray = field(init=False, repr=False, compare=False)
    # The ids in scene order, read on every frame by the intent stage.
    object_ids: tuple[str, ...] = field(init=False, repr=False, compare=False)
    slot_ids: tuple[str, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for kind, items in (("objects", self.objects), ("slots", self.slots)):
            if len(items) > MAX_ENTITIES:
                raise ValueError(f"scene has {len(items)} {kind}; the model handles at most {MAX_ENTITIES}")
            ids = [it.id for it in items]
            if len(set(ids)) != len(ids):
                raise ValueError(f"scene {kind} ids must be unique, got {ids}")
        obj = np.array([o.descriptor() for o in self.objects]).reshape(-1, OBJECT_DIM)
        slot = np.array([s.descriptor() for s in self.slots]).reshape(-1, SLOT_DIM)
        object.__setattr__(self, "object_descriptors", obj)
        object.__setattr__(self, "slot_descriptors", slot)
        object.__setattr__(self, "object_ids", tuple(o.id for o in self.objects))
        object.__setattr__(self, "slot_ids", tuple(s.id for s in self.slots))

    @staticmethod
    def cuboid(id: str, position: object, size: object, rotation: object = (0, 0, 0, 1)) -> Cuboid:
        return Cuboid(
            id=id,
            position=np.asarray(position, dtype=np.float64),
            rotation=quat_normalize(np.asarray(rotation, dtype=np.float64)),
            size=np.asarray(size, dtype=np.float64),
        )

    @staticmethod
    def sphere(id: str, centre: object, radius: float) -> Sphere:
        return Sphere(id=id, centre=np.asarray(centre, dtype=np.float64), radius=float(radius))
