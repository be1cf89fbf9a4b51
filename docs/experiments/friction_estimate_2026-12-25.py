"""How well a history estimate carries the friction (docs/RESULTS.md, thirty-ninth session).

The friction an estimate z implies is the one on a 0.3-1.3 grid whose z^p (the student's privileged encoder, payload and
motor strength as they are) lies nearest to z; the same search on z^p itself recovers the true friction (a sanity
check, printed). Frames are drawn from the episodes of the run's own training split (``--split``), read from its run.json.

    # the student's own z_hat: per bin of the true friction, the implied one (median and 10-90 %), its mean absolute
    # error and the mean squared gap |z_hat - z^p|^2 that ROA's adaptation term trains down
    .venv/bin/python docs/experiments/friction_estimate_2026-12-25.py estimate RUN_DIR DATASET [...] [--split all|train|val]
    # would a longer history do better? Fresh adaptation encoders of the student's shape trained to match its frozen z^p
    # from H frames on the training episodes, scored on the validation episodes
    .venv/bin/python docs/experiments/friction_estimate_2026-12-25.py probe RUN_DIR DATASET [...] [--histories 10 25 50]
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch

from distill.data import DistillData
from distill.networks import mlp
from distill.policy import load_student
from tawbc_data.sim.observation import PROPRIO_DIM

GRID = torch.linspace(0.3, 1.3, 101)
BINS = np.arange(0.4, 1.2, 0.1)


def z_p(student, privileged: torch.Tensor) -> torch.Tensor:
    with torch.no_grad():
        return student.priv(student._norm("privileged", privileged))


def implied_friction(student, z: torch.Tensor, privileged: torch.Tensor) -> torch.Tensor:
    """Per row, the grid friction whose z^p (the rest of the privileged state as it is) lies nearest to ``z``."""
    priv = privileged[:, None, :].repeat(1, len(GRID), 1)
    priv[:, :, 0] = GRID
    return GRID[((z_p(student, priv) - z[:, None, :]) ** 2).sum(-1).argmin(1)]


def run_split(run: str, data: DistillData) -> tuple[torch.Tensor, torch.Tensor]:
    training = json.loads((Path(run) / "run.json").read_text())["training"]
    return data.episode_split(training["val_fraction"], training["seed"])  # the split the run trained on


def sample(pool: torch.Tensor, n: int, seed: int = 0) -> torch.Tensor:
    rng = np.random.default_rng(seed)
    return torch.from_numpy(np.sort(rng.choice(pool.numpy(), size=min(n, len(pool)), replace=False)))


def score(student, data: DistillData, idx: torch.Tensor, encode) -> tuple[np.ndarray, ...]:
    """(true friction, implied by encode(batch), recovered from z^p, |z - z^p|^2) over the frames ``idx``."""
    true_f, implied, recovered, gap = [], [], [], []
    with torch.no_grad():
        for chunk in idx.split(8192):
            b = data.batch(chunk)
            z, target = encode(b), z_p(student, b.privileged)
            true_f.append(b.privileged[:, 0])
            implied.append(implied_friction(student, z, b.privileged))
            recovered.append(implied_friction(student, target, b.privileged))
            gap.append(((z - target) ** 2).sum(-1))
    return tuple(torch.cat(x).numpy() for x in (true_f, implied, recovered, gap))


def estimate(args, student) -> None:
    data = DistillData.from_paths(args.datasets, student.cfg.history, privileged=student.cfg.privileged)
    train_idx, val_idx = run_split(args.run, data)
    pool = {"all": torch.arange(len(data)), "train": train_idx, "val": val_idx}[args.split]
    true_f, implied, recovered, gap = score(
        student, data, sample(pool, args.frames), lambda b: student.latents(b.history, None)[0]
    )
    print(
        f"{len(true_f)} frames; the friction recovered from z^p itself is off by {np.abs(recovered - true_f).max():.3f} at most"
    )
    print("| true friction | frames | implied by z_hat: median (10-90 %) | mean abs error | mean of abs(z_hat - z^p)^2 |")
    print("| --- | --- | --- | --- | --- |")
    for lo in BINS:
        sel = (true_f >= lo) & (true_f < lo + 0.1)
        if sel.any():
            q = np.percentile(implied[sel], [10, 50, 90])
            mae = np.abs(implied[sel] - true_f[sel]).mean()
            spread = f"{q[1]:.2f} ({q[0]:.2f}-{q[2]:.2f})"
            cells = (f"{lo:.1f}-{lo + 0.1:.1f}", sel.sum(), spread, f"{mae:.2f}", f"{gap[sel].mean():.3f}")
            print("| " + " | ".join(map(str, cells)) + " |")
    slope = np.polyfit(true_f, implied, 1)[0]
    print(f"least-squares slope of the implied friction on the true one: {slope:.2f} (1 would be a perfect estimate)")


def probe(args, student) -> None:
    torch.set_num_threads(2)
    for h in args.histories:
        data = DistillData.from_paths(args.datasets, h, privileged=student.cfg.privileged)
        train_idx, val_idx = run_split(args.run, data)
        mean, std = data.proprio[train_idx].mean(0), data.proprio[train_idx].std(0).clamp_min(1e-6)
        enc = mlp([h * PROPRIO_DIM, *student.cfg.adapt_hidden, student.cfg.latent_dim])

        def encode(b, enc=enc, mean=mean, std=std):
            return enc(((b.history - mean) / std).flatten(1))

        opt = torch.optim.Adam(enc.parameters(), lr=1e-3)
        gen, t0 = torch.Generator().manual_seed(0), time.perf_counter()
        for _ in range(args.epochs):
            for chunk in train_idx[torch.randperm(len(train_idx), generator=gen)][: args.frames].split(1024):
                b = data.batch(chunk)
                loss = ((encode(b) - z_p(student, b.privileged)) ** 2).sum(-1).mean()
                opt.zero_grad(set_to_none=True)
                loss.backward()
                opt.step()
            for group in opt.param_groups:
                group["lr"] *= args.lr_decay
        true_f, implied, _, gap = score(student, data, sample(val_idx, 100_000), encode)
        low = (true_f >= 0.4) & (true_f < 0.5)
        q = np.percentile(implied[low], [10, 50, 90])
        print(
            f"H = {h}: {time.perf_counter() - t0:.0f} s; validation gap {gap.mean():.3f}; "
            f"slope {np.polyfit(true_f, implied, 1)[0]:.2f}; implied at a true 0.4-0.5: {q[1]:.2f} ({q[0]:.2f}-{q[2]:.2f}); "
            f"mean abs error {np.abs(implied - true_f).mean():.3f}",
            flush=True,
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    for name in ("estimate", "probe"):
        p = sub.add_parser(name)
        p.add_argument("run")
        p.add_argument("datasets", nargs="+")
    e, pr = sub.choices["estimate"], sub.choices["probe"]
    e.add_argument("--frames", type=int, default=200_000, help="frames sampled (default 200,000)")
    e.add_argument("--split", choices=("all", "train", "val"), default="all", help="which episodes of the run's split")
    pr.add_argument("--histories", type=int, nargs="+", default=[10, 25, 50])
    pr.add_argument("--epochs", type=int, default=20)
    pr.add_argument("--lr-decay", type=float, default=0.85, help="learning rate factor per epoch (from 1e-3)")
    pr.add_argument("--frames", type=int, default=300_000, help="training frames sampled per epoch (default 300,000)")
    args = parser.parse_args()
    student = load_student(args.run)
    (estimate if args.cmd == "estimate" else probe)(args, student)


if __name__ == "__main__":
    main()
