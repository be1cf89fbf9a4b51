"""Where pi_s's EE position error comes from, 2026-12-14: flat ground, tawbc-eval's protocol.

    .venv/bin/python docs/experiments/ee_tracking_2026-12-14.py --episodes 20 --seed 930000 [--path-checks 1]

Per frame it records the EE error, the goal's distance from the shoulder, whether an arm
joint sits within 0.02 rad of a limit, whether a keep-out row of the arm IK is active, and
whether an arm geom touches the robot's body; it prints E_eep, the share of frames with an
error above 0.1 m and their share of E_eep, the arm-body contact share, how many candidate
goals the sampler rejected per goal, and E_eep by the goal's distance from the shoulder.
``--path-checks 1`` checks only the goal itself for collisions, not the path there.
Tuning seeds 930000-949999 (never used by an evaluation recorded in docs/RESULTS.md).
"""

from __future__ import annotations

import argparse

import numpy as np

import tawbc_data.sim.commands as C
from tawbc_data.evaluate import _arm_geoms, load_policy, run_episode
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.rotations import mat_from_quat

GOALS = 10  # per episode, tawbc-eval's default


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--seed", type=int, default=930000)
    ap.add_argument("--path-checks", type=int, default=C.PATH_CHECKS)
    args = ap.parse_args()
    C.PATH_CHECKS = args.path_checks
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, episode_length_s=GOALS * C.EE_GOAL_INTERVAL))
    policy = load_policy("wbc", env.course)
    arm, arm_geoms = env.arm, _arm_geoms(env.model)
    rows, falls = [], 0

    def record(info: dict) -> bool:
        rot = mat_from_quat(info["base_quat"])
        shoulder = np.asarray(info["base_pos"]) + rot @ C.SHOULDER_IN_BASE
        goal = np.asarray(info["ee_goal_pos"])
        q = env.data.qpos[arm.qpos_adr]
        at_limit = bool(np.any((q < arm.lo + 0.02) | (q > arm.hi - 0.02)))
        keep_out = arm.keep_out(env.data)[1].size > 0
        geoms = env.data.contact.geom[: env.data.ncon]
        touch = bool(np.isin(geoms, arm_geoms).any())
        error = np.linalg.norm(np.asarray(info["ee_pos"]) - goal)
        rows.append((error, np.linalg.norm(goal - shoulder), at_limit, keep_out, touch))
        return False

    for i in range(args.episodes):
        falls += run_episode(env, policy, args.seed + i, stop=record).fell
    e, dist, at_limit, keep_out, touch = np.array(rows, dtype=float).T
    big = e > 0.1
    print(f"path checks {args.path_checks}: {args.episodes} episodes, {falls} falls, {len(e)} frames")
    print(f"E_eep {e.mean():.4f}; frames > 0.1 m {big.mean():.3f}, their share of E_eep {e[big].sum() / e.sum():.2f}")
    print(f"arm touches the body in {touch.mean():.3f} of frames; candidates rejected per goal "
          f"{env.goal_sampler.rejected / (args.episodes * GOALS):.2f}")  # fmt: skip
    print(f"frames > 0.1 m: keep-out active {keep_out[big].mean():.2f}, a joint at its limit {at_limit[big].mean():.2f}")
    for lo, hi in [(0, 0.4), (0.4, 0.5), (0.5, 0.6), (0.6, 0.7), (0.7, 1.5)]:
        m = (dist >= lo) & (dist < hi)
        if m.any():
            print(f"  goal {lo:.1f}-{hi:.1f} m from the shoulder: share {m.mean():.2f}, E_eep {e[m].mean():.4f}")


if __name__ == "__main__":
    main()
