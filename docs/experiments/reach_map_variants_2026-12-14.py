"""Variants of pi_s's reachability map and trot settings (docs/RESULTS.md, "The goal orientation
and the reachability map", 2026-12-14), all on tuning seeds.

    # 1. the IK errors of every cell at every posture of the wide grid (about 2 minutes)
    .venv/bin/python docs/experiments/reach_map_variants_2026-12-14.py raw /tmp/raw.npy
    # 2. a variant map from them: posture range, cost weights, and whether postures need
    #    reaching grid neighbours (--margin)
    .venv/bin/python docs/experiments/reach_map_variants_2026-12-14.py map /tmp/raw.npy /tmp/m.json \\
        --dh-min -0.10 --pitch-max 0.4 --scale 0.10 1.0 0.25
    # 3. tawbc-eval with that map (and optional TrotParams / WbcExpert overrides as JSON)
    .venv/bin/python docs/experiments/reach_map_variants_2026-12-14.py eval /tmp/m.json \\
        --trot '{"posture_rate": 0.12}' --wbc '{"walking_share": 0.25}' -- \\
        --policy wbc --terrain flat --levels 0-9 --episodes 20 --seed 960000 --out /tmp/ev

The wide grid is the first one tried: height -0.15..+0.05 m, pitch -0.35..0.6 rad, roll
+-0.25 rad; the module's grid is its part that the trot stays upright in. Variant maps
index the wide grid, and ``eval`` swaps it in for the run.
"""

import argparse
import itertools
import json
import sys

import numpy as np

import tawbc_data.experts.loco as L
import tawbc_data.experts.reach_map as M
import tawbc_data.experts.wbc as W
from tawbc_data.experts.trot import TrotParams

WIDE = ((-0.15, -0.10, -0.05, 0.0, 0.05), (-0.35, -0.2, 0.0, 0.2, 0.4, 0.6), (-0.25, 0.0, 0.25))
WIDE_POSTURES = np.array(list(itertools.product(*WIDE)))
NEIGHBOURS = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))


def raw(out: str) -> None:
    solver = M._Solver()
    shape = (len(M.CELLS_L), len(M.CELLS_P), len(M.CELLS_Y))
    errs = np.zeros((*shape, 2, len(WIDE_POSTURES)))
    for a, b, c in itertools.product(*(range(n) for n in shape)):
        goal = M.cell_goal(M.CELLS_L[a], M.CELLS_P[b], M.CELLS_Y[c])
        errs[a, b, c] = np.array([solver.error(*goal, *posture) for posture in WIDE_POSTURES]).T
    np.save(out, errs)


def variant(errs_path: str, out: str, dh_min: float, pitch_max: float, roll_max: float, scale, margin: bool) -> None:
    errs = np.load(errs_path)
    allowed = (WIDE_POSTURES[:, 0] >= dh_min - 1e-9) & (WIDE_POSTURES[:, 1] <= pitch_max + 1e-9)
    allowed &= np.abs(WIDE_POSTURES[:, 2]) <= roll_max + 1e-9
    cost = np.abs(WIDE_POSTURES / np.array(scale)).sum(axis=1)
    grid = tuple(len(v) for v in WIDE)
    choice, n_ok = np.zeros(errs.shape[:3], int), np.zeros(errs.shape[:3], int)
    for idx in np.ndindex(*errs.shape[:3]):
        pos_err, rot_err = errs[idx]
        ok = (pos_err <= M.REACH_POS_TOL) & (rot_err <= M.REACH_ROT_TOL) & allowed
        pool = ok
        if margin:  # within the allowed region, on its edge along one axis at most
            g, al = ok.reshape(grid), allowed.reshape(grid)
            inner = np.zeros_like(g)
            for i in zip(*np.nonzero(g), strict=True):
                near = [tuple(np.add(i, d)) for d in NEIGHBOURS]
                near = [n for n in near if all(0 <= n[k] < grid[k] for k in range(3)) and al[n]]
                inner[i] = len(near) >= 4 and all(g[n] for n in near)
            pool = inner.ravel() if inner.any() else ok
        if ok.any():
            choice[idx] = int(np.argmin(np.where(pool, cost, np.inf)))
        else:
            choice[idx] = int(np.argmin(np.where(allowed, pos_err + M.ROT_WEIGHT * rot_err + 1e-3 * cost, np.inf)))
        n_ok[idx] = int(ok.sum())
    doc = {"heights": WIDE[0], "pitches": WIDE[1], "rolls": WIDE[2], "ik_iterations": M.IK_ITERATIONS,
           "cells_l": M.CELLS_L.tolist(), "cells_p": M.CELLS_P.tolist(), "cells_y": M.CELLS_Y.tolist(),
           "posture_index": choice.tolist(), "reaching_postures": n_ok.tolist(),
           "home_distance": M._Solver().home_distance()}  # fmt: skip
    with open(out, "w") as f:
        json.dump(doc, f)
    print(f"{out}: {int((n_ok > 0).sum())} of {n_ok.size} cells reached")


def evaluate(map_path: str, trot: dict, wbc: dict, eval_args: list[str]) -> None:
    M.HEIGHTS, M.PITCHES, M.ROLLS = WIDE
    M.POSTURES = WIDE_POSTURES
    W._shared_map = lambda: M.ReachMap(map_path)
    std, scale, _ = L.LocoExpert.__init__.__defaults__
    L.LocoExpert.__init__.__defaults__ = (std, scale, TrotParams(**trot))
    W.WbcExpert.__init__.__kwdefaults__.update(wbc)
    from tawbc_data.evaluate import main

    main(eval_args)


if __name__ == "__main__":
    argv = sys.argv[1:]
    rest = argv[argv.index("--") + 1 :] if "--" in argv else []
    argv = argv[: argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="cmd", required=True)
    sub.add_parser("raw").add_argument("out")
    m = sub.add_parser("map")
    m.add_argument("raw")
    m.add_argument("out")
    m.add_argument("--dh-min", type=float, default=-0.15)
    m.add_argument("--pitch-max", type=float, default=0.6)
    m.add_argument("--roll-max", type=float, default=0.25)
    m.add_argument("--scale", type=float, nargs=3, default=(0.15, 0.6, 0.25))
    m.add_argument("--margin", action="store_true")
    e = sub.add_parser("eval")
    e.add_argument("map")
    e.add_argument("--trot", default="{}")
    e.add_argument("--wbc", default="{}")
    args = parser.parse_args(argv)
    if args.cmd == "raw":
        raw(args.out)
    elif args.cmd == "map":
        variant(args.raw, args.out, args.dh_min, args.pitch_max, args.roll_max, args.scale, args.margin)
    else:
        evaluate(args.map, json.loads(args.trot), json.loads(args.wbc), rest)
