"""The paper's offline evaluation (IV-A): 5-fold leave-one-subject-out over Nearest, Unified, Decoupled.

Each fold trains the learned models on four participants and predicts every window of the fifth; the
held-out predictions of all folds are pooled and scored with :mod:`ahead.eval.metrics`. Accuracies
and curves use the protocol's stride-5 windows; Lead50 and Flip use every window (stride 1), so
"six consecutive windows" is 0.1 s at 60 Hz as in the paper.

Fold checkpoints and predictions are kept under ``OUT/folds/``: a rerun with the same training
settings reuses them, so an interrupted evaluation resumes where it stopped.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ahead.core.hand import PALM21
from ahead.data.windows import WindowSet
from ahead.eval.metrics import PhaseMetrics, phase_metrics
from ahead.eval.report import plot_curves, summary, table_markdown, thresholds
from ahead.model.net import Target

METHODS = ("nearest", "goal", "unified", "decoupled", "relational")
ANALYTIC = ("nearest", "goal")  # no network to train; goal's few parameters are fitted per fold
TARGETS: tuple[Target, ...] = ("object", "slot")
PROTOCOL_STRIDE = 5


@dataclass
class EvalResult:
    results: dict[str, dict[str, PhaseMetrics]]
    per_fold: dict[str, dict[str, dict[str, float]]]  # method -> participant -> metric -> value
    thresholds: dict[str, dict[str, float | None]]
    report: Path


def nearest_probs(windows: WindowSet, target: Target, rows: npt.NDArray[np.bool_]) -> npt.NDArray[np.float32]:
    """The Nearest heuristic as one-hot probabilities: the candidate whose centroid is nearest the palm."""
    entities, mask, _ = windows.candidates(target)
    palm = windows.hand[rows, -1, PALM21]
    d = np.linalg.norm(entities[rows, :, :3] - palm[:, None, :], axis=-1)
    d[~mask[rows]] = np.inf
    probs = np.zeros(d.shape, dtype=np.float32)
    probs[np.arange(len(d)), d.argmin(axis=1)] = 1.0
    return probs


def score(
    windows: WindowSet,
    target: Target,
    rows: npt.NDArray[np.bool_],
    probs: npt.NDArray[np.float32],
    rank: npt.NDArray[np.int64],
) -> PhaseMetrics:
    entities, mask, tgt = windows.candidates(target)
    if target == "object":
        distance, tte = windows.dist_object, windows.time_to_grasp
    else:
        distance, tte = windows.dist_slot, windows.time_to_release
    return phase_metrics(
        probs,
        mask[rows],
        tgt[rows],
        entities[rows, :, :3],
        distance[rows].astype(np.float64),
        tte[rows],
        windows.episode[rows],
        windows.t_end[rows],
        eval_rows=(rank[rows] % PROTOCOL_STRIDE) == 0,
    )


def run_loso(
    windows: WindowSet,
    out: Path,
    *,
    methods: Sequence[str] = METHODS,
    train_config: Any = None,
    progress: bool = True,
    jobs: int = 1,
    log: Callable[[str], None] = print,
) -> EvalResult:
    """Run the evaluation; write ``report.md``, ``metrics.json``, ``thresholds.json`` and plots to ``out``."""
    # torch is only needed for the learned methods: Nearest alone runs without it.
    from ahead.model.train import TrainConfig, phase_rows, window_rank

    unknown = set(methods) - set(METHODS)
    if unknown:
        raise ValueError(f"unknown methods {sorted(unknown)}; choose from {', '.join(METHODS)}")
    base = train_config if train_config is not None else TrainConfig()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rank = window_rank(windows)
    participants = sorted(set(windows.participant.tolist()))
    if len(participants) < 2:
        raise ValueError(
            f"leave-one-subject-out needs at least two participants, the windows have {participants}"
        )
    rows = {t: phase_rows(windows, t) for t in TARGETS}
    probs: dict[str, dict[Target, npt.NDArray[np.float32]]] = {}
    for method in methods:
        probs[method] = {}
        for t in TARGETS:
            if method == "nearest":
                probs[method][t] = nearest_probs(windows, t, rows[t])
            else:
                probs[method][t] = np.full((int(rows[t].sum()), windows.objects.shape[1]), np.nan, np.float32)
    started = time.perf_counter()
    learned = [m for m in methods if m not in ANALYTIC]
    if jobs > 1 and learned:
        # Each spec is stored with threads=1 by the workers: evaluate with the same settings.
        base = base.model_copy(update={"threads": 1})
        _train_parallel(
            windows,
            [s for p in participants for m in learned for s in _fold_specs(m, p, base, out)],
            jobs,
            log,
        )
    for k, held_out in enumerate(participants):
        for method in methods:
            if method == "nearest":
                continue
            log(f"fold {k + 1}/{len(participants)} (held out {held_out}): {method}")
            if method == "goal":  # fitted on the four training participants only
                from ahead.eval.goalfit import fit_goal, goal_probs

                model = fit_goal(windows, exclude=[held_out])
                for t in TARGETS:
                    held = windows.participant[rows[t]] == held_out
                    probs[method][t][held] = goal_probs(
                        windows, t, rows[t] & (windows.participant == held_out), model
                    )
                continue
            for t, p in _fold_predictions(windows, method, held_out, base, out, progress, log).items():
                held = windows.participant[rows[t]] == held_out
                probs[method][t][held] = p
        log(f"fold {k + 1} done after {(time.perf_counter() - started) / 60:.1f} min")
    results: dict[str, dict[str, PhaseMetrics]] = {
        m: {t: score(windows, t, rows[t], probs[m][t], rank) for t in TARGETS} for m in methods
    }
    per_fold = _per_fold(windows, rows, probs, rank, participants)
    chosen = next((m for m in ("relational", "decoupled") if m in results), methods[-1])
    limits = thresholds(results[chosen])
    report = _write_report(out, results, per_fold, limits, chosen, base, windows)
    return EvalResult(results, per_fold, limits, report)


@dataclass(frozen=True)
class _Spec:
    """One model of one fold: what to train and where its checkpoint lives."""

    config: Any  # TrainConfig
    targets: tuple[Target, ...]
    checkpoint: Path


def _fold_specs(method: str, held_out: str, base: Any, out: Path) -> list[_Spec]:
    folder = out / "folds" / held_out
    if method == "unified":
        models = [(base.model.model_copy(update={"kind": "unified", "target": None}), TARGETS, method)]
    else:
        kind = "relational" if method == "relational" else "decoupled"
        models = [
            (base.model.model_copy(update={"kind": kind, "target": t}), (t,), f"{method}-{t}")
            for t in TARGETS
        ]
    return [
        _Spec(base.model_copy(update={"model": args, "exclude": (held_out,)}), targets, folder / f"{name}.pt")
        for args, targets, name in models
    ]


def _load_current(spec: _Spec, log: Callable[[str], None]) -> Any:
    """The fold model if its checkpoint exists and was trained with these settings, else None."""
    from ahead.model.checkpoint import load_checkpoint

    if not spec.checkpoint.exists():
        return None
    net, meta = load_checkpoint(spec.checkpoint)
    if meta.get("train") != json.loads(spec.config.model_dump_json()):
        log(f"  {spec.checkpoint} was trained with other settings: training again")
        return None
    log(f"  reusing {spec.checkpoint}")
    return net


_SHARED: dict[str, WindowSet] = {}


def _train_in_worker(spec: _Spec) -> str:
    from ahead.model.train import train

    train(spec.config, _SHARED["windows"], out=spec.checkpoint, progress=False, log=lambda s: None)
    return str(spec.checkpoint)


def _train_parallel(windows: WindowSet, specs: list[_Spec], jobs: int, log: Callable[[str], None]) -> None:
    """Train the missing fold models in ``jobs`` processes of one torch thread each.

    Workers are forked, so they share the parent's windows without copying them; the parent has not
    run a torch operation yet, so no thread pool is forked half-initialised.
    """
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    todo = [s for s in specs if _load_current(s, lambda _: None) is None]
    if not todo:
        return
    log(f"training {len(todo)} fold models in {jobs} processes")
    _SHARED["windows"] = windows
    single = [_Spec(s.config.model_copy(update={"threads": 1}), s.targets, s.checkpoint) for s in todo]
    with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("fork")) as pool:
        futures = [pool.submit(_train_in_worker, s) for s in single]
        for k, fut in enumerate(as_completed(futures), 1):
            log(f"  [{k}/{len(todo)}] {fut.result()}")
    _SHARED.clear()


def _fold_predictions(
    windows: WindowSet,
    method: str,
    held_out: str,
    base: Any,
    out: Path,
    progress: bool,
    log: Callable[[str], None],
) -> dict[Target, npt.NDArray[np.float32]]:
    from ahead.model.train import phase_rows, predict, train

    predictions: dict[Target, npt.NDArray[np.float32]] = {}
    for spec in _fold_specs(method, held_out, base, out):
        net = _load_current(spec, log)
        if net is None:
            net = train(
                spec.config, windows, out=spec.checkpoint, progress=progress, log=lambda s: log("  " + s)
            ).net
        for t in spec.targets:
            held = phase_rows(windows, t) & (windows.participant == held_out)
            predictions[t] = predict(net, windows, t, held)
    return predictions


def _per_fold(
    windows: WindowSet,
    rows: dict[Target, npt.NDArray[np.bool_]],
    probs: dict[str, dict[Target, npt.NDArray[np.float32]]],
    rank: npt.NDArray[np.int64],
    participants: list[str],
) -> dict[str, dict[str, dict[str, float]]]:
    from ahead.eval.metrics import correctness

    table: dict[str, dict[str, dict[str, float]]] = {}
    for method, by_target in probs.items():
        table[method] = {}
        for p in participants:
            cells: dict[str, float] = {}
            for t in TARGETS:
                r = rows[t]
                keep = (windows.participant[r] == p) & (rank[r] % PROTOCOL_STRIDE == 0)
                ent, mask, tgt = windows.candidates(t)
                top1, top3 = correctness(
                    by_target[t][keep], mask[r][keep], tgt[r][keep], ent[r][keep][:, :, :3]
                )
                cells[f"{t}_top1"], cells[f"{t}_top3"] = float(top1.mean()), float(top3.mean())
            table[method][p] = cells
    return table


def _write_report(
    out: Path,
    results: dict[str, dict[str, PhaseMetrics]],
    per_fold: dict[str, dict[str, dict[str, float]]],
    limits: dict[str, dict[str, float | None]],
    chosen: str,
    base: Any,
    windows: WindowSet,
) -> Path:
    plots = plot_curves(results, out)
    data = summary(results)
    data["per_fold"] = per_fold
    data["thresholds"] = {"method": chosen, **limits}
    data["train"] = json.loads(base.model_dump_json())
    (out / "metrics.json").write_text(json.dumps(data, indent=1))
    (out / "thresholds.json").write_text(json.dumps({"method": chosen, **limits}, indent=1))
    n_obj = windows.object_mask.sum(1)
    n_slot = windows.slot_mask.sum(1)
    who = sorted(set(windows.participant.tolist()))
    lines = [
        "# Offline intent evaluation (5-fold leave-one-subject-out)",
        "",
        f"{len(np.unique(windows.episode))} episodes, participants {', '.join(who)}; "
        f"objects per scene {n_obj.mean():.2f} ± {n_obj.std():.2f}, "
        f"slots {n_slot.mean():.2f} ± {n_slot.std():.2f} (per window). "
        "Accuracy and Cross over stride-5 windows; Lead50 and Flip over every window.",
        "",
        table_markdown(results),
        "",
        "## Per held-out participant (Top-1 / Top-3)",
        "",
        "| Method | Participant | Obj | Slot |",
        "|---|---|---|---|",
    ]
    for method, by_p in per_fold.items():
        for p, c in by_p.items():
            obj = f"{c['object_top1']:.2f}/{c['object_top3']:.2f}"
            lines.append(f"| {method} | {p} | {obj} | {c['slot_top1']:.2f}/{c['slot_top3']:.2f} |")
    lines += ["", f"## Controller thresholds ({chosen}, distance where accuracy reaches 0.8)", ""]
    for t, v in limits.items():
        lines.append(f"- {t}: d_top1 = {_m(v['d_top1'])}, d_top3 = {_m(v['d_top3'])}")
    lines += ["", *[f"![{p.stem}]({p.name})" for p in plots], ""]
    report = out / "report.md"
    report.write_text("\n".join(lines))
    return report


def _m(v: float | None) -> str:
    return "none (never reliable)" if v is None else f"{v:.3f} m"
