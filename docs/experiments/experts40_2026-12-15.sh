#!/usr/bin/env bash
# pi_l's l_ter with 40 episodes per cell on fresh held-out seeds (1,600,000), one terrain type at
# a time, 4 EE targets per episode. l_ter needs success > 95 % at a level: with 20 episodes that
# is no fall at all (19 / 20 = 95 % fails), with 40 one fall is allowed. A policy whose true
# success at a level is 97 % passes a 20-episode cell about half the time, so the 40-episode run
# estimates the rate the paper's criterion names more closely. docs/RESULTS.md, the thirteenth
# session's section. Also BL+IK on the stairs and pi_s on quasi-level ground (40 episodes per flat
# level, the default 10 EE targets each), and, with STUDENT=RUN_DIR, that student on the same cells
# as pi_l (EXPERTS=0 skips the experts). From the repository root; the experts take about 15 minutes on the 2 cores (pi_l 7,
# BL+IK 3, pi_s 6), a student about 11 more.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/experts40}
mkdir -p "$E"
common="--levels 0-9 --episodes 40 --targets-per-episode 4 --seed 1600000"
one() { OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$1" --terrain "$2" $common --out "$E/$1_$2" > "$E/$1_$2.log" 2>&1; }
if [[ "${EXPERTS:-1}" != 0 ]]; then
  one loco stairs_up & one loco stairs_down; wait
  one loco slope_down & one loco slope_up; wait
  one loco steps & one loco flat; wait
  one blind-loco stairs_up & one blind-loco stairs_down; wait
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy wbc --terrain flat --levels 0-9 --episodes 40 --seed 1600000 --out "$E/wbc_flat10" \
    > "$E/wbc_flat10.log" 2>&1
fi
if [[ -n "${STUDENT:-}" ]]; then
  name=$(basename "$(dirname "$(dirname "$STUDENT")")")  # runs/X/students/ta-wbc -> X
  s() { OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$STUDENT" --terrain "$1" $common --out "$E/${name}_$1" > "$E/${name}_$1.log" 2>&1; }
  s stairs_up & s stairs_down; wait
  s slope_down & s slope_up; wait
  s steps & s flat; wait
fi
