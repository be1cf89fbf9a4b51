#!/usr/bin/env bash
# Is the student's miss on the stairs up its width? (docs/RESULTS.md, thirty-first session.) Two students trained
# from scratch, offline only, on the whole aggregate of a finished reference-style run FROM (its pi_s and pi_l
# collections, its extra pi_l stairs episodes and all its DAgger rounds' frames, e.g. runs/s31r: 1.55M frames):
# one with the actor 1024-1024-512 (WIDE; 1.99M parameters against 0.49M), one with the default 512-256-128 (the
# control), 16 epochs each. Then one DAgger round of its own for each (96 episodes on stairs up, stairs down and the
# steps, levels 2-9, beta 0.0625 as in the reference's first hard round, 10 epochs on the aggregate). Stairs up,
# levels 3-7, on issue 5's seeds (40 episodes per level) after each phase.
# From the repository root; alone on the 2 cores the wide student trains at about 10k samples/s (the control
# 27-37k): about 41 + 30 minutes for the wide one, 14 + 12 for the control, 3 for each pair of evaluations.
# Usage: FROM=runs/s31r E=runs/s33 docs/experiments/wide_student_2026-12-24.sh
set -euo pipefail
B=${B:-.venv/bin}
FROM=${FROM:?set FROM to a finished run, e.g. runs/s31r}
E=${E:-runs/wide_student}
WIDE=${WIDE:-1024,1024,512}
mkdir -p "$E"
data=(--dataset "$FROM/student10/rollouts/wbc" --dataset "$FROM/student10/rollouts/loco" --dataset "$FROM/loco_stairs"
  --dataset "$FROM/hard/ta-wbc/dagger")
train() {  # NAME WIDTHS ROUNDS: offline, then ROUNDS DAgger rounds (a rerun resumes)
  $B/tawbc-distill "${data[@]}" --out "$E/$1" --seed 0 --epochs 16 --eval-episodes 0 --actor-hidden "$2" --resume \
    --dagger-rounds "$3" --round-epochs 10 --episodes-per-round 96 --episode-seconds 20 --workers 2 --beta 0.0625 \
    --dagger-terrain stairs_up,stairs_down,steps --dagger-levels 2-9 > "$E/$1_r$3.log" 2>&1
}
ev() {  # NAME ROUND
  mkdir -p "$E/eval_$1_r$2"
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$E/$1/rounds/round_00$2" --terrain stairs_up --levels 3-7 --episodes 40 \
    --targets-per-episode 4 --seed 1600000 --out "$E/eval_$1_r$2/stairs_up" > "$E/eval_$1_r$2/stairs_up.log" 2>&1
}
for r in 0 1; do
  train wide "$WIDE" $r
  train control 512,256,128 $r
  ev wide $r & ev control $r; wait
done
