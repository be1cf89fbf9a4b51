#!/usr/bin/env bash
# Does the student's standing workspace grow with standing data? (docs/RESULTS.md, "A
# standing-data experiment for the student".) Two students from the reproduction's pi_s and
# pi_l datasets (runs/paper/rollouts, from `tawbc-reproduce --out runs/paper`) plus 24 more
# pi_s episodes, drawn as usual or all standing; standing and walking reach tests as in
# workspace_2026-12-14.sh. Run on the trot of commit 45ed107. From the repository root.
set -euo pipefail
B=.venv/bin
E=runs/standing_data
P=runs/paper/rollouts
$B/tawbc-collect --expert wbc --terrain flat --levels 0-9 --episodes 24 --episode-seconds 20 --seed 51 --workers 2 \
  --out $E/rollouts/wbc-extra
$B/tawbc-collect --expert wbc --terrain flat --levels 0-9 --episodes 24 --episode-seconds 20 --seed 52 --workers 2 \
  --standing-share 1.0 --out $E/rollouts/wbc-standing
D="--epochs 30 --round-epochs 10 --dagger-rounds 1 --episodes-per-round 12 --episode-seconds 20 --workers 1
   --eval-episodes 1 --eval-levels 0-2 --eval-seconds 9 --seed 0 --threads 1"
# the recorded run had 2 threads each (before --threads existed): slower, the same training
$B/tawbc-distill --dataset $P/wbc --dataset $P/loco --dataset $E/rollouts/wbc-extra --out $E/students/extra $D &
$B/tawbc-distill --dataset $P/wbc --dataset $P/loco --dataset $E/rollouts/wbc-standing --out $E/students/standing $D
wait
for s in extra standing; do
  $B/tawbc-eval --policy $E/students/$s --terrain flat --levels 0 --episodes 0 --workspace --targets 200 --seed 600000 \
    --out $E/eval/$s &
done
wait
