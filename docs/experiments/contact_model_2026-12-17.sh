#!/usr/bin/env bash
# Issue 3's and issue 5's figures again after the change to stiff friction (elliptic cones,
# impratio 100; docs/RESULTS.md, fourteenth session), on the protocols of the earlier figures:
# - the experts on 40 episodes per cell, seed 1,600,000 (experts40_2026-12-15.sh; EXPERTS=0 skips);
# - with STUDENT=1, the ten-times student (the eleventh session's recipe, student_scale_2026-12-14.sh,
#   default options) on the same cells and on the mixed course;
# - the mixed course on 20 episodes at seed 1,500,000 for both experts;
# - pi_s's standing workspace over PL+IK's with 1000 targets on the five earlier seeds (SEEDS).
# From the repository root; E is the output folder. Alone on the 2 cores: experts about 15 minutes,
# mixed course 5, workspaces 4 per seed; the student about 50 on an Intel Xeon of this machine kind,
# far longer on the AMD EPYC one (benchmarks/RESULTS.md, distillation throughput).
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/contact}
SEEDS=${SEEDS:-1600000 1700000 700000 600000 1300000}
[[ "${EXPERTS:-1}" == 0 ]] || STUDENT= E=$E/experts40 docs/experiments/experts40_2026-12-15.sh  # its STUDENT is a run dir
mixed() {
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$1" --episodes 0 --mixed-course 20 --mixed-level 4 --seed 1500000 \
    --out "$E/mixed20/$2" > "$E/mixed20/$2.log" 2>&1
}
mkdir -p "$E/mixed20"
for seed in $SEEDS; do
  R= E=$E/ws1000_$seed SEED=$seed docs/experiments/workspace1000_2026-12-14.sh
done
mixed loco loco & mixed wbc wbc; wait
if [[ "${STUDENT:-0}" == 1 ]]; then
  E=$E/student10 WBC=240 LOCO=480 ROUND=36 docs/experiments/student_scale_2026-12-14.sh
  STUDENT=$E/student10/students/ta-wbc E=$E/experts40 EXPERTS=0 docs/experiments/experts40_2026-12-15.sh  # STUDENT first: a prefix assignment sees the ones before it
  mixed "$E/student10/students/ta-wbc" ta-wbc
fi
