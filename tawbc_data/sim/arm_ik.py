"""Arm control: damped least squares IK in the world frame (the paper's "Arm Control").

Each control step, with the 6-D pose error e = [p_goal - p_ee, rotvec(R_goal R_ee^T)]
(p_goal led by the command's velocity times the servos' time constant: ``IK_MAX_LEAD``)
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
from tawbc_data.sim.rotations import matmul3, matvec3, rotvec_from_mat

IK_DAMPING = 0.05  # lambda
_IDENTITY_BASE = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # free joint at the origin, unrotated
ARM_SERVO_LAG = R.KD["arm_joint1"] / R.KP["arm_joint1"]  # s: the arm servos' time constant
# largest lead of a target over its joint: the servo then moves the joint at no more than
# the Z1's 3.14 rad/s
IK_MAX_STEP = R.ARM_VELOCITY_LIMIT * ARM_SERVO_LAG
# the IK aims where the EE command will be one servo time constant ahead (the rate of
# the goal's interpolation, in its frame; this far at most), so that the EE does not
# follow a moving command a servo lag behind
IK_MAX_LEAD = 0.05  # m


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
def dls_targets_kernel(
    jacp, jacr, dof_adr, ee_pos, ee_rot, goal_pos, goal_rot, qpos, qpos_adr, lo, hi, damping, max_step, extra_jac, extra_err
):
    """Arm joint targets q + dq, dq = J^T (J J^T + lambda^2 I)^-1 e, within the joint ranges.

    Extra rows (``extra_jac`` k x n, ``extra_err`` k) join the six of the pose task: the
    keep-out rows that push arm points away from the trunk and the lidar.
    A joint already at a limit that the step would push further is taken out of J and
    the step re-solved (otherwise it would eat the step-size budget below and stall the
    others); then dq is scaled down so that no joint leads by more than ``max_step``.
    Compiled, as it runs every control step on a 6 x 6 system where numpy's per-call
    overhead dominates.
    """
    n, k = dof_adr.size, extra_err.size
    jac = np.empty((6 + k, n))
    q = np.empty(n)
    for j in range(n):
        q[j] = qpos[qpos_adr[j]]
        for i in range(3):
            jac[i, j] = jacp[i, dof_adr[j]]
            jac[3 + i, j] = jacr[i, dof_adr[j]]
    jac[6:] = extra_jac
    err = np.empty(6 + k)
    err[:3] = goal_pos - ee_pos
    err[3:6] = rotvec_from_mat(matmul3(goal_rot, ee_rot.T.copy()))
    err[6:] = extra_err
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


# points of the arm kept out of the trunk, head and lidar: (body, offset in the body frame)
KEEP_OUT_POINTS = (
    ("arm_link03", (0.13, 0.0, 0.035)),  # mid-forearm
    ("arm_link04", (0.0, 0.0, 0.0)),  # wrist
    ("arm_link06", (0.0, 0.0, 0.0)),
    ("gripper_stator", (0.045, 0.0, 0.0)),
)
KEEP_OUT_MARGIN = 0.10  # m: within this of the body a point is pushed out
KEEP_OUT_GAIN = 1.0  # share of the missing margin asked back per step
_BOXES = np.array([[0.0, 0.0, 0.0, *R.TRUNK_HALF], [*R.HEAD_POS, *R.HEAD_HALF]])  # centre, half sizes
_LIDAR = np.array([*R.LIDAR_POS, R.LIDAR_RADIUS, R.LIDAR_HALF_LENGTH])


@numba.njit(cache=True)
def _clearance(p):
    """Distance (m, < 0 inside) of a base-frame point from the trunk, head and lidar, and the
    outward direction (base frame) of the nearest."""
    best, normal = 1e9, np.zeros(3)
    for b in range(_BOXES.shape[0]):
        d = np.abs(p - _BOXES[b, :3]) - _BOXES[b, 3:]
        outside = np.sqrt(np.sum(np.maximum(d, 0.0) ** 2))
        dist = outside if outside > 0 else d.max()
        if dist < best:
            best = dist
            g = np.maximum(d, 0.0) if outside > 0 else (d == d.max()) * 1.0
            g = g * np.sign(p - _BOXES[b, :3])
            normal = g / max(np.sqrt(np.sum(g * g)), 1e-12)
    r = p[:2] - _LIDAR[:2]
    radial, axial = np.hypot(r[0], r[1]) - _LIDAR[3], abs(p[2] - _LIDAR[2]) - _LIDAR[4]
    dist = np.hypot(max(radial, 0.0), max(axial, 0.0)) if (radial > 0 or axial > 0) else max(radial, axial)
    if dist < best:
        best = dist
        g = np.zeros(3)
        if radial > 0 or radial >= axial:
            g[:2] = r / max(np.hypot(r[0], r[1]), 1e-12) * max(radial, 1e-9 if radial >= axial else 0.0)
        if axial > 0 or axial > radial:
            g[2] = np.sign(p[2] - _LIDAR[2]) * max(axial, 1e-9 if axial > radial else 0.0)
        normal = g / max(np.sqrt(np.sum(g * g)), 1e-12)
    return best, normal


@numba.njit(cache=True)
def keep_out_rows(xpos, xmat, xaxis, xanchor, joint_ids, point_bodies, point_offsets, point_joints, base_pos, base_rot):
    """Rows n^T J_p and errors that push protected arm points out of the robot's own body.

    J_p of a point comes from the joint axes and anchors (world): column j is
    axis_j x (p - anchor_j) for the joints upstream of the point.
    """
    rows = np.zeros((point_bodies.size, joint_ids.size))
    err = np.zeros(point_bodies.size)
    k = 0
    for i in range(point_bodies.size):
        b = point_bodies[i]
        rot = xmat[b].reshape(3, 3)
        p = xpos[b] + matvec3(rot, point_offsets[i])
        p_base = matvec3(base_rot.T.copy(), p - base_pos)
        dist, n_base = _clearance(p_base)
        if dist >= KEEP_OUT_MARGIN:
            continue
        n_world = matvec3(base_rot, n_base)
        for j in range(point_joints[i]):
            a, c = xaxis[joint_ids[j]], p - xanchor[joint_ids[j]]
            col = np.array([a[1] * c[2] - a[2] * c[1], a[2] * c[0] - a[0] * c[2], a[0] * c[1] - a[1] * c[0]])
            rows[k, j] = np.sum(n_world * col)
        err[k] = KEEP_OUT_GAIN * (KEEP_OUT_MARGIN - dist)
        k += 1
    return rows[:k].copy(), err[:k].copy()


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
        self.joint_ids = np.array(joints)
        names = [link.name for link in R.ARM_LINKS]
        self.point_bodies = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, b) for b, _ in KEEP_OUT_POINTS])
        self.point_offsets = np.array([o for _, o in KEEP_OUT_POINTS], dtype=np.float64)
        # joints upstream of each point: the chain's joints up to and including its body's
        chain = [link.joint for link in R.ARM_LINKS]
        self.point_joints = np.array(
            [sum(1 for j in chain[: names.index(b) + 1] if j in R.ARM_JOINTS) for b, _ in KEEP_OUT_POINTS]
        )
        self.trunk = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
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
        extra_jac, extra_err = self.keep_out(data)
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
            extra_jac,
            extra_err,
        )

    def keep_out(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Keep-out rows for the current arm pose (see ``keep_out_rows``)."""
        return keep_out_rows(
            data.xpos,
            data.xmat,
            data.xaxis,
            data.xanchor,
            self.joint_ids,
            self.point_bodies,
            self.point_offsets,
            self.point_joints,
            data.xpos[self.trunk],
            data.xmat[self.trunk].reshape(3, 3),
        )

    def touches_body(self, q_arm: np.ndarray) -> bool:
        """Does the arm at ``q_arm`` (base at the origin) bring a protected point within the
        keep-out margin of the trunk, head or lidar."""
        self.fk_in_base(q_arm)
        return bool(self.keep_out(self._scratch)[1].size)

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
