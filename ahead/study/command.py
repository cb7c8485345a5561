"""`ahead study`: run the simulated user study and write its report (``report.md``, ``results.json``,
``react.png``).

Participants are drawn from the synthetic population (``random:<seed>``), so none of them is one of the
five operators the shipped model was trained on, as the paper's study participants were new people.
Participants run in parallel processes (``--jobs``); conditions follow a balanced Latin square.
"""

from __future__ import annotations

import itertools
import json
import math
import multiprocessing as mp
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from ahead.config import AheadConfig
from ahead.study.report import box_plots, posthoc_table, react_table
from ahead.study.run import CONDITIONS, LABELS, PAPER_REACT, RATE_HZ, run_participant
from ahead.study.stats import describe, friedman, order_for
from ahead.synth.participants import participant

TARGET_REACT: dict[str, float] = {"React_obj [s]": 0.9, "React_slot [s]": 0.8}


def _one(args: tuple[AheadConfig, str, list[str], int, int]) -> list[dict[str, Any]]:
    config, who, order, trials, seed = args
    records = run_participant(config, participant(who), order, trials=trials, seed=seed)
    return [r.to_json() for r in records]


def run_study(
    config: AheadConfig,
    *,
    participants: int,
    trials: int,
    jobs: int,
    out: Path,
    seed: int = 1000,
    population: str = "random",
) -> dict[str, Any]:
    """Run every participant x condition; returns (and writes) the results. ``population``: random,
    broad or a held-out family (``ahead.synth.participants.FAMILIES``)."""
    if participants < 2:
        raise ValueError("a within-subject study needs at least 2 participants (the paper had 15)")
    if not 1 <= trials <= 6:
        raise ValueError("trials: the study layout has 6 object -> slot pairs; choose 1 to 6")
    out.mkdir(parents=True, exist_ok=True)
    who = [f"{population}:{seed + i}" for i in range(participants)]
    participant(who[0])  # an unknown population fails here, naming the valid ones, not in a worker
    tasks = [(config, w, order_for(i, CONDITIONS), trials, seed + 17 * i) for i, w in enumerate(who)]
    start = time.perf_counter()
    rows: list[dict[str, Any]] = []
    bar = tqdm(total=len(tasks), desc="study", unit="participant")
    if jobs <= 1:
        for task in tasks:
            rows += _one(task)
            bar.update()
    else:
        # spawn: each worker imports afresh (onnxruntime and MuJoCo do not like being forked warm).
        with ProcessPoolExecutor(jobs, mp_context=mp.get_context("spawn")) as pool:
            for fut in as_completed([pool.submit(_one, t) for t in tasks]):
                rows += fut.result()
                bar.update()
    bar.close()
    wall = time.perf_counter() - start
    simulated = sum(r["frames"] for r in rows) / RATE_HZ  # headset time the sessions spanned
    results = {
        "participants": who,
        "trials": trials,
        "wall_s": wall,
        "simulated_s": simulated,
        "conditions": rows,
    }
    (out / "results.json").write_text(json.dumps(results, indent=1))
    write_report(results, out)
    return results


def _per_participant(rows: Sequence[dict[str, Any]], who: Sequence[str], key: str) -> np.ndarray:
    """(participants x conditions) means of a per-trial value (NaN where none)."""
    data = np.full((len(who), len(CONDITIONS)), np.nan)
    for r in rows:
        values = [t[key] for t in r["trials"] if t[key] is not None]
        if values:
            data[who.index(r["participant"]), CONDITIONS.index(r["condition"])] = float(np.mean(values))
    return data


def summarise(results: dict[str, Any]) -> dict[str, Any]:
    rows, who = results["conditions"], results["participants"]
    react = {
        "React_obj [s]": _per_participant(rows, who, "react_obj"),
        "React_slot [s]": _per_participant(rows, who, "react_slot"),
    }
    completion = np.full((len(who), len(CONDITIONS)), np.nan)
    summary: dict[str, Any] = {"conditions": {}}
    for c in CONDITIONS:
        mine = [r for r in rows if r["condition"] == c]
        trials = [t for r in mine for t in r["trials"]]
        commits = [(t["object_id"], x) for t in trials for x in t["commits_obj"]]
        commits += [(t["slot_id"], x) for t in trials for x in t["commits_slot"]]
        wrong = sum(1 for want, got in commits if got != want)
        # issue 22's measure: trials in which the robot committed to a wrong object or slot at least once
        wrong_trials = sum(
            any(x != t["object_id"] for x in t["commits_obj"])
            or any(x != t["slot_id"] for x in t["commits_slot"])
            for t in trials
        )
        missing = {k: sum(t[k] is None for t in trials) for k in ("react_obj", "react_slot")}
        for r in mine:
            if r["completion_s"] is not None:
                completion[who.index(r["participant"]), CONDITIONS.index(c)] = r["completion_s"]
        summary["conditions"][c] = {
            "trials": len(trials),
            "success": sum(t["success"] for t in trials) / max(1, len(trials)),
            "commits": len(commits),
            "wrong_commits": wrong,
            "wrong_commit_rate": wrong / len(commits) if commits else 0.0,
            "wrong_commit_trials": wrong_trials,
            "wrong_commit_trial_rate": wrong_trials / max(1, len(trials)),
            "never_reacted": missing,
            **{
                k: dict(zip(("mean", "sd"), describe(v[:, CONDITIONS.index(c)]), strict=True))
                for k, v in react.items()
            },
        }
    summary["friedman"] = {k: friedman(v).__dict__ for k, v in react.items()}
    summary["react"] = react
    summary["completion"] = completion
    return summary


