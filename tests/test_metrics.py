"""The paper's metrics on synthetic logs with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from tawbc_data import metrics as M
from tawbc_data.sim.rotations import mat_from_rpy, quat_from_mat


def _yawed(yaw: np.ndarray) -> np.ndarray:
    return np.array([quat_from_mat(mat_from_rpy(0.0, 0.0, a)) for a in yaw])


def test_velocity_errors_are_in_the_heading_frame():
    yaw = np.array([0.1, 2.0, -0.3])
    heading = np.array([[0.5, 0.0], [0.4, 0.3], [0.0, 0.0]])  # (forward, left) of the base's heading
    c, s = np.cos(yaw), np.sin(yaw)
    world = np.stack([c * heading[:, 0] - s * heading[:, 1], s * heading[:, 0] + c * heading[:, 1], np.full(3, 0.2)], 1)
    yaw_rate = np.array([0.1, 0.2, -0.3])
    ang_vel = np.stack([np.full(3, 0.4), np.zeros(3), yaw_rate], 1)  # base frame; roll rate is not yaw
    cmd = np.array([[0.5, 0.1], [0.4, 0.0], [-0.2, 0.0]])
    e_v, e_yaw = M.velocity_errors(_yawed(yaw), world, ang_vel, cmd)
    assert e_v == pytest.approx([0.0, 0.3, 0.2])
    assert e_yaw == pytest.approx([0.0, 0.2, 0.3])


def test_ee_errors_use_distance_and_geodesic_angle():
    goal_q = np.array([quat_from_mat(np.eye(3))] * 2)
    ee_q = np.array([quat_from_mat(mat_from_rpy(0.3, 0, 0)), -quat_from_mat(mat_from_rpy(0, 0, -0.5))])  # sign-free
    e_p, e_o = M.ee_errors(np.array([[0.0, 0.0, 0.1], [0.3, 0.4, 0.0]]), ee_q, np.zeros((2, 3)), goal_q)
    assert e_p == pytest.approx([0.1, 0.5])
    assert e_o == pytest.approx([0.3, 0.5])


def test_pooled_metrics_weight_frames_and_contact_phases_not_episodes():
    def episode(n: int, speed: float, pitch: float, slip_at: int | None) -> dict:
        feet = np.zeros((n, 4, 3))
        if slip_at is not None:  # FL slides 0.01 m per frame (0.5 m/s) for three frames
            feet[slip_at:, 0, 0] = 0.01 * np.minimum(np.arange(n - slip_at) + 1, 3)
        frames = {
            "base_quat": np.array([quat_from_mat(mat_from_rpy(0.0, pitch if t == n - 1 else 0.0, 0.0)) for t in range(n)]),
            "lin_vel": np.tile([speed, 0.0, 0.0], (n, 1)), "ang_vel": np.zeros((n, 3)), "command": np.zeros((n, 2)),
            "ee_pos": np.zeros((n, 3)), "ee_quat": _yawed(np.zeros(n)), "goal_pos": np.tile([0.0, 0.0, 0.1], (n, 1)),
            "goal_quat": _yawed(np.zeros(n)), "foot_pos": feet, "foot_force": np.tile([0.0, 0.0, 100.0], (n, 4, 1)),
        }  # fmt: skip
        return {**M.episode_sums(frames, fps=50.0), "frames": n, "fell": slip_at is not None}

    p = M.pool([episode(10, 0.2, 0.1, None), episode(30, 0.6, 0.3, slip_at=5)])
    assert p["E_v"] == pytest.approx((10 * 0.2 + 30 * 0.6) / 40)
    assert p["E_eep"] == pytest.approx(0.1) and p["E_eeo"] == pytest.approx(0.0)
    assert p["r_c"] == pytest.approx(100 * 1 / 8)  # one slipping phase of the eight (four feet, two episodes)
    assert p["pitch_range"] == pytest.approx((0.1 + 0.3) / 2) and p["success"] == 0.5
    assert np.isnan(M.pool([{"frames": 3, "fell": False, "sum_E_v": 0.3}])["r_c"])  # no contact inputs: not computed
    # the standard error over episodes: residual sums 2 - 0.5 * 10 = -3 and 18 - 0.5 * 30 = 3,
    # sqrt(2 / 1 * 18) / 40 = 0.15; both episodes track the EE goal alike, so E_eep's is 0
    assert p["E_v_se"] == pytest.approx(0.15) and p["E_eep_se"] == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(M.pool([episode(10, 0.2, 0.1, None)])["E_v_se"])  # one episode: no spread to measure


def test_pooled_standard_error_matches_the_spread_of_resampled_cells():
    """Cells of 40 episodes of unequal length, each episode's errors around its own level:
    the formula's standard error agrees with the spread of the pooled mean over many cells."""
    rng = np.random.default_rng(3)

    def cell():
        frames = rng.integers(100, 1000, 40).astype(float)
        level = rng.normal(0.08, 0.02, 40)  # episodes differ more than their frames do
        sums = np.array([rng.normal(lv, 0.05, int(n)).sum() for lv, n in zip(level, frames, strict=True)])
        return sums, frames

    cells = [cell() for _ in range(400)]
    means = [s.sum() / n.sum() for s, n in cells]
    predicted = np.median([M.pooled_standard_error(s, n) for s, n in cells])
    assert predicted == pytest.approx(np.std(means), rel=0.15)
    # frames counted as independent would claim far less spread
    assert 0.05 / np.sqrt(np.mean([n.sum() for _, n in cells])) < 0.3 * predicted


