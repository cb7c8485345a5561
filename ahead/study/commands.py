"""``ahead study``: its parsers and handlers. ``ahead study [options]`` runs the simulated study
(ahead.study.command, imported only when the command runs, since it loads numpy and the whole service);
``ahead study analyze CSV`` computes the statistics of a real one (ahead.study.analyze, imported likewise)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ahead.cli_support import add_config_flags, load_service_config
from ahead.study.design import CONDITIONS, LIKERT_RANGE, TLX_RANGE


def add_parsers(sub: Any) -> None:
    """Register study on the ``ahead`` sub-parser."""
    study = sub.add_parser(
        "study",
        help="the user study: simulate it (4 interfaces x participants), or `study analyze` a real one's "
        "ratings; Friedman/Wilcoxon, box plots",
    )
    add_config_flags(study)
    study.add_argument("--participants", type=int, default=15, help="simulated participants (paper: 15)")
    study.add_argument("--trials", type=int, default=6, help="objects per condition (the layout has 6)")
    study.add_argument("--jobs", type=int, default=2, help="participants simulated in parallel")
    study.add_argument(
        "--seed", type=int, default=1000, help="participants are POPULATION:SEED, POPULATION:SEED+1..."
    )
    study.add_argument(
        "--population",
        default="random",
        help="who takes part: random (the synthetic population, default), broad, or a held-out family "
        "(drop, controller, packing, mind, hesitant, gaze, realistic: people with real people's habits)",
    )
    study.add_argument("--out", type=Path, default=Path("bench/results/study"))
    study.set_defaults(func=_study)
    # Optional, so that a bare `ahead study [options]` stays the simulated study.
    what = study.add_subparsers(dest="study_command", metavar="{analyze}", title="instead of simulating")
    _add_analyze(what)


def _add_analyze(sub: Any) -> None:
    p = sub.add_parser(
        "analyze",
        help="the statistics of a real study: Table III from a ratings CSV (docs/study.md)",
        description="Mean ± SD, Friedman chi2/p, Kendall's W, Holm-corrected Wilcoxon post-hoc tests and box "
        "plots per measure, from a CSV participant,condition,measure,value (long) or "
        "participant,condition,<measure>,... (wide); see docs/study.md and docs/examples/ratings.csv.",
    )
    p.add_argument("csv", type=Path, help="the ratings (Likert scales, NASA-TLX subscales or tlx)")
    p.add_argument(
        "--react",
        type=Path,
        help="React per participant and condition: the JSON of `ahead report`, or a CSV "
        "participant,condition,react_obj_s,react_slot_s",
    )
    p.add_argument("--out", type=Path, help="output folder (default: CSV's folder/<CSV name>-analysis)")
    p.add_argument(
        "--conditions",
        type=_names,
        default=CONDITIONS,
        help=f"the conditions in Table III's order, B1 first (default: {','.join(CONDITIONS)})",
    )
    p.add_argument(
        "--likert-range",
        type=_range,
        default=LIKERT_RANGE,
        metavar="LO,HI",
        help="Likert scale (paper: 0,10)",
    )
    p.add_argument(
        "--tlx-range", type=_range, default=TLX_RANGE, metavar="LO,HI", help="NASA-TLX (paper: 0,100)"
    )
    p.add_argument(
        "--tlx-performance",
        choices=("standard", "reversed"),
        default="standard",
        help="standard: 0 = perfect, 100 = failure (NASA's form); reversed: 100 = perfect, flipped for the "
        "raw TLX",
    )
    p.add_argument(
        "--lower-better",
        type=_names,
        default=(),
        metavar="MEASURE,...",
        help="Likert scales where a low rating is the good one (for Table III's bold)",
    )
    p.add_argument(
        "--drop-incomplete",
        action="store_true",
        help="leave out participants missing a condition or a value (a warning lists them), not fail",
    )
    p.set_defaults(func=_analyze)


def _names(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    lowered = [n.lower() for n in names]
    if not names or len(set(lowered)) != len(lowered):
        raise argparse.ArgumentTypeError(f"{text!r}: give distinct names separated by commas")
    return names


def _range(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: write LO,HI, e.g. 0,10") from None
    if not lo < hi:
        raise argparse.ArgumentTypeError(f"{text!r}: LO must be below HI")
    return lo, hi


def _analyze(args: argparse.Namespace) -> int:
    from ahead.study.analyze import Options, run_analysis

    options = Options(
        conditions=args.conditions,
        likert_range=args.likert_range,
        tlx_range=args.tlx_range,
        tlx_performance=args.tlx_performance,
        lower_better=frozenset(n.lower() for n in args.lower_better),
        drop_incomplete=args.drop_incomplete,
    )
    study, report = run_analysis(args.csv, react=args.react, out=args.out, options=options)
    for warning in study.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    print(f"{len(study.participants)} participants x {len(study.conditions)} conditions\n")
    print(report.table)
    if report.differ:
        print(
            "Pairs that differ (Wilcoxon signed-rank, Holm-corrected, where Friedman's test is significant):"
        )
        print("\n".join(f"  {line}" for line in report.differ))
    print(f"\nfull report: {report.path}")
    return 0


def _study(args: argparse.Namespace) -> int:
    from ahead.study.command import run_study

    run_study(
        load_service_config(args),
        participants=args.participants,
        trials=args.trials,
        jobs=args.jobs,
        out=args.out,
        seed=args.seed,
        population=args.population,
    )
    # The headline (reaction times) on the terminal; the rest stays in the report.
    report = (args.out / "report.md").read_text()
    print(report[report.index("## Reaction time") : report.index("## Task success")].rstrip())
    print(f"\nfull report: {args.out / 'report.md'}")
    return 0
