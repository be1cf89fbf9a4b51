"""The twenty-fourth session's probes of r_c's slips on the stairs (docs/RESULTS.md, 2026-12-20), on tuning seeds.

    # r_c, falls, E_v and E_yaw of pi_l on a cell, with TrotParams overrides (the variants' table)
    .venv/bin/python docs/experiments/slips_2026-12-20.py cell --cell stairs_down:5 --seed 968000 --episodes 80 \\
        --trot '{"push_per_friction": 0.07, "map_ground": 0.0}'
    # each slipping contact phase of the cell: friction use, load, distance to a step edge, direction, timing
    .venv/bin/python docs/experiments/slips_2026-12-20.py slips --cell stairs_down:5 --seed 968000 --episodes 40
    # one episode frame by frame: the feet's vertical forces and one foot's horizontal force and velocity
    .venv/bin/python docs/experiments/slips_2026-12-20.py trace --cell stairs_down:5 --seed 968010 --foot 0 --frames 358-382

A slip and an impact are r_c's (``tawbc_data.metrics.contact_phases``); "use" is |F_xy| / F_z at the foot, the share
of the friction cone a contact on level ground spends; "edge" is the distance to the nearest point within 0.2 m
whose height differs by more than 2 cm. The trot of the defaults before this session is
``--trot '{"push_per_friction": 0.07, "climb_push_per_friction": 0.0, "map_ground": 0.0}'``.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from tawbc_data import metrics as M
from tawbc_data.evaluate import cell_metrics, run_episode
from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.rotations import yaw_from_quat

_ANGLES = np.linspace(0, 2 * np.pi, 24, endpoint=False)
_RADII = np.arange(1, 21) * 0.01


def _setup(args):
    terrain, level = args.cell.split(":")
    env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=12.0))
    return env, LocoExpert(env.course, params=TrotParams(**json.loads(args.trot)))


def _edge_distance(course, x, y) -> float:
    h0 = course.height(np.array([x]), np.array([y]))[0]
    h = course.height(x + np.outer(_RADII, np.cos(_ANGLES)), y + np.outer(_RADII, np.sin(_ANGLES)))
    rows = np.flatnonzero((np.abs(h - h0) > 0.02).any(axis=1))
    return float(_RADII[rows[0]]) if rows.size else 0.25


def _phases(env, policy, seed):
    """The episode's log, the foot friction and r_c's per-frame arrays (from the second frame, as the metrics)."""
    friction = []
    log = run_episode(env, policy, seed, operator=lambda t, info: friction.append(info["friction"]))
    force = np.array(log.foot_force).reshape(-1, 4, 3)[1:]
    pos = np.array(log.foot_pos).reshape(-1, 4, 3)
    vel = np.diff(pos, axis=0) / CONTROL_DT
    touching = np.linalg.norm(force, axis=-1) > M.TOUCH_FORCE
    impact = touching & (np.hypot(force[..., 0], force[..., 1]) > M.HORIZONTAL_IMPACT_RATIO * np.abs(force[..., 2]))
    sliding = touching & (np.hypot(vel[..., 0], vel[..., 1]) > M.SLIP_SPEED)
    mu = np.broadcast_to(np.asarray(friction[0], float), (4,))
    return log, mu, force, pos[1:], vel, touching, impact, sliding


def cell(args) -> None:
    env, policy = _setup(args)
    logs = [run_episode(env, policy, args.seed + e) for e in range(args.episodes)]
    m = cell_metrics(logs)
    print(f"{args.cell} {args.trot}: r_c {m['r_c']:.2f} % falls {m['falls']} E_v {m['E_v']:.3f} E_yaw {m['E_yaw']:.3f}")


def slips(args) -> None:
    env, policy = _setup(args)
    rows, total = [], 0
    for e in range(args.episodes):
        log, mu, force, pos, vel, touching, impact, sliding = _phases(env, policy, args.seed + e)
        yaw = np.array([yaw_from_quat(q) for q in log.base_quat])[1:]
        for k in range(4):
            for s, t in M._runs(touching[:, k]):
                total += 1
                runs = [(s + 1 + a, s + 1 + b) for a, b in M._runs(sliding[s + 1 : t, k]) if b - a >= M.SLIP_FRAMES]
                if impact[s:t, k].any() or not runs:
                    continue
                a, b = runs[0]
                v, f = vel[a:b, k, :2].mean(0), force[a:b, k]
                c, sn = np.cos(yaw[a]), np.sin(yaw[a])
                rows.append({
                    "mu": mu[k], "use": np.median(np.hypot(f[:, 0], f[:, 1]) / np.maximum(f[:, 2], 1.0)), "load": f[:, 2].mean(),
                    "edge": _edge_distance(env.course, *pos[a, k, :2]), "at": a - s, "along": c * v[0] + sn * v[1],
                    "higher": pos[a, k, 2] - np.median(pos[a, :, 2]),
                })  # fmt: skip
    print(f"{args.cell} seed {args.seed}: {len(rows)} slips (impacts aside) in {total} contact phases")
    for key, what in (("mu", "foot friction"), ("use", "|F_xy| / F_z"), ("load", "F_z (N)"), ("edge", "edge distance (m)"),
                      ("at", "frames after touchdown"), ("along", "slip velocity along the heading (m/s)"),
                      ("higher", "foot height over the feet's median (m)")):  # fmt: skip
        print(f"  {what}: 10 / 50 / 90th percentiles {np.percentile([r[key] for r in rows], [10, 50, 90]).round(3)}")
    print(f"  at the friction limit (use >= 0.8 mu): {sum(r['use'] >= 0.8 * r['mu'] for r in rows)} of {len(rows)}")


def trace(args) -> None:
    env, policy = _setup(args)
    phase = []
    log = run_episode(env, policy, args.seed, operator=lambda t, info: phase.append(info["gait_phase"]))
    force, pos = np.array(log.foot_force).reshape(-1, 4, 3), np.array(log.foot_pos).reshape(-1, 4, 3)
    vel = np.vstack([np.zeros((1, 4, 3)), np.diff(pos, axis=0) / CONTROL_DT])
    k, (t0, t1) = args.foot, map(int, args.frames.split("-"))
    for t in range(t0, t1):
        clock = "".join(
            "S" if phase[t] is None or (phase[t] + FOOT_PHASE_OFFSETS[j]) % 1 < DUTY_FACTOR else "-" for j in range(4)
        )
        fz = " ".join(f"{force[t, j, 2]:5.0f}" for j in range(4))
        print(f"{t:4d} {clock} F_z {fz} | foot {k}: F_xy {force[t, k, 0]:+5.0f} {force[t, k, 1]:+5.0f} "
              f"v {vel[t, k, 0]:+.2f} {vel[t, k, 1]:+.2f} {vel[t, k, 2]:+.2f} | base v_z {log.lin_vel[t][2]:+.2f}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="what", required=True)
    for name in ("cell", "slips", "trace"):
        p = sub.add_parser(name)
        p.add_argument("--cell", default="stairs_down:5")
        p.add_argument("--seed", type=int, default=968000)
        p.add_argument("--trot", default="{}", help="TrotParams overrides as JSON")
        if name == "trace":
            p.add_argument("--foot", type=int, default=0)
            p.add_argument("--frames", default="358-382")
        else:
            p.add_argument("--episodes", type=int, default=40)
    args = parser.parse_args()
    {"cell": cell, "slips": slips, "trace": trace}[args.what](args)


if __name__ == "__main__":
    main()
