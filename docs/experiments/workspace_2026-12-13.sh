#!/usr/bin/env bash
# Reach tests (V_w^s, V_w^w) of the distilled student of distill_2026-12-13.sh and the experts.
set -euo pipefail
B=.venv/bin
E=runs/exp
for p in $E/tawbc wbc loco; do
  name=$(basename $p)
  $B/tawbc-eval --policy $p --terrain flat --levels 0 --episodes 1 --targets-per-episode 1 --workspace --targets 200 \
    --seed 600000 --out $E/workspace/$name
done
