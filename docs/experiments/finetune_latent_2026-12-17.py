"""Fine-tune a trained student on a data aggregate, its actor on z^p or on the deployed z_hat
(docs/RESULTS.md, eighteenth session, "The actor trained on the deployed latent").

One more training pass as a DAgger round makes it (warm start, ``round_epochs`` at
``round_lr_scale`` of the learning rate, the same split and shuffle seed), without collecting:
it separates what the training latent changes from what new data would. The result is a run
directory of one round, a policy for tawbc-eval. The recorded runs were made at commit 8e30379,
before the validation split by episode name; on later code the split differs.

Usage (from the repository root; one torch thread each, so two can share the 2 cores):
  python docs/experiments/finetune_latent_2026-12-17.py --from runs/d19b/ta-wbc --actor-latent deployed \\
      --dataset runs/c14/student10/rollouts/wbc --dataset runs/c14/student10/rollouts/loco \\
      --dataset runs/d19b/ta-wbc/dagger --out runs/ft20/deployed
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

from distill.cli import export_onnx
from distill.data import DistillData
from distill.policy import ONNX_FILE, RUN_FILE, load_student
from distill.train import ACTOR_LATENTS, Run, TrainConfig, fit, log


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--from", dest="source", required=True, help="a student run directory (its policy is the start)")
    p.add_argument("--dataset", action="append", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--actor-latent", choices=ACTOR_LATENTS, required=True)
    p.add_argument("--epochs", type=int, default=TrainConfig.round_epochs)
    p.add_argument("--threads", type=int, default=1)
    args = p.parse_args()

    source = json.loads((Path(args.source) / RUN_FILE).read_text())["training"]
    known = {f.name for f in dataclasses.fields(TrainConfig)}
    cfg = TrainConfig(
        **{**{k: v for k, v in source.items() if k in known}, "actor_latent": args.actor_latent, "threads": args.threads}
    )
    student = load_student(args.source).train()
    data = DistillData.from_paths(args.dataset, student.cfg.history, student.cfg.exteroception, student.cfg.privileged)
    train_idx, val_idx = data.episode_split(cfg.val_fraction, cfg.seed)
    log(f"{len(data)} frames ({len(train_idx)} train); {args.epochs} epochs, actor on {args.actor_latent}")

    def on_epoch(row: dict) -> None:
        log(
            f"epoch {row['epoch']}: train KL {row['train_kl']:.3f}  val KL {row['val_kl']:.3f}  "
            f"{row['samples_per_s']:.0f} samples/s"
        )

    curves = fit(student, data, train_idx, val_idx, cfg, args.epochs, cfg.lr * cfg.round_lr_scale, on_epoch)
    run = Run(Path(args.out), student.cfg, cfg, args.dataset)
    run.save_round(0, student)
    run.finish_round(0, curves, {})
    export_onnx(load_student(args.out), Path(args.out) / ONNX_FILE)
    log(f"wrote {args.out}")


if __name__ == "__main__":
    main()
