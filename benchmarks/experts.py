"""Each expert's act time as a fraction of one env step, measured in the same run.

The env is driven by the expert on a stairs tile (level 4) and on flat ground; the time
of ``policy.act`` and of ``env.step`` are summed separately over the same control steps,
after a warm-up. Prints a table of medians over repeats, then one line per expert:

    ratio <expert>: act time / env step time

Target: <= 0.25, so that collecting with both experts labelling every frame stays fast.
Usage: python benchmarks/experts.py [--steps 400] [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

from tawbc_data.experts import POLICY_NAMES, make_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig

TERRAINS = (("stairs_up", 4), ("flat", 4))


def time_expert(env: B2Z1Env, name: str, steps: int, seed: int) -> float:
    policy = make_policy(name, env.course)
    obs, info = env.reset(seed=seed)
    policy.reset(1)
    t_act = t_env = 0.0
    for _ in range(steps):
        start = time.perf_counter()
        mean, _ = policy.act(batch_obs([obs]), [info])
        mid = time.perf_counter()
        obs, _, terminated, truncated, info = env.step(mean[0])
        t_act += mid - start
        t_env += time.perf_counter() - mid
        if terminated or truncated:
            obs, info = env.reset()
            policy.reset(1)
    return t_act / t_env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    envs = {t: B2Z1Env(EnvConfig(terrain=t, level=lv, episode_length_s=600.0)) for t, lv in TERRAINS}
    for env in envs.values():  # warm-up: compiled kernels
        for name in POLICY_NAMES:
            time_expert(env, name, 20, 0)
    ratios = {}
    print(f"{'expert':11s} " + " ".join(f"{t:>10s}" for t in envs))
    for name in POLICY_NAMES:
        per_terrain = [
            statistics.median(time_expert(env, name, args.steps, r) for r in range(args.repeats)) for env in envs.values()
        ]
        ratios[name] = statistics.median(per_terrain)
        print(f"{name:11s} " + " ".join(f"{x:10.2f}" for x in per_terrain))
    for name, ratio in ratios.items():
        print(f"ratio {name}: {ratio:.2f}")


if __name__ == "__main__":
    main()
