"""``ahead study``: its parser and handler. The study itself is in ahead.study.command, imported only when
the command runs, since it loads numpy and the whole service."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ahead.cli_support import add_config_flags, load_service_config


def add_parsers(sub: Any) -> None:
    """Register study on the ``ahead`` sub-parser."""
    study = sub.add_parser(
        "study", help="the simulated user study: 4 interfaces x participants, Friedman/Wilcoxon, box plots"
    )
    add_config_flags(study)
    study.add_argument("--participants", type=int, default=15, help="simulated participants (paper: 15)")
    study.add_argument("--trials", type=int, default=6, help="objects per condition (the layout has 6)")
    study.add_argument("--jobs", type=int, default=2, help="participants simulated in parallel")
    study.add_argument(
        "--seed", type=int, default=1000, help="participants are random:SEED, random:SEED+1..."
    )
    study.add_argument("--out", type=Path, default=Path("bench/results/study"))
    study.set_defaults(func=_study)


def _study(args: argparse.Namespace) -> int:
    from ahead.study.command import run_study

    run_study(
        load_service_config(args),
        participants=args.participants,
        trials=args.trials,
        jobs=args.jobs,
        out=args.out,
        seed=args.seed,
    )
    # The headline (reaction times) on the terminal; the rest stays in the report.
    report = (args.out / "report.md").read_text()
    print(report[report.index("## Reaction time") : report.index("## Task success")].rstrip())
    print(f"\nfull report: {args.out / 'report.md'}")
    return 0
