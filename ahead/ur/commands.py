"""``ahead emulate ur10e`` and ``ahead robot check``: the UR10e controller emulator and a read-only check
of a real (or emulated) controller. Handlers import the drivers when they run."""

from __future__ import annotations

import argparse
from typing import Any

from ahead.cli_support import stop_on_signals
from ahead.errors import AheadError


def add_parsers(sub: Any) -> None:
    """Register emulate and robot on the ``ahead`` sub-parser."""
    emulate = sub.add_parser("emulate", help="a robot controller emulator on 127.0.0.1 (for tests and demos)")
    emulate.add_argument("robot", choices=["ur10e"])
    emulate.add_argument("--rtde-port", type=int, default=30004)
    emulate.add_argument("--secondary-port", type=int, default=30002)
    emulate.add_argument("--dashboard-port", type=int, default=29999)
    emulate.add_argument("--gripper-port", type=int, default=63352)
    emulate.set_defaults(func=_emulate)

    robot = sub.add_parser("robot", help="robot diagnostics")
    rsub = robot.add_subparsers(dest="robot_command", required=True, metavar="ACTION")
    check = rsub.add_parser("check", help="connect, print versions, modes and limits; never moves the arm")
    check.add_argument("--host", required=True, help="the UR controller's address (127.0.0.1: the emulator)")
    check.add_argument("--rtde-port", type=int, default=30004)
    check.add_argument("--dashboard-port", type=int, default=29999)
    check.add_argument("--gripper-port", type=int, default=63352)
    check.set_defaults(func=_check)


def _emulate(args: argparse.Namespace) -> int:
    import asyncio

    return asyncio.run(_emulate_until_stopped(args))


async def _emulate_until_stopped(args: argparse.Namespace) -> int:
    from ahead.ur.emulator.controller import EmulatedController, EmulatorPorts

    ports = EmulatorPorts(args.rtde_port, args.secondary_port, args.dashboard_port, args.gripper_port)
    stop = stop_on_signals()
    try:
        async with EmulatedController(ports) as ur:
            print(
                f"UR10e emulator on 127.0.0.1: RTDE {ur.rtde.port}, secondary {ur.secondary.port}, "
                f"dashboard {ur.dashboard.port}, gripper {ur.gripper.port}; Ctrl-C to stop",
                flush=True,
            )
            await stop.wait()
    except OSError as exc:
        raise AheadError(
            f"cannot start the emulator: {exc}; is another emulator or a robot driver running?"
        ) from None
    print("stopped")
    return 0


def _check(args: argparse.Namespace) -> int:
    import asyncio

    from ahead.ur.check import CheckPorts, robot_check

    ports = CheckPorts(args.rtde_port, args.dashboard_port, args.gripper_port)
    return asyncio.run(robot_check(args.host, ports))
