"""How often pi_l's planned foothold jumps within a swing (docs/RESULTS.md, twenty-eighth session, "The
student's fit on the stairs"): pi_l drives one terrain cell (20 s episodes, the training command and goal
distributions) and, at each step of each swing, the change of the trot's planned foothold is taken. Prints
the median and 99th percentile of that change, the share of swing steps where it exceeds 3 and 6 cm, such
jumps per swing, and reversals (two jumps over 3 cm in opposite directions within 5 steps).

Usage: .venv/bin/python docs/experiments/foothold_jumps_2026-12-24.py TYPE:LEVEL EPISODES SEED [latch]
``latch`` needs docs/experiments/foothold_latch_2026-12-24.patch applied (TrotParams.foothold_latch).
The twenty-eighth session ran `stairs_up:5 6 971000` and the same for slope_up:5, steps:5 and stairs_down:5.
"""

import itertools
import sys

import numpy as np

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS

cell, episodes, seed0 = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
terrain, level = cell.split(":")
env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=20.0))
pol = load_policy("loco", env.course)
if len(sys.argv) > 4 and sys.argv[4] == "latch":
    pol.params = TrotParams(foothold_latch=True)
changes, swings, reversals = [], 0, 0
for i in range(episodes):
    obs, info = env.reset(seed=seed0 + i)
    pol.reset(1)
    prev, moves = [None] * 4, [[] for _ in range(4)]
    for _ in range(env.max_steps):
        mean, _ = pol.act(batch_obs([obs]), [info])
        foothold = pol._trots[0]._foothold.copy()
        for k in range(4):
            if env.clock.on and (env.clock.phase + FOOT_PHASE_OFFSETS[k]) % 1.0 >= DUTY_FACTOR:
                if prev[k] is None:
                    swings += 1
                else:
                    d = foothold[k] - prev[k]
                    changes.append(np.hypot(*d))
                    moves[k].append(d)
                prev[k] = foothold[k]
            else:  # the swing is over
                m = np.array(moves[k]).reshape(-1, 2)
                big = np.flatnonzero(np.hypot(m[:, 0], m[:, 1]) > 0.03)
                reversals += sum(1 for a, b in itertools.pairwise(big) if b - a <= 5 and m[a] @ m[b] < 0)
                prev[k], moves[k] = None, []
        obs, _, term, trunc, info = env.step(mean[0])
        if term or trunc:
            break
c = np.array(changes)
print(
    f"{cell}: {swings} swings, {len(c)} swing steps; foothold change per step: median {np.median(c) * 100:.1f} cm, "
    f"99th percentile {np.percentile(c, 99) * 100:.1f} cm; steps with a change over 3 cm {np.mean(c > 0.03):.3f}, "
    f"over 6 cm {np.mean(c > 0.06):.3f}; jumps over 3 cm per swing {(c > 0.03).sum() / swings:.2f}; reversals {reversals}"
)