def write_report(results: dict[str, Any], out: Path) -> Path:
    s = summarise(results)
    react: dict[str, np.ndarray] = s["react"]
    names = [LABELS[c] for c in CONDITIONS]
    plot = box_plots(
        {**react, "Completion [s]": s["completion"]},
        names,
        out / "react.png",
        paper={k: list(v) for k, v in PAPER_REACT.items()},
    )
    means = {k: [s["conditions"][c][k]["mean"] for c in CONDITIONS] for k in react}
    ordered = {k: bool(all(a > b for a, b in itertools.pairwise(m))) for k, m in means.items()}
    ahead = s["conditions"]["ahead"]
    checks = [
        (
            f"AHEAD {k.split()[0]} at or below the paper's {TARGET_REACT[k]} s",
            math.isfinite(ahead[k]["mean"]) and ahead[k]["mean"] <= TARGET_REACT[k],
            f"{ahead[k]['mean']:.2f} s",
        )
        for k in react
    ]
    checks += [(f"order UI > Dwell > Nearest > AHEAD for {k.split()[0]}", ordered[k], "") for k in react]
    checks.append(
        (
            "100% task success in every condition",
            all(s["conditions"][c]["success"] == 1.0 for c in CONDITIONS),
            "",
        )
    )
    checks.append(
        (
            "AHEAD wrong-target commits under 2%",
            ahead["wrong_commit_rate"] < 0.02,
            f"{100 * ahead['wrong_commit_rate']:.1f}%",
        )
    )
    checks.append(
        (
            "AHEAD trials with a wrong-target commit at most 2%",
            ahead["wrong_commit_trial_rate"] <= 0.02,
            f"{100 * ahead['wrong_commit_trial_rate']:.1f}% "
            f"({ahead['wrong_commit_trials']} of {ahead['trials']})",
        )
    )
    n = len(results["participants"])
    pop = str(results["participants"][0]).partition(":")[0]
    lines = [
        "# Simulated user study (paper IV-B)",
        "",
        f"{n} simulated participants (unseen by the model: `{pop}:<seed>` draws from "
        f"{'the synthetic population' if pop == 'random' else 'the population or family ' + repr(pop)}) "
        f"x 4 interfaces x {results['trials']} objects into their slots on the study layout, conditions in a "
        f"balanced Latin-square order; {results['simulated_s'] / 60:.0f} min of simulated sessions in "
        f"{results['wall_s'] / 60:.1f} min of wall time "
        f"({results['simulated_s'] / results['wall_s']:.0f}x real time) "
        f"(`ahead study --participants {n} --trials {results['trials']}`).",
        "",
        "React is measured as in the paper: from the palm leaving a 0.1 m sphere around its start position "
        "to the robot's first motion toward the correct target (the TCP approaching the target's hover point "
        "at >= 0.05 m/s while the controller's goal is that target, or a preview that includes it). For the "
        "slot phase the start position is where the palm is when the robot holds the object (the simulated "
        "operator waits for it, as a person watching the twin would). See `ahead/study/run.py`.",
        "",
        "## Reaction time (Table III, React rows)",
        "",
        react_table(react, names),
        "",
        "Paper (15 real participants): "
        + "; ".join(f"{k}: " + ", ".join(f"{v:.1f}" for v in vals) for k, vals in PAPER_REACT.items()),
        "",
        "## Targets",
        "",
        "| target | met | value |",
        "|---|:---:|---|",
        *[f"| {name} | {'yes' if ok else 'no'} | {value} |" for name, ok, value in checks],
        "",
        "## Task success, wrong-target commits, completion",
        "",
        "| | " + " | ".join(names) + " |",
        "|---|" + "---|" * len(names),
        "| task success | "
        + " | ".join(f"{100 * s['conditions'][c]['success']:.0f}%" for c in CONDITIONS)
        + " |",
        "| commits (wrong) | "
        + " | ".join(
            f"{s['conditions'][c]['commits']} ({s['conditions'][c]['wrong_commits']})" for c in CONDITIONS
        )
        + " |",
        "| wrong-commit rate | "
        + " | ".join(f"{100 * s['conditions'][c]['wrong_commit_rate']:.1f}%" for c in CONDITIONS)
        + " |",
        "| trials with a wrong commit | "
        + " | ".join(
            "{:.1f}% ({})".format(
                100 * s["conditions"][c]["wrong_commit_trial_rate"], s["conditions"][c]["wrong_commit_trials"]
            )
            for c in CONDITIONS
        )
        + " |",
        "| completion [s] | "
        + " | ".join("{:.1f}±{:.1f}".format(*describe(s["completion"][:, j])) for j in range(len(CONDITIONS)))
        + " |",
        "| trials with no React (obj/slot) | "
        + " | ".join(
            f"{s['conditions'][c]['never_reacted']['react_obj']}/{s['conditions'][c]['never_reacted']['react_slot']}"
            for c in CONDITIONS
        )
        + " |",
        "",
        "Nearest follows the nearest object frame by frame, so every change of the nearest object is a "
        "commit (wrong commits are its nature, not a failure); UI and Dwell commit only to explicit "
        "selections.",
        "",
        "## Post-hoc tests (Wilcoxon signed-rank, Holm-corrected)",
        "",
        posthoc_table(react, names),
        "",
        f"![React and completion per condition]({plot.name})",
        "",
    ]
    path = out / "report.md"
    path.write_text("\n".join(lines))
    metrics = {k: v for k, v in s.items() if k not in ("react", "completion")}
    metrics["checks"] = [{"target": a, "met": b, "value": c} for a, b, c in checks]
    (out / "metrics.json").write_text(json.dumps(metrics, indent=1, default=float))
    return path
