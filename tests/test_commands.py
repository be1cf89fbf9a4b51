"""Base commands, EE goal sampling in S (and the alternatives), interpolation, rejection."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import course_and_model

from tawbc_data.sim import commands as C
from tawbc_data.sim.arm_ik import ArmKinematics
from tawbc_data.sim.rotations import geodesic_angle, mat_from_quat, mat_from_rpy, quat_from_mat, rpy_from_mat
from tawbc_data.sim.sensing import NOMINAL_HEIGHT, ground_frame


def test_base_commands_cover_the_ranges_with_a_share_standing():
    rng = np.random.default_rng(0)
    cmds = [C.sample_base_command(rng) for _ in range(5000)]
    standing = np.mean([c.standing for c in cmds])
    assert abs(standing - C.STANDING_SHARE) < 0.02
    moving = np.array([c.as_array() for c in cmds if not c.standing])
    assert moving[:, 0].min() >= -0.8 and moving[:, 0].max() <= 0.8
    assert moving[:, 1].min() >= -0.6 and moving[:, 1].max() <= 0.6
    assert moving[:, 0].min() < -0.75 and moving[:, 1].max() > 0.55  # uniform over the whole range


def _sampler(mode, height=-10.0, orientation="outward"):
    _, model = course_and_model("flat", 0)
    return C.EEGoalSampler(mode, lambda x, y: height, ArmKinematics(model), orientation=orientation)


def test_fcp_goals_are_spherical_around_the_centre_of_s():
    sampler = _sampler("fcp")
    rng = np.random.default_rng(1)
    eye, zero = np.eye(3), np.zeros(3)
    ls, ps, ys, rpys = [], [], [], []
    for _ in range(2000):
        goal = sampler.sample(rng, zero, eye, np.array([0, 0, NOMINAL_HEIGHT]), eye, np.ones(3), eye)
        off = goal.end_pos - C.SPHERE_CENTRE_IN_G
        ls.append(np.linalg.norm(off))
        ps.append(np.arcsin(off[2] / ls[-1]))
        ys.append(np.arctan2(off[1], off[0]))
        rpys.append(rpy_from_mat(mat_from_quat(goal.end_quat)))
    ls, ps, ys, rpys = map(np.array, (ls, ps, ys, rpys))
    assert 0.4 - 1e-9 <= ls.min() and ls.max() <= 0.8 + 1e-9
    assert -np.pi / 3 - 1e-9 <= ps.min() and ps.max() <= np.pi / 4 + 1e-9 and ps.min() < -0.95
    assert -1.2 - 1e-9 <= ys.min() and ys.max() <= 1.2 + 1e-9 and ys.max() > 1.15
    # orientation: the EE x axis points outward along (p, y), turned by up to 0.5 rad per axis
    x_axis_p, x_axis_y = -rpys[:, 1], rpys[:, 2]  # the x axis of rpy (r, q, w) has elevation -q, azimuth w
    for delta in (rpys[:, 0], ps - x_axis_p, x_axis_y - ys):
        assert np.abs(delta).max() <= 0.5 + 1e-9 and np.abs(delta).max() > 0.49
        assert abs(delta.mean()) < 0.03  # centred on the outward direction
    # p_c: the shoulder at the nominal stance, above the FCP
    assert C.SPHERE_CENTRE_IN_G[2] == pytest.approx(NOMINAL_HEIGHT + 0.085 + 0.1035)


def test_the_papers_goal_orientations_are_uniform_rpy_in_s():
    """--goal-orientation paper: roll, pitch and yaw each U(-pi/2, pi/2) in S, whatever the
    goal's direction (the outward default keeps them within 0.5 rad of it)."""
    sampler = _sampler("fcp", orientation="paper")
    rng = np.random.default_rng(2)
    eye, zero = np.eye(3), np.zeros(3)
    base_pos = np.array([0, 0, NOMINAL_HEIGHT])
    goals = [sampler.sample(rng, zero, eye, base_pos, eye, np.ones(3), eye) for _ in range(2000)]
    rpys = np.array([rpy_from_mat(mat_from_quat(goal.end_quat)) for goal in goals])
    assert np.abs(rpys).max() <= np.pi / 2 + 1e-9
    for axis in range(3):
        assert np.abs(rpys[:, axis]).max() > 1.5 and abs(rpys[:, axis].mean()) < 0.1
        assert 0.2 < np.mean(np.abs(rpys[:, axis]) > np.pi / 4) < 0.8  # spread over the range, not near 0
    with pytest.raises(ValueError, match="goal_orientation 'up' is unknown; allowed: outward, paper"):
        _sampler("fcp", orientation="up")


