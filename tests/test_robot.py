"""The B2+Z1 model: mass, joint table, servos, sensors, stance and standing."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import course_and_model

from tawbc_data.sim import robot as R

# the published table (shared/reference/robot.md), written out here on purpose: the
# model must match the document, not merely the constants module
TABLE_RANGES = {
    "hip": (-0.87, 0.87),
    "thigh": (-0.94, 4.69),
    "calf": (-2.82, -0.43),
    "arm_joint1": (-2.618, 2.618),
    "arm_joint2": (0.0, 2.967),
    "arm_joint3": (-2.880, 0.0),
    "arm_joint4": (-1.518, 1.518),
    "arm_joint5": (-1.344, 1.344),
    "arm_joint6": (-2.793, 2.793),
    "gripper_joint": (-1.571, 0.0),
}
TABLE_TORQUES = {"hip": 200, "thigh": 200, "calf": 320, "arm_joint2": 60, "arm_joint1": 30, "arm_joint3": 30}


def _model(kind="steps", level=0):
    """A tile whose spawn platform is flat ground at z = 0."""
    return course_and_model(kind, level)[1]


def _jid(model, name):
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)


def _default_pose(model, height):
    """Data with the base at ``height`` and the legs and arm at their default angles."""
    d = mujoco.MjData(model)
    d.qpos[2] = height
    for names, values in ((R.LEG_JOINTS, R.DEFAULT_LEG_Q), (R.ARM_JOINTS, R.DEFAULT_ARM_Q)):
        for n, v in zip(names, values, strict=True):
            d.qpos[model.jnt_qposadr[_jid(model, n)]] = v
    return d


def _stand(model, steps):
    """Default stance on default targets from the FK height; returns data after ``steps``."""
    d = _default_pose(model, R.default_standing_height() + 0.005)
    d.ctrl[:] = np.concatenate([R.DEFAULT_LEG_Q, R.DEFAULT_ARM_Q, [0.0]])
    mujoco.mj_step(model, d, nstep=steps)
    return d


def test_total_mass_about_80_kg():
    model = _model()
    robot_mass = model.body_subtreemass[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "trunk")]
    assert robot_mass == pytest.approx(R.total_mass(), abs=1e-6)
    assert 79.0 <= robot_mass <= 81.5


def test_joint_ranges_and_torque_limits_equal_the_table():
    model = _model()
    for joint in R.ACTUATED_JOINTS:
        expected = TABLE_RANGES[R.joint_kind(joint)]
        np.testing.assert_allclose(model.jnt_range[_jid(model, joint)], expected, atol=1e-9, err_msg=joint)
        act = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, joint)
        assert model.actuator_trnid[act, 0] == _jid(model, joint)
        limit = TABLE_TORQUES.get(R.joint_kind(joint), 30)
        np.testing.assert_allclose(model.actuator_forcerange[act], (-limit, limit), err_msg=joint)
        np.testing.assert_allclose(model.actuator_ctrlrange[act], expected, atol=1e-9, err_msg=joint)
        assert model.actuator_gainprm[act, 0] == R.KP[R.joint_kind(joint)]
        assert model.actuator_biasprm[act, 2] == -R.KD[R.joint_kind(joint)]


def test_pd_runs_at_500_hz_under_a_50_hz_control_step():
    from tawbc_data.sim.mjcf import CONTROL_DT, SUBSTEPS

    model = _model()
    assert 1 / model.opt.timestep >= 200 and model.opt.timestep == pytest.approx(0.002)
    assert SUBSTEPS * model.opt.timestep == pytest.approx(CONTROL_DT) and CONTROL_DT == pytest.approx(0.02)


def test_primitive_collision_geometry_only():
    model = _model()
    robot = np.flatnonzero(model.geom_bodyid > 0)
    primitives = {
        mujoco.mjtGeom.mjGEOM_BOX,
        mujoco.mjtGeom.mjGEOM_CAPSULE,
        mujoco.mjtGeom.mjGEOM_CYLINDER,
        mujoco.mjtGeom.mjGEOM_SPHERE,
    }
    assert {int(t) for t in model.geom_type[robot]} <= {int(p) for p in primitives}
    assert model.nmesh == 0  # this tile has no mesh at all


def test_arm_fk_matches_the_published_poses():
    from tawbc_data.sim.arm_ik import ArmKinematics

    arm = ArmKinematics(_model())
    for q, expected in ((R.ARM_HOME, (0.275, 0, 0.291)), (R.ARM_FORWARD, (0.50, 0, 0.41))):
        pos, _ = arm.fk_in_base(np.array(q))
        np.testing.assert_allclose(pos - np.array(R.ARM_MOUNT), expected, atol=5e-3)


def test_arm_mount_in_published_range_and_clear_of_the_lidar():
    x, y, z = R.ARM_MOUNT
    assert 0.08 <= x <= 0.15 and y == 0 and 0.08 <= z <= 0.10
    model = _model()
    d = mujoco.MjData(model)
    lidar = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "lidar")
    arm_geoms = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, link.name) for link in R.ARM_LINKS]
    for q in (R.ARM_HOME, R.ARM_FORWARD):
        for n, v in zip(R.ARM_JOINTS, q, strict=True):
            d.qpos[model.jnt_qposadr[_jid(model, n)]] = v
        mujoco.mj_kinematics(model, d)
        for g in arm_geoms:
            dist = mujoco.mj_geomDistance(model, d, lidar, g, 0.5, None)
            assert dist > 0.01, (q, g)


def test_standing_height_matches_forward_kinematics():
    # FK of the default stance from the table figures, independent of MuJoCo
    thigh, calf = 0.8, -1.5
    fk = 0.35 * np.cos(thigh) + 0.35 * np.cos(thigh + calf) + 0.032
    assert R.default_standing_height() == pytest.approx(fk, abs=1e-9)
    model = _model()
    d = _stand(model, 1000)  # 2 s to settle on default targets
    assert abs(d.qpos[2] - fk) < 0.02


def test_stands_10_s_on_default_targets_with_little_drift():
    course, model = course_and_model("flat", 9)
    d = mujoco.MjData(model)
    d.qpos[2] = course.height(0.0, 0.0) + R.default_standing_height() + 0.005
    for names, values in ((R.LEG_JOINTS, R.DEFAULT_LEG_Q), (R.ARM_JOINTS, R.DEFAULT_ARM_Q)):
        for n, v in zip(names, values, strict=True):
            d.qpos[model.jnt_qposadr[_jid(model, n)]] = v
    d.ctrl[:] = np.concatenate([R.DEFAULT_LEG_Q, R.DEFAULT_ARM_Q, [0.0]])
    mujoco.mj_step(model, d, nstep=250)
    start = d.qpos[:3].copy()
    mujoco.mj_step(model, d, nstep=5000)
    assert np.linalg.norm(d.qpos[:3] - start) < 0.05
    height = d.qpos[2] - course.height(d.qpos[0], d.qpos[1])
    assert abs(height - R.default_standing_height()) < 0.02


def test_sensors_report_orientation_angular_velocity_and_foot_forces():
    model = _model()
    d = _stand(model, 500)
    adr = {model.sensor(i).name: model.sensor_adr[i] for i in range(model.nsensor)}
    np.testing.assert_allclose(d.sensordata[adr["base_quat"] : adr["base_quat"] + 4], d.qpos[3:7], atol=1e-3)
    np.testing.assert_allclose(d.sensordata[adr["base_gyro"] : adr["base_gyro"] + 3], d.qvel[3:6], atol=1e-2)
    total = np.zeros(3)
    for leg in R.LEGS:
        a = adr[f"{leg}_foot"]
        assert d.sensordata[a] >= 1  # contact found
        total -= d.sensordata[a + 1 : a + 4]  # the sensor reports the foot's force on the ground
    weight = model.body_subtreemass[1] * 9.81
    assert total[2] == pytest.approx(weight, rel=0.02)
    assert np.hypot(total[0], total[1]) < 0.02 * weight
    assert d.sensordata[adr["trunk_contact"]] == 0
    assert d.ncon <= 8  # four feet on boxes: lean contacts


def test_default_com_is_the_models_and_the_nominal_feet_centre_under_it():
    from tawbc_data.sim.gait import DEFAULT_FEET, NOMINAL_FEET

    model = _model()
    d = _default_pose(model, R.default_standing_height())
    mujoco.mj_forward(model, d)
    trunk = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "trunk")
    com_base = d.xmat[trunk].reshape(3, 3).T @ (d.subtree_com[trunk] - d.xpos[trunk])
    np.testing.assert_allclose(com_base, R.DEFAULT_COM, atol=1e-3)
    # the arm on the trunk's front puts the centre of mass ahead of the default feet's centre
    assert NOMINAL_FEET[:, 0].mean() - DEFAULT_FEET[:, 0].mean() > 0.02
    np.testing.assert_allclose(NOMINAL_FEET[:, :2].mean(axis=0), R.DEFAULT_COM[:2], atol=1e-9)
    np.testing.assert_allclose(NOMINAL_FEET[:, 2], DEFAULT_FEET[:, 2])
