#!/usr/bin/env bash
# The reference recipe (student_on_shin_trot_2026-12-18.sh) with one more offline dataset: 120 episodes on
# stairs up and down, levels 2-9, in which the gated expert drives (pi_s under a standing command, pi_l
# otherwise; half of the base commands standing). It puts pi_s's stand on the stairs into the offline phase
# (docs/RESULTS.md, twenty-sixth and twenty-seventh sessions). The dataset enters tawbc-distill through
# DISTILL_ARGS, in both the ten-times phase and the hard rounds. REUSE (a finished reference run, e.g.
# runs/s27) hard-links its pi_s and pi_l collections instead of collecting them again (same seeds, same data).
# From the repository root; alone on the 2 cores it trained in 87 minutes, the host slowed in the hard rounds
# (827k offline frames against the reference recipe's 710k).
# BETA=0 DATA=loco_stairs makes the control of the twenty-eighth session: pi_l drives those episodes.
# EPISODES (default 120) sets their number; the twenty-ninth session's run used 480 (episode i depends on the
# seed and i alone, so a copy of a 120-episode dataset resumes to the same first 120).
# Usage: E=runs/s29 REUSE=runs/s27 docs/experiments/gated_stairs_student_2026-12-20.sh
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/gated_stairs_student}
BETA=${BETA:-1}
DATA=${DATA:-gated_stairs}
EPISODES=${EPISODES:-120}
mkdir -p "$E/student10/rollouts"
if [[ -n ${REUSE:-} ]]; then
  for d in wbc loco; do
    [[ -d "$E/student10/rollouts/$d" ]] || cp -al "$REUSE/student10/rollouts/$d" "$E/student10/rollouts/$d"
  done
fi
$B/tawbc-collect --expert loco --beta $BETA --standing-share 0.5 --terrain stairs_up,stairs_down --levels 2-9 \
  --episodes $EPISODES --episode-seconds 20 --seed 977 --workers 2 --resume --out "$E/$DATA"
DISTILL_ARGS="--dataset $E/$DATA" E=$E docs/experiments/student_on_shin_trot_2026-12-18.sh
