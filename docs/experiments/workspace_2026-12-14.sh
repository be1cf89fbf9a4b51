#!/usr/bin/env bash
# Reach tests (V_w^s, V_w^w) of the student of distill_2026-12-13.sh and the experts, rerun
# after the reach-test fix of 2026-12-14 (the env's next goal, which starts at the EE pose,
# no longer lands in the check window). Same seeds and targets as workspace_2026-12-13.sh.
set -euo pipefail
B=.venv/bin
E=runs/exp
for p in $E/tawbc wbc loco; do
  name=$(basename $p)
  $B/tawbc-eval --policy $p --terrain flat --levels 0 --episodes 1 --targets-per-episode 1 --workspace --targets 200 \
    --seed 600000 --out $E/workspace_fixed/$name
done
$B/tawbc-report $E/workspace_fixed --out $E/workspace_fixed/report --label tawbc=TA-WBC
