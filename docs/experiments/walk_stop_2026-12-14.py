"""Walk-stop protocol (docs/RESULTS.md, "The gait clock goes dark only once the feet are down"):
20 s flat episodes, 4 s walking at (0.5 m/s, 0.2 rad/s) then 6 s standing, twice; EE goals
as usual; tuning seeds 930,000 + i. Reports falls (and how many came while standing), the
share of settled standing frames (more than 1 s after the stop) with all four feet down,
the share with the env's gait on (a step in place), the base speed there, and the velocity
error while walking (after the first second).

Usage: .venv/bin/python docs/experiments/walk_stop_2026-12-14.py POLICY [EPISODES]   (a name or a run directory)
"""

import sys

import numpy as np

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import B2Z1Env, EnvConfig

spec = sys.argv[1]
episodes = int(sys.argv[2]) if len(sys.argv) > 2 else 6
WALK, STAND = BaseCommand(0.5, 0.2), BaseCommand()
env = B2Z1Env(EnvConfig(terrain="flat", level=0, episode_length_s=20.0, base_command_interval_s=3600.0))
pol = load_policy(spec, env.course)
falls = stand_falls = 0
down, speed, e_v, gait_on = [], [], [], []
for i in range(episodes):
    obs, info = env.reset(seed=930000 + i)
    pol.reset(1)
    for t in range(env.max_steps):
        second = (t * 0.02) % 10.0
        walking = second < 4.0
        env.set_base_command(WALK if walking else STAND)
        mean, _ = pol.act(batch_obs([obs]), [info])
        obs, _, term, trunc, info = env.step(mean[0])
        v = info["base_lin_vel"]
        if walking and second >= 1.0:
            c, s = np.cos(env.yaw), np.sin(env.yaw)
            e_v.append(np.hypot(c * v[0] + s * v[1] - WALK.v_x, -s * v[0] + c * v[1]))
        if not walking and second >= 5.0:
            down.append(info["contact"].all())
            speed.append(np.hypot(v[0], v[1]))
            gait_on.append(env.clock.on)
        if term:
            falls += 1
            stand_falls += int(not walking)
            break
        if trunc:
            break
print(
    f"{spec}: falls {falls}/{episodes} ({stand_falls} standing); settled standing: all feet down "
    f"{np.mean(down):.0%}, gait on {np.mean(gait_on):.0%}, base speed {np.mean(speed):.3f} m/s; "
    f"walking E_v {np.mean(e_v):.3f} m/s"
)
