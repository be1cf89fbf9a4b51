#!/usr/bin/env bash
# Three more DAgger rounds of 96 episodes on the hard terrain for the ten-times student (docs/RESULTS.md,
# seventeenth session, "More DAgger on the hard terrain"). FROM is a finished ten-times run
# (docs/experiments/student_scale_2026-12-14.sh with WBC=240 LOCO=480, e.g. runs/c14/student10): its
# student run directory is copied to E/ta-wbc, and tawbc-distill --resume, with the run's own training
# settings, adds rounds 4-6 (its rounds 0-3 are kept): 96 episodes each on stairs up, stairs down and
# steps, levels 2-9, the earlier student driving (beta 0.5 x 0.5^(r-1)). Then the final round on
# issue 5's cells (40 episodes per cell, seed 1,600,000; the experts40 script's protocol), pi_s's
# quasi-level protocol and the standing workspace. From the repository root; alone on the 2 cores about
# 25 minutes of training and collection (with sim processes beside it, training ran at 0.9-1.6k samples/s against 29k alone)
# and 25 of evaluation.
# DISTILL_ARGS adds tawbc-distill options; they must be the ones FROM's run was started with (a resume checks).
# HARD_ARGS adds options for these rounds only (DAgger settings, e.g. --dagger-standing-share 0.4).
# EVAL=0 stops after training.
# Usage: FROM=runs/c14/student10 E=runs/d19 docs/experiments/dagger_hard_more_2026-12-17.sh
set -euo pipefail
B=${B:-.venv/bin}
FROM=${FROM:?set FROM to a finished ten-times run}
E=${E:-runs/dagger_hard_more}
DISTILL_ARGS=${DISTILL_ARGS:-}
HARD_ARGS=${HARD_ARGS:-}
mkdir -p "$E"
[[ -d "$E/ta-wbc" ]] || cp -r "$FROM/students/ta-wbc" "$E/ta-wbc"
$B/tawbc-distill --dataset "$FROM/rollouts/wbc" --dataset "$FROM/rollouts/loco" --out "$E/ta-wbc" --seed 0 --resume \
  --epochs 30 --round-epochs 10 --dagger-rounds 6 --episodes-per-round 96 --episode-seconds 20 --workers 2 \
  --dagger-terrain stairs_up,stairs_down,steps --dagger-levels 2-9 \
  --eval-episodes 1 --eval-levels 0-2 --eval-seconds 9 $DISTILL_ARGS $HARD_ARGS
[[ ${EVAL:-1} == 0 ]] && exit 0
P=$E/ta-wbc/rounds/round_006
mkdir -p "$E/eval"
ev() { OMP_NUM_THREADS=1 $B/tawbc-eval --policy $P --terrain "$1" --levels 0-9 --episodes 40 --targets-per-episode 4 \
  --seed 1600000 --out "$E/eval/$1" > "$E/eval/$1.log" 2>&1; }
ev stairs_up & ev stairs_down; wait
ev slope_up & ev slope_down; wait
ev steps & ev flat; wait
q() { OMP_NUM_THREADS=1 $B/tawbc-eval --policy $P --terrain flat --levels "$1" --episodes 40 --seed 1600000 \
  --out "$E/eval/flat10_$1" > "$E/eval/flat10_$1.log" 2>&1; }
q 0-4 & q 5-9; wait
OMP_NUM_THREADS=1 $B/tawbc-eval --policy $P --terrain flat --levels 0 --episodes 0 --workspace --targets 1000 \
  --workspace-terrain flat --workspace-level 0 --seed 1600000 --out "$E/eval/ws1000" > "$E/eval/ws1000.log" 2>&1
