#!/usr/bin/env bash
# The twenty-ninth session's student (gated_stairs_student_2026-12-20.sh with BETA=0 DATA=loco_stairs EPISODES=480)
# with one more offline dataset: EXTRA (default 360) pi_l-driven episodes on stairs up alone, levels 3-7 (the
# levels around the one that stops the student's stairs-up l_ter), half the base commands standing, as in
# the 480. FROM (a finished run of that recipe, e.g. runs/s31r) hard-links its pi_s, pi_l and stairs
# collections instead of collecting them again (same seeds, same data). Both stairs datasets enter tawbc-distill
# in the ten-times phase and the hard rounds. From the repository root; alone on the 2 cores about 90 minutes.
# Usage: E=runs/s32r FROM=runs/s31r docs/experiments/stairs_up_data_2026-12-24.sh
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/stairs_up_data}
EXTRA=${EXTRA:-360}
mkdir -p "$E/student10/rollouts"
if [[ -n ${FROM:-} ]]; then
  for d in wbc loco; do
    [[ -d "$E/student10/rollouts/$d" ]] || cp -al "$FROM/student10/rollouts/$d" "$E/student10/rollouts/$d"
  done
  [[ -d "$E/loco_stairs" ]] || cp -al "$FROM/loco_stairs" "$E/loco_stairs"
fi
$B/tawbc-collect --expert loco --standing-share 0.5 --terrain stairs_up,stairs_down --levels 2-9 \
  --episodes 480 --episode-seconds 20 --seed 977 --workers 2 --resume --out "$E/loco_stairs"
$B/tawbc-collect --expert loco --standing-share 0.5 --terrain stairs_up --levels 3-7 \
  --episodes "$EXTRA" --episode-seconds 20 --seed 984 --workers 2 --resume --out "$E/loco_stairs_up"
DISTILL_ARGS="--dataset $E/loco_stairs --dataset $E/loco_stairs_up" E=$E docs/experiments/student_on_shin_trot_2026-12-18.sh
