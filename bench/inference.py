"""Latency of the learned intent model at batch 1, and of the whole per-frame path that serves it.

1. One forward pass per phase model (object, slot) at batch 1, as the ``ahead`` intent plugin runs it
   (ONNX Runtime on the CPU, inputs bound once, with 1 and with 2 intra-op threads). Baseline, in the
   same run: the same model in torch eager (``torch.no_grad``, ``torch.set_num_threads(1)`` and 2).
2. The per-frame path of the service with that plugin: ``Resampler.push`` + ``HeadCentric`` +
   ``AheadIntent.predict`` on a scripted pick-and-place stream (as ``bench/pipeline.py`` builds it),
   in the phase its events give (objects until a grasp, slots until the release).

The models are ``weights/ahead-object.onnx`` and ``weights/ahead-slot.onnx``; where those are absent,
the checkpoints in ``--checkpoint-dir`` are exported, and without that, freshly initialised models of
the paper's size (``ModelArgs()`` defaults, D = 128) are exported to a temporary folder: latency does
not depend on the weight values. The torch baseline is rebuilt from the ONNX file's ``ahead.model_args``.

    python bench/inference.py [--iterations 2000] [--out bench/results/inference.json]

Target (issue: learned intent model): model p50 < 1 ms on one core; per-frame path p99 < 3 ms.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from _machine import cpu_model, write_result  # noqa: E402

from ahead.scene_io import load_scene  # noqa: E402
from ahead.synth.scripted import scripted_trials  # noqa: E402

SCENE = ROOT / "configs" / "scenes" / "tabletop.yaml"
TARGETS = ("object", "slot")


def models_from(args: argparse.Namespace, tmp: Path) -> tuple[dict[str, Path], str]:
    """The ONNX file per target and a sentence on where it came from."""
    given = {"object": args.object_model, "slot": args.slot_model}
    if all(p.is_file() for p in given.values()):
        return given, f"trained models {given['object']} and {given['slot']}"
    from ahead.model.checkpoint import load_checkpoint
    from ahead.model.export import export_onnx
    from ahead.model.net import ModelArgs, build

    nets: dict[str, Any] = {}
    source = ""
    if args.checkpoint_dir is not None:
        for ckpt in sorted(Path(args.checkpoint_dir).glob("*.pt")):
            net, _ = load_checkpoint(ckpt)
            targets = TARGETS if net.args.kind == "unified" else (net.args.target,)
            for target in targets:
                nets.setdefault(target, (net, ckpt.name))
        if set(nets) != set(TARGETS):
            raise SystemExit(f"{args.checkpoint_dir}: no checkpoint for {set(TARGETS) - set(nets)}")
        source = f"checkpoints in {args.checkpoint_dir} ({nets['object'][1]}, {nets['slot'][1]}), exported"
    else:
        for target in TARGETS:
            nets[target] = (build(ModelArgs(target=target)), "fresh")
        source = (
            "freshly initialised models of the default size (ModelArgs(), D=128) exported to a temp dir: "
            f"{given['object']} / {given['slot']} are absent (latency does not depend on the weights)"
        )
    paths = {t: export_onnx(nets[t][0], t, tmp / f"ahead-{t}.onnx") for t in TARGETS}
    return paths, source


def timed(fn: Callable[[], object], iterations: int, warmup: int, budget_s: float) -> dict[str, Any]:
    """p50/p90/p99 (ms) of ``fn`` over ``iterations`` calls after ``warmup`` calls, stopping early
    once ``budget_s`` is spent (a contended machine can make some configurations very slow)."""
    for _ in range(warmup):
        fn()
    out = []
    deadline = time.perf_counter() + budget_s
    for _ in range(iterations):
        t0 = time.perf_counter_ns()
        fn()
        out.append(time.perf_counter_ns() - t0)
        if time.perf_counter() > deadline:
            break
    ms = np.array(out) / 1e6
    return {
        "n": len(ms),
        "p50_ms": round(float(np.percentile(ms, 50)), 4),
        "p90_ms": round(float(np.percentile(ms, 90)), 4),
        "p99_ms": round(float(np.percentile(ms, 99)), 4),
    }


def torch_forward(view: Any, tensors: list[Any]) -> object:
    import torch

    with torch.no_grad():
        return torch.softmax(view(*tensors), dim=-1)


def model_latency(
    paths: dict[str, Path], iterations: int, warmup: int, budget_s: float
) -> list[dict[str, Any]]:
    import onnx
    import torch
    from ahead_plugins.intent.learned import AheadConfig, AheadIntent

    from ahead.model.export import example_inputs
    from ahead.model.net import ModelArgs, PhaseView, build
    from ahead.plugins import Phase

    rows = []
    for target, path in paths.items():
        meta = {p.key: p.value for p in onnx.load(str(path), load_external_data=False).metadata_props}
        model_args = ModelArgs.model_validate_json(meta["ahead.model_args"])
        net = build(model_args).eval()
        view = PhaseView(net, target)
        hand, head, ents, mask = (a[0] for a in example_inputs(net, target, batch=1))
        row: dict[str, Any] = {"target": target, "model_args": model_args.model_dump(mode="json")}
        for threads in (1, 2):
            # The plugin's own session for this phase: its options, buffers and I/O binding.
            config = AheadConfig(object_model=paths["object"], slot_model=paths["slot"], threads=threads)
            served = AheadIntent(config).models[Phase(target)]
            row[f"ort_{threads}t"] = timed(
                partial(served, hand, head, ents, mask), iterations, warmup, budget_s
            )
        tensors = [torch.from_numpy(np.array(a)[None]) for a in (hand, head, ents, mask)]
        saved = torch.get_num_threads()
        for threads in (1, 2):
            torch.set_num_threads(threads)
            row[f"torch_{threads}t"] = timed(
                partial(torch_forward, view, tensors), iterations, warmup, budget_s
            )
        torch.set_num_threads(saved)
        row["torch_over_ort_p50_1t"] = round(row["torch_1t"]["p50_ms"] / row["ort_1t"]["p50_ms"], 2)
        row["torch_over_ort_p50_2t"] = round(row["torch_2t"]["p50_ms"] / row["ort_2t"]["p50_ms"], 2)
        rows.append(row)
    return rows


def baseline_latency(
    paths: dict[str, Path], iterations: int, warmup: int, budget_s: float
) -> dict[str, dict[str, Any]]:
    """ORT batch-1 forward of the baseline export (the paper's GATv2 model, ``weights/paper-*.onnx``),
    timed in the same run as the shipped models: the denominator of the speed-up."""
    from ahead_plugins.intent.learned import AheadConfig, AheadIntent

    from ahead.model.export import example_inputs
    from ahead.model.net import ModelArgs, build
    from ahead.plugins import Phase

    out = {}
    for target in TARGETS:
        served = AheadIntent(AheadConfig(object_model=paths["object"], slot_model=paths["slot"], threads=1))
        inputs = (a[0] for a in example_inputs(build(ModelArgs(target=target)), target, batch=1))
        out[target] = timed(partial(served.models[Phase(target)], *inputs), iterations, warmup, budget_s)
    return out


def pipeline_latency(paths: dict[str, Path], seconds: float) -> dict[str, Any]:
    """Resampler.push + HeadCentric + AheadIntent.predict per frame of a scripted stream, 60 Hz."""
    from ahead_plugins.intent.learned import AheadConfig, AheadIntent

    from ahead.core.resampler import Hold, Resampler
    from ahead.core.transform import HeadCentric
    from ahead.plugins import Phase
    from ahead.protocol.convert import frame_to_sample
    from ahead.protocol.messages import Event, Frame

    scene = load_scene(SCENE)
    pairs = list(zip(scene.object_ids, scene.slot_ids, strict=True)) * 4
    rate = 60.0
    stream: list[tuple[Any, Phase]] = []
    phase = Phase.OBJECT
    for m in scripted_trials(scene, pairs, rate_hz=rate):
        if isinstance(m, Event):
            phase = Phase.SLOT if m.kind == "grasp" else Phase.OBJECT if m.kind == "release" else phase
        elif isinstance(m, Frame):
            stream.append((frame_to_sample(m), phase))
    stream = stream[: int(rate * seconds)]
    resampler, transform = Resampler(), HeadCentric()
    plugin = AheadIntent(AheadConfig(object_model=paths["object"], slot_model=paths["slot"], threads=1))
    predicted: list[int] = []
    held = 0
    phases = {Phase.OBJECT: 0, Phase.SLOT: 0}
    for sample, ph in stream:
        t0 = time.perf_counter_ns()
        w = resampler.push(sample)
        if isinstance(w, Hold):
            held += 1
            continue
        plugin.predict(transform(w, scene), ph)
        predicted.append(time.perf_counter_ns() - t0)
        phases[ph] += 1
    warm = np.array(predicted[int(rate) :] if len(predicted) > 2 * rate else predicted) / 1e6
    return {
        "frames": len(stream),
        "frames_with_prediction": len(predicted),
        "frames_held": held,
        "predictions_by_phase": {p.value: n for p, n in phases.items()},
        "measured_after_first_second": len(warm),
        "p50_ms": round(float(np.percentile(warm, 50)), 4),
        "p90_ms": round(float(np.percentile(warm, 90)), 4),
        "p99_ms": round(float(np.percentile(warm, 99)), 4),
        "max_ms": round(float(warm.max()), 4),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--object-model", type=Path, default=ROOT / "weights" / "ahead-object.onnx")
    ap.add_argument("--slot-model", type=Path, default=ROOT / "weights" / "ahead-slot.onnx")
    ap.add_argument(
        "--checkpoint-dir", type=Path, help="export the *.pt checkpoints here if the .onnx are absent"
    )
    ap.add_argument("--baseline-object-model", type=Path, default=ROOT / "weights" / "paper-object.onnx")
    ap.add_argument("--baseline-slot-model", type=Path, default=ROOT / "weights" / "paper-slot.onnx")
    ap.add_argument("--iterations", type=int, default=2000, help="timed forward passes per configuration")
    ap.add_argument("--warmup", type=int, default=100)
    ap.add_argument("--budget", type=float, default=20.0, help="seconds at most per configuration")
    ap.add_argument("--stream-seconds", type=float, default=30.0, help="length of the scripted stream")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "inference.json")
    args = ap.parse_args()

    import onnxruntime
    import torch

    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        paths, source = models_from(args, Path(tmp))
        print(f"models: {source}")
        rows = model_latency(paths, args.iterations, args.warmup, args.budget)
        base_paths = {"object": args.baseline_object_model, "slot": args.baseline_slot_model}
        baseline = None
        if all(p.is_file() for p in base_paths.values()):
            baseline = baseline_latency(base_paths, args.iterations, args.warmup, args.budget)
            for r in rows:
                b = baseline[r["target"]]
                r["baseline_ort_1t"] = b
                r["baseline_over_ort_p50_1t"] = round(b["p50_ms"] / r["ort_1t"]["p50_ms"], 2)
        pipe = pipeline_latency(paths, args.stream_seconds)
    load_after = os.getloadavg()

    model_p50 = max(r["ort_1t"]["p50_ms"] for r in rows)
    result = {
        "benchmark": "learned intent model: batch-1 forward (ONNX Runtime vs torch eager) and per-frame path",
        "machine": {
            "cpu": cpu_model(),
            "arch": platform.machine(),
            "cores": os.cpu_count(),
            "python": platform.python_version(),
            "onnxruntime": onnxruntime.__version__,
            "torch": torch.__version__,
            "numpy": np.__version__,
            "load_average_1m_before_after": [round(load_before[0], 2), round(load_after[0], 2)],
        },
        "models": source,
        "baseline": None if baseline is None else {k: str(v) for k, v in base_paths.items()},
        "iterations": args.iterations,
        "warmup": args.warmup,
        "forward": rows,
        "per_frame_path": pipe,
        "target": {"model_p50_ms_below_1_thread": 1.0, "per_frame_p99_ms_below": 3.0},
        "meets_target": {"model_p50": model_p50 < 1.0, "per_frame_p99": pipe["p99_ms"] < 3.0},
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }

    print(f"machine: {result['machine']['cpu']}, {os.cpu_count()} cores, load {load_before[0]:.2f} at start")
    print("\nbatch-1 forward, ms (p50 / p90 / p99)")
    print(f"{'model':>7} {'runtime':>16} {'n':>6} {'p50':>8} {'p90':>8} {'p99':>8}")
    for r in rows:
        for key, label in (
            ("ort_1t", "onnxruntime 1t"),
            ("ort_2t", "onnxruntime 2t"),
            ("torch_1t", "torch eager 1t"),
            ("torch_2t", "torch eager 2t"),
        ):
            s = r[key]
            cols = f"{s['n']:>6} {s['p50_ms']:>8.3f} {s['p90_ms']:>8.3f} {s['p99_ms']:>8.3f}"
            print(f"{r['target']:>7} {label:>16} {cols}")
        print(
            f"{'':>7} torch/ORT p50: {r['torch_over_ort_p50_1t']:.2f}x on 1 thread, "
            f"{r['torch_over_ort_p50_2t']:.2f}x on 2"
        )
        if "baseline_ort_1t" in r:
            b = r["baseline_ort_1t"]
            print(
                f"{'':>7} baseline (paper GATv2 export) ORT 1t p50 {b['p50_ms']:.3f} ms: "
                f"{r['baseline_over_ort_p50_1t']:.2f}x the shipped model's"
            )
    print(
        f"\nper-frame path (push + head-centric + predict), {pipe['measured_after_first_second']} frames: "
        f"p50 {pipe['p50_ms']:.3f} ms, p90 {pipe['p90_ms']:.3f} ms, p99 {pipe['p99_ms']:.3f} ms, "
        f"max {pipe['max_ms']:.3f} ms"
    )
    met = result["meets_target"]
    print(
        f"target model p50 < 1 ms on one core: {'met' if met['model_p50'] else 'NOT met'} "
        f"({model_p50:.3f} ms); "
        f"per-frame p99 < 3 ms: {'met' if met['per_frame_p99'] else 'NOT met'} ({pipe['p99_ms']:.3f} ms)"
    )
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
