"""Training throughput of the intent model on the CPU: windows/s of forward + backward, with the GATv2 hand
encoder as it is now (:class:`ahead.model.layers.GATv2`) against the previous implementation
(:class:`ahead.model.layers.GATv2Reference`), both measured in the same run on the same weights.

1. The whole model (decoupled object model, ``ModelArgs()`` defaults: D = 128, 4 heads), a batch of 100
   random windows of the right shapes, forward + cross-entropy + backward as ``ahead train`` runs it:
   as 4 micro-batches of 25 (gradients accumulated, the default ``micro_batch``) and as one batch of
   100, in float32 and under bfloat16 autocast (``bf16``, the training default). The implementations
   take turns within every round, so a load that changes during the run hits both alike.
2. The two GATv2 layers alone (gat1 -> ReLU -> gat2 on 25 windows = 750 hand graphs), forward + backward.
3. The batch preparation of one micro-batch (gather + augmentation, ``ahead.model.batches.Tensors``),
   which runs on the training thread between micro-batches: its share of a step says whether moving it
   off the critical path could pay.
4. Optionally (``--compile``) the new model under ``torch.compile``: compile time and throughput.
5. The model the service ships (``kind: relational``, fp32, one batch of 100) against the paper model
   with the previous GATv2 at today's training default (bf16, 4 x 25), interleaved in the same run.

Each number is the median over ``--rounds`` rounds after one warm-up round (best also kept); wall time,
and the process CPU time beside it (the two differ when other work shares the cores).

    python bench/train.py [--rounds 3] [--threads 1] [--precision fp32 bf16] [--compile]
                          [--out bench/results/train.json]

Target (issue: training that uses the machine): >= 3x the previous implementation's windows/s.
"""

from __future__ import annotations

import argparse
import copy
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import Tensor, nn

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from _machine import cpu_model, write_result  # noqa: E402

from ahead.model.layers import GATv2, GATv2Reference, hand_edges  # noqa: E402
from ahead.model.net import IntentNet, ModelArgs, build  # noqa: E402

BATCH, MICRO = 100, 25


def with_reference_layers(net: IntentNet) -> IntentNet:
    """A copy of ``net`` whose two GATv2 layers are the previous implementation, same weights."""
    ref = copy.deepcopy(net)
    src, dst = hand_edges()
    for name in ("gat1", "gat2"):
        layer = getattr(ref.hand, name)
        old = GATv2Reference(layer.in_dim, layer.out_dim, layer.heads, src, dst)
        old.load_state_dict(layer.state_dict())
        setattr(ref.hand, name, old)
    return ref


def random_windows(n: int, entity_dim: int, seed: int = 0) -> dict[str, Tensor]:
    g = torch.Generator().manual_seed(seed)
    mask = torch.rand(n, 10, generator=g) < 0.5
    mask[:, :3] = True  # at least three candidates; the target is one of them
    return {
        "hand": torch.randn(n, 30, 21, 3, generator=g) * 0.3,
        "head": torch.randn(n, 30, 6, generator=g),
        "entities": torch.randn(n, 10, entity_dim, generator=g),
        "mask": mask,
        "target": torch.randint(0, 3, (n,), generator=g),
    }


def fwd_bwd(net: Callable[..., Tensor], b: dict[str, Tensor], micro: int, bf16: bool) -> None:
    """One batch: forward + summed cross-entropy + backward per micro-batch, as training runs it."""
    if isinstance(net, nn.Module):
        net.zero_grad(set_to_none=True)
    n = int(b["hand"].shape[0])
    for m in range(0, n, micro):
        sl = slice(m, m + micro)
        with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
            logits = net(b["hand"][sl], b["head"][sl], b["entities"][sl], b["mask"][sl]).float()
        loss = nn.functional.cross_entropy(logits, b["target"][sl], reduction="sum")
        (loss / n).backward()  # type: ignore[no-untyped-call]