def test_sampling_frame_s_is_g_translated_by_p_c():
    n = np.array([0.2, -0.1, 1.0]) / np.linalg.norm([0.2, -0.1, 1.0])
    base_pos, base_rot = np.array([1.0, 2.0, 0.6]), mat_from_rpy(0.1, 0.3, -0.7)
    g_pos, g_rot = ground_frame(n, -0.05, base_pos, base_rot)
    s_pos, s_rot = C.sampling_frame(g_pos, g_rot)
    np.testing.assert_allclose(s_rot, g_rot)
    np.testing.assert_allclose(g_rot.T @ (s_pos - g_pos), C.SPHERE_CENTRE_IN_G, atol=1e-12)
    assert (s_pos - g_pos) @ n == pytest.approx(C.SPHERE_CENTRE_IN_G[2])  # p_c's height is along n_f
    # a goal drawn in S is the same point as its position in G minus p_c
    sampler = _sampler("fcp")
    goal = sampler.sample(np.random.default_rng(0), g_pos, g_rot, base_pos, base_rot, base_pos, base_rot)
    in_s = s_rot.T @ (g_pos + g_rot @ goal.end_pos - s_pos)
    assert 0.4 - 1e-9 <= np.linalg.norm(in_s) <= 0.8 + 1e-9


def test_goal_velocity_is_the_rate_along_the_path_and_zero_once_reached():
    eye = quat_from_mat(np.eye(3))
    centre = np.array([0.1, 0.0, 0.7])
    goal = C.EEGoal("G", np.array([0.5, -0.3, 0.6]), eye, np.array([0.2, 0.5, 0.4]), eye, 2.0, centre, hold=1.0)
    for _ in range(3):
        goal.advance(0.4)
        before, rate = goal.pose()[0], goal.velocity()
        goal.advance(1e-4)
        np.testing.assert_allclose((goal.pose()[0] - before) / 1e-4, rate, atol=1e-3)
        goal.elapsed -= 1e-4
    goal.advance(2.0)  # in the hold
    np.testing.assert_allclose(goal.velocity(), 0.0)


def test_interpolation_moves_on_the_sphere_from_the_current_pose_to_the_goal():
    """VBC's interpolation: (l, p, y) about the centre go linearly, so a path between two goals
    either side of the centre goes round it, where a straight line would cut through (the
    trunk, in the robot's case); the yaw takes the short way round."""
    start_rot, end_rot = mat_from_rpy(0.0, 0.0, 0.0), mat_from_rpy(0.0, 0.0, 1.0)
    centre = np.array([0.1, 0.0, 0.7])
    start, end = centre + C.spherical_offset(0.4, 0.2, 1.0), centre + C.spherical_offset(0.6, -0.4, -1.0)
    goal = C.EEGoal("G", start, quat_from_mat(start_rot), end, quat_from_mat(end_rot), 2.0, centre)
    pos, rot = goal.pose()
    np.testing.assert_allclose(pos, start, atol=1e-12)
    np.testing.assert_allclose(rot, start_rot, atol=1e-12)
    goal.advance(1.0)
    pos, rot = goal.pose()
    np.testing.assert_allclose(pos, centre + C.spherical_offset(0.5, -0.1, 0.0), atol=1e-12)
    assert np.linalg.norm(pos - centre) > np.linalg.norm((start + end) / 2 - centre) + 0.2
    assert geodesic_angle(rot, start_rot) == pytest.approx(0.5)
    goal.advance(5.0)
    pos, rot = goal.pose()
    assert goal.done
    np.testing.assert_allclose(pos, end, atol=1e-12)
    np.testing.assert_allclose(rot, end_rot, atol=1e-12)
    behind = C.EEGoal("G", centre + C.spherical_offset(0.5, 0.0, 3.0), eye4 := quat_from_mat(np.eye(3)),
                      centre + C.spherical_offset(0.5, 0.0, -3.0), eye4, 1.0, centre)  # fmt: skip
    behind.advance(0.5)
    np.testing.assert_allclose(behind.pose()[0], centre + C.spherical_offset(0.5, 0.0, np.pi), atol=1e-12)


