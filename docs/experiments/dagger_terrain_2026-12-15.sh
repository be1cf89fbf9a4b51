#!/usr/bin/env bash
# DAgger rounds on the terrain the student falls on (docs/RESULTS.md, "DAgger on the hard
# terrain", 2026-12-15). Starts from round 0 (the offline round) of the ten-times student S
# (default runs/student_scale10w_p/students/ta-wbc, from student_scale_2026-12-14.sh) and runs
# its three DAgger rounds again, with the same episodes per round, seeds and epochs, on the
# five non-flat types at levels 2-9 instead of the six-type mix at levels 0-9. Then the
# evaluations of that student's section: issue 3's protocol (20 episodes per cell, seed
# 1,200,000) and the mixed course (level 4, 5 episodes, seed 700,000).
# Usage: [S=...] [E=runs/student_daghard] docs/experiments/dagger_terrain_2026-12-15.sh
# About 20 minutes of training alone, then about 7 minutes of evaluation.
set -euo pipefail
B=${B:-.venv/bin}
S=${S:-runs/student_scale10w_p/students/ta-wbc}
E=${E:-runs/student_daghard}
D=$(dirname "$(dirname "$S")")/rollouts
N=$E/students/ta-wbc
if [ ! -e "$N/run.json" ]; then
  mkdir -p "$N/rounds"
  cp -r "$S/rounds/round_000" "$N/rounds/"
  cp "$S/rounds/round_000/model.safetensors" "$N/model.safetensors"
  $B/python - "$S/run.json" "$N/run.json" <<'EOF'
import json, sys
run = json.load(open(sys.argv[1]))
run["rounds"] = [r for r in run["rounds"] if r["round"] == 0]
run["best_round"] = 0
json.dump(run, open(sys.argv[2], "w"), indent=1)
EOF
fi
$B/tawbc-distill --dataset "$D/wbc" --dataset "$D/loco" --out "$N" --seed 0 --resume \
  --epochs 30 --round-epochs 10 --dagger-rounds 3 --episodes-per-round 36 --episode-seconds 20 --workers 2 \
  --eval-episodes 1 --eval-levels 0-2 --eval-seconds 9 \
  --dagger-terrain slope_up,slope_down,stairs_up,stairs_down,steps --dagger-levels 2-9
one() {
  OMP_NUM_THREADS=1 $B/tawbc-eval --policy "$N" --terrain "$1" --levels 0-9 --episodes 20 --targets-per-episode 4 \
    --seed 1200000 --out "$E/eval20/$1" > "$E/eval20/$1.log" 2>&1
}
mkdir -p "$E/eval20"
one flat & one slope_up; wait
one slope_down & one stairs_up; wait
one stairs_down & one steps; wait
$B/tawbc-eval --policy "$N" --episodes 0 --mixed-course 5 --mixed-level 4 --seed 700000 --log --out "$E/mixed"
