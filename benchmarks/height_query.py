"""The compiled exact height query against a vectorised numpy version of the same formulas.

The env queries 205 points per control step (200 ring samples, four feet, the base).
Two references run on the same points in the same process:

- numpy: the same per-tile formulas as vectorised numpy (kept here, as the reference);
- mj_ray: MuJoCo's own ray cast straight down, one call per point (the ground truth the
  tests compare against).

Prints a table of medians, then ``ratio numpy/compiled: X`` and ``ratio mj_ray/compiled: X``.
Usage: python benchmarks/height_query.py [--repeats 7] [--calls 2000]
"""

from __future__ import annotations

import argparse
import statistics
import time

import mujoco
import numpy as np

from tawbc_data.sim import terrain as T
from tawbc_data.sim.mjcf import compile_model


def numpy_height(course: T.Course, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Vectorised numpy version of ``terrain.course_height_kernel`` (the reference)."""
    out = np.full(x.shape, T.SAFETY_FLOOR_Z)
    col = np.floor((x - course.x_min) / T.TILE_SIZE).astype(int)
    row = np.floor((y - course.y_min) / T.TILE_SIZE).astype(int)
    on = (col >= 0) & (col < course.n_cols) & (row >= 0) & (row < course.n_rows)
    idx = np.where(on, row * course.n_cols + col, -1)
    half = T.TILE_SIZE / 2
    for k in np.unique(idx[idx >= 0]):
        m = idx == k
        t = course.tiles[k]
        lx, ly = x[m] - t.centre[0], y[m] - t.centre[1]
        cheb = np.maximum(np.abs(lx), np.abs(ly))
        if t.code == T._SLOPE:
            out[m] = t.sign * t.param * (half - np.maximum(cheb, T.PLATFORM_HALF))
        elif t.code == T._STAIRS:
            ring = np.clip(np.ceil((cheb - T.PLATFORM_HALF) / T.STAIR_TREAD), 0, t.n_steps)
            out[m] = t.sign * (t.n_steps - ring) * t.param
        elif t.code == T._STEPS:
            b = t.blocks
            inside = (lx[:, None] >= b[:, 0]) & (lx[:, None] <= b[:, 2]) & (ly[:, None] >= b[:, 1]) & (ly[:, None] <= b[:, 3])
            out[m] = np.max(np.where(inside, b[:, 4], 0.0), axis=1)
        else:
            u, v = (lx + half) / T.HFIELD_SPACING, (ly + half) / T.HFIELD_SPACING
            c = np.clip(np.floor(u).astype(int), 0, t.n - 2)
            r = np.clip(np.floor(v).astype(int), 0, t.n - 2)
            fu, fv = u - c, v - r
            h = t.data.astype(np.float64)
            z00, z01, z10, z11 = h[r, c], h[r, c + 1], h[r + 1, c], h[r + 1, c + 1]
            z = np.where(fu >= fv, z00 + fu * (z01 - z00) + fv * (z11 - z01), z00 + fv * (z10 - z00) + fu * (z11 - z10))
            out[m] = t.z0 + t.scale * z
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--calls", type=int, default=2000, help="queries of 205 points per timing")
    args = parser.parse_args()

    course = T.Course(T.CourseSpec(seed=0))
    model = compile_model(course)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    rng = np.random.default_rng(0)
    # 205 points around one robot: four feet and the base, spanning two tiles
    centre = np.array(course.tiles[7].centre) + np.array([T.TILE_SIZE / 2 - 0.3, 0.0])
    pts = centre + rng.uniform(-0.7, 0.7, (205, 2))
    x, y = pts[:, 0].copy(), pts[:, 1].copy()
    np.testing.assert_allclose(numpy_height(course, x, y), course.height(x, y), atol=1e-12)

    groups = np.zeros(6, np.uint8)
    groups[T.TERRAIN_GROUP] = 1
    geom = np.zeros(1, np.int32)
    down = np.array([0.0, 0.0, -1.0])

    def ray():
        for px, py in pts:
            mujoco.mj_ray(model, data, np.array([px, py, 10.0]), down, groups, 1, -1, geom)

    candidates = {"compiled": lambda: course.height(x, y), "numpy": lambda: numpy_height(course, x, y), "mj_ray": ray}
    times = {k: [] for k in candidates}
    for _ in range(args.repeats):
        for name, fn in candidates.items():
            calls = args.calls if name != "mj_ray" else max(args.calls // 20, 10)
            start = time.perf_counter()
            for _ in range(calls):
                fn()
            times[name].append((time.perf_counter() - start) / calls)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"{'method':10s} {'us per 205-point query':>24s}")
    for name, t in med.items():
        print(f"{name:10s} {t * 1e6:24.1f}")
    print(f"ratio numpy/compiled: {med['numpy'] / med['compiled']:.1f}")
    print(f"ratio mj_ray/compiled: {med['mj_ray'] / med['compiled']:.1f}")


if __name__ == "__main__":
    main()
