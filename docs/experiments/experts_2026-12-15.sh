#!/usr/bin/env bash
# The experts on the trot of 2026-12-15 (feet centred under the centre of mass, E=runs/experts_m;
# then lateral damping, E=runs/experts_n), on the held-out seeds of
# experts_2026-12-14e.sh (1,200,000; a cell's seeds do not depend on the type, so one type
# at a time matches a --terrain mix run): pi_l per terrain type and BL+IK on the stairs
# (20 episodes per cell, 4 EE targets per episode), pi_s on quasi-level ground (20 episodes
# per flat level, 10 targets). Two evaluations at a time; from the repository root, about
# 8 minutes on the 2 cores. docs/RESULTS.md, "The feet centred under the centre of mass".
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/experts_m}
mkdir -p "$E"
common="--levels 0-9 --episodes 20 --targets-per-episode 4 --seed 1200000"
one() { $B/tawbc-eval --policy "$1" --terrain "$2" $common --out "$E/$1_$2" > "$E/$1_$2.log" 2>&1; }
one loco stairs_up & one loco stairs_down; wait
one loco slope_down & one loco slope_up; wait
one loco steps & one loco flat; wait
one blind-loco stairs_up & one blind-loco stairs_down; wait
$B/tawbc-eval --policy wbc --terrain flat --levels 0-9 --episodes 20 --seed 1200000 --out "$E/wbc_flat10" > "$E/wbc_flat10.log" 2>&1
