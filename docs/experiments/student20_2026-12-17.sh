#!/usr/bin/env bash
# The twenty-times student (docs/RESULTS.md, sixteenth session): the eleventh session's recipe
# (student_scale_2026-12-14.sh) with 480 pi_s and 960 pi_l episodes, 3 DAgger rounds of 36, and ROA's
# privileged state extended by the base velocity (--privileged physics+velocity); then the student on
# the 40-episode cells of experts40_2026-12-15.sh (seed 1,600,000) and on the mixed course (20
# episodes, seed 1,500,000), as the ten-times student was measured.
# FROM (optional) is a ten-times run whose datasets are copied first: the collection seeds are the
# same, so tawbc-collect --resume only adds the missing episodes. From the repository root, alone on
# the 2 cores: collection about 5 minutes (10 with no FROM), training about 45 (measured), evaluation about 15.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/student20}
FROM=${FROM:-}
if [[ -n "$FROM" && ! -e "$E/rollouts" ]]; then
  mkdir -p "$E/rollouts"
  cp -r "$FROM/rollouts/wbc" "$FROM/rollouts/loco" "$E/rollouts/"
fi
E=$E WBC=480 LOCO=960 ROUND=36 DISTILL_ARGS="--privileged physics+velocity" docs/experiments/student_scale_2026-12-14.sh
STUDENT=$E/students/ta-wbc E=$E/experts40 EXPERTS=0 docs/experiments/experts40_2026-12-15.sh
mkdir -p "$E/mixed20"
OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$E/students/ta-wbc" --episodes 0 --mixed-course 20 --mixed-level 4 \
  --seed 1500000 --out "$E/mixed20/ta-wbc" > "$E/mixed20/ta-wbc.log" 2>&1
