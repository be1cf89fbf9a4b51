"""What pi_l's E_v and r_c on the stairs are made of (docs/RESULTS.md, "The trot on the stairs:
where E_v and r_c come from", ninth session), for one trot setting and a list of cells.

    .venv/bin/python docs/experiments/stairs_tracking_2026-12-14.py '{}' \
        --cells flat:0,stairs_up:5,stairs_down:5 --episodes 10 --seed 976500

The first argument overrides fields of `TrotParams` (JSON, '{}' for the defaults). 12 s
episodes with the training command and goal distributions, as tawbc-eval's. Per cell:
- E_v of settled walking frames (a walking command held for more than 1 s), split into the
  cycle mean (the velocity error averaged over one gait period: tracking) and the rest
  (the swing of the velocity within a cycle), and by command sign; on flat ground, how much
  of the cycle-mean lateral error the turn (yaw-rate command x v_x) explains;
- r_c's unexpected contact phases (metrics.contact_phases' rule) sorted into impacts and
  slips, slips into landing slips (from the first frame the rule checks) and later ones,
  and by distance of the contact to a height step;
- touchdowns: the share that come two or more control steps after the clock's stance
  began, and how many of the very late ones (4 or more steps) are a foot touching again
  after losing contact within the same stance.
Tuning seeds: 900000-979999 (never used by an evaluation recorded in docs/RESULTS.md).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams
from tawbc_data.metrics import HORIZONTAL_IMPACT_RATIO, SLIP_FRAMES, SLIP_SPEED, TOUCH_FORCE, _runs
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS, GAIT_PERIOD
from tawbc_data.sim.mjcf import CONTROL_DT

CYCLE = round(GAIT_PERIOD / CONTROL_DT)
SETTLED = round(1.0 / CONTROL_DT)
EDGE_NEAR = 0.045  # m


def episode(env: B2Z1Env, policy: LocoExpert, seed: int) -> dict:
    obs, info = env.reset(seed=seed)
    policy.reset(1)
    rec: dict[str, list] = {k: [] for k in ("lon", "lat", "vx", "wz", "walk", "yaw", "force", "vel", "pos", "phase", "on")}
    last, since, prev_feet = None, 0, info["foot_pos"].copy()
    for _ in range(env.max_steps):
        mean, _ = policy.act(batch_obs([obs]), [info])
        obs, _, term, trunc, info = env.step(mean[0])
        cmd = env.base_command
        since = since + 1 if (cmd.v_x, cmd.yaw_rate) == last else 0
        last = (cmd.v_x, cmd.yaw_rate)
        v, c, s = info["base_lin_vel"], np.cos(env.yaw), np.sin(env.yaw)
        rec["lon"].append(c * v[0] + s * v[1] - cmd.v_x)
        rec["lat"].append(-s * v[0] + c * v[1])
        rec["vx"].append(cmd.v_x)
        rec["yaw"].append(env.yaw)
        rec["wz"].append(cmd.yaw_rate)
        rec["walk"].append(not cmd.standing and since > SETTLED)
        rec["force"].append(info["contact_forces"])
        rec["vel"].append((info["foot_pos"] - prev_feet) / CONTROL_DT)
        rec["pos"].append(info["foot_pos"].copy())
        rec["phase"].append(env.clock.phase)
        rec["on"].append(env.clock.on)
        prev_feet = info["foot_pos"].copy()
        if term or trunc:
            break
    out = {k: np.asarray(v) for k, v in rec.items()}
    kernel = np.ones(CYCLE) / CYCLE
    out["lon_m"] = np.convolve(out["lon"], kernel, "same")
    out["lat_m"] = np.convolve(out["lat"], kernel, "same")
    out["fell"] = bool(term)
    return out


def near_edge(env: B2Z1Env, p: np.ndarray) -> bool:
    """A height step of more than 2 cm within EDGE_NEAR of the point."""
    ang = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    for d in np.linspace(0.01, EDGE_NEAR, 4):
        h = env.course.height(np.r_[p[0], p[0] + d * np.cos(ang)], np.r_[p[1], p[1] + d * np.sin(ang)])
        if np.abs(h[1:] - h[0]).max() > 0.02:
            return True
    return False


def contacts(env: B2Z1Env, ep: dict, tally: dict) -> None:
    force, vel, phase, on = ep["force"], ep["vel"], ep["phase"], ep["on"]
    touching = np.linalg.norm(force, axis=-1) > TOUCH_FORCE
    impact = touching & (np.hypot(force[..., 0], force[..., 1]) > HORIZONTAL_IMPACT_RATIO * np.abs(force[..., 2]))
    sliding = touching & (np.hypot(vel[..., 0], vel[..., 1]) > SLIP_SPEED)
    for k in range(4):
        foot_phase = (phase + FOOT_PHASE_OFFSETS[k]) % 1.0
        in_swing = on & (foot_phase >= DUTY_FACTOR)
        for start, end in _runs(touching[:, k]):
            tally["phases"] += 1
            slips = [(a + start + 1) for a, b in _runs(sliding[start + 1 : end, k]) if b - a >= SLIP_FRAMES]
            if impact[start:end, k].any():
                tally["impact"] += 1
                # when in the foot's cycle the contact began: a landing, a later touch, or in the swing
                tally["impact begun " + ("in the swing" if in_swing[start] else "at phase < 0.2" if foot_phase[start] < 0.2
                                         else "later in the stance")] += 1  # fmt: skip
            elif slips:
                tally["landing slip" if slips[0] == start + 1 else "later slip"] += 1
            else:
                continue
            tally["near an edge"] += near_edge(env, ep["pos"][start, k])
        for start, _ in _runs(touching[:, k]):  # touchdowns in the clock's stance: steps since it began
            if start == 0 or not on[start] or in_swing[start]:
                continue
            back = start
            while back > 0 and not in_swing[back - 1]:
                back -= 1
            if back == 0:
                continue
            late = start - back
            tally["touchdowns"] += 1
            tally["2+ steps late"] += late >= 2
            if late >= 4:
                tally["4+ steps late"] += 1
                tally["of them a second touch"] += bool(touching[back:start, k].any())


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("params", help="TrotParams overrides as JSON")
    ap.add_argument("--cells", default="flat:0,stairs_up:5,stairs_down:5")
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--seed", type=int, default=976500)
    args = ap.parse_args()
    params = TrotParams(**json.loads(args.params))
    print(json.dumps(json.loads(args.params)))
    for cell in args.cells.split(","):
        terrain, level = cell.split(":")[0], int(cell.split(":")[1])
        env = B2Z1Env(EnvConfig(terrain=terrain, level=level, episode_length_s=12.0))
        policy = LocoExpert(env.course, params=params)
        tally: dict[str, int] = dict.fromkeys(
            ("phases", "impact", "landing slip", "later slip", "near an edge", "touchdowns", "2+ steps late",
             "4+ steps late", "of them a second touch", "impact begun at phase < 0.2", "impact begun later in the stance",
             "impact begun in the swing"), 0)  # fmt: skip
        eps, falls = [], 0
        for i in range(args.episodes):
            ep = episode(env, policy, args.seed + i)
            falls += ep["fell"]
            contacts(env, ep, tally)
            eps.append(ep)
        a = {k: np.concatenate([e[k] for e in eps]) for k in ("lon", "lat", "lon_m", "lat_m", "vx", "wz", "walk", "yaw")}
        w = a["walk"]
        if w.sum() < CYCLE:
            raise SystemExit(f"{cell}: no settled walking in {args.episodes} episodes; run more")
        err, err_m = np.hypot(a["lon"], a["lat"]), np.hypot(a["lon_m"], a["lat_m"])
        err_in = np.hypot(a["lon"] - a["lon_m"], a["lat"] - a["lat_m"])
        print(f"  {cell}: falls {falls}/{args.episodes}; settled walking E_v {err[w].mean():.3f} = cycle mean "
              f"{err_m[w].mean():.3f} (|lon| {np.abs(a['lon_m'][w]).mean():.3f}, |lat| {np.abs(a['lat_m'][w]).mean():.3f})"
              f" + in-cycle {err_in[w].mean():.3f}")  # fmt: skip
        for name, m in (("forward", w & (a["vx"] > 0.3)), ("backward", w & (a["vx"] < -0.3))):
            if m.any():
                print(f"    {name} (|v_x| > 0.3): E_v {err[m].mean():.3f}, mean longitudinal error {a['lon'][m].mean():+.3f}")
        turn = a["wz"][w] * a["vx"][w]
        coef = np.polyfit(turn, a["lat_m"][w], 1)
        r2 = 1 - np.var(a["lat_m"][w] - np.polyval(coef, turn)) / np.var(a["lat_m"][w])
        print(f"    cycle-mean lateral error = {coef[0]:+.3f} s x (w_cmd v_x) {coef[1]:+.3f}: R^2 {r2:.2f}")
        if terrain.startswith("stairs"):  # the drift against the heading's angle to the flight (uphill +x on up tiles)
            up = -np.sin(a["yaw"][w]) * (1 if terrain.endswith("up") else -1)  # lateral share of the uphill direction
            coef = np.polyfit(up, a["lat_m"][w], 1)
            r2 = 1 - np.var(a["lat_m"][w] - np.polyval(coef, up)) / np.var(a["lat_m"][w])
            print(f"    cycle-mean lateral error = {coef[0]:+.3f} x (lateral share of uphill) {coef[1]:+.3f}: R^2 {r2:.2f}")
            for lo, hi in ((0.0, 0.3), (0.3, 0.7), (0.7, 1.01)):
                m = (np.abs(up) >= lo) & (np.abs(up) < hi)
                print(f"    |lateral share of uphill| {lo}-{hi}: mean |lateral| {np.abs(a['lat_m'][w][m]).mean():.3f}, "
                      f"E_v {err[w][m].mean():.3f}")  # fmt: skip
        unexpected = tally["impact"] + tally["landing slip"] + tally["later slip"]
        print(f"    r_c {100 * unexpected / max(tally['phases'], 1):.1f} % of {tally['phases']} phases: impacts "
              f"{tally['impact']}, landing slips {tally['landing slip']}, later slips {tally['later slip']}; "
              f"{tally['near an edge']} within {100 * EDGE_NEAR:.1f} cm of a step; impacts begun at phase < 0.2 "
              f"{tally['impact begun at phase < 0.2']}, later in the stance {tally['impact begun later in the stance']}, "
              f"in the swing {tally['impact begun in the swing']}")  # fmt: skip
        print(f"    touchdowns {tally['touchdowns']}: 2+ steps late {tally['2+ steps late']}, 4+ steps late "
              f"{tally['4+ steps late']} (of them a second touch {tally['of them a second touch']})")  # fmt: skip


if __name__ == "__main__":
    main()
