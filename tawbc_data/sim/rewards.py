"""The reward terms of the paper's Table I, by name, with the table's weights.

The paper gives names and weights only; the term definitions follow the legged-RL
conventions its references use (legged_gym, Deep WBC, VBC) and are written here once:

tracking (positive weights, kernels in (0, 1]):
  base_yaw_rate  exp(-(w_z - w_cmd)^2 / 0.25)
  base_lin_vel   exp(-|v_xy - (v_cmd, 0)|^2 / 0.25)      (heading frame)
  arm_pose       exp(-(|p_ee - p_cmd| / 0.1 + angle(R_ee, R_cmd) / 1.0))
stability (negative weights, penalties >= 0):
  base_height    (h_base - h_nominal)^2, height above the terrain under the base
  base_pitch     pitch^2 of the base relative to the FCP frame G
  base_hip       sum of squared hip-joint deviations from the default stance
  feet_height    sum over swing feet of (clearance - 0.08 sin(pi s))^2, s = swing progress
  feet_drag      sum over feet in contact of |v_foot_xy|^2
  feet_gait      number of feet whose contact disagrees with the gait clock
regularisation:
  torque         sum of squared leg torques
  smoothness     |a_t - 2 a_{t-1} + a_{t-2}|^2
  dof_limit      sum of joint excursions beyond 90 % of each joint's range (rad)

The step reward is the weighted sum (not scaled by dt).
"""

from __future__ import annotations

import numba
import numpy as np

from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS
from tawbc_data.sim.rotations import geodesic_angle, matmul3, rpy_from_mat
from tawbc_data.sim.sensing import NOMINAL_HEIGHT

REWARD_WEIGHTS: dict[str, float] = {
    "base_yaw_rate": 2.0,
    "base_lin_vel": 1.5,
    "arm_pose": 1.8,
    "base_height": -5.0,
    "base_pitch": -0.1,
    "base_hip": -0.8,
    "feet_height": -4.5,
    "feet_drag": -0.25,
    "feet_gait": -3.0,
    "torque": -1e-7,
    "smoothness": -0.015,
    "dof_limit": -1.5,
}
REWARD_NAMES: tuple[str, ...] = tuple(REWARD_WEIGHTS)
WEIGHT_VECTOR = np.array([REWARD_WEIGHTS[k] for k in REWARD_NAMES])
TRACKING_SIGMA = 0.25
EE_POS_SCALE, EE_ROT_SCALE = 0.1, 1.0
SWING_CLEARANCE = 0.08  # m, apex of the swing-foot clearance profile
SOFT_LIMIT = 0.9


# compiled: it runs every control step on a few dozen numbers (see benchmarks/env_step.py)
@numba.njit(cache=True)
def reward_terms(
    qvel,
    base_rot,
    command,
    ee_pos,
    ee_rot,
    goal_pos,
    goal_rot,
    height_above_ground,
    g_rot,
    qpos,
    q_adr,
    hip_idx,
    default_q,
    foot_clearance,
    phase,
    gait_off,
    contact,
    foot_pos,
    foot_prev,
    dt,
    leg_torque,
    a0,
    a1,
    a2,
    q_soft_lo,
    q_soft_hi,
):
    """Every term of Table I, unweighted, in the order of ``REWARD_NAMES``.

    ``qvel`` holds the free joint's linear velocity (world frame) and angular velocity
    (base frame) first; the linear velocity is tracked in the heading frame, the yaw rate
    about the world z axis. Foot velocities are finite differences over ``dt``.
    """
    lin_vel_w, ang_vel_b = qvel[:3], qvel[3:6]
    q = np.empty(q_adr.size)
    for i in range(q_adr.size):
        q[i] = qpos[q_adr[i]]
    out = np.empty(12)
    yaw = np.arctan2(base_rot[1, 0], base_rot[0, 0])
    c, s = np.cos(yaw), np.sin(yaw)
    vx, vy = c * lin_vel_w[0] + s * lin_vel_w[1], -s * lin_vel_w[0] + c * lin_vel_w[1]
    yaw_rate = base_rot[2, 0] * ang_vel_b[0] + base_rot[2, 1] * ang_vel_b[1] + base_rot[2, 2] * ang_vel_b[2]
    out[0] = np.exp(-((yaw_rate - command[1]) ** 2) / TRACKING_SIGMA)
    out[1] = np.exp(-((vx - command[0]) ** 2 + vy**2) / TRACKING_SIGMA)
    pos_err = np.sqrt(np.sum((ee_pos - goal_pos) ** 2))
    out[2] = np.exp(-(pos_err / EE_POS_SCALE + geodesic_angle(ee_rot, goal_rot) / EE_ROT_SCALE))
    out[3] = (height_above_ground - NOMINAL_HEIGHT) ** 2
    out[4] = rpy_from_mat(matmul3(g_rot.T.copy(), base_rot))[1] ** 2
    hip = 0.0
    for i in hip_idx:
        hip += (q[i] - default_q[i]) ** 2
    out[5] = hip
    feet_height = drag = gait = 0.0
    for k in range(4):
        foot_phase = (phase + FOOT_PHASE_OFFSETS[k]) % 1.0
        desired = gait_off or foot_phase < DUTY_FACTOR
        if not desired:
            progress = (foot_phase - DUTY_FACTOR) / (1.0 - DUTY_FACTOR)
            feet_height += (foot_clearance[k] - SWING_CLEARANCE * np.sin(np.pi * progress)) ** 2
        if contact[k]:
            drag += ((foot_pos[k, 0] - foot_prev[k, 0]) ** 2 + (foot_pos[k, 1] - foot_prev[k, 1]) ** 2) / dt**2
        gait += contact[k] != desired
    out[6], out[7], out[8] = feet_height, drag, gait
    out[9] = np.sum(leg_torque**2)
    out[10] = np.sum((a0 - 2 * a1 + a2) ** 2)
    out[11] = np.sum(np.maximum(q - q_soft_hi, 0.0) + np.maximum(q_soft_lo - q, 0.0))
    return out


def as_dict(terms: np.ndarray) -> dict[str, float]:
    return dict(zip(REWARD_NAMES, terms.tolist(), strict=False))
