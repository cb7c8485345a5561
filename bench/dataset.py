"""Dataset generation speed: the paper-sized synthetic dataset (5 participants x 40 scenes x 5 trials).

Also times reading it back and cutting windows (T = 30, stride 5), the first step of training. The
baseline in the same run is one worker process, so the parallel figure is a ratio against it.

    python bench/dataset.py [--scenes 40] [--out bench/results/dataset.json]

Target (issue 3): the 1,000 trials generate in under two minutes on this 2-core machine.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.data.dataset import generate_dataset, load_episodes  # noqa: E402
from ahead.data.windows import WindowPhase, make_windows  # noqa: E402
from bench._machine import write_result  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", type=int, default=40)
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "dataset.json")
    args = ap.parse_args()
    people = [f"p{k}" for k in range(1, 6)]
    timings: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for workers in (1, os.cpu_count() or 1):
            out = Path(tmp) / f"w{workers}"
            t = time.perf_counter()
            manifest = generate_dataset(
                out,
                participants=people,
                scenes=args.scenes,
                trials=args.trials,
                workers=workers,
                progress=False,
            )
            timings[f"generate_{workers}_workers_s"] = time.perf_counter() - t
            if workers == 1 and (os.cpu_count() or 1) == 1:
                break
        size = sum(p.stat().st_size for p in out.rglob("*.mcap"))
        t = time.perf_counter()
        episodes = load_episodes(out)
        timings["load_s"] = time.perf_counter() - t
        t = time.perf_counter()
        windows = make_windows(episodes, stride=5)
        timings["windows_s"] = time.perf_counter() - t
    eps = manifest["episodes"]
    parallel = timings[f"generate_{os.cpu_count() or 1}_workers_s"]
    result = {
        "benchmark": "synthetic dataset generation (paper-sized by default)",
        "participants": len(people),
        "scenes": args.scenes,
        "trials_per_scene": args.trials,
        "episodes": len(eps),
        "frames": sum(e["frames"] for e in eps),
        "mean_trial_s": round(sum(e["duration_s"] for e in eps) / len(eps), 3),
        "megabytes": round(size / 1e6, 1),
        "windows": len(windows),
        "windows_by_phase": {p.name: int((windows.phase == p).sum()) for p in WindowPhase},
        **{k: round(v, 2) for k, v in timings.items()},
        "speedup_vs_one_worker": round(timings["generate_1_workers_s"] / parallel, 2),
        "target_s": 120,
        "meets_target": parallel < 120,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }
    for k, v in result.items():
        print(f"{k:>24}: {v}")
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
