"""How much of pi_l's velocity tracking on flat ground rests on the trot's pose reference, a
memory the student cannot observe (docs/RESULTS.md, "The trot's pose reference is hidden
from the student"): pi_l as it is, and with the reference's terms off (``ref_gain`` and
``yaw_gain`` 0). 10 s flat episodes with the training commands, tuning seeds 950,000 + i.

Usage: .venv/bin/python docs/experiments/pose_reference_2026-12-14.py [EPISODES]
"""

import sys

import numpy as np

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import B2Z1Env, EnvConfig

episodes = int(sys.argv[1]) if len(sys.argv) > 1 else 8
variants = {"as it is": TrotParams(), "no pose reference": TrotParams(ref_gain=0.0, yaw_gain=0.0)}
env = B2Z1Env(EnvConfig(terrain="flat", level=0, episode_length_s=10.0, goal_sampling="arm_config"))
for name, params in variants.items():
    policy = LocoExpert(env.course, params=params)
    e_v, e_yaw, falls = [], [], 0
    for i in range(episodes):
        obs, info = env.reset(seed=950000 + i)
        policy.reset(1)
        for t in range(env.max_steps):
            mean, _ = policy.act(batch_obs([obs]), [info])
            obs, _, term, trunc, info = env.step(mean[0])
            cmd, v = env.base_command, info["base_lin_vel"]
            c, s = np.cos(env.yaw), np.sin(env.yaw)
            if t > 25:  # past the first half second
                e_v.append(np.hypot(c * v[0] + s * v[1] - cmd.v_x, -s * v[0] + c * v[1]))
                e_yaw.append(abs(info["base_ang_vel"][2] - cmd.yaw_rate))
            if term:
                falls += 1
            if term or trunc:
                break
    print(f"pi_l, {name}: falls {falls}/{episodes}, E_v {np.mean(e_v):.3f} m/s, E_yaw {np.mean(e_yaw):.3f} rad/s")
