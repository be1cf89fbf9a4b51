"""Where and why pi_l (the trot of `loco`) fails, 2026-12-14: one cell list, one trot setting.

    .venv/bin/python docs/experiments/trot_failures_2026-12-14.py '{"vel_damping": 0.12}' \
        --cells stairs_up:4,slope_down:6 --episodes 20 --seed 910000 [--no-randomization]

The first argument overrides fields of `TrotParams` (JSON, '{}' for the defaults). Per cell it
prints tawbc-eval's success, E_v, r_c and E_yaw (12 s episodes, the evaluation's protocol) and:
- |v_lat|: mean lateral base speed in the heading frame (the share of E_v that is sway);
- edge landings: touchdowns whose sole lies within 4 cm of a height step (a kink of more than
  1 cm in the height 4 cm either side; the planner keeps footholds 7 cm away from steps);
- falls after a switch: falls within 1.5 s after a base-command change (30 % if uniform);
- friction of the episodes that fell, against the mean of all.
Tuning seeds: 900000-969999 (never used by an evaluation recorded in docs/RESULTS.md).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from tawbc_data.evaluate import EpisodeLog, cell_metrics, run_episode
from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.rotations import mat_from_quat

PROBES = np.array([[0.04, 0.0], [-0.04, 0.0], [0.0, 0.04], [0.0, -0.04], [0.0, 0.0]])  # +x, -x, +y, -y, centre
AFTER_SWITCH_S = 1.5


def episode(env: B2Z1Env, policy: LocoExpert, seed: int) -> tuple[EpisodeLog, dict]:
    """tawbc-eval's episode, with touchdowns and command changes counted after each step."""
    stats = {"landings": 0, "edge": 0, "switches": [], "steps": 0}
    last: dict = {}

    def observe(info: dict) -> bool:
        contact = np.array(info["contact"])
        if last:  # the first step is the baseline: the robot stands on four feet after the reset
            for k in np.flatnonzero(contact & ~last["contact"]):
                p = info["foot_pos"][k]
                h = env.course.height(p[0] + PROBES[:, 0], p[1] + PROBES[:, 1])
                stats["landings"] += 1
                kink = max(abs(h[0] + h[1] - 2 * h[4]), abs(h[2] + h[3] - 2 * h[4]))  # zero on a plane, a slope too
                stats["edge"] += bool(kink > 0.01)
            if np.any(info["base_command"] != last["command"]):
                stats["switches"].append(stats["steps"] * CONTROL_DT)
        last.update(contact=contact, command=info["base_command"].copy())
        stats["steps"] += 1
        return False  # never stops the episode

    log = run_episode(env, policy, seed, stop=observe)
    stats["end_s"] = len(log.command) * CONTROL_DT
    return log, stats


def lateral_speed(log: EpisodeLog) -> float:
    rot = np.array([mat_from_quat(q) for q in log.base_quat])
    yaw = np.arctan2(rot[:, 1, 0], rot[:, 0, 0])
    v = np.array(log.lin_vel)
    return float(np.mean(np.abs(-v[:, 0] * np.sin(yaw) + v[:, 1] * np.cos(yaw))))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("params", help="TrotParams overrides as JSON")
    ap.add_argument("--cells", default="flat:0,stairs_up:4,stairs_down:4,slope_down:6,steps:6")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--seed", type=int, default=910000)
    ap.add_argument("--no-randomization", action="store_true", help="nominal friction, payload and motor strength")
    args = ap.parse_args()
    params = TrotParams(**json.loads(args.params))
    out = []
    for cell in args.cells.split(","):
        terrain, level = cell.split(":")[0], int(cell.split(":")[1])
        env = B2Z1Env(EnvConfig(terrain=terrain, level=level, episode_length_s=12.0,
                                domain_randomization=not args.no_randomization))  # fmt: skip
        policy = LocoExpert(env.course, params=params)
        logs, stats, friction = [], [], []
        for i in range(args.episodes):
            log, st = episode(env, policy, args.seed + 1000 * level + i)
            logs.append(log)
            stats.append(st)
            friction.append(env.physics_params["friction"])
        m = cell_metrics(logs)
        fell = [i for i, lg in enumerate(logs) if lg.fell]
        after = sum(any(0 <= stats[i]["end_s"] - s <= AFTER_SWITCH_S for s in stats[i]["switches"]) for i in fell)
        landings = sum(s["landings"] for s in stats)
        edge = sum(s["edge"] for s in stats)
        fr_fell = f"{np.mean([friction[i] for i in fell]):.2f}" if fell else "-"
        out.append(
            f"{terrain} L{level}: success {m['success']:.2f} E_v {m['E_v']:.3f} |v_lat| "
            f"{np.mean([lateral_speed(lg) for lg in logs]):.3f} r_c {m['r_c']:.1f} % edge landings "
            f"{100 * edge / max(landings, 1):.1f} % falls after a switch {after}/{len(fell)} friction fell "
            f"{fr_fell} all {np.mean(friction):.2f} E_yaw {m['E_yaw']:.3f}"
        )
    print(json.dumps(json.loads(args.params)), *out, sep="\n  ")


if __name__ == "__main__":
    main()
