#!/usr/bin/env bash
# A/B of DAgger rollouts whose standing EE goals are in part the paper's bottle grasps (docs/RESULTS.md, forty-second
# session), on a small whole-body student distilled from pi_s alone (--labels wbc): one pi_s-driven collection on flat
# ground at levels 0-9, then per arm 20 offline epochs and three DAgger rounds of 40 episodes on flat ground with 50 %
# standing commands. ARM base keeps the FCP sampler's goals; ARM bottle makes half of the DAgger rollouts' standing
# goals bottle grasps (--dagger-bottle-share 0.5; the session ran it first through an equivalent scratch patch, which
# gave the same model to the bit). Both arms train side by side, one torch thread each. Then the 50 standing bottle
# grasps of issue 3's protocol and pi_s's quasi-level cells (flat levels 0-9, 10 episodes each). From the repository
# root; about 40 minutes.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/bottle_dagger}
mkdir -p "$E"
$B/tawbc-collect --expert wbc --terrain flat --levels 0-9 --episodes 120 --episode-seconds 20 --seed 982000 --workers 2 \
  --resume --out "$E/coll"
arm() {  # NAME SHARE
  $B/tawbc-distill --dagger-bottle-share "$2" --dataset "$E/coll" --out "$E/$1/student" --labels wbc \
    --epochs 20 --dagger-rounds 3 --episodes-per-round 40 --episode-seconds 20 --dagger-terrain flat --dagger-levels 0-9 \
    --dagger-standing-share 0.5 --eval-terrain flat --eval-levels 0-9 --eval-episodes 1 --eval-seed 991000 --workers 1 \
    --threads 1 --resume > "$E/$1.log" 2>&1
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$E/$1/student" --terrain flat --levels 0 --episodes 0 --bottle 50 \
    --seed 610000 --out "$E/$1/bottle" >> "$E/$1.log" 2>&1
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$E/$1/student" --terrain flat --levels 0-9 --episodes 10 --seed 1600000 \
    --out "$E/$1/flat" >> "$E/$1.log" 2>&1
}
mkdir -p "$E/base" "$E/bottle"
arm base 0 &
arm bottle 0.5 &
wait
