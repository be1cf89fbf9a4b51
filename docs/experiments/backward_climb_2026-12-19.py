"""The twenty-third session's probes of the turn cap and of stairs-up E_v (docs/RESULTS.md, 2026-12-19), tuning seeds.

    # how often the turn cap acts: share of random poses whose plane under the body misses by > step_residual
    .venv/bin/python docs/experiments/backward_climb_2026-12-19.py residual
    # E_v split into stride-averaged drift and in-stride sway, and by climbing direction (stairs_up:6, 20 episodes)
    .venv/bin/python docs/experiments/backward_climb_2026-12-19.py drift --cell stairs_up:6 --episodes 20 --seed 966000
    # roll and lateral sway climbing a level-6 flight square-on, backward (-0.5 m/s) and forward (+0.5)
    .venv/bin/python docs/experiments/backward_climb_2026-12-19.py roll
    # backward up level 6 at headings 0, 0.3, 0.6 rad off square, 2 seeds: |v_lat|, v_lon, calf-contact frames,
    # with TrotParams overrides (JSON; the variants tried: behind_pitch, shin_slope, swing_clearance, ...)
    .venv/bin/python docs/experiments/backward_climb_2026-12-19.py climb --trot '{"behind_pitch": 0.8}'
    # where the calf contacts of backward climbs sit relative to the foot, and in which gait phase
    .venv/bin/python docs/experiments/backward_climb_2026-12-19.py calves

Variants that need code (roll-rate damping, footholds shifted toward the rear) were tried from a worktree with
``climb`` and ``docs/experiments/trot_failures_2026-12-14.py`` and are described in docs/RESULTS.md only.
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

import tawbc_data.experts.loco as L
from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams, step_residual
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS
from tawbc_data.sim.rotations import rpy_from_mat
from tawbc_data.sim.terrain import TILE_SIZE, Course, CourseSpec

LEGS = ("FL", "FR", "RL", "RR")


def _heading_velocity(env, v):
    c, s = np.cos(env.yaw), np.sin(env.yaw)
    return c * v[0] + s * v[1], -s * v[0] + c * v[1]


def _on_flight(env) -> bool:
    return 1.2 < abs(env.base_pos[0]) < 3.6


def _climb(env, yaw, v_x, seed, steps=250):
    """Drive pi_l from the tile's centre at ``yaw`` under a fixed command; yield each step on the flight."""
    obs, info = env.reset(seed=seed, options={"spawn": (0.0, 0.0, yaw)})
    env.set_base_command(BaseCommand(v_x, 0.0))
    pol = load_policy("loco", env.course)
    pol.reset(1)
    for _ in range(steps):
        mean, _ = pol.act(batch_obs([obs]), [info])
        obs, _, term, _, info = env.step(mean[0])
        if term:
            print("  fell")
            return
        if _on_flight(env):
            yield info


def residual(args) -> None:
    rng = np.random.default_rng(0)
    for kind, level in (("stairs_up", 4), ("stairs_up", 5), ("stairs_up", 6), ("stairs_up", 7), ("steps", 6), ("slope_down", 9)):
        course = Course(CourseSpec.tile(kind, level, seed=0))
        r = []
        for _ in range(2000):
            x, y = rng.uniform(-3.5, 3.5, 2)
            if max(abs(x), abs(y)) >= 1.2:
                r.append(step_residual(np.array([x, y, 0.5]), rng.uniform(-np.pi, np.pi), course.kernel_args))
        r = np.array(r)
        print(f"{kind} {level}: miss 10/50/90 % {np.round(np.percentile(r, [10, 50, 90]), 3)}, "
              f"capped share {(r > TrotParams().step_residual).mean():.2f}")  # fmt: skip


def drift(args) -> None:
    terrain, level = args.cell.split(":")
    env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=20.0))
    pol = load_policy("loco", env.course)
    window = 27  # about one gait period (0.55 s) at 50 Hz
    inst, rows, falls = [], [], 0
    for i in range(args.episodes):
        obs, info = env.reset(seed=args.seed + i)
        pol.reset(1)
        seg, last = [], None
        for _ in range(env.max_steps):
            mean, _ = pol.act(batch_obs([obs]), [info])
            obs, _, term, trunc, info = env.step(mean[0])
            cmd = env.base_command
            if (cmd.v_x, cmd.yaw_rate) != last:
                seg, last = [], (cmd.v_x, cmd.yaw_rate)
            lon, lat = _heading_velocity(env, info["base_lin_vel"])
            seg.append((lon - cmd.v_x, lat))
            if not cmd.standing and len(seg) > 50:  # walking, over a second after the command changed
                inst.append(np.hypot(*seg[-1]))
                m = np.mean(seg[-window:], axis=0)
                lx = env.base_pos[0] - np.round(env.base_pos[0] / TILE_SIZE) * TILE_SIZE
                ly = env.base_pos[1] - np.round(env.base_pos[1] / TILE_SIZE) * TILE_SIZE
                outward = np.arctan2(0.0, np.sign(lx)) if abs(lx) > abs(ly) else np.arctan2(np.sign(ly), 0.0)
                rows.append((cmd.v_x, m[0], m[1], np.cos(outward - env.yaw), max(abs(lx), abs(ly))))
            falls += bool(term)
            if term or trunc:
                break
    vx, lon, lat, cos_out, radius = np.array(rows).T
    avg = np.hypot(lon, lat)
    print(f"{args.cell} falls {falls}: walking, E_v {np.mean(inst):.3f}, of the stride-averaged velocity {avg.mean():.3f}")
    out = cos_out * np.sign(vx)  # > 0: the command walks outward (up the flight on stairs_up)
    for name, m in (("up, square-on", out > 0.9), ("up, oblique", (out > 0) & (out <= 0.9)), ("down", out < 0)):
        for d, mm in (("forward", m & (radius > 1.2) & (vx > 0)), ("backward", m & (radius > 1.2) & (vx < 0))):
            print(f"  {name:14s} {d:8s} share {mm.mean():.2f}: stride-averaged error {avg[mm].mean():.3f}, "
                  f"|lat| {np.abs(lat[mm]).mean():.3f}")  # fmt: skip


