"""pi_s's reachability map: the file matches a rebuild, the choice rule, and the postures it gives."""

from __future__ import annotations

import numpy as np
import pytest

from tawbc_data.experts import reach_map as M
from tawbc_data.experts.wbc import WbcExpert
from tawbc_data.metrics import REACH_POS_TOL, REACH_ROT_TOL
from tawbc_data.sim.sensing import NOMINAL_HEIGHT

NOMINAL = int(np.flatnonzero(np.abs(M.POSTURES).sum(axis=1) == 0)[0])


def _index(dh, pitch, roll):
    return int(np.flatnonzero(np.all(np.isclose(M.POSTURES, (dh, pitch, roll)), axis=1))[0])


def test_the_stored_map_matches_a_rebuild_of_some_cells():
    stored = M.ReachMap()
    solver = M._Solver()
    for a, b, c in ((3, 4, 4), (4, 0, 4), (0, 7, 2), (3, 1, 7)):  # level ahead, low far ahead, high near, low side
        index, n_ok = M.build_cell(solver, M.CELLS_L[a], M.CELLS_P[b], M.CELLS_Y[c])
        np.testing.assert_allclose(stored.postures[a, b, c], M.POSTURES[index])
        assert stored.reaching[a, b, c] == n_ok


def test_choice_is_the_least_moving_posture_that_reaches():
    n = len(M.POSTURES)
    far, wrong = np.full(n, 1.0), np.zeros(n)
    assert M.choose(np.zeros(n), wrong) == (NOMINAL, n)
    # reached at a few postures: the least-moving of them; the orientation counts too
    some = far.copy()
    for posture in ((-0.1, 0.4, 0.25), (-0.05, 0.4, 0.25), (-0.1, 0.2, 0.0)):
        some[_index(*posture)] = REACH_POS_TOL
    assert M.choose(some, wrong) == (_index(-0.1, 0.2, 0.0), 3)
    assert M.choose(some, np.full(n, REACH_ROT_TOL + 0.01))[1] == 0
    # reached nowhere: the smallest error
    nowhere = far.copy()
    nowhere[_index(-0.05, 0.2, 0.0)] = 0.2
    assert M.choose(nowhere, wrong) == (_index(-0.05, 0.2, 0.0), 0)


def test_lookup_gives_the_cells_at_the_nodes_and_blends_between():
    m = M.ReachMap()
    a, b, c = 4, 1, 4
    node = m.lookup(M.CELLS_L[a], M.CELLS_P[b], M.CELLS_Y[c])
    np.testing.assert_allclose(node, m.postures[a, b, c])
    half = m.lookup(M.CELLS_L[a], (M.CELLS_P[b] + M.CELLS_P[b + 1]) / 2, M.CELLS_Y[c])
    np.testing.assert_allclose(half, (m.postures[a, b, c] + m.postures[a, b + 1, c]) / 2)
    np.testing.assert_allclose(m.lookup(5.0, -5.0, 0.0), m.lookup(M.CELLS_L[-1], M.CELLS_P[0], 0.0))  # clamped


def test_pi_s_pitches_down_to_a_bottle_ahead_and_stays_nominal_for_an_easy_goal():
    m, solver = M.ReachMap(), M._Solver()
    base = np.array([0.0, 0.0, NOMINAL_HEIGHT])
    down = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # the gripper pointing down
    for ahead in (0.55, 0.65):  # a bottle 0.10 m above the ground: out of reach at the nominal posture
        bottle = np.array([ahead, 0.0, 0.10])
        low = m.posture(bottle, base, 0.0, 0.0, 1.0)
        assert low.pitch > 0.3
        assert solver.error(bottle, down, 0.0, 0.0, 0.0)[0] > 0.15
        e_pos, e_rot = solver.error(bottle, down, low.height - NOMINAL_HEIGHT, low.pitch, low.roll)
        assert e_pos <= REACH_POS_TOL and e_rot <= REACH_ROT_TOL
    turned = m.posture(np.array([0.0, 0.65, 0.10]), base, np.pi / 2, 0.0, 1.0)  # the same goal, robot turned
    assert turned.pitch == pytest.approx(low.pitch) and turned.height == pytest.approx(low.height)
    easy_goal = M.C.SPHERE_CENTRE_IN_G + M.C.spherical_offset(M.CELLS_L[3], 0.0, M.CELLS_Y[4])  # a cell whose choice is nominal
    easy = m.posture(easy_goal, base, 0.0, 0.0, 1.0)
    assert easy.height == pytest.approx(NOMINAL_HEIGHT) and easy.pitch == pytest.approx(0.0)
    walking = m.posture(np.array([0.65, 0.0, 0.10]), base, 0.0, 0.0, 0.5)
    assert walking.pitch == pytest.approx(low.pitch / 2)
    with pytest.raises(ValueError, match="walking_share"):
        WbcExpert(None, walking_share=1.5)


def test_map_postures_reach_more_sampled_goals_than_the_nominal_one():
    """Kinematics on goals of the sampler's distribution, off the grid's cells and with the
    orientation deltas the map ignores: its postures reach clearly more of them."""
    m, solver = M.ReachMap(), M._Solver()
    rng = np.random.default_rng(5)
    reached = {"nominal": 0, "map": 0}
    base = np.array([0.0, 0.0, NOMINAL_HEIGHT])
    for _ in range(60):
        l, p, y = (rng.uniform(*r) for r in (M.C.EE_L_RANGE, M.C.EE_P_RANGE, M.C.EE_Y_RANGE))
        goal_pos = M.C.SPHERE_CENTRE_IN_G + M.C.spherical_offset(l, p, y)
        goal_rot = M.C.goal_orientation(p, y, rng.uniform(*M.C.EE_DELTA_RPY_RANGE, 3))
        e_pos, e_rot = solver.error(goal_pos, goal_rot, 0.0, 0.0, 0.0)
        reached["nominal"] += e_pos <= REACH_POS_TOL and e_rot <= REACH_ROT_TOL
        pst = m.posture(goal_pos, base, 0.0, 0.0, 1.0)
        e_pos, e_rot = solver.error(goal_pos, goal_rot, pst.height - NOMINAL_HEIGHT, pst.pitch, pst.roll)
        reached["map"] += e_pos <= REACH_POS_TOL and e_rot <= REACH_ROT_TOL
    assert reached["map"] >= reached["nominal"] + 3, reached
