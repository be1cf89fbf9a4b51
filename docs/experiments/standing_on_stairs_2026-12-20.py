"""How a policy stands on one terrain cell (docs/RESULTS.md, twenty-sixth session, "Half the
student's E_v gap on the stairs is its stand"): 20 s episodes with the training command and goal
distributions. For settled standing (more than 1 s into a standing command): how often the
env's gait clock is on (a step in place), the base speed with the gait off and on, the feet's
largest distance from their nominal places (foot_offset; 0.08 m starts a step in place) and how
often a step in place begins.

Usage: .venv/bin/python docs/experiments/standing_on_stairs_2026-12-20.py POLICY EPISODES TYPE:LEVEL SEED
(the twenty-sixth session ran `POLICY 15 stairs_up:5 971000` for the student, pi_s and pi_l).
"""

import sys

import numpy as np

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import foot_offset

spec, episodes, cell, seed0 = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
terrain, level = cell.split(":")
env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=20.0))
pol = load_policy(spec, env.course)
rows = []  # standing, seconds since the command changed, base speed, foot offset, gait on, a step in place begins
falls = 0
for i in range(episodes):
    obs, info = env.reset(seed=seed0 + i)
    pol.reset(1)
    last, since, was_on = None, 0, False
    for _ in range(env.max_steps):
        mean, _ = pol.act(batch_obs([obs]), [info])
        obs, _, term, trunc, info = env.step(mean[0])
        cmd = env.base_command
        since = since + 1 if (cmd.v_x, cmd.yaw_rate, cmd.standing) == last else 0
        last = (cmd.v_x, cmd.yaw_rate, cmd.standing)
        v = info["base_lin_vel"]
        on = env.clock.on
        rows.append((cmd.standing, since * 0.02, np.hypot(v[0], v[1]), foot_offset(env.base_pos, env.yaw, env.foot_pos), on,
                     on and not was_on))  # fmt: skip
        was_on = on
        falls += bool(term)
        if term or trunc:
            break
standing, since, speed, offset, on, begins = np.array(rows, dtype=float).T
settled = (standing == 1) & (since > 1.0)
off, stepping = settled & (on == 0), settled & (on == 1)


def avg(x: np.ndarray) -> float:
    return float(x.mean()) if x.size else float("nan")


print(f"{spec} on {cell}: falls {falls} of {episodes}; settled standing {settled.mean():.2f} of the frames")
print(f"  gait on {on[settled].mean():.2f}; base speed (m/s), gait off {avg(speed[off]):.3f}, on {avg(speed[stepping]):.3f}")
print(f"  foot offset with the gait off (m): mean {offset[off].mean():.3f}, 90th percentile {np.percentile(offset[off], 90):.3f}")
print(f"  steps in place begun per second of settled standing: {begins[settled].sum() / (settled.sum() * 0.02):.2f}")
