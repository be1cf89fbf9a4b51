"""The trot walking straight on one stairs tile, 2026-12-14: what limits pi_l on the stairs.

    .venv/bin/python docs/experiments/stairs_straight_2026-12-14.py '{}' --level 5 --speeds 0.8,0.5,-0.5 \
        --yaws 0,0.785 --seeds 3 --seconds 6

The first argument overrides fields of `TrotParams` (JSON). From the tile's centre, with a fixed
heading (`--yaws`, 0 faces a flight square-on) and a fixed command (v_x, 0), no domain
randomisation and no command changes. Per tile, speed and heading it prints the falls, the mean
and spread of v_x, the mean |v_y| (heading frame) and the share of steps in which a calf or thigh
touches the terrain (the knees bend backward: walking backward up a flight the shins meet the
risers). Seeds 0.. are tuning seeds.
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

from tawbc_data.experts.trot import BodyPosture, Trot, TrotParams
from tawbc_data.sim import robot as R
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.observation import PROPRIO_SLICES


def walk(env: B2Z1Env, params: TrotParams, v_x: float, yaw: float, seed: int, seconds: float):
    obs, info = env.reset(seed=seed, options={"spawn": (0.0, 0.0, yaw)})
    env.set_base_command(BaseCommand(v_x, 0.0))
    trot = Trot(env.course, params)
    names = [mujoco.mj_id2name(env.model, mujoco.mjtObj.mjOBJ_GEOM, i) or "" for i in range(env.model.ngeom)]
    leg_geoms = {i for i, name in enumerate(names) if "calf" in name or "thigh" in name}
    terrain_body = 0  # world: the terrain geoms hang on it
    vel, shin, fell = [], 0, False
    for t in range(round(seconds / CONTROL_DT)):
        q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
        target = trot.targets(info, np.array([v_x, 0.0]), info["gait_phase"], BodyPosture(), q)
        obs, _, terminated, truncated, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
        d = env.data
        shin += any((c.geom1 in leg_geoms and env.model.geom_bodyid[c.geom2] == terrain_body)
                    or (c.geom2 in leg_geoms and env.model.geom_bodyid[c.geom1] == terrain_body)
                    for c in d.contact[: d.ncon])  # fmt: skip
        if t >= 50:  # after the first second
            c, s = np.cos(env.yaw), np.sin(env.yaw)
            v = info["base_lin_vel"]
            vel.append((c * v[0] + s * v[1], -s * v[0] + c * v[1]))
        if terminated or truncated:
            fell = bool(info.get("fall"))
            break
    vel = np.array(vel).reshape(-1, 2)
    return fell, vel, shin, t + 1


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("params", help="TrotParams overrides as JSON")
    ap.add_argument("--level", type=int, default=5)
    ap.add_argument("--speeds", default="0.8,0.5,-0.5")
    ap.add_argument("--yaws", default="0,0.785")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=6.0)
    args = ap.parse_args()
    params = TrotParams(**json.loads(args.params))
    print(json.dumps(json.loads(args.params)), f"level {args.level}")
    for terrain in ("stairs_up", "stairs_down"):
        env = B2Z1Env(EnvConfig(terrain=terrain, level=args.level, base_command_interval_s=3600.0,
                                episode_length_s=args.seconds, domain_randomization=False))  # fmt: skip
        for v_x in (float(v) for v in args.speeds.split(",")):
            for yaw in (float(y) for y in args.yaws.split(",")):
                runs = [walk(env, params, v_x, yaw, seed, args.seconds) for seed in range(args.seeds)]
                vel = np.concatenate([r[1] for r in runs])
                shin = sum(r[2] for r in runs) / sum(r[3] for r in runs)
                print(f"  {terrain} v_x {v_x:+.1f} heading {yaw:.3f}: falls {sum(r[0] for r in runs)}/{len(runs)} "
                      f"v_x {vel[:, 0].mean():+.2f} +- {vel[:, 0].std():.2f} |v_y| {np.abs(vel[:, 1]).mean():.2f} "
                      f"shin contact {100 * shin:.0f} % of steps", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
