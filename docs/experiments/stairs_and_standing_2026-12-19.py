"""The twenty-second session's one-off measurements (docs/RESULTS.md, 2026-12-19), all on tuning seeds.

    # r_c's unexpected contact phases on the level-5 stairs by kind, foot, timing and command
    .venv/bin/python docs/experiments/stairs_and_standing_2026-12-19.py contacts --seed 959000 --episodes 40
    # whether the stance feet's horizontal forces ring frame to frame, in phases that slip and that do not
    .venv/bin/python docs/experiments/stairs_and_standing_2026-12-19.py ringing --seed 959000 --episodes 20
    # what the feet did in the last 1.5 s before each fall
    .venv/bin/python docs/experiments/stairs_and_standing_2026-12-19.py falls --cell stairs_up:7 --seed 962000 --episodes 60
    # pi_l with its yaw-rate command capped (9: no cap)
    .venv/bin/python docs/experiments/stairs_and_standing_2026-12-19.py yawcap --cap 0.3 --seed 962000
    # the IK errors of every reach-map cell over a wider posture grid, and a map on part of it
    .venv/bin/python docs/experiments/stairs_and_standing_2026-12-19.py grid /tmp/raw_wide.npy
    .venv/bin/python docs/experiments/stairs_and_standing_2026-12-19.py map /tmp/raw_wide.npy /tmp/map_f.json \\
        --dh-min -0.15 --pitch-max 0.6 --roll-max 0.25
    # pi_s's standing V_w^s (1000 targets) with that map ('module': the module's) and TrotParams overrides
    .venv/bin/python docs/experiments/stairs_and_standing_2026-12-19.py standing /tmp/map_f.json --seed 955000 \\
        --trot '{"yaw_damping": 0.1}'

The grid is height -0.25..0.05 m, pitch -0.35..0.8 rad, roll +-0.4 rad; ``map`` keeps the part asked for and
applies the module's least-moving rule (``docs/experiments/reach_map_variants_2026-12-14.py``).
"""

from __future__ import annotations

import argparse
import collections
import importlib.util
import itertools
import json
from pathlib import Path

import numpy as np

from tawbc_data import metrics as M
from tawbc_data.evaluate import cell_metrics, run_episode
from tawbc_data.experts.loco import _BASE_CMD, LocoExpert
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS
from tawbc_data.sim.mjcf import CONTROL_DT

FEET = ("FL", "FR", "RL", "RR")
WIDE = ((-0.25, -0.2, -0.15, -0.10, -0.05, 0.0, 0.05), (-0.35, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8), (-0.4, -0.25, 0.0, 0.25, 0.4))


