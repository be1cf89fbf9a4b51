"""How many FCP-sphere targets can the arm reach at all (docs/RESULTS.md, 2026-12-14)?

Kinematics only, no dynamics and no collisions but the arm's keep-out rows: the robot stands
at its nominal pose on flat ground; for each of 60 targets of the env's sampler the DLS IK
is iterated to convergence (150 steps) from the home configuration, with the base at the
nominal posture, at pi_s's posture (the reachability map, experts.reach_map; until commit
82d6534 a rule, experts.wbc.reach_posture), and at each of 72 base postures (height change x
pitch x yaw, over the fixed feet); a target counts when E_eep <= 0.03 m and E_eeo <= 0.2 rad.
The figures in docs/RESULTS.md name the commit they were run at.

Usage: .venv/bin/python docs/experiments/reach_feasibility_2026-12-14.py
"""

import itertools

import numpy as np

from tawbc_data.evaluate import sphere_target
from tawbc_data.experts.reach_map import ReachMap
from tawbc_data.metrics import REACH_POS_TOL, REACH_ROT_TOL
from tawbc_data.sim import robot as R
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.rotations import geodesic_angle, mat_from_quat, mat_from_rpy, quat_from_mat

env = B2Z1Env(EnvConfig(terrain="flat", level=0))
env.reset(seed=1)
rng = np.random.default_rng(0)
base = env.data.qpos[:7].copy()
base_rot = mat_from_quat(base[3:7])
ground = env.course.height(base[0], base[1])


def reached(goal_pos, goal_rot, dh, pitch, yaw, roll=0.0) -> bool:
    posed = base.copy()
    posed[2] += dh
    posed[3:7] = quat_from_mat(base_rot @ mat_from_rpy(roll, pitch, yaw))
    env.arm.solve(goal_pos, goal_rot, np.array(R.ARM_HOME), iterations=150, base_qpos=posed)
    pos, rot = env.arm.scratch_ee_pose()
    return np.linalg.norm(pos - goal_pos) <= REACH_POS_TOL and geodesic_angle(rot, goal_rot) <= REACH_ROT_TOL


grid = list(itertools.product((-0.15, -0.075, 0.0, 0.05), (-0.35, -0.15, 0.0, 0.2, 0.4, 0.6), (-0.3, 0.0, 0.3)))
nominal = rules = best = 0
reach_map = ReachMap()
n = 60
for _ in range(n):
    goal_pos, goal_rot = sphere_target(env, rng)
    nominal += reached(goal_pos, goal_rot, 0.0, 0.0, 0.0)
    p = reach_map.posture(goal_pos, base[:3], np.arctan2(base_rot[1, 0], base_rot[0, 0]), ground, 1.0)
    rules += reached(goal_pos, goal_rot, p.height - (base[2] - ground), p.pitch, 0.0, p.roll)
    best += any(reached(goal_pos, goal_rot, *c) for c in grid)
print(f"of {n} targets: {nominal} at the nominal posture, {rules} at pi_s's posture, {best} at the best of {len(grid)}")
