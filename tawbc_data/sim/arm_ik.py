"""Arm control: damped least squares IK in the world frame (the paper's "Arm Control").

Each control step, with the 6-D pose error e = [p_goal - p_ee, rotvec(R_goal R_ee^T)]
and the 6 x 6 world-frame Jacobian J of the end-effector site over the arm joints,
dq = J^T (J J^T + lambda^2 I)^-1 e is added to the current arm joint positions to give
the arm joint targets (clipped to the joint ranges). The arm's gravity and Coriolis
torques are fed forward as joint torques, as the Z1's own controller does.
``ArmKinematics`` also gives the arm's forward kinematics in the base frame, used by the
goal sampler.
"""

from __future__ import annotations

import mujoco
import numba
import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.rotations import matmul3, rotvec_from_mat

IK_DAMPING = 0.05  # lambda
_IDENTITY_BASE = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # free joint at the origin, unrotated
# largest lead of a target over its joint: the servo (time constant Kd / Kp = 0.1 s)
# then moves the joint at no more than the Z1's 3.14 rad/s
IK_MAX_STEP = R.ARM_VELOCITY_LIMIT * R.KD["arm_joint1"] / R.KP["arm_joint1"]


@numba.njit(cache=True)
def _dls(jac, err, damping):
    """J^T (J J^T + lambda^2 I)^-1 e; the 6 x 6 SPD system is solved by Cholesky."""
    m, n = jac.shape
    a = np.empty((m, m))
    for i in range(m):
        for j in range(m):
            a[i, j] = np.sum(jac[i] * jac[j]) + (damping * damping if i == j else 0.0)
    low = np.zeros((m, m))
    for i in range(m):
        for j in range(i + 1):
            acc = a[i, j] - np.sum(low[i, :j] * low[j, :j])
            low[i, j] = np.sqrt(acc) if i == j else acc / low[j, j]
    y = np.empty(m)
    for i in range(m):
        y[i] = (err[i] - np.sum(low[i, :i] * y[:i])) / low[i, i]
    x = np.empty(m)
    for i in range(m - 1, -1, -1):
        x[i] = (y[i] - np.sum(low[i + 1 :, i] * x[i + 1 :])) / low[i, i]
    dq = np.empty(n)
    for j in range(n):
        dq[j] = np.sum(jac[:, j] * x)
    return dq


@numba.njit(cache=True)
def dls_targets_kernel(jacp, jacr, dof_adr, ee_pos, ee_rot, goal_pos, goal_rot, qpos, qpos_adr, lo, hi, damping, max_step):
    """Arm joint targets q + dq, dq = J^T (J J^T + lambda^2 I)^-1 e, within the joint ranges.

    A joint already at a limit that the step would push further is taken out of J and
    the step re-solved (otherwise it would eat the step-size budget below and stall the
    others); then dq is scaled down so that no joint leads by more than ``max_step``.
    Compiled, as it runs every control step on a 6 x 6 system where numpy's per-call
    overhead dominates.
    """
    n = dof_adr.size
    jac = np.empty((6, n))
    q = np.empty(n)
    for j in range(n):
        q[j] = qpos[qpos_adr[j]]
        for i in range(3):
            jac[i, j] = jacp[i, dof_adr[j]]
            jac[3 + i, j] = jacr[i, dof_adr[j]]
    err = np.empty(6)
    err[:3] = goal_pos - ee_pos
    err[3:] = rotvec_from_mat(matmul3(goal_rot, ee_rot.T.copy()))
    dq = _dls(jac, err, damping)
    blocked = False
    for j in range(n):
        if (q[j] >= hi[j] - 1e-6 and dq[j] > 0) or (q[j] <= lo[j] + 1e-6 and dq[j] < 0):
            jac[:, j] = 0.0
            blocked = True
    if blocked:
        dq = _dls(jac, err, damping)
    peak = np.max(np.abs(dq))
    if peak > max_step:
        dq *= max_step / peak
    return np.minimum(np.maximum(q + dq, lo), hi)


@numba.njit(cache=True)
def feed_forward(qfrc_bias, qfrc_applied, dof_adr, limit):
    for j in range(dof_adr.size):
        qfrc_applied[dof_adr[j]] = min(max(qfrc_bias[dof_adr[j]], -limit[j]), limit[j])


class ArmKinematics:
    """DLS IK and FK of the Z1 on a compiled B2Z1 model."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.ee_site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "ee")
        joints = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in R.ARM_JOINTS]
        self.qpos_adr = model.jnt_qposadr[joints]
        self.dof_adr = model.jnt_dofadr[joints]
        self.lo, self.hi = model.jnt_range[joints].T.copy()
        self.torque_limit = np.array([R.TORQUE_LIMIT[j] for j in R.ARM_JOINTS])
        self.jacp, self.jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        self._scratch = mujoco.MjData(model)
        self._scratch.qpos[:] = model.qpos0

    def ee_pose(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        return data.site_xpos[self.ee_site].copy(), data.site_xmat[self.ee_site].reshape(3, 3).copy()

    def dls_targets(
        self, data: mujoco.MjData, goal_pos: np.ndarray, goal_rot: np.ndarray, damping: float = IK_DAMPING
    ) -> np.ndarray:
        """Arm joint targets for one control step (needs kinematics and com positions of ``data``)."""
        mujoco.mj_jacSite(self.model, data, self.jacp, self.jacr, self.ee_site)
        return dls_targets_kernel(
            self.jacp,
            self.jacr,
            self.dof_adr,
            data.site_xpos[self.ee_site],
            data.site_xmat[self.ee_site].reshape(3, 3),
            goal_pos,
            goal_rot,
            data.qpos,
            self.qpos_adr,
            self.lo,
            self.hi,
            damping,
            IK_MAX_STEP,
        )

    def hold_against_gravity(self, data: mujoco.MjData) -> None:
        """Feed forward the arm's bias torques (gravity, Coriolis) as applied joint torques,
        as the Z1's own controller does, so that its servos track without sag.

        They are joint torques, internal to the robot: the arm's weight still rests on the
        trunk. Taken from ``qfrc_bias`` of the last forward pass and clipped to the limits.
        """
        feed_forward(data.qfrc_bias, data.qfrc_applied, self.dof_adr, self.torque_limit)

    def fk_in_base(self, q_arm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """End-effector position and rotation in the base frame for arm angles ``q_arm``."""
        d = self._scratch
        d.qpos[self.qpos_adr] = q_arm
        d.qpos[:7] = _IDENTITY_BASE
        mujoco.mj_kinematics(self.model, d)
        return d.site_xpos[self.ee_site].copy(), d.site_xmat[self.ee_site].reshape(3, 3).copy()

    def solve(
        self, goal_pos: np.ndarray, goal_rot: np.ndarray, q_start: np.ndarray, iterations: int = 300, base_qpos=None
    ) -> np.ndarray:
        """Iterate the DLS step kinematically (no dynamics) from ``q_start``; returns the final angles."""
        d = self._scratch
        d.qpos[:7] = _IDENTITY_BASE if base_qpos is None else base_qpos
        d.qpos[self.qpos_adr] = q_start
        for _ in range(iterations):
            mujoco.mj_kinematics(self.model, d)
            mujoco.mj_comPos(self.model, d)
            d.qpos[self.qpos_adr] = self.dls_targets(d, goal_pos, goal_rot)
        mujoco.mj_kinematics(self.model, d)
        return d.qpos[self.qpos_adr].copy()

    def scratch_ee_pose(self) -> tuple[np.ndarray, np.ndarray]:
        return self.ee_pose(self._scratch)
