"""The arm over RTDE, for ``ahead calibrate base``: the TCP pose ``actual_TCP_pose`` read with the arm at
rest (``TcpReader``), the table board measured by touching three of its points with the TCP
(``touch_board``), and the thread the operator's prompts wait in (``_in_thread``). ``flange`` is the
frame of ``actual_TCP_pose`` (frames as in ``base_calibration``).
"""

from __future__ import annotations

import asyncio
import contextlib
import functools
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any, Final, TypeVar

import numpy as np

from ahead.core.geometry import FloatArray
from ahead.errors import PerceptionError
from ahead.perception.board_placement import board_pose_from_points
from ahead.perception.board_views import _deviation, average_poses
from ahead.perception.transforms import from_rvec_tvec

__all__ = [
    "STILL_DEG",
    "STILL_MM",
    "ArmMoving",
    "Confirm",
    "TcpReader",
    "tcp_pose_matrix",
    "touch_board",
]

STILL_MM: Final = 0.5  # the TCP moved more than this while it was read: the arm was not at rest
STILL_DEG: Final = 0.1

_T = TypeVar("_T")

Confirm = Callable[[str], None]


# ----------------------------------------------------------------------------------------- the TCP (RTDE)


def tcp_pose_matrix(pose: Sequence[float]) -> FloatArray:
    """A UR pose (x, y, z, rx, ry, rz: metres and an axis-angle vector, base frame) as a 4x4 T_base_tcp."""
    p = np.asarray(pose, dtype=np.float64).reshape(6)
    return from_rvec_tvec(p[3:], p[:3])


class ArmMoving(PerceptionError):
    """The TCP moved while it was being read."""


class TcpReader:
    """``actual_TCP_pose`` over RTDE: ``async with TcpReader(host, port) as tcp: await tcp.pose()``."""

    def __init__(
        self, host: str, port: int = 30004, *, timeout: float = 3.0, frequency: float = 50.0
    ) -> None:
        self.host = host
        self.port = port
        self.timeout = timeout
        self.frequency = frequency
        self._stack = contextlib.AsyncExitStack()
        self._rtde: Any = None

    async def __aenter__(self) -> TcpReader:
        from ahead.ur.rtde.client import RTDEClient

        rtde = await self._stack.enter_async_context(RTDEClient(self.host, self.port, timeout=self.timeout))
        await rtde.setup_outputs(["timestamp", "actual_TCP_pose"], frequency=self.frequency)
        await rtde.start()
        self._rtde = rtde
        return self

    async def __aexit__(self, *exc: object) -> None:
        self._rtde = None
        await self._stack.aclose()

    async def pose(self, samples: int = 5) -> FloatArray:
        """The TCP pose now, from ``samples`` fresh packages that must agree (the arm at rest)."""
        if self._rtde is None:
            raise RuntimeError("TcpReader is not open")
        await self._rtde.receive()  # the newest package may predate the operator's Enter
        poses = []
        for _ in range(max(1, samples)):
            state = await self._rtde.receive()
            poses.append(tcp_pose_matrix(state["actual_TCP_pose"]))
        mm = max(_deviation(p, poses[0])[0] for p in poses)
        deg = max(_deviation(p, poses[0])[1] for p in poses)
        if mm > STILL_MM or deg > STILL_DEG:
            raise ArmMoving(
                f"the arm moved {mm:.1f} mm / {deg:.2f} deg while its TCP was read: let it come to rest"
            )
        return average_poses(poses)


async def _in_thread(fn: Callable[[], _T]) -> _T:
    """``fn()`` in a daemon thread (a blocked input() or camera read never holds up the exit)."""
    loop = asyncio.get_running_loop()
    future: asyncio.Future[_T] = loop.create_future()

    def done(result: _T | None, exc: BaseException | None) -> None:
        if future.done():
            return
        if exc is not None:
            future.set_exception(exc)
        else:
            future.set_result(result)  # type: ignore[arg-type]

    def work() -> None:
        try:
            result = fn()
        except StopIteration as exc:  # a Future refuses StopIteration
            loop.call_soon_threadsafe(done, None, RuntimeError(f"{fn!r} raised StopIteration"))
            del exc
        except BaseException as exc:
            loop.call_soon_threadsafe(done, None, exc)
        else:
            loop.call_soon_threadsafe(done, result, None)

    threading.Thread(target=work, name="ahead-calibrate-base", daemon=True).start()
    return await future


TOUCH_POINTS: Final = (
    (
        "origin",
        "the board's origin: the outer top-left corner of the printed board (its first square's corner)",
    ),
    ("+x", "a point on the board's top edge (x), as far from the origin as the board allows"),
    (
        "+y",
        "a point on the board's left edge (y, down the printed page), as far from the origin as it allows",
    ),
)


async def touch_board(tcp: TcpReader, confirm: Confirm) -> tuple[FloatArray, dict[str, float]]:
    """T_base_board by touching the board's origin, a point on its x edge and one on its y edge with the TCP.

    For each point, ``confirm(prompt)`` returns when the operator has put the TCP there (jog or
    freedrive) and pressed Enter; then the TCP position is read (the arm must be at rest)."""
    points: list[FloatArray] = []
    for k, (name, what) in enumerate(TOUCH_POINTS, start=1):
        while True:
            prompt = (
                f"touch {k}/3: jog or freedrive the TCP (the pointer tip) onto {what}, let go, press Enter"
            )
            await _in_thread(functools.partial(confirm, prompt))
            try:
                pose = await tcp.pose()
            except ArmMoving as exc:
                print(f"  {exc}; again", file=sys.stderr)
                continue
            points.append(pose[:3, 3])
            p = 1000.0 * pose[:3, 3]
            print(f"  {name}: TCP at ({p[0]:.1f}, {p[1]:.1f}, {p[2]:.1f}) mm in the base")
            break
    return board_pose_from_points(*points)
