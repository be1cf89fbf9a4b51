"""How well the student's history estimate z_hat carries the friction (docs/RESULTS.md, thirty-ninth session).

For sampled frames of a dataset (all, or the episodes on the training or the validation side of the run's own split,
``--split``), the friction that z_hat implies: the friction on a grid of 0.3-1.3 whose z^p
(the privileged encoder's latent, payload and motor strength as they are) lies nearest to z_hat. A sanity check
recovers the true friction from z^p itself the same way. Prints, per bin of the true friction, the implied one
(median and 10-90 %) and the mean squared gap |z_hat - z^p|^2 that ROA's adaptation term trains down.

    .venv/bin/python docs/experiments/friction_estimate_2026-12-25.py RUN_DIR DATASET [DATASET ...] [--frames N]
        [--split all|train|val]
"""

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from distill.data import DistillData
from distill.policy import load_student

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run")
parser.add_argument("datasets", nargs="+")
parser.add_argument("--frames", type=int, default=200_000, help="frames sampled (default 200,000)")
parser.add_argument("--split", choices=("all", "train", "val"), default="all", help="which episodes of the run's split")
args = parser.parse_args()

student = load_student(args.run)
data = DistillData.from_paths(args.datasets, student.cfg.history, privileged=student.cfg.privileged)
training = json.loads((Path(args.run) / "run.json").read_text())["training"]
train_idx, val_idx = data.episode_split(training["val_fraction"], training["seed"])  # the split the run trained on
pool = {"all": torch.arange(len(data)), "train": train_idx, "val": val_idx}[args.split].numpy()
rng = np.random.default_rng(0)
idx = torch.from_numpy(np.sort(rng.choice(pool, size=min(args.frames, len(pool)), replace=False)))
grid = torch.linspace(0.3, 1.3, 101)
true_f, implied, recovered, gap = [], [], [], []
with torch.no_grad():
    for chunk in idx.split(8192):
        b = data.batch(chunk)
        z_hat, z_p = student.latents(b.history, b.privileged)
        priv = b.privileged[:, None, :].repeat(1, len(grid), 1)
        priv[:, :, 0] = grid  # every friction of the grid, the rest of the state as it is
        z_grid = student.priv(student._norm("privileged", priv))
        implied.append(grid[((z_grid - z_hat[:, None, :]) ** 2).sum(-1).argmin(1)])
        recovered.append(grid[((z_grid - z_p[:, None, :]) ** 2).sum(-1).argmin(1)])
        true_f.append(b.privileged[:, 0])
        gap.append(((z_hat - z_p) ** 2).sum(-1))
true_f, implied, recovered, gap = (torch.cat(x).numpy() for x in (true_f, implied, recovered, gap))
print(f"{len(true_f)} frames; the friction recovered from z^p itself is off by {np.abs(recovered - true_f).max():.3f} at most")
print("| true friction | frames | implied by z_hat: median (10-90 %) | mean abs error | mean of abs(z_hat - z^p)^2 |")
print("| --- | --- | --- | --- | --- |")
for lo in np.arange(0.4, 1.2, 0.1):
    sel = (true_f >= lo) & (true_f < lo + 0.1)
    if sel.any():
        q = np.percentile(implied[sel], [10, 50, 90])
        mae = np.abs(implied[sel] - true_f[sel]).mean()
        spread = f"{q[1]:.2f} ({q[0]:.2f}-{q[2]:.2f})"
        cells = (f"{lo:.1f}-{lo + 0.1:.1f}", sel.sum(), spread, f"{mae:.2f}", f"{gap[sel].mean():.3f}")
        print("| " + " | ".join(map(str, cells)) + " |")
slope = np.polyfit(true_f, implied, 1)[0]
print(f"least-squares slope of the implied friction on the true one: {slope:.2f} (1 would be a perfect estimate)")
