"""A variant of pi_s's reachability map that scores every posture over sampled EE orientations
(docs/RESULTS.md, "pi_s's workspace: a posture score over orientations, and the hull's ceiling",
tenth session). Tuning seeds only. Not kept.

The module's map keeps per cell the least-moving posture that reaches the goal with the EE
pointing straight outward, and interpolates postures between cells. The variant stores, per
cell and posture, the share of ``K`` orientation deltas (the first zero, the rest drawn from
``EE_DELTA_RPY_RANGE``) that the posture reaches, minus ``WERR`` x the mean error; online it
interpolates these scores and takes the best posture, less ``LAM`` x its movement cost.

    # 1. scores: K = 8 deltas per cell, all module postures (about 5 minutes on 2 cores)
    .venv/bin/python docs/experiments/reach_score_map_2026-12-14.py raw /tmp/raw8.npy 8
    # 2. kinematics on 400 goals of the sampler: the module map against the variant
    .venv/bin/python docs/experiments/reach_score_map_2026-12-14.py kin /tmp/raw8.npy 400 2 --lam 0.01 --werr 0.5 --best
    # 3. tawbc-eval with the variant in pi_s
    .venv/bin/python docs/experiments/reach_score_map_2026-12-14.py eval /tmp/raw8.npy --lam 0.01 --werr 0.5 -- \\
        --policy wbc --terrain flat --levels 0-9 --episodes 20 --seed 965000 --out /tmp/am/flat
    # 4. the hull of every standing target tried, against that of the reached ones
    .venv/bin/python docs/experiments/reach_score_map_2026-12-14.py hull runs/ws1000_n/wbc runs/ws1000_n/loco
"""

import argparse
import itertools
import sys
import time
from multiprocessing import Pool

import numpy as np

import tawbc_data.experts.reach_map as M
import tawbc_data.experts.wbc as W
from tawbc_data.metrics import REACH_POS_TOL, REACH_ROT_TOL
from tawbc_data.sim import commands as C
from tawbc_data.sim.sensing import NOMINAL_HEIGHT

_solver = None


def _cell(args):
    global _solver
    if _solver is None:
        _solver = M._Solver()
    (a, b, c), deltas = args
    l, p, y = M.CELLS_L[a], M.CELLS_P[b], M.CELLS_Y[c]
    pos = C.SPHERE_CENTRE_IN_G + C.spherical_offset(l, p, y)
    out = np.zeros((len(deltas), len(M.POSTURES), 2))
    for k, d in enumerate(deltas):
        rot = C.goal_orientation(p, y, d)
        for j, posture in enumerate(M.POSTURES):
            out[k, j] = _solver.error(pos, rot, *posture)
    return out


def raw(out: str, k: int) -> None:
    rng = np.random.default_rng(123)
    deltas = np.concatenate([np.zeros((1, 3)), rng.uniform(*C.EE_DELTA_RPY_RANGE, (k - 1, 3))])
    cells = list(itertools.product(range(len(M.CELLS_L)), range(len(M.CELLS_P)), range(len(M.CELLS_Y))))
    t0 = time.time()
    with Pool(2) as pool:
        errs = pool.map(_cell, [(cell, deltas) for cell in cells], chunksize=4)
    np.save(out, np.array(errs).reshape(len(M.CELLS_L), len(M.CELLS_P), len(M.CELLS_Y), k, len(M.POSTURES), 2))
    print(f"wrote {out} in {time.time() - t0:.0f} s")


def scores(raw_path: str, werr: float) -> np.ndarray:
    errs = np.load(raw_path)
    ok = (errs[..., 0] <= REACH_POS_TOL) & (errs[..., 1] <= REACH_ROT_TOL)
    return np.ascontiguousarray(ok.mean(3) - werr * (errs[..., 0] + M.ROT_WEIGHT * errs[..., 1]).mean(3))


class ScoreMap(M.ReachMap):
    def __init__(self, score: np.ndarray, lam: float):
        super().__init__()
        self.score, self.cost = score, lam * np.abs(M.POSTURES / M.POSTURE_SCALE).sum(axis=1)

    def lookup(self, l, p, y):
        s = M._trilinear(*self.axes, self.score, l, p, y)
        return M.POSTURES[int(np.argmax(s - self.cost))]


