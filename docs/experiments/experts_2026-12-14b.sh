#!/usr/bin/env bash
# The experts after the posture rate limit (session 4, 2026-12-14), on held-out seeds never
# used before (from 1,200,000): pi_s on quasi-level ground (20 episodes per flat level, base
# and EE commands together) and its reach tests (the seeds of workspace_2026-12-14.sh, a
# paired comparison); pi_l on the whole course and BL+IK on the stairs, 20 episodes per cell.
# pi_l's posture never changes, so the rate limit leaves it as it was: its figures in
# docs/RESULTS.md were run on commit 45ed107, and one cell (stairs_up level 5) rerun on the
# final code gave the same metrics. From the repository root; about 25 minutes on 2 cores.
set -euo pipefail
B=.venv/bin
E=runs/experts_b
mkdir -p $E
common="--levels 0-9 --episodes 20 --targets-per-episode 4 --seed 1200000"
$B/tawbc-eval --policy wbc --terrain flat $common --out $E/wbc_flat > $E/wbc_flat.log 2>&1 &
$B/tawbc-eval --policy wbc --terrain flat --levels 0 --episodes 1 --targets-per-episode 1 --workspace --targets 200 \
  --seed 600000 --out $E/wbc_workspace > $E/wbc_ws.log 2>&1
wait
$B/tawbc-eval --policy blind-loco --terrain stairs_up $common --out $E/blind-loco-up > $E/blup.log 2>&1 &
$B/tawbc-eval --policy blind-loco --terrain stairs_down $common --out $E/blind-loco-down > $E/bldown.log 2>&1
wait
$B/tawbc-eval --policy loco --terrain mix $common --out $E/loco > $E/loco.log 2>&1
