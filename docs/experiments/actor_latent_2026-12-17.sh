#!/usr/bin/env bash
# The actor trained on z^p (ROA as in Deep WBC) against the actor trained on the deployed estimate z_hat
# (`tawbc-distill --actor-latent deployed`), both from scratch on the same aggregate: the ten-times offline
# datasets plus every DAgger frame of a run that went on with rounds on the hard terrain (docs/RESULTS.md,
# eighteenth session). FROM is the ten-times run (runs/c14/student10), DAGGER that run's DAgger dataset after
# rounds 1-9 (runs/d19b/ta-wbc/dagger). The two trainings run side by side with one torch thread each
# (about 40 minutes on the 2 cores, 75 s an epoch each on 1.32 M frames); then both, and REF (a student run
# directory to compare with, e.g. runs/d19b/ta-wbc), on tuning cells: stairs up, stairs down and the steps at
# levels 3-7, 20 episodes each, tuning seed 953,000 (about 8 minutes). The recorded runs were made at commit
# 8e30379, before the validation split by episode name: on later code the split, and so the figures, differ.
# Usage: FROM=runs/c14/student10 DAGGER=runs/d19b/ta-wbc/dagger REF=runs/d19b/ta-wbc E=runs/agg20 \
#          docs/experiments/actor_latent_2026-12-17.sh
set -euo pipefail
B=${B:-.venv/bin}
FROM=${FROM:?set FROM to the ten-times run}
DAGGER=${DAGGER:?set DAGGER to a DAgger dataset}
E=${E:-runs/actor_latent}
mkdir -p "$E"
for m in privileged deployed; do
  [[ -f "$E/$m/model.safetensors" ]] && continue
  OMP_NUM_THREADS=1 $B/tawbc-distill --dataset "$FROM/rollouts/wbc" --dataset "$FROM/rollouts/loco" --dataset "$DAGGER" \
    --out "$E/$m" --actor-latent "$m" --threads 1 --epochs 30 --eval-episodes 0 > "$E/$m.log" 2>&1 &
done
wait
tune() {  # policy label
  for t in stairs_up stairs_down steps; do
    OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$1" --terrain $t --levels 3-7 --episodes 20 --targets-per-episode 4 \
      --seed 953000 --out "$E/tune/$2_$t" > "$E/tune/$2_$t.log" 2>&1
  done
}
mkdir -p "$E/tune"
tune "$E/privileged" privileged & tune "$E/deployed" deployed; wait
if [[ -n "${REF:-}" ]]; then tune "$REF" ref; fi