def test_goals_colliding_with_terrain_or_trunk_are_rejected():
    course, model = course_and_model("stairs_down", 9)
    sampler = C.EEGoalSampler("fcp", course.height, ArmKinematics(model))
    rng = np.random.default_rng(2)
    base_pos = np.array([0.9, 0.0, course.height(0.9, 0.0) + NOMINAL_HEIGHT])  # at the platform edge
    base_rot = mat_from_rpy(0.0, 0.3, 0.0)
    g_pos, g_rot = ground_frame(np.array([0.0, 0.0, 1.0]), -course.height(0.0, 0.0), base_pos, base_rot)
    for _ in range(300):
        goal = sampler.sample(rng, g_pos, g_rot, base_pos, base_rot, base_pos, base_rot)
        pos_w, rot_w = g_pos + g_rot @ goal.end_pos, g_rot @ mat_from_quat(goal.end_quat)
        assert not sampler.collides(pos_w, rot_w, base_pos, base_rot)
        for p in (pos_w, pos_w - C.WRIST_TO_EE * rot_w[:, 0]):
            assert p[2] >= course.height(p[0], p[1]) + C.GOAL_CLEARANCE
    assert sampler.rejected > 0  # low goals beyond the edge hit the steps
    assert C.collides_with_trunk(np.array([0.2, 0.1, 0.05]))
    assert C.collides_with_trunk(np.array([0.342, 0.0, 0.25]))  # above the lidar, inside the margin
    assert not C.collides_with_trunk(np.array([0.6, 0.0, 0.2]))


def test_goals_whose_path_cuts_through_the_trunk_are_rejected():
    course, model = course_and_model("flat", 0)
    sampler = C.EEGoalSampler("base", course.height, ArmKinematics(model))
    base_pos, base_rot = np.array([0.0, 0.0, NOMINAL_HEIGHT]), np.eye(3)
    ends = []  # low, front left and front right, pointing outward
    for yaw in (1.4, -1.4):
        pos, rot = C.SHOULDER_IN_BASE + C.spherical_offset(0.75, -0.3, yaw), C.goal_orientation(-0.3, yaw, np.zeros(3))
        assert not sampler.collides(base_pos + pos, rot, base_pos, base_rot)
        ends += [pos, quat_from_mat(rot)]
    assert C.collides_with_trunk((ends[0] + ends[2]) / 2)  # the straight line cuts the trunk's front
    # about the shoulder the path goes round the front, clear of it; about a centre far behind
    # it is nearly the straight line
    assert not sampler.path_collides(*ends, base_pos, base_rot, base_pos, base_rot)
    sampler.centre = np.array([-20.0, 0.0, C.SHOULDER_IN_BASE[2]])
    assert sampler.path_collides(*ends, base_pos, base_rot, base_pos, base_rot)


def test_fcp_goals_stay_put_when_the_base_pitches_and_base_frame_goals_do_not():
    """The paper's point: the goal is decoupled from base height, roll and pitch."""
    normal, offset = np.array([0.0, 0.0, 1.0]), 0.0
    goal_pos, goal_rot = np.array([0.7, 0.1, 0.3]), np.eye(3)

    goal = C.EEGoal("G", goal_pos, quat_from_mat(goal_rot), goal_pos, quat_from_mat(goal_rot), 1.0, C.SPHERE_CENTRE_IN_G)
    world = []
    for pitch, height in ((0.0, 0.54), (0.5, 0.40), (-0.3, 0.6)):
        base_pos, base_rot = np.array([0.0, 0.0, height]), mat_from_rpy(0.1, pitch, 0.4)
        g_pos, g_rot = ground_frame(normal, offset, base_pos, base_rot)
        fcp_w, _, _ = goal.command(g_pos, g_rot, base_pos, base_rot)
        base_w, _, _ = goal.command(base_pos, base_rot, base_pos, base_rot)
        world.append((fcp_w, base_w))
    for fcp_w, base_w in world[1:]:
        np.testing.assert_allclose(fcp_w, world[0][0], atol=1e-12)
        assert np.linalg.norm(base_w - world[0][1]) > 0.05


def test_arm_config_goals_are_forward_kinematics_in_the_base_frame():
    sampler = _sampler("arm_config")
    assert sampler.frame == "B"
    rng = np.random.default_rng(3)
    eye, zero = np.eye(3), np.zeros(3)
    _, model = course_and_model("flat", 0)
    arm = ArmKinematics(model)
    for _ in range(20):
        goal = sampler.sample(rng, zero, eye, zero, eye, np.ones(3), eye)
        q = arm.solve(goal.end_pos, mat_from_quat(goal.end_quat), np.array(C.R.ARM_HOME))
        assert np.all(q >= arm.lo - 1e-9) and np.all(q <= arm.hi + 1e-9)
        pos, _ = arm.scratch_ee_pose()
        assert np.linalg.norm(pos - goal.end_pos) < 0.01


def test_unknown_goal_mode_raises():
    with pytest.raises(ValueError, match="goal_sampling 'sphere' is unknown; allowed: fcp, base, arm_config"):
        _sampler("sphere")
