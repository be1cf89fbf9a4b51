"""A probe of the stand on the stairs (docs/RESULTS.md, twenty-sixth session): a trained student
run is fine-tuned for a few epochs, at its DAgger rounds' learning rate, on its own training data
plus a dataset in which the gated expert drove (`tawbc-collect --expert loco --beta 1`), so that
pi_s stands on the stairs in it. The result goes to OUT (the round's run.json and the new
model.safetensors, so that OUT is a policy for tawbc-eval and the standing scripts). Not the
recipe: a quick signal.

Usage: .venv/bin/python docs/experiments/gated_stairs_finetune_2026-12-20.py RUN_DIR ROUND EPOCHS OUT DATASET [...]
(RUN_DIR the tawbc-distill run, ROUND the round to start from; DATASETs: the run's and the new one)
"""

import json
import sys
from pathlib import Path

import torch

from distill.data import DistillData
from distill.policy import MODEL_FILE, RUN_FILE, load_student, save_student
from distill.train import TrainConfig, fit

run, start, epochs, out = Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
torch.set_num_threads(2)
cfg = json.loads((run / RUN_FILE).read_text())
train_cfg = TrainConfig(**{k: v for k, v in cfg["training"].items() if k in TrainConfig.__dataclass_fields__})
source = run / "rounds" / f"round_{start:03d}"
student = load_student(source).train()
data = DistillData.from_paths(sys.argv[5:], student.cfg.history, student.cfg.exteroception, student.cfg.privileged)
train_idx, val_idx = data.episode_split(train_cfg.val_fraction, train_cfg.seed)
print(f"{len(data)} frames ({len(train_idx)} train)")


def report(row: dict) -> None:
    print(f"epoch: train KL {row['train_kl']:.3f}, val KL {row.get('val_kl', float('nan')):.3f}", flush=True)


fit(student, data, train_idx, val_idx, train_cfg, epochs, train_cfg.lr * train_cfg.round_lr_scale, report)
out.mkdir(parents=True, exist_ok=True)
(out / RUN_FILE).write_text((source / RUN_FILE).read_text())
save_student(student.eval(), out / MODEL_FILE)
print(f"wrote {out}")
