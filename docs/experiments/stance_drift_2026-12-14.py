"""Standing still, the trot's stance rocks and its feet drift (docs/RESULTS.md, 2026-12-14, third
session): the robot stands on flat ground (no randomisation, friction 1) with a fixed body
posture, commands zero, an EE goal 3600 s away; every few control steps this prints each
foot's horizontal offset from its nominal place (heading frame, m), the contacts, the base
position and the steps left of a step in place. With STEPS > 150 it then sums up the steps
from 150 on: the share spent stepping in place, and over the loaded feet (F_z > 20 N) the
mean |F_h| / F_z and the mean horizontal speed.

Usage: .venv/bin/python docs/experiments/stance_drift_2026-12-14.py [HEIGHT_CHANGE PITCH [STEPS [EVERY]]]
e.g. `0 0` (the first 45 steps), `-0.1 0 250 1000` (the summary only)
"""

import sys

import numpy as np

from tawbc_data.experts.trot import BodyPosture, Trot, TrotParams
from tawbc_data.sim import robot as R
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import NOMINAL_FEET
from tawbc_data.sim.observation import PROPRIO_SLICES
from tawbc_data.sim.rotations import mat_from_quat

dh, pitch = (float(v) for v in sys.argv[1:3]) if len(sys.argv) > 2 else (0.0, 0.0)
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 45
every = int(sys.argv[4]) if len(sys.argv) > 4 else 3
config = EnvConfig(terrain="flat", level=0, base_command_interval_s=3600.0, ee_goal_interval_s=3600.0, domain_randomization=False)
env = B2Z1Env(config)
obs, info = env.reset(seed=0)
env.set_base_command(BaseCommand(0.0, 0.0))
trot = Trot(env.course, TrotParams())
posture = BodyPosture(height=BodyPosture().height + dh, pitch=pitch)
stepping, ratios, speeds = 0, [], []
for t in range(steps):
    rot = mat_from_quat(info["base_quat"])
    yaw = np.arctan2(rot[1, 0], rot[0, 0])
    c, s = np.cos(yaw), np.sin(yaw)
    rel = info["foot_pos"] - info["base_pos"]
    off = np.stack([c * rel[:, 0] + s * rel[:, 1] - NOMINAL_FEET[:, 0], -s * rel[:, 0] + c * rel[:, 1] - NOMINAL_FEET[:, 1]], 1)
    if t % every == 0:
        print(t, np.round(off, 3).tolist(), info["contact"].astype(int), np.round(info["base_pos"], 3), env.clock.on)
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    target = trot.targets(info, np.zeros(2), info["gait_phase"], posture, q)
    prev = info["foot_pos"].copy()
    obs, _, _, _, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
    if t >= 150:
        f = np.asarray(info["contact_forces"])
        loaded = info["contact"] & (f[:, 2] > 20.0)
        stepping += int(env.clock.on)
        ratios += list((np.hypot(f[:, 0], f[:, 1]) / np.maximum(f[:, 2], 1e-6))[loaded])
        speeds += list((np.hypot(*(info["foot_pos"] - prev)[:, :2].T) / 0.02)[loaded])
if steps > 150:
    print(
        f"steps 150-{steps}: stepping in place {stepping / (steps - 150):.0%}, loaded feet |F_h|/F_z "
        f"{np.mean(ratios):.2f}, speed {np.mean(speeds):.3f} m/s"
    )
