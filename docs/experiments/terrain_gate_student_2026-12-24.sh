#!/usr/bin/env bash
# The twenty-ninth session's student (the reference recipe with 480 pi_l-driven stairs episodes offline;
# gated_stairs_student_2026-12-20.sh with BETA=0 DATA=loco_stairs EPISODES=480) trained again with another
# rule for I(s): GATE=terrain (tawbc-distill --gate) hands pi_l the frames that stand on the stairs, slopes
# and steps, which the paper's rule gives pi_s (docs/RESULTS.md, thirty-second session); GATE=planar hands
# pi_l only the frames that stand where the ground around the feet is not planar, among step edges
# (thirty-third session, E=runs/s35 REUSE=runs/s31r GATE=planar); GATE=standing gives pi_s only the frames
# that stand on planar ground, and pi_l every walking frame (thirty-sixth, E=runs/s38). Everything else
# is that run's: REUSE (its run directory, e.g. runs/s31r) hard-links its pi_s, pi_l and stairs collections,
# so only the students and the DAgger rounds are new (whose gated expert follows the same rule). Then
# issue 5's cells, pi_s's quasi-level protocol, the standing workspace and the mixed course, as the
# reference recipe runs them. EXTRA adds tawbc-distill options to every stage (thirty-seventh session,
# E=runs/s39 REUSE=runs/s31r GATE=standing EXTRA="--dagger-standing-share 0.4"; thirty-eighth, pi_s's walking
# labels on quasi-level ground weighed by a half: E=runs/s40 REUSE=runs/s40 GATE=standing EXTRA="--walking-gate 0.5",
# on a fresh collection). LABELS=wbc|loco
# (tawbc-distill --labels) trains the no-distillation ablation (e) instead: one expert labels every frame
# and acts on the DAgger rounds' mixed steps (thirty-fourth session,
# E=runs/s36e REUSE=runs/s31r GATE=paper LABELS=wbc; thirty-fifth, E=runs/s37e ... LABELS=loco). From the
# repository root; alone on the AMD EPYC's 2 cores about 90 minutes of training and 35 of evaluation.
# An empty REUSE collects afresh. COLLECT_ARGS adds tawbc-collect options to every collection, e.g. pi_l's trot
# settings (forty-first session, E=runs/s43 REUSE= GATE=standing COLLECT_ARGS='--loco-trot {"slip_speed":0.1}'
# EXTRA='--loco-trot {"slip_speed":0.1}': the slip-learnt push in every label, written without spaces).
# EVAL=0 stops after training.
# Usage: E=runs/s34 REUSE=runs/s31r docs/experiments/terrain_gate_student_2026-12-24.sh
set -euo pipefail
B=${B:-.venv/bin}
E=${E:-runs/terrain_gate_student}
REUSE=${REUSE?set REUSE to a finished run of the twenty-ninth session recipe, or empty to collect afresh}
GATE=${GATE:-terrain}
LABELS=${LABELS:-gated}
EXTRA=${EXTRA:-}
export COLLECT_ARGS=${COLLECT_ARGS:-}
mkdir -p "$E/student10/rollouts" "$E/mixed20"
if [[ -n $REUSE ]]; then
  for d in wbc loco; do
    [[ -d "$E/student10/rollouts/$d" ]] || cp -al "$REUSE/student10/rollouts/$d" "$E/student10/rollouts/$d"
  done
  [[ -d "$E/loco_stairs" ]] || cp -al "$REUSE/loco_stairs" "$E/loco_stairs"
  # the experts' mixed-course runs are deterministic: take REUSE's instead of running them again (8 minutes)
  for d in wbc loco; do
    [[ -d "$E/mixed20/$d" || ! -d "$REUSE/mixed20/$d" ]] || cp -al "$REUSE/mixed20/$d" "$E/mixed20/$d"
  done
fi
$B/tawbc-collect --expert loco --beta 0 --standing-share 0.5 --terrain stairs_up,stairs_down --levels 2-9 \
  --episodes 480 --episode-seconds 20 --seed 977 --workers 2 --resume --out "$E/loco_stairs" $COLLECT_ARGS
DISTILL_ARGS="--dataset $E/loco_stairs --gate $GATE --labels $LABELS $EXTRA" E=$E docs/experiments/student_on_shin_trot_2026-12-18.sh
