"""Would a longer history estimate the friction better? (docs/RESULTS.md, thirty-ninth session)

Fresh adaptation encoders of the student's shape (H x 70 -> 256 -> 128 -> 20) are trained to match a trained student's
z^p (frozen) from histories of H frames, on a dataset's training episodes; on its validation episodes each is scored as
``friction_estimate_2026-12-25.py`` scores the student's own: the friction implied by its estimate, per bin of the true
one, and the least-squares slope of implied on true (1: a perfect estimate).

    .venv/bin/python docs/experiments/history_probe_2026-12-25.py RUN_DIR DATASET [...] [--histories 10 25 50] [--epochs 20]
"""

import argparse
import time

import numpy as np
import torch

from distill.data import DistillData
from distill.networks import mlp
from distill.policy import load_student
from tawbc_data.sim.observation import PROPRIO_DIM

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run")
parser.add_argument("datasets", nargs="+")
parser.add_argument("--histories", type=int, nargs="+", default=[10, 25, 50])
parser.add_argument("--epochs", type=int, default=20)
parser.add_argument("--lr-decay", type=float, default=0.85, help="learning rate factor per epoch (from 1e-3)")
parser.add_argument("--frames", type=int, default=300_000, help="training frames sampled per epoch (default 300,000)")
args = parser.parse_args()
torch.set_num_threads(2)
student = load_student(args.run)
grid = torch.linspace(0.3, 1.3, 101)


def implied_friction(z: torch.Tensor, privileged: torch.Tensor) -> torch.Tensor:
    priv = privileged[:, None, :].repeat(1, len(grid), 1)
    priv[:, :, 0] = grid
    with torch.no_grad():
        z_grid = student.priv(student._norm("privileged", priv))
    return grid[((z_grid - z[:, None, :]) ** 2).sum(-1).argmin(1)]


for h in args.histories:
    data = DistillData.from_paths(args.datasets, h, privileged=student.cfg.privileged)
    train_idx, val_idx = data.episode_split(0.1, seed=0)
    mean, std = data.proprio[train_idx].mean(0), data.proprio[train_idx].std(0).clamp_min(1e-6)
    enc = mlp([h * PROPRIO_DIM, *student.cfg.adapt_hidden, student.cfg.latent_dim])
    opt = torch.optim.Adam(enc.parameters(), lr=1e-3)
    gen, t0 = torch.Generator().manual_seed(0), time.perf_counter()
    for _ in range(args.epochs):
        perm = train_idx[torch.randperm(len(train_idx), generator=gen)][: args.frames]
        for chunk in perm.split(1024):
            b = data.batch(chunk)
            with torch.no_grad():
                target = student.priv(student._norm("privileged", b.privileged))
            loss = ((enc(((b.history - mean) / std).flatten(1)) - target) ** 2).sum(-1).mean()
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
        for group in opt.param_groups:
            group["lr"] *= args.lr_decay
    true_f, implied, gap = [], [], []
    with torch.no_grad():
        for chunk in val_idx[torch.randperm(len(val_idx), generator=gen)][:100_000].split(8192):
            b = data.batch(chunk)
            z = enc(((b.history - mean) / std).flatten(1))
            target = student.priv(student._norm("privileged", b.privileged))
            implied.append(implied_friction(z, b.privileged))
            true_f.append(b.privileged[:, 0])
            gap.append(((z - target) ** 2).sum(-1))
    true_f, implied, gap = (torch.cat(x).numpy() for x in (true_f, implied, gap))
    slope = np.polyfit(true_f, implied, 1)[0]
    low = (true_f < 0.5) & (true_f >= 0.4)
    q = np.percentile(implied[low], [10, 50, 90])
    print(
        f"H = {h}: {time.perf_counter() - t0:.0f} s; validation gap {gap.mean():.3f}; slope {slope:.2f}; "
        f"implied at a true 0.4-0.5: {q[1]:.2f} ({q[0]:.2f}-{q[2]:.2f}); mean abs error {np.abs(implied - true_f).mean():.3f}",
        flush=True,
    )