def interleaved(fns: dict[str, Callable[[], object]], rounds: int) -> dict[str, dict[str, float]]:
    """Wall and CPU seconds of every ``fn``, taking turns within each round, after one warm-up round."""
    wall: dict[str, list[float]] = {k: [] for k in fns}
    cpu: dict[str, list[float]] = {k: [] for k in fns}
    for r in range(rounds + 1):
        for k, fn in fns.items():
            c0, t0 = time.process_time(), time.perf_counter()
            fn()
            t1, c1 = time.perf_counter(), time.process_time()
            if r > 0:
                wall[k].append(t1 - t0)
                cpu[k].append(c1 - c0)
    return {
        k: {
            "wall_s_median": statistics.median(wall[k]),
            "wall_s_best": min(wall[k]),
            "cpu_s_median": statistics.median(cpu[k]),
        }
        for k in fns
    }


def model_throughput(nets: dict[str, nn.Module], precisions: list[str], rounds: int) -> list[dict[str, Any]]:
    b = random_windows(BATCH, 27)
    fns: dict[str, Callable[[], object]] = {}
    for impl, net in nets.items():
        for precision in precisions:
            for mode, micro in (("micro_4x25", MICRO), ("single_100", BATCH)):
                key = f"{impl}|{precision}|{mode}"
                fns[key] = partial(fwd_bwd, net, b, micro, precision == "bf16")
    times = interleaved(fns, rounds)
    rows = []
    for key, t in times.items():
        impl, precision, mode = key.split("|")
        rows.append(
            {
                "implementation": impl,
                "precision": precision,
                "batches": mode,
                "windows_per_s": round(BATCH / t["wall_s_median"], 1),
                "windows_per_s_best": round(BATCH / t["wall_s_best"], 1),
                "ms_per_100_windows": round(1000 * t["wall_s_median"], 1),
                "cpu_ms_per_100_windows": round(1000 * t["cpu_s_median"], 1),
            }
        )
    return rows


def layer_time(net: IntentNet, rounds: int) -> list[dict[str, Any]]:
    """The two GATv2 layers alone on one micro-batch (750 graphs), float32, forward + backward."""
    ref = with_reference_layers(net)
    x = torch.randn(MICRO, 30, 21, 3) * 3.0
    grad = torch.randn(MICRO, 30, 21, net.args.dim)

    def run(g1: nn.Module, g2: nn.Module) -> None:
        g2(torch.relu(g1(x))).backward(grad)

    fns: dict[str, Callable[[], object]] = {
        "reference": lambda: run(ref.hand.gat1, ref.hand.gat2),
        "new": lambda: run(net.hand.gat1, net.hand.gat2),
    }
    times = interleaved(fns, rounds)
    return [
        {
            "implementation": k,
            "ms_per_25_windows": round(1000 * t["wall_s_median"], 1),
            "cpu_ms_per_25_windows": round(1000 * t["cpu_s_median"], 1),
        }
        for k, t in times.items()
    ]


def data_prep_time(rounds: int) -> dict[str, Any] | None:
    """Gather + augmentation of one micro-batch of 25 from 20 000 windows (``Tensors.batch``)."""
    try:
        from ahead.data.windows import WindowSet
        from ahead.model.batches import AugmentConfig, Tensors
    except ImportError:  # the batch code moved: nothing to measure
        return None
    from dataclasses import fields

    n = 20_000
    rng = np.random.default_rng(0)
    shapes: dict[str, tuple[tuple[int, ...], Any]] = {
        "hand": ((n, 30, 21, 3), np.float32),
        "head": ((n, 30, 6), np.float32),
        "objects": ((n, 10, 27), np.float32),
        "slots": ((n, 10, 4), np.float32),
    }
    arrays: dict[str, Any] = {k: rng.normal(size=s).astype(dt) for k, (s, dt) in shapes.items()}
    mask = rng.random((n, 10)) < 0.5
    mask[:, :3] = True
    arrays |= {"object_mask": mask, "slot_mask": mask.copy()}
    arrays |= {"object_target": np.zeros(n, np.int64), "slot_target": np.zeros(n, np.int64)}
    for f in fields(WindowSet):
        if f.name not in arrays:
            arrays[f.name] = np.zeros(n, np.str_ if f.name == "participant" else np.int64)
    arrays["phase"] = np.zeros(n, np.int8)
    tensors = Tensors(WindowSet(**arrays))
    aug, gen = AugmentConfig(), torch.Generator().manual_seed(0)
    order = torch.randperm(n, generator=gen)
    times = []
    for r in range(20 * rounds):
        idx = order[(r * MICRO) % n :][:MICRO]
        t0 = time.perf_counter()
        tensors.batch(idx, aug, gen)
        times.append(time.perf_counter() - t0)
    return {"ms_per_25_windows": round(1000 * statistics.median(times), 3), "calls": len(times)}