# the wide grid of reach_map_variants_2026-12-14.py: the module's, lowering to 0.15 m and pitching to 0.6 rad
WIDE = np.array(list(itertools.product((-0.15, *M.HEIGHTS), (*M.PITCHES, 0.6), M.ROLLS)))
IN_MODULE = np.isin(WIDE[:, 0], M.HEIGHTS) & np.isin(WIDE[:, 1], M.PITCHES)


def kinematics(raw_path: str, n: int, seed: int, lam: float, werr: float, best: bool) -> None:
    """Share of n sampled goals (off the cells, random orientation deltas) each map's posture reaches;
    ``best``: also the best of the module's postures and of the wide grid, per goal (slow)."""
    rng, solver = np.random.default_rng(seed), M._Solver()
    maps = {"module map": M.ReachMap(), "score map": ScoreMap(scores(raw_path, werr), lam)}
    hits = dict.fromkeys([*maps, *(("best module posture", "best wide-grid posture") if best else ())], 0)
    base, drawn = np.array([0.0, 0.0, NOMINAL_HEIGHT]), 0
    while drawn < n:
        l, p, y = (rng.uniform(*r) for r in (C.EE_L_RANGE, C.EE_P_RANGE, C.EE_Y_RANGE))
        pos = C.SPHERE_CENTRE_IN_G + C.spherical_offset(l, p, y)
        rot = C.goal_orientation(p, y, rng.uniform(*C.EE_DELTA_RPY_RANGE, 3))
        if min(pos[2], (pos - C.WRIST_TO_EE * rot[:, 0])[2]) < C.GOAL_CLEARANCE:
            continue  # the sampler rejects these
        drawn += 1
        for name, m in maps.items():
            pst = m.posture(pos, base, 0.0, 0.0, 1.0)
            e_pos, e_rot = solver.error(pos, rot, pst.height - NOMINAL_HEIGHT, pst.pitch, pst.roll)
            hits[name] += e_pos <= REACH_POS_TOL and e_rot <= REACH_ROT_TOL
        if best:
            errs = np.array([solver.error(pos, rot, *posture) for posture in WIDE])
            ok = (errs[:, 0] <= REACH_POS_TOL) & (errs[:, 1] <= REACH_ROT_TOL)
            hits["best module posture"] += ok[IN_MODULE].any()
            hits["best wide-grid posture"] += ok.any()
    print({name: round(h / n, 3) for name, h in hits.items()}, f"of {n} goals")


def hull(runs: list[str]) -> None:
    """V_w^s of each run against the hull of all its standing targets, reached or not."""
    from tawbc_data.dataset import reach_tests as T
    from tawbc_data.metrics import convex_hull_volume

    for run in runs:
        cols = T.read(f"{run}/{T.FILE_NAME}")
        standing = cols["mode"] == "standing"
        v_all, ws = convex_hull_volume(T.targets_s(cols)[standing]), T.workspace(cols, standing)
        print(f"{run}: all {ws['targets']} targets {v_all:.3f} m^3, reached {ws['reached']} {ws['volume']:.3f} m^3 "
              f"({ws['volume'] / v_all:.0%})")  # fmt: skip


if __name__ == "__main__":
    argv = sys.argv[1:]
    rest = argv[argv.index("--") + 1 :] if "--" in argv else []
    argv = argv[: argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("raw")
    r.add_argument("out")
    r.add_argument("k", type=int)
    sub.add_parser("hull").add_argument("runs", nargs="+")
    for name in ("kin", "eval"):
        s = sub.add_parser(name)
        s.add_argument("raw")
        if name == "kin":
            s.add_argument("n", type=int)
            s.add_argument("seed", type=int)
            s.add_argument("--best", action="store_true")
        s.add_argument("--lam", type=float, default=0.01)
        s.add_argument("--werr", type=float, default=0.0)
    args = parser.parse_args(argv)
    if args.cmd == "raw":
        raw(args.out, args.k)
    elif args.cmd == "hull":
        hull(args.runs)
    elif args.cmd == "kin":
        kinematics(args.raw, args.n, args.seed, args.lam, args.werr, args.best)
    else:
        W._shared_map = lambda: ScoreMap(scores(args.raw, args.werr), args.lam)
        from tawbc_data.evaluate import main

        main(rest)