def roll(args) -> None:
    env = B2Z1Env(EnvConfig(terrain="stairs_up", level=6, base_command_interval_s=3600.0, domain_randomization=False))
    for name, yaw, v_x in (("backward", np.pi, -0.5), ("forward", 0.0, 0.5)):
        rolls, lats, lons = [], [], []
        for info in _climb(env, yaw, v_x, seed=0):
            lon, lat = _heading_velocity(env, info["base_lin_vel"])
            rolls.append(rpy_from_mat(env.base_rot)[0])
            lats.append(lat)
            lons.append(lon)
        print(f"{name}: roll std {np.std(rolls):.3f} rad, |v_lat| {np.mean(np.abs(lats)):.3f}, v_lon {np.mean(lons):+.3f}")


def climb(args) -> None:
    defaults = L.LocoExpert.__init__.__defaults__
    L.LocoExpert.__init__.__defaults__ = (*defaults[:-1], TrotParams(**json.loads(args.trot)))
    env = B2Z1Env(EnvConfig(terrain="stairs_up", level=6, base_command_interval_s=3600.0))
    m = env.model
    calf = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{leg}_calf") for leg in LEGS}
    lats, lons, calf_frames = [], [], 0
    for off in (0.0, 0.3, 0.6):
        for seed in (0, 1):
            for info in _climb(env, np.pi + off, -0.5, seed):
                lon, lat = _heading_velocity(env, info["base_lin_vel"])
                lats.append(abs(lat))
                lons.append(lon)
                cons = env.data.contact[: env.data.ncon]
                calf_frames += sum(int(c.geom1 in calf) + int(c.geom2 in calf) for c in cons)
    print(f"{args.trot}: |v_lat| {np.mean(lats):.3f}, v_lon {np.mean(lons):+.3f}, calf contact frames {calf_frames}")


def calves(args) -> None:
    env = B2Z1Env(EnvConfig(terrain="stairs_up", level=6, base_command_interval_s=3600.0))
    m = env.model
    calf = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{leg}_calf"): k for k, leg in enumerate(LEGS)}
    rows = []
    for seed in range(4):
        for off in (0.0, 0.3, 0.6):
            for info in _climb(env, np.pi + off, -0.5, seed):
                c, s = np.cos(env.yaw), np.sin(env.yaw)
                for con in env.data.contact[: env.data.ncon]:
                    for g in (con.geom1, con.geom2):
                        if g in calf:
                            leg = calf[g]
                            d = con.pos - info["foot_pos"][leg]
                            phase = (info["gait_phase"] + FOOT_PHASE_OFFSETS[leg]) % 1.0
                            swing = phase >= DUTY_FACTOR
                            share = (phase - DUTY_FACTOR) / (1 - DUTY_FACTOR) if swing else phase / DUTY_FACTOR
                            rows.append((leg, swing, share, c * d[0] + s * d[1], d[2]))
    r = np.array(rows, dtype=float)
    print(len(r), "calf contact frames")
    for sw, name in ((0, "stance"), (1, "swing")):
        q = r[r[:, 1] == sw]
        if len(q):
            print(f"{name} {len(q)}: share of the phase 25/50/75 % {np.round(np.percentile(q[:, 2], [25, 50, 75]), 2)}, "
                  f"along the heading from the foot (m) {np.round(np.percentile(q[:, 3], [25, 50, 75]), 3)}, "
                  f"above the foot (m) {np.round(np.percentile(q[:, 4], [25, 50, 75]), 3)}")  # fmt: skip


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="cmd", required=True)
    sub.add_parser("residual")
    d = sub.add_parser("drift")
    d.add_argument("--cell", default="stairs_up:6")
    d.add_argument("--episodes", type=int, default=20)
    d.add_argument("--seed", type=int, default=966000)
    sub.add_parser("roll")
    c = sub.add_parser("climb")
    c.add_argument("--trot", default="{}")
    sub.add_parser("calves")
    args = parser.parse_args()
    globals()[args.cmd](args)
