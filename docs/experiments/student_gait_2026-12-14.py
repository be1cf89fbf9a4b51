"""Where the student's velocity error comes from (docs/RESULTS.md, 2026-12-14, third session):
mean |forward speed - v_x command| and mean |lateral speed|, standing and walking, on flat
levels 0, 2, 4, 6, 8 (3 episodes of 12 s each, tuning seeds 960,000 + 1000 level + i).

Usage: .venv/bin/python docs/experiments/student_gait_2026-12-14.py POLICY   (a name or a run directory)
"""

import sys

import numpy as np

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.rotations import mat_from_quat

spec = sys.argv[1]
acc = {"stand_fwd": [], "stand_lat": [], "walk_fwd": [], "walk_lat": []}
for level in range(0, 10, 2):
    env = B2Z1Env(EnvConfig(terrain="flat", level=level, episode_length_s=12.0))
    pol = load_policy(spec, env.course)
    for i in range(3):
        obs, info = env.reset(seed=960000 + 1000 * level + i)
        pol.reset(1)
        for _ in range(env.max_steps):
            mean, _ = pol.act(batch_obs([obs]), [info])
            obs, r, term, trunc, info = env.step(mean[0])
            rot = mat_from_quat(info["base_quat"])
            yaw = np.arctan2(rot[1, 0], rot[0, 0])
            v = info["base_lin_vel"]
            fwd = np.cos(yaw) * v[0] + np.sin(yaw) * v[1]
            lat = -np.sin(yaw) * v[0] + np.cos(yaw) * v[1]
            cmd = info["base_command"]
            k = "walk" if np.any(cmd != 0) else "stand"
            acc[k + "_fwd"].append(abs(fwd - cmd[0]))
            acc[k + "_lat"].append(abs(lat))
            if term or trunc:
                break
print(
    spec,
    {k: round(float(np.mean(v)), 3) for k, v in acc.items()},
    "stand share",
    round(len(acc["stand_fwd"]) / (len(acc["stand_fwd"]) + len(acc["walk_fwd"])), 2),
)
