"""Learning each operator while they work (issue 22): Top-1 on trials 1-5, 6-10, 11-20 (and 21-30) of
every held-out operator, the per-operator adapter on versus the global fusion gate, per held-out set
and family, object and slot phase.

Each operator's trials are replayed in the order performed; trial k is predicted with the gate the
adapter decided on trials 1..k-1 (refit, applied only while it beats the global gate on the
operator's left-out trials), exactly the decision the service makes (ahead.eval.adaptcurve). The
model's probabilities come from the checkpoints that the service's ONNX files were exported from.

    python bench/adapt.py [--set NAME=DIR ...] [--trials 20] [--jobs 2] [--out bench/results/adapt.json]

Targets: on the family the shipped model handles worst, trials 11-20 gain >= 0.05 Top-1; on the
best family they lose <= 0.01.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.core.adapt import AdaptConfig  # noqa: E402
from ahead.core.fusion import FusionModel  # noqa: E402
from ahead.eval.adaptcurve import OperatorCurve, operator_curve, summarise  # noqa: E402
from bench._machine import cpu_model, write_result  # noqa: E402

TEST = ROOT / "data" / "test"
DEFAULT_SETS = [
    "heldout",
    "others",
    "rate20",
    "rate90",
    "rigid",
    "dense-box",
    "dense-tray",
    "dense-shelf",
    *(f"fam-{f}" for f in ("drop", "controller", "packing", "mind", "hesitant", "gaze", "realistic")),
]


def phase_trials(windows: Any, target: str, probs_fn: Any, limit: int) -> dict[str, list[Any]]:
    """Per operator, the first ``limit`` trials of ``target``'s phase: (x, mask, target) each."""
    from ahead.eval.fusefit import window_inputs
    from ahead.model.rows import phase_rows

    rows = phase_rows(windows, target)
    x, mask = window_inputs(windows, target, rows, probs_fn(windows, target, rows))
    idx = np.flatnonzero(rows)
    _, _, tgt = windows.candidates(target)
    out: dict[str, list[Any]] = {}
    episodes = windows.episode[idx]
    for person in sorted(set(windows.participant[idx].tolist())):
        mine = windows.participant[idx] == person
        trials = []
        for ep in np.unique(episodes[mine])[:limit]:  # episode order is the order performed
            sel = np.flatnonzero(mine & (episodes == ep))
            trials.append((x[sel], mask[sel], int(tgt[idx[sel[0]]])))
        out[person] = trials
    return out


def _run(job: tuple[str, list[Any], Any, AdaptConfig]) -> OperatorCurve:
    person, trials, prior, config = job
    return operator_curve(person, trials, prior, config)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--set", dest="sets", action="append", metavar="NAME=DIR", help="default: data/test/*")
    ap.add_argument("--learned", default="weights/ahead-object.pt,weights/ahead-slot.pt")
    ap.add_argument("--fusion", type=Path, default=ROOT / "weights" / "fusion.json")
    ap.add_argument("--trials", type=int, default=20, help="trials per operator (the curve's length)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "adapt.json")
    ap.add_argument("--plot", type=Path, default=ROOT / "bench" / "results" / "adapt.png")
    args = ap.parse_args()

    from tqdm import tqdm

    from ahead.data.cache import cached_windows
    from ahead.eval.heldout import learned_predictor

    sets = dict(s.split("=", 1) for s in args.sets) if args.sets else {n: str(TEST / n) for n in DEFAULT_SETS}
    missing = [f"{n}={d}" for n, d in sets.items() if not (Path(d) / "dataset.json").exists()]
    if missing:
        raise SystemExit(f"no dataset at {', '.join(missing)}: run `make data/test/heldout/dataset.json`")
    obj, slot = (Path(p) for p in args.learned.split(","))
    probs_fn = learned_predictor({"object": obj, "slot": slot})
    gate = FusionModel.load(args.fusion)
    config = AdaptConfig()
    start = time.perf_counter()
    results: dict[str, Any] = {}
    curves_by: dict[tuple[str, str], list[OperatorCurve]] = {}
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for name, folder in sets.items():
            windows = cached_windows(Path(folder), progress=False)
            results[name] = {}
            for target in ("object", "slot"):
                per_op = phase_trials(windows, target, probs_fn, args.trials)
                jobs = [(p, t, gate.params(target), config) for p, t in per_op.items()]
                curves = list(
                    tqdm(pool.map(_run, jobs), total=len(jobs), desc=f"{name} {target}", unit="operator")
                )
                curves_by[(name, target)] = curves
                results[name][target] = summarise(curves)
    seconds = time.perf_counter() - start

    print(f"\nTop-1 adapted / global (gain) per trial bin, {args.trials} trials per operator")
    bins = [
        b for b in ("1-5", "6-10", "11-20", "21-30") if any(b in r[t] for r in results.values() for t in r)
    ]
    print(f"{'set':<16}{'phase':<8}" + "".join(f"{b:>22}" for b in bins))
    for name, per in results.items():
        for target, s in per.items():
            cells = [
                f"{s[b]['adapted']:.3f}/{s[b]['global']:.3f} ({s[b]['gain']:+.3f})" if b in s else "-"
                for b in bins
            ]
            print(f"{name:<16}{target:<8}" + "".join(f"{c:>22}" for c in cells))
    late = "11-20"
    families = {n: r for n, r in results.items() if n.startswith("fam-")} or results
    summary: dict[str, Any] = {}
    for target in ("object", "slot"):
        ranked = sorted((r[target][late]["global"], n) for n, r in families.items() if late in r[target])
        if not ranked:
            continue
        worst, best = ranked[0][1], ranked[-1][1]
        summary[target] = {
            "worst_family": worst,
            "worst_gain_11_20": families[worst][target][late]["gain"],
            "best_family": best,
            "best_gain_11_20": families[best][target][late]["gain"],
            "target_worst_gain_ge_0.05": families[worst][target][late]["gain"] >= 0.05,
            "target_best_loss_le_0.01": families[best][target][late]["gain"] >= -0.01,
        }
        print(
            f"{target}: worst family {worst} gains {summary[target]['worst_gain_11_20']:+.3f} on "
            f"trials 11-20 (target >= +0.05); best {best} {summary[target]['best_gain_11_20']:+.3f} "
            "(target >= -0.01)"
        )
    write_result(
        args.out,
        {
            "machine": cpu_model(),
            "learned": args.learned,
            "fusion": str(args.fusion),
            "adapt": vars(config),
            "trials_per_operator": args.trials,
            "seconds": seconds,
            "sets": results,
            "summary": summary,
        },
    )
    _plot(curves_by, args.plot)
    return 0


def _plot(curves_by: dict[tuple[str, str], list[OperatorCurve]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = sorted({n for n, _ in curves_by})
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, target in zip(axes, ("object", "slot"), strict=True):
        for name in names:
            curves = curves_by.get((name, target), [])
            if not curves:
                continue
            n = max(len(c.adapted) for c in curves)
            gain = [
                np.mean([c.adapted[k] - c.base[k] for c in curves if len(c.adapted) > k]) for k in range(n)
            ]
            smooth = np.convolve(gain, np.ones(5) / 5, mode="valid") if n >= 5 else gain
            ax.plot(np.arange(len(smooth)) + (5 if n >= 5 else 1), smooth, label=name, lw=1.2)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_title(f"{target}: Top-1 gain of the adapter (5-trial mean)")
        ax.set_xlabel("trial of the operator")
    axes[0].set_ylabel("adapted - global Top-1")
    axes[1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    raise SystemExit(main())