def _variants_module():
    """docs/experiments/reach_map_variants_2026-12-14.py on the wider grid."""
    path = Path(__file__).with_name("reach_map_variants_2026-12-14.py")
    spec = importlib.util.spec_from_file_location("reach_map_variants", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.WIDE, mod.WIDE_POSTURES = WIDE, np.array(list(itertools.product(*WIDE)))
    return mod


def _episode_arrays(log):
    force = np.array(log.foot_force).reshape(-1, 4, 3)
    vel = np.diff(np.array(log.foot_pos).reshape(-1, 4, 3), axis=0) / CONTROL_DT
    force = force[1:]  # velocities from successive frames: from the second frame on, as metrics.episode_sums
    touching = np.linalg.norm(force, axis=-1) > M.TOUCH_FORCE
    impact = touching & (np.hypot(force[..., 0], force[..., 1]) > M.HORIZONTAL_IMPACT_RATIO * np.abs(force[..., 2]))
    sliding = touching & (np.hypot(vel[..., 0], vel[..., 1]) > M.SLIP_SPEED)
    return force, touching, impact, sliding


def contacts(args) -> None:
    for cell in args.cells.split(","):
        terrain, level = cell.split(":")
        env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=12.0))
        policy = LocoExpert(env.course)
        kinds, by_command, total = collections.Counter(), collections.Counter(), 0
        for e in range(args.episodes):
            phases: list = []
            log = run_episode(env, policy, args.seed + e, operator=lambda t, info, ph=phases: ph.append(info["gait_phase"]))
            _, touching, impact, sliding = _episode_arrays(log)
            command, phases = np.array(log.command)[1:], phases[1:]
            for k in range(4):
                for s, t in M._runs(touching[:, k]):
                    total += 1
                    slips = [(s + 1 + a, s + 1 + b) for a, b in M._runs(sliding[s + 1 : t, k]) if b - a >= M.SLIP_FRAMES]
                    hit = bool(impact[s:t, k].any())
                    if not (hit or slips):
                        continue
                    kind = []
                    if hit:
                        kind.append("impact@" + ("start" if int(np.argmax(impact[s:t, k])) < 3 else "mid"))
                    if slips:
                        a, b = slips[0]
                        kind.append("slip@" + ("early" if a - s <= 3 else "end" if t - b <= 1 else "mid"))
                    p0 = phases[s]
                    clock = "off" if p0 is None else ("stance" if (p0 + FOOT_PHASE_OFFSETS[k]) % 1.0 < DUTY_FACTOR else "swing")
                    kinds[("front" if k < 2 else "rear", "+".join(kind), clock, "short" if t - s < 5 else "long")] += 1
                    v_x = command[s, 0]
                    way = "forward" if v_x > 0.05 else "backward" if v_x < -0.05 else "turn or stand"
                    by_command[(way, "impact" if hit else "slip")] += 1
        unexpected = sum(kinds.values())
        print(f"{cell} seed {args.seed}: r_c {100 * unexpected / total:.2f} % ({unexpected} of {total} phases)")
        print("  by command:", sorted(by_command.items()))
        for key, n in kinds.most_common():
            print(f"  {n:4d}  {key}")


def ringing(args) -> None:
    for cell in args.cells.split(","):
        terrain, level = cell.split(":")
        env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=12.0))
        policy, per_phase, num, den = LocoExpert(env.course), {True: [], False: []}, 0.0, 0.0
        for e in range(args.episodes):
            force, touching, _, sliding = _episode_arrays(run_episode(env, policy, args.seed + e))
            for k in range(4):
                for s, t in M._runs(touching[:, k]):
                    if t - s < 6:
                        continue
                    f_xy = force[s:t, k, :2]
                    second = np.linalg.norm(f_xy[2:] - 2 * f_xy[1:-1] + f_xy[:-2], axis=1)  # large for a 2-frame ring
                    size = np.linalg.norm(f_xy, axis=1)
                    num, den = num + second.sum(), den + size.sum()
                    slip = max((b - a for a, b in M._runs(sliding[s + 1 : t, k])), default=0) >= M.SLIP_FRAMES
                    per_phase[slip].append(second.mean() / (size.mean() + 1e-9))
        ok, slipped = per_phase[False], per_phase[True]
        print(
            f"{cell}: |second difference| / |F_xy| pooled {num / den:.2f}; per phase median {np.median(ok):.2f} without a"
            f" slip ({len(ok)}), {np.median(slipped) if slipped else float('nan'):.2f} with one ({len(slipped)})"
        )


def falls(args) -> None:
    terrain, level = args.cell.split(":")
    env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=12.0))
    policy, window = LocoExpert(env.course), round(1.5 / CONTROL_DT)
    for e in range(args.episodes):
        phases: list = []
        log = run_episode(env, policy, args.seed + e, operator=lambda t, info, ph=phases: ph.append(info["gait_phase"]))
        if not log.fell:
            continue
        _, touching, impact, sliding = _episode_arrays(log)
        phases, n = phases[1:], len(touching)
        lo, events = max(n - window, 0), []
        for k in range(4):
            events += [(n - lo - s, f"slip {FEET[k]}") for s, t in M._runs(sliding[lo:, k]) if t - s >= M.SLIP_FRAMES]
            events += [(n - lo - s, f"impact {FEET[k]}") for s, _ in M._runs(impact[lo:, k])]
            stance = np.array([p is not None and (p + FOOT_PHASE_OFFSETS[k]) % 1.0 < DUTY_FACTOR for p in phases[lo:]])
            late = M._runs(stance & ~touching[lo:, k])  # in the clock's stance without touching
            events += [(n - lo - s, f"late {FEET[k]} {t - s} frames") for s, t in late if t - s >= 5]
        text = "; ".join(f"{what} at -{ago * CONTROL_DT:.2f} s" for ago, what in sorted(events, reverse=True))
        print(f"seed {args.seed + e}: fell at {n * CONTROL_DT:.1f} s, command {np.round(log.command[-1], 2)}: {text}")


