"""A reachability map for pi_s: the base posture that brings an EE goal within the arm's reach.

For a grid of goals around the nominal shoulder (distance l, elevation p and azimuth y in
the ground frame G, as the FCP sampler draws them; the EE pointing outward along the goal's
direction), the DLS IK of the env is iterated to convergence on the kinematic model with the
base at each of ``POSTURES`` (height change x pitch x roll over flat ground). Each cell keeps:

- the least-moving posture among those that reach the goal (E_eep <= 3 cm, E_eeo <= 0.2 rad),
  else the one with the smallest error;
- how many postures reach it (the cell's reachability).

The grid stops where the trot stays upright: with the base allowed down to 0.15 m lower and
0.6 rad nose-down, pi_s fell in 20 of 200 quasi-level episodes (11 of 200 after the trot's
yaw-damping fix), within this grid in none (tuning seeds; docs/RESULTS.md, 2026-12-14).
Preferring postures with reaching neighbours (a margin against the base's own error) moved
the body more and fell more often; it was not kept.

The map is built once by ``python -m tawbc_data.experts.reach_map`` (about a minute on one
core) into ``reach_map.json`` beside this file; a test rebuilds some cells and compares.
Online, ``ReachMap.posture`` interpolates the cells trilinearly: a lookup, no IK. Goals
nearer than the grid blend toward the nominal posture at the arm's home distance (where every
episode's EE starts).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import time
from pathlib import Path

import numba
import numpy as np

from tawbc_data.experts.trot import BodyPosture
from tawbc_data.metrics import REACH_POS_TOL, REACH_ROT_TOL
from tawbc_data.sim import commands as C
from tawbc_data.sim import robot as R
from tawbc_data.sim.arm_ik import ArmKinematics
from tawbc_data.sim.mjcf import compile_model
from tawbc_data.sim.rotations import geodesic_angle, mat_from_rpy, quat_from_mat
from tawbc_data.sim.sensing import NOMINAL_HEIGHT
from tawbc_data.sim.terrain import Course, CourseSpec

MAP_PATH = Path(__file__).with_name("reach_map.json")
HEIGHTS = (-0.10, -0.05, 0.0, 0.05)  # m from the nominal height
PITCHES = (-0.35, -0.2, 0.0, 0.2, 0.4)  # rad, nose down > 0
ROLLS = (-0.25, 0.0, 0.25)  # rad
POSTURES = np.array(list(itertools.product(HEIGHTS, PITCHES, ROLLS)))
POSTURE_SCALE = np.array([0.10, 1.0, 0.25])  # m, rad, rad: moving this much on one axis costs 1
CELLS_L = np.linspace(*C.EE_L_RANGE, 5)
CELLS_P = np.linspace(*C.EE_P_RANGE, 8)
CELLS_Y = np.linspace(*C.EE_Y_RANGE, 9)
IK_ITERATIONS = 150
ROT_WEIGHT = 0.1  # m per rad when ranking postures that do not reach the goal


def choose(pos_err: np.ndarray, rot_err: np.ndarray) -> tuple[int, int]:
    """(index into POSTURES, number that reach) for one goal's errors over all postures."""
    ok = (pos_err <= REACH_POS_TOL) & (rot_err <= REACH_ROT_TOL)
    cost = np.abs(POSTURES / POSTURE_SCALE).sum(axis=1)
    if not ok.any():
        return int(np.argmin(pos_err + ROT_WEIGHT * rot_err + 1e-3 * cost)), 0
    return int(np.argmin(np.where(ok, cost, np.inf))), int(ok.sum())


