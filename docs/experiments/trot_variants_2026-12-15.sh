#!/usr/bin/env bash
# Trot variants of the thirteenth session (docs/RESULTS.md): each runs trot_failures_2026-12-14.py
# on nine cells (stairs up and down at levels 5-7, flat 0, slope down 7, steps 7; 20 episodes
# each, 180 per seed) from a snapshot of HEAD with the variant applied, one seed per process.
#   docs/experiments/trot_variants_2026-12-15.sh LABEL 'PARAMS' SEED [SEED ...]
#   PATCH=docs/experiments/force_plan_2026-12-15.patch ... : apply a patch to the snapshot first
#   GAIT='s/^DUTY_FACTOR = 0.58/DUTY_FACTOR = 0.55/' ...  : edit sim/gait.py with sed first
#   docs/experiments/trot_variants_2026-12-15.sh --summary [SEED ...] : one row per label, over the seeds given (all)
# PARAMS overrides TrotParams fields (JSON). Outputs: $OUT/LABEL_SEED.txt (OUT default
# /tmp/trot_variants). Tuning seeds only (900,000-979,999). Two seeds at a time fill the 2 cores.
set -euo pipefail
OUT=${OUT:-/tmp/trot_variants}
if [[ "$1" == "--summary" ]]; then
  shift
  exec python3 - "$OUT" "$@" <<'PY'
import collections, glob, re, sys
out, chosen = sys.argv[1], set(sys.argv[2:])
rows = collections.defaultdict(lambda: collections.defaultdict(list))
for path in sorted(glob.glob(f"{out}/*_*.txt")):
    label, seed = path[len(out) + 1 : -4].rsplit("_", 1)
    if chosen and seed not in chosen:
        continue
    cells = re.findall(r"^\s+(\w+) L(\d): success ([\d.]+) E_v ([\d.]+) .* r_c ([\d.]+) %", open(path).read(), re.M)
    if len(cells) != 9:
        continue
    r = rows[label]
    r["seeds"].append(seed)
    for kind, _, success, e_v, r_c in cells:
        falls = round((1 - float(success)) * 20)
        r["falls"].append(falls)
        group = "stairs" if kind.startswith("stairs") else "other"
        r[group + "_falls"].append(falls)
        r[group + "_ev"].append(float(e_v))
        if group == "stairs":
            r["rc"].append(float(r_c))
mean = lambda x: sum(x) / len(x)
print("| variant | seeds | falls | of them on the stairs | E_v stairs | E_v other cells | r_c stairs (%) |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for label, r in rows.items():
    print(f"| {label} | {len(r['seeds'])} | {sum(r['falls'])} | {sum(r['stairs_falls'])} | {mean(r['stairs_ev']):.3f} "
          f"| {mean(r['other_ev']):.3f} | {mean(r['rc']):.2f} |")
PY
fi
label=$1; params=$2; shift 2
CELLS=${CELLS:-stairs_up:5,stairs_up:6,stairs_up:7,stairs_down:5,stairs_down:6,stairs_down:7,flat:0,slope_down:7,steps:7}
root=$(pwd); snap="$OUT/src_$label"
rm -rf "$snap"; mkdir -p "$snap"; git archive HEAD | tar -x -C "$snap"
if [[ -n "${PATCH:-}" ]]; then (cd "$snap" && git apply "$root/$PATCH"); fi
if [[ -n "${GAIT:-}" ]]; then sed -i "$GAIT" "$snap/tawbc_data/sim/gait.py"; fi
for seed in "$@"; do
  (cd "$snap" && OMP_NUM_THREADS=1 PYTHONPATH="$snap" "$root/.venv/bin/python" docs/experiments/trot_failures_2026-12-14.py \
    "$params" --cells "$CELLS" --episodes 20 --seed "$seed" > "$OUT/${label}_$seed.txt" 2>&1) &
done
wait
