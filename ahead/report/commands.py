"""``ahead report RECORDING... [--out DIR]``: per-session and per-trial measures of recorded sessions,
pooled per participant and condition (docs/report.md). The work is in ahead.report.build, imported when
the command runs."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ahead.cli_support import load_service_config


def add_parsers(sub: Any) -> None:
    """Register report on the ``ahead`` sub-parser."""
    p = sub.add_parser(
        "report",
        help="a report of recorded sessions: trials, React per phase, wrong commits, intent accuracy, "
        "frame rate and tracking; Markdown, JSON and figures",
        description="Measure recorded sessions (a headset, a replay or a simulation) from the recordings "
        "alone: per trial the reach and transport onsets, the controller's marks, the robot's timings, "
        "React per phase (the paper's IV-B rule, the same as `ahead study`), wrong commits and corrections; "
        "the intent's Top-1 against time to the event and palm distance; frame rate, gaps and tracking "
        "losses. Several recordings are pooled per participant and condition (interface/intent). "
        "Definitions: docs/report.md.",
    )
    p.add_argument(
        "recordings", type=Path, nargs="+", metavar="RECORDING", help=".mcap files or folders of them"
    )
    p.add_argument("--out", type=Path, help="output folder (default: reports/<first recording's name>)")
    p.add_argument(
        "--config",
        type=Path,
        help="the service config the sessions ran with (default: configs/default.yaml): its calibration "
        "converts the robot's TCP, its robot block's motion.h_clear is the hover height",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config key, e.g. --set calibration.translation=[0.6,0,0] (repeatable)",
    )
    p.add_argument(
        "--h-clear",
        type=float,
        metavar="M",
        help="the robot's hover height above a target, m (default: the config's robot.motion.h_clear, "
        "else the motion layer's 0.3)",
    )
    p.add_argument(
        "--participant",
        action="append",
        default=[],
        metavar="NAME",
        help="the participant: once for every recording, or once per recording in order (repeatable)",
    )
    p.add_argument(
        "--participant-from",
        default="auto",
        metavar="RULE",
        help="without --participant: auto (the metadata's participant key, else the hello's client name), "
        "metadata, client, stem (the file name), dir (the folder's name) or re:PATTERN (its first group "
        "in the path). Default: auto",
    )
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_report)


def _report(args: argparse.Namespace) -> int:
    from ahead.report.build import build_report, expand, hover_height
    from ahead.report.pool import check_participant_rule

    check_participant_rule(args.participant_from)
    paths = expand(args.recordings)
    config = load_service_config(args)
    h_clear, h_from = hover_height(config, args.h_clear)
    out = args.out if args.out is not None else Path("reports") / paths[0].stem
    result = build_report(
        paths,
        out,
        calibration=config.calibration.build(),
        h_clear=h_clear,
        h_clear_from=h_from,
        participants=args.participant,
        participant_rule=args.participant_from,
        figures=not args.no_figures,
        progress=not args.no_progress,
    )
    for r in result.reports:
        n = len(r.trials)
        print(f"{r.name}: {r.participant}, {r.condition}: {n} trial{'s' if n != 1 else ''}", end="")
        print("" if not r.notes else f" ({'; '.join(r.notes)})")
    text = result.markdown.read_text()
    print(
        "\n" + text.split("\n## Per condition")[0].split("## Per participant and condition\n", 1)[-1].strip()
    )
    print(f"\nreport: {result.markdown}\njson:   {result.json}")
    if result.figures:
        print(f"figures: {len(result.figures)} in {result.out}")
    return 0