class _CappedTurn(LocoExpert):
    """pi_l following a yaw-rate command capped at ``cap`` (rad/s)."""

    def __init__(self, course, cap: float):
        super().__init__(course)
        self.cap = cap

    def act(self, obs, priv):
        obs = {k: v.copy() for k, v in obs.items()}
        i = _BASE_CMD.start + 1
        obs["proprio"][:, i] = np.clip(obs["proprio"][:, i], -self.cap, self.cap)
        return super().act(obs, priv)


def yawcap(args) -> None:
    total = 0
    for cell in args.cells.split(","):
        terrain, level = cell.split(":")
        env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=12.0))
        policy = _CappedTurn(env.course, args.cap)
        logs = [run_episode(env, policy, args.seed + 1000 * int(level) + i) for i in range(args.episodes)]
        m, fell = cell_metrics(logs), sum(log.fell for log in logs)
        total += fell
        print(f"cap {args.cap} {cell}: falls {fell}/{args.episodes} E_v {m['E_v']:.3f} E_yaw {m['E_yaw']:.3f} r_c {m['r_c']:.2f}")
    print(f"cap {args.cap} seed {args.seed}: {total} falls")


def standing(args) -> None:
    import tawbc_data.experts.loco as L
    import tawbc_data.experts.reach_map as RM
    import tawbc_data.experts.wbc as W
    from tawbc_data.dataset import reach_tests
    from tawbc_data.evaluate import reach_test
    from tawbc_data.experts.trot import TrotParams

    if args.map != "module":
        mod = _variants_module()
        RM.HEIGHTS, RM.PITCHES, RM.ROLLS = mod.WIDE
        RM.POSTURES = mod.WIDE_POSTURES
        W._shared_map = lambda: RM.ReachMap(args.map)
    defaults = L.LocoExpert.__init__.__defaults__
    L.LocoExpert.__init__.__defaults__ = (*defaults[:-1], TrotParams(**json.loads(args.trot)))
    rows = reach_test("wbc", args.targets, args.seed, "standing")
    cols = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    print(args.map, args.seed, args.trot, json.dumps(reach_tests.workspace(cols)), "falls", int(cols["fell"].sum()))


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("contacts")
    c.add_argument("--cells", default="stairs_up:5,stairs_down:5")
    r = sub.add_parser("ringing")
    r.add_argument("--cells", default="flat:0,stairs_up:5,stairs_down:5")
    f = sub.add_parser("falls")
    f.add_argument("--cell", default="stairs_up:7")
    y = sub.add_parser("yawcap")
    y.add_argument("--cells", default="stairs_up:6,stairs_down:6,stairs_up:7,stairs_down:7")
    y.add_argument("--cap", type=float, default=0.3)
    for p in (c, r, f, y):
        p.add_argument("--episodes", type=int, default=40)
        p.add_argument("--seed", type=int, default=959000)
    g = sub.add_parser("grid")
    g.add_argument("out")
    m = sub.add_parser("map")
    m.add_argument("raw")
    m.add_argument("out")
    m.add_argument("--dh-min", type=float, default=-0.15)
    m.add_argument("--pitch-max", type=float, default=0.6)
    m.add_argument("--roll-max", type=float, default=0.25)
    s = sub.add_parser("standing")
    s.add_argument("map")
    s.add_argument("--seed", type=int, default=955000)
    s.add_argument("--targets", type=int, default=1000)
    s.add_argument("--trot", default="{}")
    args = parser.parse_args()
    if args.cmd == "grid":
        _variants_module().raw(args.out)
    elif args.cmd == "map":
        _variants_module().variant(args.raw, args.out, args.dh_min, args.pitch_max, args.roll_max, (0.10, 1.0, 0.25), False)
    else:
        {"contacts": contacts, "ringing": ringing, "falls": falls, "yawcap": yawcap, "standing": standing}[args.cmd](args)
