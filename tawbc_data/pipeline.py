"""tawbc-run: the toolkit's main job at a small embedded default scale.

Today it runs seeded episodes of the env with the standing policy (zero action: the
legs hold the default stance while the arm follows the EE commands by DLS IK) and
prints what it measured. Later stages (collect -> distill -> evaluate -> report) join
this command as they land.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.rotations import geodesic_angle, mat_from_quat


def run_standing(config: EnvConfig, episodes: int, seed: int) -> dict[str, float]:
    """Roll out the standing policy; aggregate what a user checks first."""
    env = B2Z1Env(config)
    steps = falls = unstable = fcp_updates = gate_on = 0
    drift, heights, e_pos, e_rot = [], [], [], []
    start = time.perf_counter()
    for episode in range(episodes):
        _, info = env.reset(seed=seed + episode)
        xy0 = env.base_pos[:2].copy()
        while True:
            _, _, terminated, truncated, info = env.step(np.zeros(12))
            steps += 1
            fcp_updates += info["fcp_updated"]
            gate_on += info["gate"]
            heights.append(env.base_pos[2] - env.ground_under_base)
            e_pos.append(np.linalg.norm(info["ee_pos"] - info["ee_goal_pos"]))
            e_rot.append(geodesic_angle(mat_from_quat(info["ee_quat"]), mat_from_quat(info["ee_goal_quat"])))
            if terminated or truncated:
                falls += info["fall"]
                unstable += info["numerical_instability"]
                break
        drift.append(float(np.linalg.norm(env.base_pos[:2] - xy0)))
    wall = time.perf_counter() - start
    return {
        "episodes": episodes,
        "control steps": steps,
        "simulated s": steps * CONTROL_DT,
        "falls": falls,
        "numerical instabilities": unstable,
        "base drift (m, max)": max(drift),
        "base height above terrain (m, mean)": float(np.mean(heights)),
        "FCP refitted (share of steps)": fcp_updates / steps,
        "gate I(s)=1 (share of steps)": gate_on / steps,
        "EE position error (m, median)": float(np.median(e_pos)),
        "EE orientation error (rad, median)": float(np.median(e_rot)),
        "control steps/s (wall clock, this run)": steps / wall,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="tawbc-run", description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="seed of the first episode (default 0)")
    parser.add_argument("--episodes", type=int, default=2, help="episodes of the standing policy (default 2)")
    parser.add_argument("--seconds", type=float, default=10.0, help="length of each episode in s (default 10)")
    parser.add_argument("--terrain", default="course", help="'course' or one tile type (default course)")
    parser.add_argument("--level", type=int, default=None, help="terrain level 0..9 (default: any on the course)")
    args = parser.parse_args(argv)
    try:
        if args.episodes < 1:
            raise ValueError(f"--episodes {args.episodes} is out of range; allowed: >= 1")
        config = EnvConfig(terrain=args.terrain, level=args.level, episode_length_s=args.seconds)
    except ValueError as err:
        print(f"tawbc-run: error: {err}", file=sys.stderr)
        return 2
    print(f"tawbc-run: standing policy, {args.episodes} episode(s) of {args.seconds:g} s on {args.terrain}, seed {args.seed}")
    results = run_standing(config, args.episodes, args.seed)
    width = max(len(k) for k in results)
    for key, value in results.items():
        print(f"  {key:<{width}}  {value:.4g}" if isinstance(value, float) else f"  {key:<{width}}  {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
