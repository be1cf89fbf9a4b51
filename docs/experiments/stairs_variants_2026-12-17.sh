#!/usr/bin/env bash
# Trot settings on the stairs after the change to stiff friction (docs/RESULTS.md, fifteenth session):
# with the slips mostly gone, r_c on the level-5 stairs is landings on step edges and risers, and stairs up
# stops at level 5 on E_v. Each variant (TrotParams overrides as JSON, one per line of VARIANTS) runs
# trot_failures_2026-12-14.py on stairs up and down, levels 5 and 6, EPISODES per cell, on each seed of
# SEEDS (tuning seeds), two variants at a time on the 2 cores. From the repository root; E is the output
# folder, one log per variant and seed.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/stairs_variants}
SEEDS=${SEEDS:-940000 941000}
EPISODES=${EPISODES:-20}
CELLS=${CELLS:-stairs_up:5,stairs_up:6,stairs_down:5,stairs_down:6}
VARIANTS=${VARIANTS:-'{}
{"edge_margin": 0.05}
{"edge_margin": 0.09}
{"edge_margin": 0.11}
{"swing_clearance": 0.11}
{"raibert_gain": 0.3}'}
mkdir -p "$E"
run() {
  local tag
  tag=$(echo "$1" | tr -dc 'a-z0-9._-' | cut -c1-60)  # keep the sign: 1 and -1 are two logs
  OMP_NUM_THREADS=1 $B/python docs/experiments/trot_failures_2026-12-14.py "$1" --cells "$CELLS" \
    --episodes "$EPISODES" --seed "$2" > "$E/${tag:-defaults}_$2.log" 2>&1
}
jobs=0
while IFS= read -r v; do
  [[ -z "$v" ]] && continue
  for seed in $SEEDS; do
    run "$v" "$seed" &
    jobs=$((jobs + 1))
    if ((jobs % 2 == 0)); then wait; fi
  done
done <<< "$VARIANTS"
wait
