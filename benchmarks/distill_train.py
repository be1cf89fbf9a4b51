"""Distillation training throughput on this machine's 2 cores: samples/s per terrain encoder.

Collects a small real dataset (loco drives on the course mix, both experts label; about
4,000 frames), then trains each student variant for --epochs epochs (batch 1024, Adam,
the terrain-gated KL plus ROA terms) and reports the median samples/s over the epochs
after the first (which warms up). Prints a table, then one line per variant:

    <encoder> samples/s: <value>

With --profile it then profiles --epochs epochs of the rings student with torch.profiler and prints
the operators by self CPU time, the data gather (``DistillData.batch``) labelled as one row.

Usage: python benchmarks/distill_train.py [--epochs 4] [--episodes 8] [--threads 2] [--profile]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

import torch

from distill.data import DistillData
from distill.networks import TERRAIN_ENCODERS, Student, StudentConfig
from distill.train import TrainConfig, fit
from tawbc_data.collect import CollectConfig, collect


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--epochs", type=int, default=4)
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--threads", type=int, default=TrainConfig.threads, help="torch threads (tawbc-distill --threads)")
    parser.add_argument("--profile", action="store_true", help="then profile the rings student's training")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "loco"
        collect(
            CollectConfig(driver="loco", terrain="mix", levels=(0, 5), seed=4, episode_length_s=10.0),
            root,
            args.episodes,
            progress=False,
        )
        data = DistillData.from_paths([root], 10)
    idx = torch.arange(len(data))
    cfg = TrainConfig(threads=args.threads)
    results = {}
    for encoder in TERRAIN_ENCODERS:
        student = Student(StudentConfig(terrain=encoder))
        student.set_normalization(data.normalization(idx))
        rows = fit(student, data, idx, idx[:1], cfg, epochs=args.epochs, lr=cfg.lr)
        results[encoder] = statistics.median(r["samples_per_s"] for r in rows[1:])
    print(f"{len(data)} frames, batch {cfg.batch_size}, {cfg.threads} threads, median of epochs 2..{args.epochs}")
    for encoder, v in results.items():
        print(f"{encoder:8s} {v:10.0f} samples/s")
    for encoder, v in results.items():
        print(f"{encoder} samples/s: {v:.0f}")
    if args.profile:
        profile_training(data, cfg, args.epochs)


def profile_training(data: DistillData, cfg: TrainConfig, epochs: int) -> None:
    from torch.profiler import ProfilerActivity, profile, record_function

    idx = torch.arange(len(data))
    student = Student(StudentConfig(terrain="rings"))
    student.set_normalization(data.normalization(idx))
    gather = data.batch

    def labelled(rows):
        with record_function("DistillData.batch"):
            return gather(rows)

    data.batch = labelled
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        fit(student, data, idx, idx[:1], cfg, epochs=epochs, lr=cfg.lr)
    events = prof.key_averages()
    print(events.table(sort_by="self_cpu_time_total", row_limit=14))
    total = sum(e.self_cpu_time_total for e in events)
    gather = next(e for e in events if e.key == "DistillData.batch").cpu_time_total
    print(f"data gather (DistillData.batch): {gather / total:.1%} of the profiled CPU time")


if __name__ == "__main__":
    main()
