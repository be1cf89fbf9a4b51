#!/usr/bin/env bash
# One more DAgger round for the run of dagger_from_aggregate_2026-12-17.sh (docs/RESULTS.md, nineteenth session):
# its rounds 1-3 ran on the stairs and the steps, and its falls on slope up rose (16 of 400 on issue 5's cells,
# against 12 before the rounds). FROM is that run (runs/e15d); it is copied to E/ta-wbc and tawbc-distill --resume
# adds round 4 of 96 episodes on both slopes, both stairs and the steps, levels 2-9 (beta 0.016), 10 epochs.
# Then round 4 on issue 5's cells (40 episodes per cell, seed 1,600,000). About 10 minutes of training and
# collection and 20 of evaluation, alone on the 2 cores.
# Usage: FROM=runs/e15d E=runs/e15d2 docs/experiments/dagger_slopes_2026-12-18.sh
set -euo pipefail
B=${B:-.venv/bin}
FROM=${FROM:?set FROM to the run of dagger_from_aggregate_2026-12-17.sh}
E=${E:-runs/dagger_slopes}
mkdir -p "$E"
[[ -d "$E/ta-wbc" ]] || cp -r "$FROM/ta-wbc" "$E/ta-wbc"
args=()
while IFS= read -r d; do args+=(--dataset "$d"); done < <($B/python -c '
import json, sys
print("\n".join(json.load(open(sys.argv[1]))["datasets"]))' "$E/ta-wbc/run.json")
$B/tawbc-distill "${args[@]}" --out "$E/ta-wbc" --seed 0 --resume --epochs 15 --round-epochs 10 \
  --dagger-rounds 4 --episodes-per-round 96 --episode-seconds 20 --workers 2 --beta 0.125 --beta-decay 0.5 \
  --dagger-terrain slope_up,slope_down,stairs_up,stairs_down,steps --dagger-levels 2-9 \
  --eval-episodes 1 --eval-levels 0-2 --eval-seconds 9
P=$E/ta-wbc/rounds/round_004
mkdir -p "$E/eval"
ev() { OMP_NUM_THREADS=1 $B/tawbc-eval --policy $P --terrain "$1" --levels 0-9 --episodes 40 --targets-per-episode 4 \
  --seed 1600000 --out "$E/eval/$1" > "$E/eval/$1.log" 2>&1; }
ev slope_up & ev stairs_down; wait
ev steps & ev stairs_up; wait
ev slope_down & ev flat; wait
