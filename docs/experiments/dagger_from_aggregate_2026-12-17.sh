#!/usr/bin/env bash
# DAgger rounds on the hard terrain for the student trained from scratch on a DAgger aggregate (docs/RESULTS.md,
# nineteenth session). FROM is that student's run directory (the eighteenth session's 15-epoch run,
# runs/agg20/privileged_e15: 15 epochs on the ten-times offline datasets of runs/c14/student10 plus
# runs/d19b/ta-wbc/dagger); it is copied to E/ta-wbc and tawbc-distill --resume adds rounds 1-3 of 96 episodes
# each on stairs up, stairs down and steps, levels 2-9, the student driving (beta 0.125, 0.0625, 0.031), 10
# epochs each at 0.3 x the learning rate. Then the last round on issue 5's cells (40 episodes per cell, seed
# 1,600,000). From the repository root; alone on the 2 cores about 30 minutes of training and collection and
# 15 of evaluation.
# Usage: FROM=runs/agg20/privileged_e15 E=runs/e15d docs/experiments/dagger_from_aggregate_2026-12-17.sh
set -euo pipefail
B=${B:-.venv/bin}
FROM=${FROM:?set FROM to a finished run trained on the aggregate}
E=${E:-runs/dagger_from_aggregate}
mkdir -p "$E"
[[ -d "$E/ta-wbc" ]] || cp -r "$FROM" "$E/ta-wbc"
args=()
while IFS= read -r d; do args+=(--dataset "$d"); done < <($B/python -c '
import json, sys
print("\n".join(json.load(open(sys.argv[1]))["datasets"]))' "$E/ta-wbc/run.json")
$B/tawbc-distill "${args[@]}" --out "$E/ta-wbc" --seed 0 --resume --epochs 15 --round-epochs 10 \
  --dagger-rounds 3 --episodes-per-round 96 --episode-seconds 20 --workers 2 --beta 0.125 --beta-decay 0.5 \
  --dagger-terrain stairs_up,stairs_down,steps --dagger-levels 2-9 --eval-episodes 1 --eval-levels 0-2 --eval-seconds 9
P=$E/ta-wbc/rounds/round_003
mkdir -p "$E/eval"
ev() { OMP_NUM_THREADS=1 $B/tawbc-eval --policy $P --terrain "$1" --levels 0-9 --episodes 40 --targets-per-episode 4 \
  --seed 1600000 --out "$E/eval/$1" > "$E/eval/$1.log" 2>&1; }
ev stairs_up & ev stairs_down; wait
ev steps & ev slope_up; wait
ev slope_down & ev flat; wait
