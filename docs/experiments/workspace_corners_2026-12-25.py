"""Why pi_s misses the targets that bound the standing workspace (docs/RESULTS.md, forty-second session).

``probe SEED N OUT.npy``: tawbc-eval's standing reach test for pi_s (the same targets as ``--workspace --seed SEED``),
recording per target the goal, the base pose at the end of the hold and the posture pi_s commanded.
``corners OUT.npy K``: the K missed targets whose reaching would grow the hull of the reached ones most; for each,
the arm's IK iterated kinematically at the base pose pi_s reached, from its home and from 24 random configurations
within the joint ranges: whether any start reaches the goal (E_eep <= 3 cm, E_eeo <= 0.2 rad, clear of the body).

Usage: .venv/bin/python docs/experiments/workspace_corners_2026-12-25.py probe 970000 1000 /tmp/probe.npy
       .venv/bin/python docs/experiments/workspace_corners_2026-12-25.py corners /tmp/probe.npy 30
"""

import sys

import numpy as np
from scipy.spatial import ConvexHull

from tawbc_data import evaluate as E
from tawbc_data import metrics as M
from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.reach_map import _Solver
from tawbc_data.sim import robot as R
from tawbc_data.sim.commands import BaseCommand, sampling_frame
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.rotations import geodesic_angle, mat_from_quat


def probe(seed: int, n: int, out: str) -> None:
    """E.reach_test's standing loop (flat level 0), with the extra records."""
    rng = np.random.default_rng(seed)
    steps = round((E.REACH_MOVE_S + E.REACH_HOLD_S) / CONTROL_DT)
    check_from = steps - round(E.REACH_CHECK_S / CONTROL_DT)
    config = EnvConfig(terrain="flat", level=0, base_command_interval_s=3600.0, episode_length_s=3600.0)
    env = B2Z1Env(config)
    policy, arm_geoms, rec, info = load_policy("wbc", env.course), E._arm_geoms(env.model), [], {}
    for i in range(n):
        if i % E.REACH_BLOCK == 0 or info.get("fall"):
            obs, info = env.reset(seed=seed + 1 + i)
            policy.reset(1)
        env.set_base_command(BaseCommand())
        s_pos, s_rot = sampling_frame(env.g_pos, env.g_rot)
        goal_pos, goal_rot = E.sphere_target(env, rng)
        env.set_ee_goal(goal_pos, goal_rot, E.REACH_MOVE_S, E.REACH_HOLD_S + E.REACH_MARGIN_S)
        hit = touched = False
        for t in range(steps):
            obs, _, _, _, info = env.step(policy.act(batch_obs([obs]), [info])[0][0])
            touched |= bool(np.isin(env.data.contact.geom[: env.data.ncon], arm_geoms).any())
            e_p = float(np.linalg.norm(info["ee_pos"] - info["ee_goal_pos"]))
            e_o = float(geodesic_angle(mat_from_quat(info["ee_quat"]), mat_from_quat(info["ee_goal_quat"])))
            hit |= t >= check_from and e_p <= M.REACH_POS_TOL and e_o <= M.REACH_ROT_TOL
        posture = policy.posture({}, info)
        rec.append({"target_s": s_rot.T @ (goal_pos - s_pos), "goal_pos": goal_pos, "goal_rot": goal_rot,
                    "base_qpos": env.data.qpos[:7].copy(), "ground_z": float(env.g_pos[2]),
                    "posture": np.array([posture.height, posture.pitch, posture.roll]),
                    "e_p": e_p, "e_o": e_o, "reached": hit and not touched})  # fmt: skip
        if i % 100 == 99:
            print(f"{i + 1}/{n} targets", flush=True)
    np.save(out, np.array(rec, dtype=object), allow_pickle=True)  # this script's own scratch file


def corners(path: str, k: int) -> None:
    rec = list(np.load(path, allow_pickle=True))
    x = np.array([r["target_s"] for r in rec])
    ok = np.array([r["reached"] for r in rec])
    volume = ConvexHull(x[ok]).volume
    gains = sorted(((ConvexHull(np.vstack([x[ok], x[i]])).volume - volume, i) for i in np.flatnonzero(~ok)), reverse=True)
    print(f"reached {ok.sum()} of {len(rec)}; hull {volume:.4f} m^3; hull of all targets {ConvexHull(x).volume:.4f} m^3")
    solver, rng = _Solver(), np.random.default_rng(0)
    starts = [np.array(R.ARM_HOME)] + [rng.uniform(solver.arm.lo, solver.arm.hi) for _ in range(24)]
    found = found_gain = 0.0
    for gain, i in gains[:k]:
        r, hits, best = rec[i], 0, (np.inf, np.inf)
        for q0 in starts:
            q = solver.arm.solve(r["goal_pos"], r["goal_rot"], q0, iterations=200, base_qpos=r["base_qpos"])
            pos, rot = solver.arm.scratch_ee_pose()
            e = (float(np.linalg.norm(pos - r["goal_pos"])), float(geodesic_angle(rot, r["goal_rot"])))
            best = min(best, e)
            hits += e[0] <= M.REACH_POS_TOL and e[1] <= M.REACH_ROT_TOL and not solver.arm.touches_body(q)
        l = np.linalg.norm(x[i])
        elev, azim = np.degrees(np.arcsin(x[i][2] / l)), np.degrees(np.arctan2(x[i][1], x[i][0]))
        print(
            f"hull gain {gain:.4f} m^3  l {l:.2f} m  elevation {elev:4.0f}  azimuth {azim:4.0f}  online {r['e_p']:.3f} m "
            f"{r['e_o']:.2f} rad  posture {np.round(r['posture'], 2)}  best kinematic {best[0]:.3f} m {best[1]:.2f} rad  "
            f"starts reaching {hits}/{len(starts)}",
            flush=True,
        )
        found, found_gain = found + (hits > 0), found_gain + gain * (hits > 0)
    print(f"reachable at pi_s's base pose from some start: {found:.0f} of {k} (their hull gains sum to {found_gain:.4f} m^3)")


if __name__ == "__main__":
    if sys.argv[1] == "probe":
        probe(int(sys.argv[2]), int(sys.argv[3]), sys.argv[4])
    else:
        corners(sys.argv[2], int(sys.argv[3]))
