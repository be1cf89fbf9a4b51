"""Analytic leg kinematics against MuJoCo's, and IK as the inverse of FK."""

from __future__ import annotations

import mujoco
import numpy as np
from conftest import course_and_model

from tawbc_data.sim import robot as R
from tawbc_data.sim.leg_kinematics import foot_positions, leg_ik, leg_jacobians

LO = np.array([R.JOINT_RANGE[p][0] for p in R.LEG_PARTS])
HI = np.array([R.JOINT_RANGE[p][1] for p in R.LEG_PARTS])


def _random_q(rng, n):
    # the working range of a walking leg: thigh forward of the vertical-down ... tucked
    return rng.uniform([-0.6, -0.5, -2.6], [0.6, 2.0, -0.6], (n, 4, 3))


def test_forward_kinematics_matches_mujoco():
    _, model = course_and_model("flat", 0)
    data = mujoco.MjData(model)
    adr = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)] for j in R.LEG_JOINTS]
    sites = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{leg}_foot") for leg in R.LEGS]
    rng = np.random.default_rng(0)
    for q in _random_q(rng, 50):
        data.qpos[:7] = (0, 0, 0, 1, 0, 0, 0)
        data.qpos[adr] = q.ravel()
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(foot_positions(q), data.site_xpos[sites], atol=1e-12)


def test_inverse_kinematics_inverts_forward_kinematics():
    rng = np.random.default_rng(1)
    q = _random_q(rng, 500)
    # the solution IK returns: the foot below the hip axis (a tucked leg can have it above)
    below = (-0.35 * np.cos(q[..., 1]) - 0.35 * np.cos(q[..., 1] + q[..., 2])) < 0
    assert below.mean() > 0.9
    np.testing.assert_allclose(leg_ik(foot_positions(q))[below], q[below], atol=1e-9)
    # the default stance: the feet under the hips at the nominal height
    stance = foot_positions(np.tile(R.DEFAULT_LEG_Q.reshape(4, 3), (1, 1)))
    np.testing.assert_allclose(leg_ik(stance), R.DEFAULT_LEG_Q.reshape(4, 3), atol=1e-12)


def test_out_of_reach_targets_give_a_straight_leg_toward_them():
    far = foot_positions(R.DEFAULT_LEG_Q.reshape(4, 3)) - np.array([0.0, 0.0, 1.0])
    q = leg_ik(far)
    np.testing.assert_allclose(q[:, 2], 0.0, atol=1e-6)  # knee straight (outside the calf range: callers clip)
    assert np.isfinite(q).all()


def test_jacobian_matches_finite_differences():
    rng = np.random.default_rng(2)
    q = _random_q(rng, 20)
    jac = leg_jacobians(q)
    eps = 1e-6
    for j in range(3):
        dq = np.zeros(3)
        dq[j] = eps
        numeric = (foot_positions(q + dq) - foot_positions(q - dq)) / (2 * eps)
        np.testing.assert_allclose(jac[..., :, j], numeric, atol=1e-8)
