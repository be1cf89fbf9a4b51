#!/usr/bin/env bash
# The experts after the EE goals moved onto the sphere (VBC's interpolation in (l, p, y) and
# the path's collision check), on the held-out seeds of experts_2026-12-14d.sh: pi_s on
# quasi-level ground (20 episodes per flat level, 10 EE targets per episode), reach tests
# and bottle grasps for pi_s and pi_l, pi_l on the whole course and BL+IK on the stairs (4
# targets per episode, as before). From the repository root; about 40 minutes on one core.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/experts_g}
mkdir -p $E
$B/tawbc-eval --policy wbc --terrain flat --levels 0-9 --episodes 20 --seed 1200000 --out $E/wbc_flat10 > $E/wbc_flat10.log 2>&1
for p in wbc loco; do
  $B/tawbc-eval --policy $p --terrain flat --levels 0 --episodes 0 --workspace --targets 200 --seed 600000 --out $E/${p}_workspace > $E/${p}_ws.log 2>&1
done
$B/tawbc-eval --policy wbc --terrain flat --levels 0 --episodes 0 --bottle 50 --seed 610000 --out $E/wbc_bottle > $E/wbc_bottle.log 2>&1
common="--levels 0-9 --episodes 20 --targets-per-episode 4 --seed 1200000"
$B/tawbc-eval --policy loco --terrain mix $common --out $E/loco > $E/loco.log 2>&1
$B/tawbc-eval --policy blind-loco --terrain stairs_up $common --out $E/blind-loco-up > $E/blup.log 2>&1
$B/tawbc-eval --policy blind-loco --terrain stairs_down $common --out $E/blind-loco-down > $E/bldown.log 2>&1
