"""Env step time with the model's stiff friction against MuJoCo's default soft friction.

The model uses elliptic friction cones with impratio 100 (``sim.mjcf.FRICTION_CONE``,
``IMPRATIO``); MuJoCo's default is pyramidal cones with impratio 1. pi_l (``loco``) drives
the env on flat ground and on a stairs tile (level 5); each repeat times N control steps
of ``env.step`` with each contact setting on the same env, the two interleaved so that the
machine's timing noise hits both alike. Prints the medians per terrain, then one line per
terrain:

    ratio <terrain>: env step time, model's contacts / default contacts

Usage: python benchmarks/contact_model.py [--steps 300] [--repeats 7]
"""

from __future__ import annotations

import argparse
import statistics
import time

import mujoco

from tawbc_data.experts import make_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig

TERRAINS = (("flat", 5), ("stairs_up", 5))
DEFAULT = (mujoco.mjtCone.mjCONE_PYRAMIDAL, 1.0)


def time_steps(env: B2Z1Env, steps: int, seed: int, contacts: tuple) -> float:
    """Seconds spent in ``env.step`` over ``steps`` steps of pi_l with the given (cone, impratio)."""
    env.model.opt.cone, env.model.opt.impratio = contacts
    policy = make_policy("loco", env.course)
    obs, info = env.reset(seed=seed)
    policy.reset(1)
    spent = 0.0
    for _ in range(steps):
        mean, _ = policy.act(batch_obs([obs]), [info])
        start = time.perf_counter()
        obs, _, terminated, truncated, info = env.step(mean[0])
        spent += time.perf_counter() - start
        if terminated or truncated:
            obs, info = env.reset()
            policy.reset(1)
    return spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    ratios = {}
    print(f"{'terrain':10s} {'model ms/step':>14s} {'default ms/step':>16s}")
    for terrain, level in TERRAINS:
        env = B2Z1Env(EnvConfig(terrain=terrain, level=level, episode_length_s=600.0))
        model_contacts = (env.model.opt.cone, env.model.opt.impratio)
        time_steps(env, 20, 0, model_contacts)  # warm-up: compiled kernels
        ours, default = [], []
        for r in range(args.repeats):
            ours.append(time_steps(env, args.steps, r, model_contacts))
            default.append(time_steps(env, args.steps, r, DEFAULT))
        ratios[terrain] = statistics.median(a / b for a, b in zip(ours, default, strict=True))
        per_step = 1000 / args.steps
        print(f"{terrain:10s} {statistics.median(ours) * per_step:14.3f} {statistics.median(default) * per_step:16.3f}")
    for terrain, ratio in ratios.items():
        print(f"ratio {terrain}: {ratio:.2f}")


if __name__ == "__main__":
    main()