def compiled_throughput(net: IntentNet, rounds: int) -> dict[str, Any]:
    b = random_windows(BATCH, 27)
    compiled: Callable[..., Tensor] = torch.compile(net)
    t0 = time.perf_counter()
    fwd_bwd(compiled, b, MICRO, False)
    compile_s = time.perf_counter() - t0
    times = interleaved(
        {
            "eager": lambda: fwd_bwd(net, b, MICRO, False),
            "compiled": lambda: fwd_bwd(compiled, b, MICRO, False),
        },
        rounds,
    )
    return {
        "precision": "fp32",
        "batches": "micro_4x25",
        "compile_and_first_batch_s": round(compile_s, 1),
        "eager_windows_per_s": round(BATCH / times["eager"]["wall_s_median"], 1),
        "compiled_windows_per_s": round(BATCH / times["compiled"]["wall_s_median"], 1),
    }


def shipped_throughput(ref: IntentNet, rounds: int) -> dict[str, Any]:
    """The model the service ships (``kind: relational``, configs/train-relational.yaml: fp32, one batch
    of 100) against the reference paper model at today's training default (bf16, 4 x 25), interleaved
    in the same run on 1 thread."""
    rel = build(ModelArgs(kind="relational", target="object")).train()
    b = random_windows(BATCH, 27)
    times = interleaved(
        {
            "reference": partial(fwd_bwd, ref, b, MICRO, True),
            "relational": partial(fwd_bwd, rel, b, BATCH, False),
        },
        rounds,
    )
    wps = {k: round(BATCH / t["wall_s_median"], 1) for k, t in times.items()}
    return {
        "reference_paper_model_bf16_4x25_windows_per_s": wps["reference"],
        "relational_fp32_1x100_windows_per_s": wps["relational"],
        "speedup": round(wps["relational"] / wps["reference"], 2),
    }


