#!/usr/bin/env bash
# Is the TA-WBC student data-limited at the reproduction's scale? (docs/RESULTS.md, "The student
# with three and ten times the data".) The reproduction's TA-WBC recipe (tawbc_data/reproduce.py) with more
# collected episodes (WBC pi_s episodes on flat, LOCO pi_l episodes on the mix; defaults 72 and
# 144, 3 x the reproduction's; other collection seeds) and ROUND DAgger episodes in each of 3
# rounds (default 36), evaluated exactly as the reproduction's complex suite and mixed course
# (seed 700,000, 2 episodes per type and level, 5 mixed-course episodes).
# From the repository root; E (default runs/student_scale) is the output folder, and rerunning
# resumes it (an existing dataset, e.g. one copied from another run, is reused as far as it
# goes). DISTILL_ARGS adds tawbc-distill options (e.g. "--privileged physics+velocity"), COLLECT_ARGS
# tawbc-collect options (e.g. '--loco-trot {"slip_speed":0.1}', written without spaces). Run it alone:
# two torch trainings sharing the 2 cores each ran some 30 x slower. EVAL=0 stops after training.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/student_scale}
WBC=${WBC:-72}
LOCO=${LOCO:-144}
ROUND=${ROUND:-36}
DISTILL_ARGS=${DISTILL_ARGS:-}
COLLECT_ARGS=${COLLECT_ARGS:-}
$B/tawbc-collect --expert wbc --terrain flat --levels 0-9 --episodes $WBC --episode-seconds 20 --seed 41 --workers 2 \
  --resume --out $E/rollouts/wbc $COLLECT_ARGS
$B/tawbc-collect --expert loco --terrain mix --levels 0-9 --episodes $LOCO --episode-seconds 20 --seed 42 --workers 2 \
  --resume --out $E/rollouts/loco $COLLECT_ARGS
$B/tawbc-distill --dataset $E/rollouts/wbc --dataset $E/rollouts/loco --out $E/students/ta-wbc --seed 0 --resume \
  --epochs 30 --round-epochs 10 --dagger-rounds 3 --episodes-per-round $ROUND --episode-seconds 20 --workers 2 \
  --eval-episodes 1 --eval-levels 0-2 --eval-seconds 9 $DISTILL_ARGS
[[ ${EVAL:-1} == 0 ]] && exit 0
$B/tawbc-eval --policy $E/students/ta-wbc --terrain mix --levels 0-9 --episodes 2 --seed 700000 \
  --targets-per-episode 4 --log --out $E/eval/complex
$B/tawbc-eval --policy $E/students/ta-wbc --episodes 0 --mixed-course 5 --mixed-level 4 --seed 700000 --log \
  --out $E/eval/mixed
$B/python -m tawbc_data.report $E/eval --out $E/report
