"""The OpenXR hand model and the paper's 21-joint subset (III-A.1).

OpenXR ``XR_EXT_hand_tracking`` reports 26 joints per hand in this order (Meta's ``XRHand_*`` uses the
same order). The intent model drops the five metacarpals and keeps 21 joints, in the OpenXR order of the
survivors. Its graph is the OpenXR kinematic tree with each dropped metacarpal contracted, so the
proximal joint of every finger (and the thumb) hangs off the wrist, as its metacarpal did.
"""

from __future__ import annotations

from typing import Final

OPENXR_JOINTS: Final[tuple[str, ...]] = (
    "palm",
    "wrist",
    "thumb_metacarpal",
    "thumb_proximal",
    "thumb_distal",
    "thumb_tip",
    "index_metacarpal",
    "index_proximal",
    "index_intermediate",
    "index_distal",
    "index_tip",
    "middle_metacarpal",
    "middle_proximal",
    "middle_intermediate",
    "middle_distal",
    "middle_tip",
    "ring_metacarpal",
    "ring_proximal",
    "ring_intermediate",
    "ring_distal",
    "ring_tip",
    "little_metacarpal",
    "little_proximal",
    "little_intermediate",
    "little_distal",
    "little_tip",
)
NUM_OPENXR_JOINTS: Final = 26
PALM: Final = 0
WRIST: Final = 1

METACARPALS: Final[tuple[int, ...]] = tuple(
    i for i, n in enumerate(OPENXR_JOINTS) if n.endswith("_metacarpal")
)

# Indices into the 26 OpenXR joints of the 21 joints the model sees, in model order.
JOINTS21: Final[tuple[int, ...]] = tuple(i for i in range(NUM_OPENXR_JOINTS) if i not in METACARPALS)
JOINTS21_NAMES: Final[tuple[str, ...]] = tuple(OPENXR_JOINTS[i] for i in JOINTS21)
NUM_JOINTS: Final = 21
PALM21: Final = JOINTS21.index(PALM)
WRIST21: Final = JOINTS21.index(WRIST)


def _openxr_parent(i: int) -> int | None:
    """Parent of OpenXR joint ``i`` in the hand tree (wrist is the root; palm hangs off the wrist)."""
    name = OPENXR_JOINTS[i]
    if name == "wrist":
        return None
    if name == "palm" or name.endswith("_metacarpal"):
        return WRIST
    return i - 1  # every other joint follows its predecessor along the same finger


def _edges21() -> tuple[tuple[int, int], ...]:
    edges = []
    for child in JOINTS21:
        parent = _openxr_parent(child)
        while parent is not None and parent in METACARPALS:  # contract the dropped metacarpal
            parent = _openxr_parent(parent)
        if parent is not None:
            edges.append((JOINTS21.index(parent), JOINTS21.index(child)))
    return tuple(edges)


# (parent, child) pairs in 21-joint indices: a tree, 20 edges. Message passing uses both directions.
EDGES21: Final[tuple[tuple[int, int], ...]] = _edges21()
