"""Where a policy's E_v comes from on one terrain cell (docs/RESULTS.md, "The trot's pose
reference is hidden from the student" and "The trot's stance on the stairs"): 20 s episodes
with the training command and goal distributions, tuning seeds from 960,000 by default;
E_v split into its longitudinal and lateral parts,
standing and walking commands, and the time since the command changed.

Usage: .venv/bin/python docs/experiments/ev_breakdown_2026-12-14.py POLICY [EPISODES] [TYPE:LEVEL] [SEED]
(POLICY a name or a run directory; the cell defaults to flat:0 and the first seed to 960000;
the eighth session's stairs breakdown used `loco 15 stairs_up:5 972000`.)
"""

import sys

import numpy as np

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig

spec = sys.argv[1]
episodes = int(sys.argv[2]) if len(sys.argv) > 2 else 10
terrain, level = (sys.argv[3] if len(sys.argv) > 3 else "flat:0").split(":")
seed0 = int(sys.argv[4]) if len(sys.argv) > 4 else 960000
env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=20.0))
pol = load_policy(spec, env.course)
rows = []  # standing, seconds since the command changed, longitudinal and lateral error, |v_x cmd|, gait on
falls = 0
for i in range(episodes):
    obs, info = env.reset(seed=seed0 + i)
    pol.reset(1)
    last, since = None, 0
    for _ in range(env.max_steps):
        mean, _ = pol.act(batch_obs([obs]), [info])
        obs, _, term, trunc, info = env.step(mean[0])
        cmd = env.base_command
        since = since + 1 if (cmd.v_x, cmd.yaw_rate) == last else 0
        last = (cmd.v_x, cmd.yaw_rate)
        v = info["base_lin_vel"]
        c, s = np.cos(env.yaw), np.sin(env.yaw)
        lon, lat = c * v[0] + s * v[1] - cmd.v_x, -s * v[0] + c * v[1]
        rows.append((cmd.standing, since * 0.02, lon, lat, abs(cmd.v_x), env.clock.on))
        if term:
            falls += 1
        if term or trunc:
            break
standing, since, lon, lat, speed, gait_on = np.array(rows, dtype=float).T
err = np.hypot(lon, lat)


def line(mask: np.ndarray) -> str:
    return f"E_v {err[mask].mean():.3f}  |lon| {np.abs(lon[mask]).mean():.3f}  |lat| {np.abs(lat[mask]).mean():.3f}"


print(f"{spec}: falls {falls}/{episodes}; all frames: {line(err >= 0)}")
for name, m in (("standing", standing == 1), ("walking", standing == 0)):
    print(f"  {name}: share {m.mean():.2f}, gait on {gait_on[m].mean():.2f}; {line(m)}")
    for lo, hi in ((0, 1), (1, 2), (2, 5)):
        mm = m & (since >= lo) & (since < hi)
        print(f"    {lo}-{hi} s after a change: share {mm.sum() / m.sum():.2f}, E_v {err[mm].mean():.3f}")
for lo, hi in ((0, 0.3), (0.3, 0.6), (0.6, 0.9)):
    mm = (standing == 0) & (speed >= lo) & (speed < hi) & (since > 1)
    print(f"  walking |v_x| {lo}-{hi} m/s, settled (> 1 s): {line(mm)}, mean longitudinal error {lon[mm].mean():+.3f}")
