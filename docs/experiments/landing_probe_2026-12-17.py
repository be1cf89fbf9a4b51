"""Where pi_l's feet land against where the trot planned them, 2026-12-17 (docs/RESULTS.md, sixteenth
session, "Trot variants on the stairs"). One cell, the trot's defaults:

    .venv/bin/python docs/experiments/landing_probe_2026-12-17.py stairs_up:5 --episodes 10 --seed 946000

Per first contact of a foot after its swing began (the trot's own ``_landed`` flag), it prints:
- touchdowns in the clock's stance: the distance from the swing's planned foothold (the trot's
  ``_foothold`` at the step before the contact), its median and 90th percentile, the share beyond 4 cm,
  and the mean error along the heading;
- first contacts while the clock still says swing, by the share of the swing they come at, with the
  height under the foot relative to the liftoff sole (0: the tread the foot left).
12 s episodes with the training commands, as tawbc-eval's. Tuning seeds: 900000-979999.
"""

from __future__ import annotations

import argparse

import numpy as np

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS, phase_from_signal
from tawbc_data.sim.observation import PROPRIO_SLICES
from tawbc_data.sim.robot import FOOT_RADIUS

SWING_BINS = ((0.0, 0.35), (0.35, 0.65), (0.65, 0.85), (0.85, 1.01))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("cell", help="TYPE:LEVEL, e.g. stairs_up:5")
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--seed", type=int, default=946000)
    args = ap.parse_args()
    kind, level = args.cell.split(":")
    env = B2Z1Env(EnvConfig(terrain=kind, level=int(level)))

    stance_err, stance_along, swing_rows = [], [], []
    for e in range(args.episodes):
        obs, info = env.reset(seed=args.seed + e)
        policy = LocoExpert(env.course)
        policy.reset(1)
        trot = policy._trots[0]
        for _ in range(env.max_steps):
            phase = phase_from_signal(obs["proprio"][PROPRIO_SLICES["gait_clock"]])
            mean, _ = policy.act(batch_obs([obs]), [info])
            memory = (trot._foothold, trot._landed, trot._was_stance, trot._liftoff)  # before the step
            foothold, landed, stance, liftoff = (a.copy() for a in memory)
            obs, _, term, trunc, info = env.step(mean[0])
            if term or trunc:
                break
            for k in np.flatnonzero(np.asarray(info["contact"]) & ~landed):
                foot = np.asarray(info["foot_pos"][k])
                if stance[k]:
                    d = foot[:2] - foothold[k]
                    stance_err.append(np.hypot(*d))
                    stance_along.append(d @ np.array([np.cos(env.yaw), np.sin(env.yaw)]))
                elif phase is not None:
                    progress = ((phase + FOOT_PHASE_OFFSETS[k]) % 1.0 - DUTY_FACTOR) / (1 - DUTY_FACTOR)
                    swing_rows.append((progress, env.course.height(foot[0], foot[1]) - (liftoff[k, 2] - FOOT_RADIUS)))
    err = np.array(stance_err)
    print(f"{args.cell}, {args.episodes} episodes from seed {args.seed}")
    print(f"  touchdowns in stance {err.size}: distance from the planned foothold median {np.median(err):.3f} m, "
          f"90th percentile {np.percentile(err, 90):.3f} m, beyond 4 cm {np.mean(err > 0.04):.1%}, "
          f"mean along the heading {np.mean(stance_along):+.3f} m")  # fmt: skip
    rows = np.array(swing_rows).reshape(-1, 2)
    print(f"  first contacts in the clock's swing: {len(rows)} ({len(rows) / args.episodes:.1f} per episode)")
    for lo, hi in SWING_BINS:
        m = (rows[:, 0] >= lo) & (rows[:, 0] < hi)
        if m.any():
            print(f"    swing share {lo:.2f}-{min(hi, 1.0):.2f}: {m.sum():4d}, ground under the foot "
                  f"{np.median(rows[m, 1]):+.3f} m from the liftoff tread (median)")  # fmt: skip


if __name__ == "__main__":
    main()
