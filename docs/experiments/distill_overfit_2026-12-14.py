"""Where the student's validation-KL gap comes from (docs/RESULTS.md, "The privileged latent
lets the student memorise episodes"): offline distillation of one dataset folder under
variants, the same episode split (20 % validation), reporting the last and best
validation KL (deployment mode, z_hat) per gate value.

Variants: ``base`` (TrainConfig's defaults), ``no_zp`` (the privileged encoder outputs
zeros: the actor gets no per-episode physics latent), ``roaX`` (ROA regularisation lambda
X), ``wdX`` (AdamW with weight decay X).

Usage: .venv/bin/python docs/experiments/distill_overfit_2026-12-14.py DATASETS EPOCHS VARIANTS
       e.g. runs/demo8b/rollouts/wbc,runs/demo8b/rollouts/loco 30 base,no_zp,roa1.0,wd0.01
"""

import dataclasses
import sys
import time

import torch

import distill.train as train
from distill.data import DistillData
from distill.networks import Student, StudentConfig


class Zero(torch.nn.Module):
    def __init__(self, dim: int):
        super().__init__()
        self.dim = dim

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.zeros(x.shape[0], self.dim)


paths, epochs, variants = sys.argv[1].split(","), int(sys.argv[2]), sys.argv[3].split(",")
student_cfg = StudentConfig()
data = DistillData.from_paths(paths, student_cfg.history, student_cfg.exteroception)
base_cfg = train.TrainConfig(epochs=epochs, val_fraction=0.2)
train_idx, val_idx = data.episode_split(base_cfg.val_fraction, base_cfg.seed)
print(f"{len(train_idx)} training, {len(val_idx)} validation frames", flush=True)
adam = torch.optim.Adam
for variant in variants:
    torch.manual_seed(0)
    student = Student(student_cfg)
    student.set_normalization(data.normalization(train_idx))
    cfg = base_cfg
    if variant == "no_zp":
        student.priv = Zero(student_cfg.latent_dim)
    elif variant.startswith("roa"):
        cfg = dataclasses.replace(base_cfg, roa_reg=float(variant[3:]))
    elif variant.startswith("wd"):
        decay = float(variant[2:])
        torch.optim.Adam = lambda params, lr, decay=decay: torch.optim.AdamW(params, lr=lr, weight_decay=decay)
    elif variant != "base":
        raise SystemExit(f"unknown variant {variant!r}")
    t0 = time.perf_counter()
    rows = train.fit(student, data, train_idx, val_idx, cfg, epochs, cfg.lr)
    torch.optim.Adam = adam
    best, last = min(rows, key=lambda r: r["val_kl"]), rows[-1]
    print(
        f"{variant}: last train KL {last['train_kl']:.3f}, validation {last['val_kl']:.3f} "
        f"(I=0 {last['val_kl_gate0']:.3f}, I=1 {last['val_kl_gate1']:.3f}); best validation {best['val_kl']:.3f} "
        f"at epoch {best['epoch']}; {time.perf_counter() - t0:.0f} s",
        flush=True,
    )
