#!/usr/bin/env bash
# The experts after the trot's swing rules (and, at 37356e2, its command rate limit), on the
# held-out seeds of experts_2026-12-14c.sh: pi_s on quasi-level ground (20 episodes per flat
# level, 10 EE targets per episode), pi_l on the whole course and BL+IK on the stairs (4
# targets per episode, as before). The reach tests and bottle grasps (standing) were not
# rerun. Then pi_s under the paper's printed EE orientations. From the repository root;
# about 35 minutes on one core.
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/experts_e}
mkdir -p $E
common="--levels 0-9 --episodes 20 --targets-per-episode 4 --seed 1200000"
$B/tawbc-eval --policy loco --terrain mix $common --out $E/loco > $E/loco.log 2>&1
$B/tawbc-eval --policy wbc --terrain flat --levels 0-9 --episodes 20 --seed 1200000 --out $E/wbc_flat10 > $E/wbc_flat10.log 2>&1
$B/tawbc-eval --policy blind-loco --terrain stairs_up $common --out $E/blind-loco-up > $E/blup.log 2>&1
$B/tawbc-eval --policy blind-loco --terrain stairs_down $common --out $E/blind-loco-down > $E/bldown.log 2>&1
# pi_s under the paper's EE orientations as printed (rpy each U(-pi/2, pi/2) in S): the
# quasi-level episodes (10 per flat level) and the standing reach tests (200 targets)
$B/tawbc-eval --policy wbc --terrain flat --levels 0-9 --episodes 10 --seed 1200000 --goal-orientation paper --out $E/wbc_flat10_paper > $E/wbc_flat10_paper.log 2>&1
$B/tawbc-eval --policy wbc --terrain flat --levels 0 --episodes 0 --workspace --targets 200 --seed 600000 --goal-orientation paper --out $E/wbc_workspace_paper > $E/wbc_ws_paper.log 2>&1
