#!/usr/bin/env bash
# V_w^s and V_w^w with the paper's 1000 targets per mode (the reproduction tries 100), for the
# TA-WBC student of a reproduction run (R; R= leaves it out) and the experts pi_s and PL+IK, on
# flat ground level 0 (the simple suite's reach tests). docs/RESULTS.md, "Standing and walking
# workspaces with the paper's 1000 targets".
# Usage: R=runs/paper_n E=runs/ws1000_n [SEED=700000] docs/experiments/workspace1000_2026-12-14.sh
set -euo pipefail
B=${B:-.venv/bin}
R=${R-runs/paper_n}
E=${E:-runs/ws1000}
SEED=${SEED:-700000}
one() {
  $B/tawbc-eval --policy "$1" --terrain flat --levels 0 --episodes 0 --workspace --targets 1000 \
    --workspace-terrain flat --workspace-level 0 --seed "$SEED" --out "$E/$2" > "$E/$2.log" 2>&1
}
mkdir -p "$E"
if [ -n "$R" ]; then
  one "$R/students/ta-wbc" ta-wbc &
  one wbc wbc
  wait
  one loco loco
else
  one wbc wbc &
  one loco loco
  wait
fi
$B/tawbc-report "$E" --out "$E/report" --label ta-wbc=TA-WBC
