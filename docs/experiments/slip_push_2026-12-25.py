"""Can the student learn a push that reads slips instead of the friction? (docs/RESULTS.md, fortieth session)

pi_l caps its stance push at a share of the foot friction, which the student's history does not carry
(``friction_estimate_2026-12-25.py``). ``TrotParams.slip_speed`` > 0 makes the trot read a friction learnt from
observed slips instead. This script collects pi_l rollouts with given trot settings on the slopes and stairs, and
fits the same small regressor, from the proprioception the student sees (the current frame and the H = 10 before
it), to two targets: the true friction and the friction the trot's push read. Scored on held-out episodes: the
least-squares slope of prediction on target (1: learnt, 0: not at all) and R^2.

    .venv/bin/python docs/experiments/slip_push_2026-12-25.py --trot '{"slip_speed": 0.1}' --episodes 160 --seed 965000
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import torch

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import B2Z1Env, EnvConfig

CELLS = [("slope_up", lv) for lv in (6, 7, 8, 9)] + [("stairs_up", lv) for lv in (4, 5, 6)] + [("slope_down", 8)]
HISTORY = 10


def collect(params: TrotParams, episodes: int, seed: int):
    """Per episode: (T, H + 1, 70) windows of proprioception, the true friction, the friction the push read."""
    out = []
    envs = {cell: B2Z1Env(EnvConfig(terrain=cell[0], level=cell[1], episode_length_s=12.0)) for cell in CELLS}
    for i in range(episodes):
        env = envs[CELLS[i % len(CELLS)]]
        policy = LocoExpert(env.course, params=params)
        obs, info = env.reset(seed=seed + i)
        policy.reset(1)
        frames, read = [], []
        for _ in range(env.max_steps):
            mean, _ = policy.act(batch_obs([obs]), [info])
            frames.append(obs["proprio"].astype(np.float32))
            slip_mu = policy._trots[0]._slip_mu[0]
            read.append(slip_mu if params.slip_speed > 0 else float(np.ravel(info["friction"])[0]))
            obs, _, terminated, truncated, info = env.step(mean[0])
            if terminated or truncated:
                break
        p = np.array(frames)
        padded = np.concatenate([np.repeat(p[:1], HISTORY, axis=0), p])  # as the student starts its history
        windows = np.stack([padded[t : t + HISTORY + 1] for t in range(len(p))])
        true = np.full(len(p), float(np.ravel(env.physics_params["friction"])[0]), np.float32)
        out.append((windows, true, np.array(read, np.float32)))
        print(f"episode {i + 1}/{episodes}: {CELLS[i % len(CELLS)]} {len(p)} frames, friction {true[0]:.2f}, "
              f"read {np.min(read):.2f}-{np.max(read):.2f}", flush=True)  # fmt: skip
    return out


def fit(x_tr, y_tr, x_va, y_va, epochs: int = 15) -> tuple[float, float]:
    torch.manual_seed(0)
    mu, sd = x_tr.mean(0), x_tr.std(0) + 1e-6
    xt, xv = (torch.from_numpy((x - mu) / sd) for x in (x_tr, x_va))
    yt = torch.from_numpy(y_tr)[:, None]
    net = torch.nn.Sequential(torch.nn.Linear(xt.shape[1], 256), torch.nn.ELU(), torch.nn.Linear(256, 128),
                              torch.nn.ELU(), torch.nn.Linear(128, 1))  # fmt: skip
    opt = torch.optim.Adam(net.parameters(), 1e-3)
    for _ in range(epochs):
        for idx in torch.randperm(len(xt)).split(512):
            loss = torch.nn.functional.mse_loss(net(xt[idx]), yt[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        pred = net(xv)[:, 0].numpy()
    slope = float(np.polyfit(y_va, pred, 1)[0])
    r2 = 1 - float(np.mean((pred - y_va) ** 2) / np.var(y_va))
    return slope, r2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trot", default="{}", help="TrotParams overrides as JSON")
    ap.add_argument("--episodes", type=int, default=160)
    ap.add_argument("--seed", type=int, default=965000)
    args = ap.parse_args()
    torch.set_num_threads(2)
    data = collect(TrotParams(**json.loads(args.trot)), args.episodes, args.seed)
    val = set(range(0, len(data), 5))  # every fifth episode held out
    parts = {}
    for name, sel in (("train", [d for i, d in enumerate(data) if i not in val]), ("val", [data[i] for i in sorted(val)])):
        parts[name] = [np.concatenate(a) for a in zip(*sel, strict=True)]
        parts[name][0] = parts[name][0].reshape(len(parts[name][0]), -1)
    (x_tr, true_tr, read_tr), (x_va, true_va, read_va) = parts["train"], parts["val"]
    print(f"frames: {len(x_tr)} training, {len(x_va)} validation; read friction below the true one on "
          f"{np.mean(read_va < true_va - 0.05):.1%} of validation frames, below 1.0 on {np.mean(read_va < 1.0):.1%}")  # fmt: skip
    for name, y_tr, y_va in (("true friction", true_tr, true_va), ("friction the push read", read_tr, read_va)):
        slope, r2 = fit(x_tr, y_tr, x_va, y_va)
        print(f"{name}: validation slope {slope:.2f}, R^2 {r2:.2f}, target std {y_va.std():.3f}")


if __name__ == "__main__":
    main()
