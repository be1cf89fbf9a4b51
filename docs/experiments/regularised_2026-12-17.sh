#!/usr/bin/env bash
# Early stopping and weight decay for the student trained from scratch on a DAgger aggregate (docs/RESULTS.md,
# nineteenth session): the ten-times offline datasets of FROM (runs/c14/student10) plus DAGGER, the DAgger
# dataset of a run that went on with rounds on the hard terrain (runs/d19b/ta-wbc/dagger, rounds 1-9: 1.32 M
# frames in all). It trains `--epochs 15 --weight-decay WD --keep-best-epoch` with both torch threads (about
# 12 minutes), then evaluates it on the tuning cells of the eighteenth session: stairs up, stairs down and the
# steps at levels 3-7, 20 episodes each, tuning seeds 953,000 and 954,000 side by side (about 10 minutes).
# Usage: FROM=runs/c14/student10 DAGGER=runs/d19b/ta-wbc/dagger E=runs/reg21 WD=0.05 \
#          docs/experiments/regularised_2026-12-17.sh
set -euo pipefail
B=${B:-.venv/bin}
FROM=${FROM:?set FROM to the ten-times run}
DAGGER=${DAGGER:?set DAGGER to a DAgger dataset}
E=${E:-runs/reg21}
WD=${WD:-0.05}
RUN="$E/wd$WD"
mkdir -p "$E/tune"
if [[ ! -f "$RUN/model.safetensors" ]]; then
  $B/tawbc-distill --dataset "$FROM/rollouts/wbc" --dataset "$FROM/rollouts/loco" --dataset "$DAGGER" --out "$RUN" \
    --epochs 15 --weight-decay "$WD" --keep-best-epoch --eval-episodes 0 > "$RUN.log" 2>&1
fi
tune() {  # seed
  for t in stairs_up stairs_down steps; do
    OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$RUN" --terrain $t --levels 3-7 --episodes 20 --targets-per-episode 4 \
      --seed "$1" --out "$E/tune/wd${WD}_$1_$t" > "$E/tune/wd${WD}_$1_$t.log" 2>&1
  done
}
tune 953000 & tune 954000; wait
for s in 953000 954000; do
  $B/python -c '
import glob, json, sys
docs = [json.load(open(f)) for f in glob.glob(sys.argv[1])]
print("seed", sys.argv[2], "falls", sum(m["falls"] for d in docs for c in d["cells"].values() for m in c.values()))' \
    "$E/tune/wd${WD}_${s}_*/metrics.json" "$s"
done
