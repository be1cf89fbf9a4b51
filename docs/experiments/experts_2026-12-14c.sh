#!/usr/bin/env bash
# The experts after the goal-orientation fix, the reachability map, the trot's step-in-place
# and posture-rate changes and the arm IK's lead (2026-12-14, third session of the day), on
# the held-out seeds of experts_2026-12-14b.sh: pi_s on quasi-level ground (20 episodes per
# flat level, base and EE commands together; 10 EE targets per episode, tawbc-eval's default
# and the paper's protocol, and 4 as in the earlier run), reach tests and bottle grasps for
# pi_s and pi_l; pi_l on the whole course and BL+IK on the stairs (4 targets per episode, as
# before). From the repository root; about 35 minutes on 2 cores.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/experts_c}
mkdir -p $E
$B/tawbc-eval --policy wbc --terrain flat --levels 0-9 --episodes 20 --seed 1200000 --out $E/wbc_flat10 > $E/wbc_flat10.log 2>&1 &
$B/tawbc-eval --policy wbc --terrain flat --levels 0-9 --episodes 20 --targets-per-episode 4 --seed 1200000 --out $E/wbc_flat4 > $E/wbc_flat4.log 2>&1
wait
for p in wbc loco; do
  $B/tawbc-eval --policy $p --terrain flat --levels 0 --episodes 0 --workspace --targets 200 --seed 600000 --out $E/${p}_workspace > $E/${p}_ws.log 2>&1 &
done
wait
for p in wbc loco; do
  $B/tawbc-eval --policy $p --terrain flat --levels 0 --episodes 0 --bottle 50 --seed 610000 --out $E/${p}_bottle > $E/${p}_bottle.log 2>&1 &
done
wait
common="--levels 0-9 --episodes 20 --targets-per-episode 4 --seed 1200000"
$B/tawbc-eval --policy blind-loco --terrain stairs_up $common --out $E/blind-loco-up > $E/blup.log 2>&1 &
$B/tawbc-eval --policy blind-loco --terrain stairs_down $common --out $E/blind-loco-down > $E/bldown.log 2>&1
wait
$B/tawbc-eval --policy loco --terrain mix $common --out $E/loco > $E/loco.log 2>&1
