#!/usr/bin/env bash
# The distillation experiment of docs/RESULTS.md (2026-12-13), from the repository root.
set -euo pipefail
B=.venv/bin
E=runs/exp
$B/tawbc-collect --expert wbc --episodes 40 --episode-seconds 20 --seed 1 --workers 2 --out $E/rollouts/wbc
$B/tawbc-collect --expert loco --episodes 80 --episode-seconds 20 --levels 0-9 --seed 2 --workers 2 --out $E/rollouts/loco
$B/tawbc-distill --dataset $E/rollouts --out $E/tawbc --epochs 30 --dagger-rounds 2 --episodes-per-round 20 --workers 2 \
  --eval-episodes 1 --eval-levels 0-4 --eval-seconds 9
$B/tawbc-distill --dataset $E/rollouts --out $E/no_gate --labels wbc --epochs 30 --eval-episodes 1 --eval-levels 0-4 --eval-seconds 9
for p in tawbc no_gate tawbc/rounds/round_000; do
  $B/tawbc-eval --policy $E/$p --terrain mix --levels 0-9 --episodes 2 --targets-per-episode 3 --seed 500000 --out $E/eval/${p//\//_}
done
for p in loco wbc; do
  $B/tawbc-eval --policy $p --terrain mix --levels 0-9 --episodes 2 --targets-per-episode 3 --seed 500000 --out $E/eval/$p
done
