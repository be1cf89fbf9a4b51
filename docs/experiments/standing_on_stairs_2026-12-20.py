"""How a policy stands on one terrain cell (docs/RESULTS.md, twenty-sixth session, "Half the
student's E_v gap on the stairs is its stand"): 20 s episodes with the training command and goal
distributions. For settled standing (more than 1 s into a standing command): how often the
env's gait clock is on (a step in place), the base speed with the gait off and on, the feet's
largest distance from their nominal places (foot_offset; 0.08 m starts a step in place), how
often a step in place begins, and with the gait off the mean base velocity along and across the
heading and the mean |a_t - a_(t-1)| over the 12 targets.

Usage: .venv/bin/python docs/experiments/standing_on_stairs_2026-12-20.py POLICY EPISODES TYPE:LEVEL SEED [hold]
With ``hold`` the policy sees, while the gait is off under a standing command, the elevation samples of
the first such frame instead of the current ones (a test of whether the stand reacts to its own rings).
The twenty-sixth session ran `POLICY 15 CELL 971000` for the student, pi_s and pi_l.
"""

import sys

import numpy as np

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import foot_offset

spec, episodes, cell, seed0 = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
hold = len(sys.argv) > 5 and sys.argv[5] == "hold"
terrain, level = cell.split(":")
env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=20.0))
pol = load_policy(spec, env.course)
rows = []  # standing, seconds since the command changed, base speed, foot offset, gait on, a step in place begins,
# base velocity along and across the heading, mean |a_t - a_(t-1)| over the 12 targets
falls = 0
for i in range(episodes):
    obs, info = env.reset(seed=seed0 + i)
    pol.reset(1)
    last, since, was_on, prev, held = None, 0, False, None, None
    for _ in range(env.max_steps):
        if hold and env.base_command.standing and not env.clock.on:
            held = obs["extero"].copy() if held is None else held
            obs = {**obs, "extero": held}
        else:
            held = None
        mean, _ = pol.act(batch_obs([obs]), [info])
        obs, _, term, trunc, info = env.step(mean[0])
        change, prev = (0.0 if prev is None else float(np.abs(mean[0] - prev).mean())), mean[0].copy()
        cmd = env.base_command
        since = since + 1 if (cmd.v_x, cmd.yaw_rate, cmd.standing) == last else 0
        last = (cmd.v_x, cmd.yaw_rate, cmd.standing)
        v = info["base_lin_vel"]
        on = env.clock.on
        c, s = np.cos(env.yaw), np.sin(env.yaw)
        rows.append((cmd.standing, since * 0.02, np.hypot(v[0], v[1]), foot_offset(env.base_pos, env.yaw, env.foot_pos), on,
                     on and not was_on, c * v[0] + s * v[1], -s * v[0] + c * v[1], change))  # fmt: skip
        was_on = on
        falls += bool(term)
        if term or trunc:
            break
standing, since, speed, offset, on, begins, along, across, change = np.array(rows, dtype=float).T
settled = (standing == 1) & (since > 1.0)
off, stepping = settled & (on == 0), settled & (on == 1)


def avg(x: np.ndarray) -> float:
    return float(x.mean()) if x.size else float("nan")


note = " (rings held while standing)" if hold else ""
print(f"{spec} on {cell}{note}: falls {falls} of {episodes}; settled standing {settled.mean():.2f} of the frames")
print(f"  gait on {on[settled].mean():.2f}; base speed (m/s), gait off {avg(speed[off]):.3f}, on {avg(speed[stepping]):.3f}")
print(f"  mean base velocity with the gait off (m/s): along the heading {avg(along[off]):+.3f}, across {avg(across[off]):+.3f}")
print(f"  mean |a_t - a_(t-1)| with the gait off (rad per step): {avg(change[off]):.4f}")
print(f"  foot offset with the gait off (m): mean {offset[off].mean():.3f}, 90th percentile {np.percentile(offset[off], 90):.3f}")
print(f"  steps in place begun per second of settled standing: {begins[settled].sum() / (settled.sum() * 0.02):.2f}")
