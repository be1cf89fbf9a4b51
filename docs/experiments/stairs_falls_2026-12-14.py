"""How pi_l falls on the stairs, 2026-12-14 (docs/RESULTS.md, "The trot's stance on the stairs").

    .venv/bin/python docs/experiments/stairs_falls_2026-12-14.py '{}' --cells stairs_down:6 --episodes 40 --seed 972000
    .venv/bin/python docs/experiments/stairs_falls_2026-12-14.py '{}' --trace stairs_down:6 --seed 972001 --window 1.6

The first argument overrides fields of `TrotParams` (JSON, '{}' for the defaults). Per cell
it counts the falls by what ended them (trunk contact, roll past 0.8 rad, pitch past 1.2
rad) and prints each with the feet in contact over its last 0.5 s. With --trace, one
episode's last seconds step by step: roll, pitch, yaw, the feet in contact (C) against the
gait's stance plan (S), each sole's height above the terrain under it, command and velocity.
Tuning seeds only (900000-979999).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from tawbc_data.evaluate import run_episode
from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import PITCH_LIMIT, ROLL_LIMIT, B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.robot import FOOT_RADIUS

EPISODE_S = 12.0  # tawbc-eval's episode length


def episode(terrain: str, level: int, params: TrotParams, seed: int) -> tuple[B2Z1Env, list[dict]]:
    env = B2Z1Env(EnvConfig(terrain=terrain, level=level, episode_length_s=EPISODE_S))
    steps: list[dict] = []

    def observe(info: dict) -> bool:
        phase, feet = info["gait_phase"], np.asarray(info["foot_pos"])
        steps.append(
            {
                "rpy": env.rpy.copy(),
                "contact": np.array(info["contact"], dtype=bool),
                "plan": [phase is None or (phase + o) % 1.0 < DUTY_FACTOR for o in FOOT_PHASE_OFFSETS],
                "clearance": feet[:, 2] - FOOT_RADIUS - env.course.height(feet[:, 0], feet[:, 1]),
                "command": (env.base_command.v_x, env.base_command.yaw_rate),
                "vel": np.asarray(info["base_lin_vel"]).copy(),
            }
        )
        return False

    run_episode(env, LocoExpert(env.course, params=params), seed, stop=observe)
    return env, steps


def fall_kind(env: B2Z1Env) -> str | None:
    roll, pitch = env.rpy[0], env.rpy[1]
    if env._trunk_contact:
        return "trunk"
    return "roll" if abs(roll) > ROLL_LIMIT else "pitch" if abs(pitch) > PITCH_LIMIT else None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("params")
    ap.add_argument("--cells", default="stairs_up:6,stairs_down:6")
    ap.add_argument("--episodes", type=int, default=40)
    ap.add_argument("--seed", type=int, default=972000)
    ap.add_argument("--trace", help="TYPE:LEVEL: print one episode (--seed) step by step")
    ap.add_argument("--window", type=float, default=1.6, help="seconds before the end to trace")
    args = ap.parse_args()
    params = TrotParams(**json.loads(args.params))
    if args.trace:
        kind, level = args.trace.split(":")
        _, steps = episode(kind, int(level), params, args.seed)
        last = int(args.window / CONTROL_DT)
        for i, s in enumerate(steps[-last:], start=max(len(steps) - last, 0)):
            contact = "".join("C" if c else "." for c in s["contact"])
            plan = "".join("S" if p else "." for p in s["plan"])
            r, p, y = s["rpy"]
            print(f"{i * CONTROL_DT:5.2f} s roll {r:+.2f} pitch {p:+.2f} yaw {y:+.2f} contact {contact} plan {plan} "
                  f"clearance {np.round(s['clearance'], 3)} command {s['command'][0]:+.2f},{s['command'][1]:+.2f} "
                  f"v {np.round(s['vel'], 2)}")  # fmt: skip
        return
    for cell in args.cells.split(","):
        kind, level = cell.split(":")
        counts, lines = {"trunk": 0, "roll": 0, "pitch": 0}, []
        for i in range(args.episodes):
            env, steps = episode(kind, int(level), params, args.seed + i)
            how = fall_kind(env)
            if how is None:
                continue
            counts[how] += 1
            tail = steps[-int(0.5 / CONTROL_DT) :]
            feet_down = np.mean([s["contact"].sum() for s in tail])
            lines.append(f"  seed {args.seed + i}: {how} at {len(steps) * CONTROL_DT:.2f} s, "
                         f"rpy {np.round(env.rpy, 2)}, feet in contact over the last 0.5 s {feet_down:.1f}")  # fmt: skip
        print(f"{cell}: {args.episodes} episodes, falls {counts}")
        print("\n".join(lines))


if __name__ == "__main__":
    main()
