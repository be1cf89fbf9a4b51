"""Damped least squares IK of the Z1: kinematic convergence and the servo-driven arm."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import course_and_model

from tawbc_data.sim import robot as R
from tawbc_data.sim.arm_ik import ArmKinematics, dls_targets_kernel
from tawbc_data.sim.rotations import geodesic_angle, mat_from_rpy

SAMPLE_LO = np.array([R.ARM_SAMPLE_RANGE[j][0] for j in R.ARM_JOINTS])
SAMPLE_HI = np.array([R.ARM_SAMPLE_RANGE[j][1] for j in R.ARM_JOINTS])


def test_dls_step_is_the_damped_least_squares_formula():
    rng = np.random.default_rng(0)
    jac = rng.normal(size=(6, 6))
    err = rng.normal(size=6) * 0.01
    lam = 0.05
    expected = jac.T @ np.linalg.solve(jac @ jac.T + lam**2 * np.eye(6), err)
    jacp, jacr = np.zeros((3, 10)), np.zeros((3, 10))
    dof = np.array([2, 3, 5, 6, 8, 9])
    jacp[:, dof], jacr[:, dof] = jac[:3], jac[3:]
    # zero orientation error when goal_rot == ee_rot: pass the position error only
    err[3:] = 0.0
    expected = jac.T @ np.linalg.solve(jac @ jac.T + lam**2 * np.eye(6), err)
    qpos = np.zeros(10)
    out = dls_targets_kernel(
        jacp, jacr, dof, np.zeros(3), np.eye(3), err[:3], np.eye(3), qpos, dof, -np.ones(6) * 10, np.ones(6) * 10, lam, 1e9,
        np.zeros((0, 6)), np.zeros(0),
    )  # fmt: skip
    np.testing.assert_allclose(out, expected, atol=1e-12)


def test_random_reachable_targets_converge_from_a_fixed_base():
    """>= 95 % of FK poses of random arm configurations, reached within 3 mm and 0.05 rad.

    Reachable: configurations that keep the arm clear of the trunk, head and lidar (the
    IK's keep-out rows would rightly refuse the others)."""
    _, model = course_and_model("flat", 0)
    arm = ArmKinematics(model)
    rng = np.random.default_rng(42)
    # the base stands somewhere in the world, pitched and turned: the IK works in the world frame
    base_rot = mat_from_rpy(0.1, -0.2, 0.8)
    base_pos = np.array([1.0, -2.0, 0.5])
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, base_rot.ravel())
    hits, n = 0, 0
    while n < 200:
        q = rng.uniform(SAMPLE_LO, SAMPLE_HI)
        if arm.touches_body(q):
            continue
        p_b, r_b = arm.fk_in_base(q)
        n += 1
        goal_pos, goal_rot = base_pos + base_rot @ p_b, base_rot @ r_b
        arm.solve(goal_pos, goal_rot, np.array(R.ARM_HOME), base_qpos=np.concatenate([base_pos, quat]))
        pos, rot = arm.scratch_ee_pose()
        hits += np.linalg.norm(pos - goal_pos) <= 0.003 and geodesic_angle(rot, goal_rot) <= 0.05
    assert hits / n >= 0.95, hits / n


def test_servo_driven_arm_reaches_front_targets_in_simulation():
    """The physical arm: servos move it toward the per-step DLS targets while the robot
    stands on its legs (trunk held still), 4 s per target. Servo lag, the lidar in the
    way and local minima of the orientation may cost a few. The trunk is held by resetting
    its pose each physics step, so the feet's contact forces still shake it within a step:
    with stiff friction (sim.mjcf) most final errors are 0.2-1.0 mm larger than with MuJoCo's
    soft default, and 17 of these 20 land within 3 mm against 18 there."""
    from tawbc_data.sim.env import B2Z1Env

    env = B2Z1Env(terrain="flat", level=0, domain_randomization=False)
    env.reset(seed=0)
    model, data, arm = env.model, env.data, env.arm
    start = data.qpos.copy()
    base_rot = data.xmat[1].reshape(3, 3).copy()
    rng = np.random.default_rng(1)
    front_lo = np.maximum(SAMPLE_LO, [-0.8, 0.3, -2.6, -1.3, -1.2, -1.5])
    front_hi = np.minimum(SAMPLE_HI, [0.8, 1.8, 0.0, 1.3, 1.2, 1.5])
    hits, n = 0, 20
    for _ in range(n):
        data.qpos[:], data.qvel[:] = start, 0.0
        mujoco.mj_forward(model, data)
        p_b, r_b = arm.fk_in_base(rng.uniform(front_lo, front_hi))
        goal_pos, goal_rot = start[:3] + base_rot @ p_b, base_rot @ r_b
        for _ in range(200):  # 4 s of 50 Hz control
            data.ctrl[12:18] = arm.dls_targets(data, goal_pos, goal_rot)
            arm.hold_against_gravity(data)
            for _ in range(10):
                mujoco.mj_step(model, data)
                data.qpos[:7], data.qvel[:6] = start[:7], 0.0
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
        pos, rot = arm.ee_pose(data)
        hits += np.linalg.norm(pos - goal_pos) <= 0.003 and geodesic_angle(rot, goal_rot) <= 0.05
    assert hits >= 17, hits


def test_keep_out_measures_clearance_and_pushes_points_away():
    from tawbc_data.sim import robot as R
    from tawbc_data.sim.arm_ik import _clearance

    above_trunk = np.array([0.0, 0.0, R.TRUNK_HALF[2] + 0.03])
    d, n = _clearance(above_trunk)
    assert d == pytest.approx(0.03) and np.allclose(n, [0, 0, 1])
    beside_lidar = np.array([R.LIDAR_POS[0], R.LIDAR_RADIUS + 0.02, R.LIDAR_POS[2]])
    d, n = _clearance(beside_lidar)
    assert d == pytest.approx(0.02) and np.allclose(n, [0, 1, 0])
    inside = np.array([0.1, 0.0, 0.0])
    assert _clearance(inside)[0] < 0
    # the IK's keep-out rows push the arm away: a step along them raises the clearance
    _, model = course_and_model("flat", 0)
    arm = ArmKinematics(model)
    rng = np.random.default_rng(0)
    touching = [q for q in rng.uniform(SAMPLE_LO, SAMPLE_HI, (400, 6)) if arm.touches_body(q)]
    assert len(touching) > 10
    for q in touching[:10]:
        arm.touches_body(q)
        rows, err = arm.keep_out(arm._scratch)
        dq = np.linalg.lstsq(rows, err, rcond=None)[0]  # what the rows ask of the joints
        arm.touches_body(q + 0.2 * dq)
        after = arm.keep_out(arm._scratch)[1]
        assert after.sum() < err.sum()
