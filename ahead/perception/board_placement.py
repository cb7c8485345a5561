"""Where the table board is, for ``ahead calibrate base``: in the headset world, as the layout places it
(``board_in_world``), and in the robot base, either typed in (``--board-in-base 'x,y,z,yaw_deg'``:
``parse_board_in_base``, ``board_pose_in_base``) or from three points of it touched with the TCP
(``board_pose_from_points``; the touching is ``tcp.touch_board``). Frames as in ``base_calibration``.
"""

from __future__ import annotations

import math
import re
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray
from ahead.errors import PerceptionError
from ahead.perception.layout import BoardSpec
from ahead.perception.transforms import make_pose

__all__ = [
    "board_in_world",
    "board_pose_from_points",
    "board_pose_in_base",
    "parse_board_in_base",
]

MIN_EDGE_M: Final = 0.05  # TCP touch: the +x and +y points at least this far from the origin
MAX_SQUARENESS_DEG: Final = 5.0  # TCP touch: the corner the three points make is 90 deg within this


# ------------------------------------------------------------------------------------------- board in base


def board_in_world(spec: BoardSpec) -> FloatArray:
    """T_Wr_board: OpenCV's board frame (z into the printed face, down for a board lying printed side
    up) in the right-handed headset world, as the layout places it (``BoardSpec.pose_world_rh``)."""
    return spec.pose_world_rh()


def parse_board_in_base(text: str) -> tuple[float, float, float, float]:
    """``'x,y,z,yaw_deg'`` (metres, degrees) of ``--board-in-base``."""
    parts = [p for p in re.split(r"[,\s]+", text.strip()) if p]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 4 or not all(math.isfinite(v) for v in values):
        raise PerceptionError(
            f"--board-in-base wants 'x,y,z,yaw_deg' (metres in the robot base, degrees), got {text!r}"
        )
    x, y, z, yaw = values
    return x, y, z, yaw


def board_pose_in_base(x: float, y: float, z: float, yaw_deg: float) -> FloatArray:
    """T_base_board of a board lying printed side up on a level table.

    (x, y, z) is the board's origin (the printed board's top-left corner) in the base; ``yaw_deg`` is the
    angle from base +x to the board's x axis (its top edge, from the origin), counter-clockwise seen from
    above (about base +z). The board's z axis points down (into the table) and its y axis (its left edge,
    down the printed page) is its x axis turned 90 deg clockwise seen from above.
    """
    a = math.radians(yaw_deg)
    bx = np.array([math.cos(a), math.sin(a), 0.0])
    bz = np.array([0.0, 0.0, -1.0])
    by = np.cross(bz, bx)
    return make_pose(np.column_stack([bx, by, bz]), [x, y, z])


def board_pose_from_points(
    origin: npt.ArrayLike, on_x: npt.ArrayLike, on_y: npt.ArrayLike
) -> tuple[FloatArray, dict[str, float]]:
    """T_base_board from three touched points (base frame, m): the board's origin, a point on its x edge
    (the top edge of the printed board) and one on its y edge (the left edge). x runs to the second point,
    z = x cross (third - origin) (into the board), y = z cross x. Refuses points that cannot be the board
    (too close, not square, or the board facing down); returns the pose and how square the corner was."""
    o, px, py = (np.asarray(p, dtype=np.float64).reshape(3) for p in (origin, on_x, on_y))
    ex, ey = px - o, py - o
    for name, e in (("+x", ex), ("+y", ey)):
        if float(np.linalg.norm(e)) < MIN_EDGE_M:
            raise PerceptionError(
                f"the {name} point is {1000 * np.linalg.norm(e):.0f} mm from the origin: touch a point at "
                f"least {1000 * MIN_EDGE_M:.0f} mm along that edge (farther is more accurate)"
            )
    corner = math.degrees(math.acos(float(np.clip(ex @ ey / np.linalg.norm(ex) / np.linalg.norm(ey), -1, 1))))
    if abs(corner - 90.0) > MAX_SQUARENESS_DEG:
        raise PerceptionError(
            f"the three points make a {corner:.1f} deg corner, not 90: touch the origin, then a point on the "
            "top edge (x), then one on the left edge (y) of the board"
        )
    bx = ex / np.linalg.norm(ex)
    bz = np.cross(bx, ey)
    bz /= np.linalg.norm(bz)
    by = np.cross(bz, bx)
    tilt = math.degrees(math.acos(float(np.clip(-bz[2], -1.0, 1.0))))
    if bz[2] > 0:
        raise PerceptionError(
            "the board's z axis came out pointing up, so it would face the table: the +x and +y points are "
            "swapped (x is the printed board's top edge, y its left edge, from the top-left corner)"
        )
    if tilt > 15.0:
        raise PerceptionError(
            f"the touched board is tilted {tilt:.1f} deg from the base's x-y plane: it must lie flat on the "
            "table (or the points were touched on different surfaces)"
        )
    return make_pose(np.column_stack([bx, by, bz]), o), {"corner_deg": corner, "tilt_deg": tilt}
