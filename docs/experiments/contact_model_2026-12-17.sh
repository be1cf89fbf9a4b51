#!/usr/bin/env bash
# Issue 3's and issue 5's figures again after the change to stiff friction (elliptic cones,
# impratio 100; docs/RESULTS.md, fourteenth session), on the protocols of the earlier figures:
# - the experts on 40 episodes per cell, seed 1,600,000 (experts40_2026-12-15.sh);
# - the ten-times student (the eleventh session's recipe, student_scale_2026-12-14.sh, default
#   options) on the same cells, and the mixed course on 20 episodes at seed 1,500,000 for it and
#   both experts;
# - pi_s's standing workspace over PL+IK's with 1000 targets on the five earlier seeds.
# From the repository root (EXPERTS=0 skips the experts' 40-episode runs); about 100 minutes alone on the 2 cores. E is the output folder.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/contact}
[[ "${EXPERTS:-1}" == 0 ]] || E=$E/experts40 docs/experiments/experts40_2026-12-15.sh
E=$E/student10 WBC=240 LOCO=480 ROUND=36 docs/experiments/student_scale_2026-12-14.sh
E=$E/experts40 STUDENT=$E/student10/students/ta-wbc EXPERTS=0 docs/experiments/experts40_2026-12-15.sh
mixed() {
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$1" --episodes 0 --mixed-course 20 --mixed-level 4 --seed 1500000 \
    --out "$E/mixed20/$2" > "$E/mixed20/$2.log" 2>&1
}
mkdir -p "$E/mixed20"
mixed "$E/student10/students/ta-wbc" ta-wbc & mixed loco loco; wait
mixed wbc wbc
for seed in 1600000 1700000 700000 600000 1300000; do
  R= E=$E/ws1000_$seed SEED=$seed docs/experiments/workspace1000_2026-12-14.sh
done