def test_hull_volume_of_known_shapes():
    rng = np.random.default_rng(0)
    cube = np.array([[x, y, z] for x in (0, 2) for y in (0, 2) for z in (0, 2)], dtype=float)
    inside = rng.uniform(0.1, 1.9, (200, 3))
    assert M.convex_hull_volume(np.vstack([cube, inside])) == pytest.approx(8.0)
    tetra = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    assert M.convex_hull_volume(tetra) == pytest.approx(1 / 6)
    assert M.convex_hull_volume(tetra[:3]) == 0.0
    assert M.convex_hull_volume(np.c_[rng.uniform(size=(50, 2)), np.zeros(50)]) == 0.0  # coplanar


def test_workspace_volume_counts_only_reached_targets():
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    targets = np.vstack([cube, [[5.0, 5.0, 5.0], [6.0, 0.0, 0.0], [0.0, 7.0, 0.0]]])
    pos_err = np.r_[np.full(8, 0.01), 0.031, 0.0, 0.0]  # beyond 3 cm
    rot_err = np.r_[np.full(8, 0.1), 0.0, 0.25, 0.0]  # beyond 0.2 rad
    collided = np.r_[np.zeros(10, bool), True]
    assert M.workspace_volume(targets, pos_err, rot_err, collided) == pytest.approx(1.0)


def test_contact_rate_of_a_scripted_contact_sequence():
    t = 20
    force = np.zeros((t, 4, 3))
    vel = np.zeros((t, 4, 3))
    down = np.array([0.0, 0.0, 200.0])
    # FL: two clean stance phases
    force[0:5, 0] = down
    force[8:14, 0] = down
    # FR: one phase with a horizontal impact (a riser hit) at its start
    force[2:9, 1] = down
    force[2, 1] = [150.0, 0.0, 40.0]
    # RL: one phase sliding for 3 frames after touchdown (a slip), one clean
    force[0:10, 2] = down
    vel[3:6, 2] = [0.3, 0.0, 0.0]
    force[12:18, 2] = down
    # RR: a phase whose touchdown frame moves fast (landing, not a slip), then 2 sliding frames
    force[5:15, 3] = down
    vel[5, 3] = [0.5, 0.0, 0.0]
    vel[8:10, 3] = [0.2, 0.0, 0.0]
    assert M.contact_phases(force, vel) == (2, 6)
    assert M.contact_phases(np.zeros((5, 4, 3)), np.zeros((5, 4, 3))) == (0, 0)


def test_success_pitch_and_terrain_level():
    assert M.success_rate([False] * 19 + [True]) == pytest.approx(0.95)
    assert M.pitch_range(np.array([0.1, -0.3, 0.25])) == pytest.approx(0.55)
    passing = dict.fromkeys(range(7), (1.0, 0.05))
    assert M.terrain_level(passing) == 6
    # a level that fails stops the count even if a higher one passes
    assert M.terrain_level({**passing, 3: (0.95, 0.05), 8: (1.0, 0.0)}) == 2  # 95 % is not > 95 %
    assert M.terrain_level({0: (1.0, 0.11)}) == -1  # E_v too high
    assert M.terrain_level({0: (1.0, 0.0), 2: (1.0, 0.0)}) == 0  # level 1 untested


def test_success_interval_is_wilsons():
    # textbook Wilson 95 % intervals
    assert M.success_interval(19, 20) == pytest.approx((0.7639, 0.9911), abs=1e-4)
    assert M.success_interval(20, 20) == pytest.approx((0.8389, 1.0), abs=1e-4)  # 20 of 20 still allows 84 %
    assert M.success_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    lo, hi = M.success_interval(0, 0)
    assert np.isnan(lo) and np.isnan(hi)
    with pytest.raises(ValueError, match="out of range"):
        M.success_interval(21, 20)


def test_terrain_level_stop_names_the_failing_level():
    passing = dict.fromkeys(range(5), (1.0, 0.05))
    assert M.terrain_level_stop({**passing, 3: (0.95, 0.05)}) == 3
    assert M.terrain_level_stop({**passing, 0: (1.0, 0.12)}) == 0
    assert M.terrain_level_stop(passing) is None  # every level evaluated passes
    assert M.terrain_level_stop({0: (1.0, 0.0), 2: (0.5, 0.0)}) is None  # level 1 untested: a gap ends the count
