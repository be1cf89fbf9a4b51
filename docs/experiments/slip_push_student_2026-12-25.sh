#!/usr/bin/env bash
# A/B of pi_l's push rule as a teacher (docs/RESULTS.md, fortieth session): a slope-up student distilled from pi_l
# alone (--labels loco), once with the trot's friction-scaled push (ARM=base, TROT='') and once with the push reading
# a friction learnt from observed slips (ARM=slip, TROT='slip_speed=0.1'). Everything else is the same: pi_l-driven
# slope-up collection at levels 4-9, 20 offline epochs, three DAgger rounds on slope up 5-9 (in this process, so that
# the override reaches the labelling experts), then slope up 7-9 on two held-out seed sets, 40 episodes per level.
# From the repository root; alone on 2 cores about 25 minutes per arm.
# Usage: ARM=slip TROT='slip_speed=0.1' docs/experiments/slip_push_student_2026-12-25.sh
set -euo pipefail
B=${B:-.venv/bin}
ARM=${ARM:?set ARM to a name}
TROT=${TROT-}
E=${E:-runs/slip_push}/$ARM
V=("$B/python" docs/experiments/trot_variant_collect_2026-12-24.py "$TROT")
mkdir -p "$E"
"${V[@]}" --expert loco --terrain slope_up --levels 4-9 --episodes 240 --episode-seconds 12 --seed 981000 --workers 2 \
  --resume --out "$E/coll"
"${V[@]}" distill --dataset "$E/coll" --out "$E/student" --labels loco --epochs 20 --dagger-rounds 3 --episodes-per-round 60 \
  --episode-seconds 12 --dagger-terrain slope_up --dagger-levels 5-9 --eval-terrain slope_up --eval-levels 8-9 \
  --eval-episodes 6 --eval-seed 990000 --workers 1 --resume
for seed in 1600000 960000; do
  $B/tawbc-eval --policy "$E/student" --terrain slope_up --levels 7-9 --episodes 40 --targets-per-episode 4 \
    --seed $seed --out "$E/eval_$seed"
done
