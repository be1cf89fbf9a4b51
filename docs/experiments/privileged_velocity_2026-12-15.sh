#!/usr/bin/env bash
# Does the student track better when ROA's privileged state includes the base velocity?
# (docs/RESULTS.md, thirteenth session.) Offline round 0 only (30 epochs, no DAgger), on the
# ten-times datasets of runs/student_scale10w_p, with --privileged physics and physics+velocity,
# for training seeds 0 and 1; each student then on stairs up, stairs down and the steps (levels
# 0-9, 20 episodes per cell, tuning seed 960,000). From the repository root; each training takes
# about 14 minutes alone on the 2 cores, the evaluations about 5 minutes per student.
set -euo pipefail
B=${B:-.venv/bin}
D=${D:-runs/student_scale10w_p/rollouts}
E=${E:-runs/privvel}
mkdir -p "$E/eval"
for seed in 0 1; do
  for priv in physics physics+velocity; do
    n="$E/${priv/+/_}_s$seed"
    $B/tawbc-distill --dataset "$D/wbc" --dataset "$D/loco" --out "$n" --seed "$seed" --epochs 30 --dagger-rounds 0 \
      --eval-episodes 0 --privileged "$priv" --resume > "$n.log" 2>&1
  done
done
common="--levels 0-9 --episodes 20 --targets-per-episode 4 --seed 960000"
for seed in 0 1; do
  for terrain in stairs_up stairs_down steps; do
    for priv in physics physics_velocity; do
      OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$E/${priv}_s$seed" --terrain "$terrain" $common \
        --out "$E/eval/${priv}_s${seed}_$terrain" > "$E/eval/${priv}_s${seed}_$terrain.log" 2>&1 &
    done
    wait
  done
done
