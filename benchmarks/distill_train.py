"""Distillation training throughput on this machine's 2 cores: samples/s per terrain encoder.

Collects a small real dataset (loco drives on the course mix, both experts label; about
4,000 frames), then trains each student variant for --epochs epochs (batch 1024, Adam,
the terrain-gated KL plus ROA terms) and reports the median samples/s over the epochs
after the first (which warms up). Prints a table, then one line per variant:

    <encoder> samples/s: <value>

Usage: python benchmarks/distill_train.py [--epochs 4] [--episodes 8] [--threads 2]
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


if __name__ == "__main__":
    main()
