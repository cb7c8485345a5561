"""MuJoCo simulation of the AHEAD cell (UR10e + parallel gripper, boxes, slots), I/O-free.

The asyncio robot plugin drives :class:`SimWorld`; nothing here needs a GPU or network access.
"""

from ahead.sim.model import SimObject, SimSlot, build_model, build_spec
from ahead.sim.world import SimWorld, write_mp4, write_png

__all__ = ["SimObject", "SimSlot", "SimWorld", "build_model", "build_spec", "write_mp4", "write_png"]
