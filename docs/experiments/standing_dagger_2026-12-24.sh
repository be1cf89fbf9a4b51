#!/usr/bin/env bash
# The twenty-seventh session's run (gated_stairs_student_2026-12-20.sh: the reference recipe with 120
# gated-driver stairs episodes offline) with twice the standing commands in the three DAgger rounds on the
# hard terrain (--dagger-standing-share 0.4 against the training distribution's 0.2), so that more of the
# student's own stand and steps in place on the stairs get pi_s's labels (docs/RESULTS.md, twenty-eighth
# session). The mix rounds and the offline phase are as in the twenty-seventh session's run.
# From the repository root, alone on the 2 cores.
# Usage: E=runs/s30 docs/experiments/standing_dagger_2026-12-24.sh
set -euo pipefail
export HARD_ARGS="--dagger-standing-share ${SHARE:-0.4}"
exec docs/experiments/gated_stairs_student_2026-12-20.sh