class _Solver:
    """The env's arm IK on a kinematic model posed over flat ground at the origin."""

    def __init__(self):
        self.arm = ArmKinematics(compile_model(Course(CourseSpec.tile("flat", 0, seed=0))))

    def error(self, goal_pos: np.ndarray, goal_rot: np.ndarray, dh: float, pitch: float, roll: float) -> tuple[float, float]:
        """(E_eep, E_eeo) of the converged IK with the base at posture (dh, pitch, roll)."""
        base = np.zeros(7)
        base[2] = NOMINAL_HEIGHT + dh
        base[3:7] = quat_from_mat(mat_from_rpy(roll, pitch, 0.0))
        self.arm.solve(goal_pos, goal_rot, np.array(R.ARM_HOME), iterations=IK_ITERATIONS, base_qpos=base)
        pos, rot = self.arm.scratch_ee_pose()
        return float(np.linalg.norm(pos - goal_pos)), float(geodesic_angle(rot, goal_rot))

    def home_distance(self) -> float:
        """How far the EE at the arm's home configuration is from the shoulder (m)."""
        return float(np.linalg.norm(self.arm.fk_in_base(np.array(R.ARM_HOME))[0] - C.SHOULDER_IN_BASE))

    def errors(self, goal_pos: np.ndarray, goal_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(E_eep, E_eeo) over all ``POSTURES``."""
        errs = np.array([self.error(goal_pos, goal_rot, *posture) for posture in POSTURES])
        return errs[:, 0], errs[:, 1]


def cell_goal(l: float, p: float, y: float) -> tuple[np.ndarray, np.ndarray]:
    """The goal of a cell, in G over flat ground at the origin (the EE pointing outward)."""
    return C.SPHERE_CENTRE_IN_G + C.spherical_offset(l, p, y), C.goal_orientation(p, y, np.zeros(3))


def build_cell(solver: _Solver, l: float, p: float, y: float) -> tuple[int, int]:
    return choose(*solver.errors(*cell_goal(l, p, y)))


def build(path: Path = MAP_PATH) -> None:
    solver, t0 = _Solver(), time.perf_counter()
    cells = list(itertools.product(range(len(CELLS_L)), range(len(CELLS_P)), range(len(CELLS_Y))))
    choice = np.zeros((len(CELLS_L), len(CELLS_P), len(CELLS_Y)), dtype=int)
    n_ok = np.zeros_like(choice)
    for k, (a, b, c) in enumerate(cells):
        choice[a, b, c], n_ok[a, b, c] = build_cell(solver, CELLS_L[a], CELLS_P[b], CELLS_Y[c])
        if k % 40 == 0:
            print(f"cell {k}/{len(cells)}, {time.perf_counter() - t0:.0f} s", flush=True)
    doc = {
        "about": "pi_s's reachability map: built by python -m tawbc_data.experts.reach_map",
        "heights": HEIGHTS, "pitches": PITCHES, "rolls": ROLLS, "ik_iterations": IK_ITERATIONS,
        "cells_l": CELLS_L.tolist(), "cells_p": CELLS_P.tolist(), "cells_y": CELLS_Y.tolist(),
        "posture_index": choice.tolist(), "reaching_postures": n_ok.tolist(),
        "home_distance": solver.home_distance(),
    }  # fmt: skip
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(doc) + "\n")
    tmp.replace(path)
    print(f"wrote {path}: {len(cells)} cells, {int((n_ok > 0).sum())} reachable, {time.perf_counter() - t0:.0f} s")


# compiled: the numpy version of this lookup took about a tenth of an env step per call
@numba.njit(cache=True)
def _trilinear(axis_l, axis_p, axis_y, values, l, p, y):
    idx, w = np.empty(3, np.int64), np.empty(3)
    for k, (axis, v) in enumerate(((axis_l, l), (axis_p, p), (axis_y, y))):
        v = min(max(v, axis[0]), axis[-1])
        i = min(max(np.searchsorted(axis, v, side="right") - 1, 0), axis.size - 2)
        idx[k], w[k] = i, (v - axis[i]) / (axis[i + 1] - axis[i])
    out = np.zeros(values.shape[3])
    for da in range(2):
        for db in range(2):
            for dc in range(2):
                weight = (w[0] if da else 1 - w[0]) * (w[1] if db else 1 - w[1]) * (w[2] if dc else 1 - w[2])
                out += weight * values[idx[0] + da, idx[1] + db, idx[2] + dc]
    return out


class ReachMap:
    """The built map: (height change, pitch, roll) per cell, interpolated trilinearly."""

    def __init__(self, path: Path = MAP_PATH):
        doc = json.loads(Path(path).read_text())
        self.axes = [np.array(doc[k]) for k in ("cells_l", "cells_p", "cells_y")]
        if (
            not all(np.allclose(a, b) for a, b in zip(self.axes, (CELLS_L, CELLS_P, CELLS_Y), strict=True))
            or tuple(doc["heights"]) + tuple(doc["pitches"]) + tuple(doc["rolls"]) != HEIGHTS + PITCHES + ROLLS
            or doc["ik_iterations"] != IK_ITERATIONS
        ):
            raise ValueError(f"{path} was built for another grid: rebuild it with python -m tawbc_data.experts.reach_map")
        self.postures = np.ascontiguousarray(POSTURES[np.array(doc["posture_index"])])  # (L, P, Y, 3)
        self.reaching = np.array(doc["reaching_postures"])
        self.home_distance = float(doc["home_distance"])

    def lookup(self, l: float, p: float, y: float) -> np.ndarray:
        """(height change, pitch, roll) for a goal at (l, p, y) from the nominal shoulder."""
        return _trilinear(self.axes[0], self.axes[1], self.axes[2], self.postures, l, p, y)

    def posture(self, goal_w: np.ndarray, base_pos: np.ndarray, yaw: float, ground_z: float, share: float) -> BodyPosture:
        """The posture for a goal (world) over ground at ``ground_z``, ``share`` of the map's
        (1 standing, less walking)."""
        c, s = math.cos(yaw), math.sin(yaw)  # plain floats: numpy costs more on three numbers
        cx, cy, cz = (float(v) for v in C.SPHERE_CENTRE_IN_G)
        dx = float(goal_w[0]) - (float(base_pos[0]) + c * cx - s * cy)
        dy = float(goal_w[1]) - (float(base_pos[1]) + s * cx + c * cy)
        dz = float(goal_w[2]) - (ground_z + cz)
        fwd, side = c * dx + s * dy, -s * dx + c * dy
        l = math.sqrt(fwd * fwd + side * side + dz * dz)
        p, y = math.asin(max(min(dz / max(l, 1e-9), 1.0), -1.0)), math.atan2(side, fwd)
        # nearer than the grid: toward the arm's home, which it reaches without help
        near = min(max((l - self.home_distance) / (self.axes[0][0] - self.home_distance), 0.0), 1.0)
        dh, pitch, roll = share * near * self.lookup(l, p, y)
        return BodyPosture(height=NOMINAL_HEIGHT + dh, pitch=pitch, roll=roll)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Build pi_s's reachability map (reach_map.json beside this module).")
    parser.add_argument("--out", type=Path, default=MAP_PATH)
    build(parser.parse_args(argv).out)


if __name__ == "__main__":
    main()
