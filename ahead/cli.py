"""The ``ahead`` command. ``main(argv)`` parses, then hands over to the module that does the work."""

# The docstring above is also `ahead --help`'s description. Each command group registers its own
# parsers next to its code (an ``add_parsers(sub)`` that sets ``func``, the handler); this module only
# puts them together, sets up logging and turns AheadError into a one-line message and exit code 2.

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Callable, Sequence
from typing import Any

from ahead import __version__
from ahead.errors import AheadError


def _registrars() -> tuple[Callable[[Any], None], ...]:
    """The groups' ``add_parsers``, in the order ``ahead --help`` lists their commands.

    Their modules import nothing heavy (torch, MuJoCo, onnxruntime, the service) until a handler runs,
    so that ``ahead --help`` stays fast.
    """
    from ahead import service_commands
    from ahead.collect import commands as collect
    from ahead.data import commands as data
    from ahead.eval import commands as evaluation
    from ahead.model import commands as model
    from ahead.perception import commands as perception
    from ahead.report import commands as report
    from ahead.study import commands as study
    from ahead.ur import commands as ur

    return (
        service_commands.add_parsers,  # serve, replay, inspect, view, demo
        data.add_parsers,  # dataset generate | plot | info
        collect.add_parsers,  # operator, collect
        study.add_parsers,
        report.add_parsers,  # report (recorded sessions: trials, React, accuracy, tracking)
        ur.add_parsers,  # emulate, robot check
        perception.add_parsers,  # markers
        model.add_train,
        evaluation.add_loso,  # eval
        _calibrate,  # calibrate camera | base | model
        model.add_offline,  # export
        evaluation.add_parsers,  # goal fit, heldout
        service_commands.add_protocol_docs,
    )


def _calibrate(sub: Any) -> None:
    """``ahead calibrate``: one group over two packages (perception: camera, base; model: temperature)."""
    from ahead.model import commands as model
    from ahead.perception import commands as perception

    calibrate = sub.add_parser(
        "calibrate", help="camera intrinsics and the robot base (ChArUco), or a model's temperature"
    )
    csub = calibrate.add_subparsers(dest="calibrate_command", required=True, metavar="WHAT")
    perception.add_calibrate(csub)
    model.add_calibrate(csub)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ahead", description=__doc__)
    parser.add_argument("--version", action="version", version=f"ahead {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output (-vv: debug)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add_parsers in _registrars():
        add_parsers(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    level = [logging.WARNING, logging.INFO, logging.DEBUG][min(args.verbose, 2)]
    logging.basicConfig(level=level, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    handler: Callable[[argparse.Namespace], int] = args.func  # every command sets one
    try:
        return handler(args)
    except AheadError as exc:
        print(f"ahead {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
