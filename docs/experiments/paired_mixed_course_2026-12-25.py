"""Paired differences between two policies on the same mixed-course episodes (docs/RESULTS.md, forty-second session).

Given two ``tawbc-eval --mixed-course N --log`` output folders run with the same --seed and --mixed-level, each
episode's segment error (its frames' mean) of policy A less that of policy B, episode by episode: the mean
difference, its standard error over episodes and how many episodes A does better in. Pairing takes out what the
episodes share (the goals, the physics drawn), which the unpaired standard errors of metrics.md keep.

Usage: .venv/bin/python docs/experiments/paired_mixed_course_2026-12-25.py DIR_A DIR_B
"""

import sys

import numpy as np

from tawbc_data.report import episode_records


def segments(folder: str) -> list[dict]:
    records, problems = episode_records([folder])
    if problems:
        raise SystemExit(f"{folder}: {problems}")
    return [r["segments"] for r in sorted(records, key=lambda r: r["episode"]) if "segments" in r]


a, b = segments(sys.argv[1]), segments(sys.argv[2])
if len(a) != len(b):
    raise SystemExit(f"{len(a)} against {len(b)} mixed-course episodes: run both with the same --mixed-course N and --seed")
for name, key in (("reach", "E_eep"), ("traverse", "E_v")):
    pairs = [(x[name], y[name]) for x, y in zip(a, b, strict=True) if x.get(name) and y.get(name)]
    diff = np.array([x[f"sum_{key}"] / x["frames"] - y[f"sum_{key}"] / y["frames"] for x, y in pairs])
    se = diff.std(ddof=1) / np.sqrt(len(diff))
    print(f"{name} {key}: A - B {diff.mean():+.4f} (s.e. {se:.4f}) over {len(diff)} episodes; A lower in {(diff < 0).sum()}")
