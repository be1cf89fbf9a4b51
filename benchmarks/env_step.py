"""Env control-step rate against a bare mj_step loop on the same model and terrain.

For each terrain and repeat, N control steps of the env with a zero action and a bare
``mj_step`` loop over the same simulated time on the same model and data
(N * SUBSTEPS physics steps), interleaved in chunks of 50 control steps so that the
machine's timing noise hits both alike.
Prints a table of medians and, last, one line per terrain:

    ratio <terrain>: env control steps/s / (bare physics steps/s / SUBSTEPS)

Target: >= 0.75 (the env adds at most a third of the physics time).
Usage: python benchmarks/env_step.py [--steps 1000] [--repeats 7]
"""

from __future__ import annotations

import argparse
import statistics
import time

import mujoco
import numpy as np

from tawbc_data.sim.env import B2Z1Env
from tawbc_data.sim.mjcf import SUBSTEPS

TERRAINS = (("flat", "flat", 5), ("stairs", "stairs_up", 5))


CHUNK = 50  # control steps per interleaved chunk


def time_env(env: B2Z1Env, steps: int) -> float:
    """Seconds for ``steps`` env steps."""
    action = np.zeros(12)
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    return time.perf_counter() - start


def time_bare(model: mujoco.MjModel, data: mujoco.MjData, steps: int) -> float:
    """Seconds for the physics of ``steps`` control steps, nothing else."""
    start = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data, nstep=SUBSTEPS)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000, help="control steps per timing")
    parser.add_argument("--repeats", type=int, default=7, help="interleaved repeats (medians reported)")
    args = parser.parse_args()

    ratios = {}
    print(f"{'terrain':8s} {'env steps/s':>12s} {'bare phys/s':>12s} {'bare/substeps':>14s} {'ratio':>7s}")
    for label, kind, level in TERRAINS:
        env = B2Z1Env(terrain=kind, level=level, domain_randomization=False)
        env.reset(seed=0)
        time_env(env, 100)  # warm-up: compiled kernels, caches
        # the bare loop runs on its own copy of the same state, standing as the env's robot does
        bare_data = mujoco.MjData(env.model)
        env_rates, bare_rates, per_repeat = [], [], []
        for _ in range(args.repeats):
            env.reset(seed=0)
            mujoco.mj_copyData(bare_data, env.model, env.data)
            t_env = t_bare = 0.0
            for _ in range(max(args.steps // CHUNK, 1)):
                t_env += time_env(env, CHUNK)
                t_bare += time_bare(env.model, bare_data, CHUNK)
            n = max(args.steps // CHUNK, 1) * CHUNK
            e, b = n / t_env, n * SUBSTEPS / t_bare
            env_rates.append(e)
            bare_rates.append(b)
            per_repeat.append(e / (b / SUBSTEPS))
        e, b = statistics.median(env_rates), statistics.median(bare_rates)
        ratios[label] = statistics.median(per_repeat)
        print(f"{label:8s} {e:12.0f} {b:12.0f} {b / SUBSTEPS:14.0f} {ratios[label]:7.3f}")
    for label, ratio in ratios.items():
        print(f"ratio {label}: {ratio:.3f}")


if __name__ == "__main__":
    main()