def equal_outputs(net: IntentNet, ref: IntentNet) -> float:
    """Largest logit difference of the two implementations in eval mode (same weights)."""
    b = random_windows(8, 27, seed=1)
    net.eval()
    ref.eval()
    with torch.no_grad():
        diff = net(b["hand"], b["head"], b["entities"], b["mask"]) - ref(
            b["hand"], b["head"], b["entities"], b["mask"]
        )
    net.train()
    ref.train()
    return float(diff.abs().max())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=3, help="timed rounds (after one warm-up round)")
    ap.add_argument("--threads", type=int, nargs="+", default=[1], help="torch intra-op thread counts")
    ap.add_argument("--precision", nargs="+", choices=["fp32", "bf16"], default=["fp32", "bf16"])
    ap.add_argument("--compile", action="store_true", help="also time torch.compile (minutes to compile)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "train.json")
    args = ap.parse_args()

    load_before = os.getloadavg()
    torch.manual_seed(args.seed)
    net = build(ModelArgs())
    assert isinstance(net, IntentNet) and isinstance(net.hand.gat1, GATv2)
    net.train()
    ref = with_reference_layers(net)
    max_diff = equal_outputs(net, ref)
    saved_threads = torch.get_num_threads()
    runs = []
    for threads in args.threads:
        torch.set_num_threads(threads)
        rows = model_throughput({"reference": ref, "new": net}, args.precision, args.rounds)
        by = {(r["implementation"], r["precision"], r["batches"]): r for r in rows}
        speedup = {
            f"{p}|{m}": round(
                by[("new", p, m)]["windows_per_s"] / by[("reference", p, m)]["windows_per_s"], 2
            )
            for (impl, p, m) in by
            if impl == "new"
        }
        runs.append(
            {
                "threads": threads,
                "model": rows,
                "speedup_new_over_reference": speedup,
                "gat_layers": layer_time(net, args.rounds),
            }
        )
    torch.set_num_threads(1)
    shipped = shipped_throughput(ref, args.rounds)
    data = data_prep_time(args.rounds)
    compiled = compiled_throughput(net, args.rounds) if args.compile else None
    torch.set_num_threads(saved_threads)
    load_after = os.getloadavg()

    # The training default: bf16 autocast, micro-batches of 25, on 1 thread where measured.
    first = runs[0]
    best_new = max(
        (r for r in first["model"] if r["implementation"] == "new"), key=lambda r: r["windows_per_s"]
    )
    default_key = "bf16|micro_4x25" if "bf16" in args.precision else "fp32|micro_4x25"
    ref_default = next(
        r
        for r in first["model"]
        if r["implementation"] == "reference" and f"{r['precision']}|{r['batches']}" == default_key
    )
    overall = round(best_new["windows_per_s"] / ref_default["windows_per_s"], 2)
    result = {
        "benchmark": "intent model training: forward + backward windows/s, new GATv2 vs the previous one",
        "machine": {
            "cpu": cpu_model(),
            "arch": platform.machine(),
            "cores": os.cpu_count(),
            "python": platform.python_version(),
            "torch": torch.__version__,
            "numpy": np.__version__,
            "load_average_1m_before_after": [round(load_before[0], 2), round(load_after[0], 2)],
        },
        "model": "decoupled object model, ModelArgs() defaults (D=128, 4 heads), random windows",
        "batch": BATCH,
        "micro_batch": MICRO,
        "rounds": args.rounds,
        "max_logit_difference_new_vs_reference": max_diff,
        "runs": runs,
        "data_preparation": data,
        "torch_compile": compiled,
        "shipped_relational_model": shipped,
        "overall": {
            "reference_training_default": ref_default,
            "best_new": best_new,
            "speedup": overall,
        },
        "target": {"speedup_at_least": 3.0},
        "meets_target": overall >= 3.0,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }

    print(f"machine: {result['machine']['cpu']}, {os.cpu_count()} cores, load {load_before[0]:.2f} at start")
    print(f"new vs reference logits (eval, same weights): max |diff| {max_diff:.2e}")
    for run in runs:
        print(f"\n{run['threads']} thread(s): windows/s, forward + backward (median of {args.rounds})")
        print(f"{'implementation':>15} {'precision':>9} {'batches':>11} {'windows/s':>10} {'cpu ms/100':>11}")
        for r in run["model"]:
            print(
                f"{r['implementation']:>15} {r['precision']:>9} {r['batches']:>11} "
                f"{r['windows_per_s']:>10.1f} {r['cpu_ms_per_100_windows']:>11.0f}"
            )
        print(
            "speed-up, new over reference:",
            ", ".join(f"{k} {v:.2f}x" for k, v in run["speedup_new_over_reference"].items()),
        )
        gl = {r["implementation"]: r for r in run["gat_layers"]}
        print(
            f"GATv2 layers alone, 25 windows fp32: reference {gl['reference']['ms_per_25_windows']:.0f} ms, "
            f"new {gl['new']['ms_per_25_windows']:.0f} ms "
            f"({gl['reference']['ms_per_25_windows'] / gl['new']['ms_per_25_windows']:.2f}x)"
        )
    if data is not None:
        print(
            f"\nbatch preparation (gather + augmentation): {data['ms_per_25_windows']:.2f} ms per 25 windows"
        )
    if compiled is not None:
        print(
            f"torch.compile (new, fp32, 4x25): {compiled['compiled_windows_per_s']:.1f} windows/s vs eager "
            f"{compiled['eager_windows_per_s']:.1f}; "
            f"compile + first batch {compiled['compile_and_first_batch_s']:.0f} s"
        )
    print(
        f"\noverall: best new ({best_new['precision']}, {best_new['batches']}) "
        f"{best_new['windows_per_s']:.1f} windows/s vs the reference at the training default ({default_key}) "
        f"{ref_default['windows_per_s']:.1f}: {overall:.2f}x; target >= 3x "
        f"{'met' if result['meets_target'] else 'NOT met'}"
    )
    rel_wps = shipped["relational_fp32_1x100_windows_per_s"]
    ref_wps = shipped["reference_paper_model_bf16_4x25_windows_per_s"]
    print(
        f"the shipped relational model (fp32, 1x100): {rel_wps:.1f} windows/s vs the paper model at "
        f"today's default {ref_wps:.1f}: {shipped['speedup']:.1f}x"
    )
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
