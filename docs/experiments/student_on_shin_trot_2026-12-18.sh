#!/usr/bin/env bash
# The reference student retrained on the twentieth session's trot (footholds that keep the step behind under
# the shins, more pitch climbing; docs/RESULTS.md, twenty-first session). The seventeenth session's best
# student, redone from a fresh collection: the ten-times recipe (student_scale_2026-12-14.sh with 240 pi_s and
# 480 pi_l episodes, 3 DAgger rounds of 36 on the mix), then three DAgger rounds of 96 on the stairs and steps
# (dagger_hard_more_2026-12-17.sh, which also runs issue 5's 40-episode cells at seed 1,600,000, pi_s's
# quasi-level protocol and the standing workspace), then the mixed course (20 episodes, seed 1,500,000, level 4)
# for the student and both experts. From the repository root; alone on the 2 cores about 35 + 25 + 25 + 8 minutes.
# The fresh-seed check of RESULTS ran afterwards: tawbc-eval --policy E/hard/ta-wbc/rounds/round_006 --terrain
# stairs_down (and steps) --levels 0-9 --episodes 40 --targets-per-episode 4 --seed 1700000.
# EVAL=0 stops after training.
# Usage: E=runs/s23 docs/experiments/student_on_shin_trot_2026-12-18.sh
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/student_shin_trot}
E=$E/student10 WBC=240 LOCO=480 ROUND=36 docs/experiments/student_scale_2026-12-14.sh
FROM=$E/student10 E=$E/hard docs/experiments/dagger_hard_more_2026-12-17.sh
[[ ${EVAL:-1} == 0 ]] && exit 0
# a policy whose mixed-course result is already there is skipped (the experts' runs are deterministic, so a
# caller may hard-link them from an earlier run)
mixed() {
  [[ -f "$E/mixed20/$2/metrics.json" ]] && return 0
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$1" --episodes 0 --mixed-course 20 --mixed-level 4 --seed 1500000 \
    --out "$E/mixed20/$2" > "$E/mixed20/$2.log" 2>&1
}
mkdir -p "$E/mixed20"
mixed "$E/hard/ta-wbc/rounds/round_006" ta-wbc & mixed loco loco; wait
mixed wbc wbc
