"""tawbc-collect throughput with 2 local workers against 1, in one run.

Collects the same episodes (loco drives on the course mix, both experts label, the dataset
written as it goes) with --workers 1 and --workers 2, alternating, and compares wall-clock
times including process start-up. Medians over repeats, then:

    ratio 2 workers: time with 1 worker / time with 2 workers   (target >= 1.7)

Usage: python benchmarks/collect_workers.py [--episodes 16] [--seconds 10] [--repeats 3]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from tawbc_data.collect import CollectConfig, collect


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=16)
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    config = CollectConfig(driver="loco", terrain="mix", levels=(0, 5), seed=2, episode_length_s=args.seconds)
    tmp = Path(tempfile.mkdtemp(prefix="tawbc-bench-"))
    times: dict[int, list[float]] = {1: [], 2: []}
    frames = 0
    try:
        collect(config, tmp / "warm", 1, progress=False)  # compile caches before timing
        for r in range(args.repeats):
            for workers in (1, 2):
                out = tmp / f"w{workers}-{r}"
                start = time.perf_counter()
                summary = collect(config, out, args.episodes, workers=workers, progress=False)
                times[workers].append(time.perf_counter() - start)
                frames = summary["new_frames"]
                shutil.rmtree(out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{args.episodes} episodes, {frames} frames per run; medians of {args.repeats} repeats")
    print(f"{'workers':8s} {'s':>8s} {'frames/s':>10s}")
    med = {k: statistics.median(v) for k, v in times.items()}
    for k, v in med.items():
        print(f"{k:<8d} {v:8.2f} {frames / v:10.0f}")
    print(f"ratio 2 workers: {med[1] / med[2]:.2f}")


if __name__ == "__main__":
    main()
