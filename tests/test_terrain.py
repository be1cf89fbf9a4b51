"""The terrain course: the exact height query against the collision surface, the level formulas."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import course_and_model

from tawbc_data.sim import terrain as T


def _ray_heights(model, points):
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    groups = np.zeros(6, np.uint8)
    groups[T.TERRAIN_GROUP] = 1
    geom = np.zeros(1, np.int32)
    down = np.array([0.0, 0.0, -1.0])
    top = 10.0
    return np.array([top - mujoco.mj_ray(model, data, np.array([x, y, top]), down, groups, 1, -1, geom) for x, y in points])


def test_height_query_equals_the_collision_surface(full_course):
    course, model = full_course
    rng = np.random.default_rng(7)
    for tile in course.tiles:  # every type x level, 1000 random points each
        pts = rng.uniform(-T.TILE_SIZE / 2, T.TILE_SIZE / 2, (1000, 2)) + np.array(tile.centre)
        err = np.abs(course.height(pts[:, 0], pts[:, 1]) - _ray_heights(model, pts))
        assert err.max() < 1e-3, (tile.kind, tile.level, err.max())


def test_height_query_on_border_and_beyond(full_course):
    course, model = full_course
    x0, _y0, x1, y1 = course.extent
    pts = np.array([[x0 - 1.0, 0.0], [x1 + T.BORDER - 0.5, y1 + 1.0], [x1 + T.BORDER + 1.0, 0.0]])
    np.testing.assert_allclose(course.height(pts[:, 0], pts[:, 1]), _ray_heights(model, pts), atol=1e-9)
    assert course.height(pts[2, 0], pts[2, 1]) == T.SAFETY_FLOOR_Z
    assert course.tile_index(*pts[0]) == -1 and course.tile_index(*pts[2]) == -2


def test_course_grid_rows_are_levels_and_columns_types(full_course):
    course, _ = full_course
    assert course.n_rows == T.NUM_LEVELS and course.n_cols == len(T.TERRAIN_TYPES)
    for tile in course.tiles:
        assert course.terrain_at(*tile.centre) == (tile.kind, tile.level)
        row, col = divmod(course.tiles.index(tile), course.n_cols)
        assert tile.level == row and tile.kind == T.TERRAIN_TYPES[col]


@pytest.mark.parametrize("level", [0, 5, 9])
def test_stairs_risers_and_treads_follow_the_level_formula(level):
    for kind, sign in (("stairs_up", 1.0), ("stairs_down", -1.0)):
        course, _ = course_and_model(kind, level)
        # walk outward from the platform along +x: heights step by one riser per 0.31 m tread
        x = T.PLATFORM_HALF + T.STAIR_TREAD * (np.arange(6) + 0.5)
        h = course.height(x, np.zeros_like(x))
        steps = np.diff(np.concatenate([[course.height(0.0, 0.0)], h]))
        np.testing.assert_allclose(steps, sign * (0.05 + 0.18 * level / 10), atol=1e-9)
    assert T.stair_riser(9) == pytest.approx(0.212)


@pytest.mark.parametrize("level", [0, 5, 9])
def test_slopes_follow_the_level_formula(level):
    for kind, sign in (("slope_up", 1.0), ("slope_down", -1.0)):
        course, _ = course_and_model(kind, level)
        x = np.array([1.5, 2.5])
        rise = np.diff(course.height(x, np.array([0.3, -0.4])))[0]
        assert rise == pytest.approx(sign * 0.4 * level / 10, abs=1e-9)


def test_obstacles_and_flat_noise_heights():
    course, _ = course_and_model("steps", 9)
    tile = course.tiles[0]
    assert set(np.round(tile.blocks[:, 4], 9)) == {0.23, 0.115}
    assert course.height(0.0, 0.0) == 0.0  # spawn platform kept clear
    for level in (0, 9):
        course, _ = course_and_model("flat", level)
        g = np.linspace(-3.9, 3.9, 200)
        x, y = np.meshgrid(g, g)
        h = course.height(x, y)
        assert 0.0 <= h.min() and h.max() - h.min() <= 0.02
    assert T.flat_noise_amplitude(9) == pytest.approx(0.02)


def test_tiles_meet_at_rim_height_zero(full_course):
    course, _ = full_course
    for tile in course.tiles:
        if tile.kind in ("flat", "steps"):
            continue
        cx, cy = tile.centre
        rim = T.TILE_SIZE / 2 - 0.01
        h = course.height(np.array([cx + rim, cx - rim, cx]), np.array([cy, cy, cy + rim]))
        np.testing.assert_allclose(h, 0.0, atol=0.4 * 0.01 + 1e-9)


def test_courses_are_seeded():
    a, b, c = (T.Course(T.CourseSpec(types=("steps", "flat"), levels=(3,), seed=s)) for s in (1, 1, 2))
    pts = np.random.default_rng(0).uniform(-8, 8, (500, 2))
    ha, hb, hc = (k.height(pts[:, 0], pts[:, 1]) for k in (a, b, c))
    np.testing.assert_array_equal(ha, hb)
    assert not np.array_equal(ha, hc)


def test_mjcf_hash_identifies_the_simulated_world():
    from tawbc_data.sim.mjcf import mjcf_hash

    a, b, c = (T.Course(T.CourseSpec(types=("flat", "steps"), levels=(2,), seed=s)) for s in (4, 4, 5))
    assert mjcf_hash(a) == mjcf_hash(b) != mjcf_hash(c)  # the flat noise and the blocks differ
    assert len(mjcf_hash(a)) == 64


def test_bad_terrain_names_and_levels_raise():
    with pytest.raises(ValueError, match="terrain type 'lava' is unknown; allowed: flat"):
        T.CourseSpec.tile("lava", 0)
    with pytest.raises(ValueError, match=r"terrain level 10 is out of range; allowed: integers 0\.\.9"):
        T.CourseSpec.tile("flat", 10)
    with pytest.raises(ValueError, match="same shape"):
        T.Course(T.CourseSpec.tile("flat", 0)).height(np.zeros(3), np.zeros(2))
