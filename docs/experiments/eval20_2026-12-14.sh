#!/usr/bin/env bash
# 20 episodes per terrain type and level (the bar of the experts and distillation issues) on
# held-out seeds from 800,000: pi_l and the 2026-12-13 student on the whole course, BL+IK on
# the stairs. Four processes side by side on the 2 cores.
set -euo pipefail
B=.venv/bin
E=runs/exp
common="--levels 0-9 --episodes 20 --targets-per-episode 4 --seed 800000"
$B/tawbc-eval --policy $E/tawbc --terrain mix $common --log --out $E/eval20/tawbc > $E/eval20_tawbc.log 2>&1 &
$B/tawbc-eval --policy loco --terrain mix $common --log --out $E/eval20/loco > $E/eval20_loco.log 2>&1 &
$B/tawbc-eval --policy blind-loco --terrain stairs_up $common --out $E/eval20/blind-loco-up > $E/eval20_blup.log 2>&1 &
$B/tawbc-eval --policy blind-loco --terrain stairs_down $common --out $E/eval20/blind-loco-down > $E/eval20_bldown.log 2>&1 &
wait
