"""How a policy stands for the EE goals of the mixed course's reach segment, against a flat-ground env.

For each policy: the reach segment of the mixed course (level 4, the course's flat tile, standing, 9 s, the
FCP goals; tawbc_data.evaluate.mixed_course's setup), and the same 9 s standing in a flat env (level 4).
Per frame the student's mean is compared with both experts' labels (mean |a - label| over the 12 targets,
in action units) and the base pitch range is taken per episode. Usage:
  .venv/bin/python docs/experiments/mixed_reach_posture_2026-12-24.py EPISODES SEED POLICY...
"""

import sys

import numpy as np

from tawbc_data.evaluate import MIXED_REACH_GOALS
from tawbc_data.experts import load_policy, make_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.commands import EE_GOAL_INTERVAL
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.mjcf import CONTROL_DT

episodes, seed, policies = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3:]
steps = round(MIXED_REACH_GOALS * EE_GOAL_INTERVAL / CONTROL_DT)


def setups():
    course = EnvConfig(terrain="course", level=4, episode_length_s=3600.0, base_command_interval_s=3600.0)
    env = B2Z1Env(course)
    row = sorted((t for t in env.course.tiles if t.level == 4), key=lambda t: t.centre[0])
    x, y = row[0].centre
    yield "mixed course, flat tile", env, {"spawn": (x, y, 0.0), "base_command": (0.0, 0.0)}
    flat = EnvConfig(terrain="flat", level=4, episode_length_s=3600.0, base_command_interval_s=3600.0)
    yield "flat env", B2Z1Env(flat), {"base_command": (0.0, 0.0)}


for name in policies:
    for where, env, options in setups():
        policy = load_policy(name, env.course)
        experts = {k: make_policy(k, env.course) for k in ("wbc", "loco")}
        d_wbc, d_loco, pitch = [], [], []
        for i in range(episodes):
            obs, info = env.reset(seed=seed + i, options=options)
            for p in (policy, *experts.values()):
                p.reset(1)
            pitches = []
            for _ in range(steps):
                b = batch_obs([obs])
                mean = policy.act(b, [info])[0][0]
                labels = {k: p.act(b, [info])[0][0] for k, p in experts.items()}
                d_wbc.append(np.abs(mean - labels["wbc"]).mean())
                d_loco.append(np.abs(mean - labels["loco"]).mean())
                pitches.append(env.rpy[1])
                obs, _, term, trunc, info = env.step(mean)
                if term or trunc:
                    break
            pitch.append(np.ptp(pitches))
        print(
            f"{name} | {where}: |a - pi_s| {np.mean(d_wbc):.3f}  |a - pi_l| {np.mean(d_loco):.3f}  "
            f"pitch range {np.mean(pitch):.3f}",
            flush=True,
        )
