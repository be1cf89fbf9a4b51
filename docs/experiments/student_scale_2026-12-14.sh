#!/usr/bin/env bash
# Is the TA-WBC student data-limited at the reproduction's scale? (docs/RESULTS.md, "The student
# at three times the data".) The reproduction's TA-WBC recipe (tawbc_data/reproduce.py) with 3 x
# the collected episodes (72 pi_s on flat, 144 pi_l on the mix; other collection seeds) and 3 x
# the DAgger episodes (3 rounds of 36), evaluated exactly as the reproduction's complex suite
# and mixed course (seed 700,000, 2 episodes per type and level, 5 mixed-course episodes).
# From the repository root; E (default runs/student_scale) is the output folder.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/student_scale}
$B/tawbc-collect --expert wbc --terrain flat --levels 0-9 --episodes 72 --episode-seconds 20 --seed 41 --workers 2 \
  --out $E/rollouts/wbc
$B/tawbc-collect --expert loco --terrain mix --levels 0-9 --episodes 144 --episode-seconds 20 --seed 42 --workers 2 \
  --out $E/rollouts/loco
$B/tawbc-distill --dataset $E/rollouts/wbc --dataset $E/rollouts/loco --out $E/students/ta-wbc --seed 0 \
  --epochs 30 --round-epochs 10 --dagger-rounds 3 --episodes-per-round 36 --episode-seconds 20 --workers 2 \
  --eval-episodes 1 --eval-levels 0-2 --eval-seconds 9
$B/tawbc-eval --policy $E/students/ta-wbc --terrain mix --levels 0-9 --episodes 2 --seed 700000 \
  --targets-per-episode 4 --log --out $E/eval/complex
$B/tawbc-eval --policy $E/students/ta-wbc --episodes 0 --mixed-course 5 --mixed-level 4 --seed 700000 --log \
  --out $E/eval/mixed
