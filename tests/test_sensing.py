"""Foot rings, base grid, the FCP fit and update rule, frames G and S."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import course_and_model

from tawbc_data.sim import sensing as S
from tawbc_data.sim.robot import FOOT_RADIUS
from tawbc_data.sim.rotations import mat_from_rpy
from tawbc_data.sim.terrain import PLATFORM_HALF, STAIR_TREAD


def test_ring_pattern_is_the_papers():
    assert S.RING_RADII == (0.07, 0.14, 0.21, 0.30, 0.42) and S.RING_COUNTS == (6, 8, 10, 12, 14)
    assert S.RING_OFFSETS.shape == (50, 2) and S.GRID_OFFSETS.shape == (200, 2)
    start = 0
    for r, n in zip(S.RING_RADII, S.RING_COUNTS, strict=True):
        ring = S.RING_OFFSETS[start : start + n]
        np.testing.assert_allclose(np.hypot(ring[:, 0], ring[:, 1]), r)
        theta = np.unwrap(np.arctan2(ring[:, 1], ring[:, 0]))
        np.testing.assert_allclose(theta, 2 * np.pi * np.arange(n) / n, atol=1e-12)  # theta = 0 first, ascending
        start += n


def test_theta_zero_follows_the_base_heading_on_the_horizontal_plane():
    yaw = 0.7
    foot = np.array([[1.0, 2.0, 0.3]])
    pts = S.sample_points(foot, S.RING_OFFSETS, yaw)[0]
    np.testing.assert_allclose(pts[0], foot[0, :2] + 0.07 * np.array([np.cos(yaw), np.sin(yaw)]))
    # heading of a base pitched and rolled: the x axis projected on the horizontal plane
    rot = mat_from_rpy(0.3, -0.4, yaw)
    assert S.heading_yaw(rot) == pytest.approx(yaw)


def test_ring_heights_see_a_stair_edge_around_the_foot():
    course, _ = course_and_model("stairs_up", 9)  # pit: one riser up at x = PLATFORM_HALF
    riser = 0.05 + 0.18 * 0.9
    floor = course.height(0.0, 0.0)
    edge_gap = 0.1  # foot 10 cm before the first riser, heading +x
    foot = np.array([[PLATFORM_HALF - edge_gap, 0.0, floor + FOOT_RADIUS]] * 4)
    o_e = S.foot_ring_heights(course, foot, 0.0)
    assert o_e.shape == (4, 50)
    pts = S.sample_points(foot[:1], S.RING_OFFSETS, 0.0)[0]
    expected = np.where(pts[:, 0] > PLATFORM_HALF, riser, 0.0)
    expected = np.where(pts[:, 0] > PLATFORM_HALF + STAIR_TREAD, 2 * riser, expected)
    np.testing.assert_allclose(o_e[0], expected, atol=1e-12)
    # relative to the sole: lifting the foot lowers every sample by the lift
    lifted = S.foot_ring_heights(course, foot + np.array([0, 0, 0.05]), 0.0)
    np.testing.assert_allclose(lifted, o_e - 0.05, atol=1e-12)


def test_base_grid_has_200_samples_relative_to_the_nominal_ground():
    course, _ = course_and_model("flat", 0)
    base = np.array([0.0, 0.0, course.height(0.0, 0.0) + S.NOMINAL_HEIGHT])
    grid = S.base_grid_heights(course, base, 0.3)
    assert grid.shape == (200,)
    assert np.abs(grid).max() < 0.01  # flat ground at the nominal height reads about zero


def _plane_points(normal, offset, rng, n=4):
    normal = normal / np.linalg.norm(normal)
    u = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    ab = rng.uniform(-0.5, 0.5, (n, 2))
    return -offset * normal + ab[:, :1] * u + ab[:, 1:] * v, normal


def test_fcp_fit_recovers_tilted_planes():
    rng = np.random.default_rng(3)
    for _ in range(200):
        normal = np.array([*rng.uniform(-0.8, 0.8, 2), 1.0])
        offset = rng.uniform(-2, 2)
        pts, n_true = _plane_points(normal, offset, rng)
        n, d = S.fit_plane(pts)
        assert np.linalg.norm(n - n_true) < 1e-6 and abs(d - offset) < 1e-6


def test_fcp_fit_on_stairs_with_feet_on_two_steps():
    # front feet one riser higher than the rear feet, 0.657 m apart: the plane pitches
    riser, dx, dy = 0.17, 0.657, 0.384
    pts = np.array([[dx / 2, dy / 2, riser], [dx / 2, -dy / 2, riser], [-dx / 2, dy / 2, 0.0], [-dx / 2, -dy / 2, 0.0]])
    n, _ = S.fit_plane(pts)
    expected = np.array([-riser, 0.0, dx]) / np.hypot(riser, dx)
    assert np.linalg.norm(n - expected) < 1e-6
    # one foot on a third step: least squares through non-coplanar points, known by brute force
    pts[0, 2] += riser
    n, d = S.fit_plane(pts)
    residual = pts @ n + d
    for _ in range(2000):  # no nearby unit normal does better
        trial = n + np.random.default_rng(_).normal(0, 1e-3, 3)
        trial /= np.linalg.norm(trial)
        d_t = -np.mean(pts @ trial)
        assert np.sum((pts @ trial + d_t) ** 2) >= np.sum(residual**2) - 1e-15


def test_fcp_updates_only_with_valid_contact_on_all_feet():
    rng = np.random.default_rng(0)
    flat, _ = _plane_points(np.array([0.0, 0.0, 1.0]), 0.0, rng)
    fcp = S.FootContactPlane(flat)
    tilted, n_tilted = _plane_points(np.array([0.3, 0.0, 1.0]), -0.1, rng)
    good = np.tile([0.0, 0.0, 200.0], (4, 1))
    sliding = good.copy()
    sliding[2] = [150.0, 0.0, 200.0]  # horizontal force not markedly smaller: not valid
    airborne = good.copy()
    airborne[1] = 0.0
    for forces in (sliding, airborne):
        assert not fcp.update(tilted, forces)
        np.testing.assert_allclose(fcp.normal, [0, 0, 1], atol=1e-9)
    assert fcp.update(tilted, good)
    np.testing.assert_allclose(fcp.normal, n_tilted, atol=1e-9)


def test_frames_g_and_s_as_equations_3_and_4():
    rng = np.random.default_rng(1)
    for _ in range(50):
        n = np.array([*rng.uniform(-0.5, 0.5, 2), 1.0])
        n /= np.linalg.norm(n)
        d = rng.uniform(-1, 1)
        base = rng.uniform(-1, 1, 3)
        rot = mat_from_rpy(*rng.uniform(-0.5, 0.5, 2), rng.uniform(-np.pi, np.pi))
        p_g, r_g = S.ground_frame(n, d, base, rot)
        assert n @ p_g + d == pytest.approx(0.0, abs=1e-12)  # on the plane
        np.testing.assert_allclose(np.cross(p_g - base, n), 0.0, atol=1e-12)  # along the normal
        np.testing.assert_allclose(r_g.T @ r_g, np.eye(3), atol=1e-12)
        assert np.linalg.det(r_g) == pytest.approx(1.0)
        np.testing.assert_allclose(r_g[:, 2], n, atol=1e-12)
        v = rot[:, 0] - (rot[:, 0] @ n) * n
        np.testing.assert_allclose(r_g[:, 0], v / np.linalg.norm(v), atol=1e-12)


def test_fcp_in_simulation_recovers_the_slope():
    from tawbc_data.sim.env import B2Z1Env

    env = B2Z1Env(terrain="slope_down", level=6, domain_randomization=False)
    env.reset(seed=0)
    s = 0.4 * 0.6  # the +x facet descends along +x with this slope
    qpos = env.unwrapped.data.qpos
    qpos[:2] = (2.5, 0.0)
    qpos[2] = env.course.height(2.5, 0.0) + S.NOMINAL_HEIGHT + 0.02
    pitch = np.arctan(s)  # base aligned with the slope, heading down it
    qpos[3:7] = (np.cos(pitch / 2), 0.0, np.sin(pitch / 2), 0.0)
    env.data.qvel[:] = 0.0
    for _ in range(100):
        _, _, terminated, _, info = env.step(np.zeros(12))
        assert not terminated
    assert info["fcp_updated"]
    # soft contacts: the feet sink by slightly different depths under different loads, so
    # the simulated contact points lie on the slope to within a millimetre, not 1e-6
    np.testing.assert_allclose(info["fcp_normal"], np.array([s, 0.0, 1.0]) / np.hypot(s, 1.0), atol=3e-3)
