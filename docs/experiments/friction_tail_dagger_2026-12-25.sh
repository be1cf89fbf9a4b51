#!/usr/bin/env bash
# A/B of DAgger rollouts that over-sample the friction tail (docs/RESULTS.md, forty-second session), on the fortieth
# session's slope-up screen (slip_push_student_2026-12-25.sh with the trot as it is): one pi_l-driven slope-up
# collection at levels 4-9, then per arm a student distilled from pi_l alone (--labels loco), 20 offline epochs and
# three DAgger rounds of 60 episodes on slope up 5-9. ARM base draws the DAgger frictions as the env does (SHARE 0);
# ARM tail draws half of the DAgger rollouts' frictions from 0.4-0.55. Both arms train side by side, one torch thread
# each. Then slope up 7-9 on two held-out seed sets, 40 episodes per level. From the repository root; about an hour.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/friction_tail}
mkdir -p "$E"
$B/tawbc-collect --expert loco --terrain slope_up --levels 4-9 --episodes 240 --episode-seconds 12 --seed 981000 \
  --workers 2 --resume --out "$E/coll"
arm() {  # NAME SHARE TOP
  $B/python docs/experiments/friction_tail_dagger_2026-12-25.py "$2" "$3" --dataset "$E/coll" --out "$E/$1/student" \
    --labels loco --epochs 20 --dagger-rounds 3 --episodes-per-round 60 --episode-seconds 12 --dagger-terrain slope_up \
    --dagger-levels 5-9 --eval-terrain slope_up --eval-levels 8-9 --eval-episodes 6 --eval-seed 990000 --workers 1 \
    --threads 1 --resume > "$E/$1.log" 2>&1
  for seed in 1600000 960000; do
    OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$E/$1/student" --terrain slope_up --levels 7-9 --episodes 40 \
      --targets-per-episode 4 --seed $seed --out "$E/$1/eval_$seed" >> "$E/$1.log" 2>&1
  done
}
mkdir -p "$E/base" "$E/tail"
arm base 0 0.55 &
arm tail 0.5 0.55 &
wait
