#!/usr/bin/env bash
# The trot's shin rule for footholds and its extra pitch climbing (docs/RESULTS.md, twentieth session), from the
# repository root. STEP picks the part (each reuses an earlier script):
#   straight  straight walks square-on on stairs up and down, levels 5 and 6, with and without both changes
#   tuning    the variants on the stairs cells, levels 5 and 6, seeds 959,000, 961,000, 969,000 (40 episodes a cell),
#             one per row of the RESULTS table, in its order (given here relative to the new defaults)
#   types     the kept setting and the old trot on cells of every type, seeds 965,000 and 966,000
#   heldout   pi_l, BL+IK and pi_s on issue 3's held-out cells (seed 1,600,000; experts40_2026-12-15.sh)
#   fresh     pi_l on the stairs on fresh seeds (1,700,000); OLD=DIR runs the same from a checkout of the old trot
#   level5    pi_l on stairs level 5 only, seeds 1,800,000 and 1,900,000 (r_c on more seed sets); OLD=DIR as above
# The old trot is '{"shin_slope": 0, "climb_pitch": 0}' on this code (the kernel takes the same path).
set -euo pipefail
B=${B:-.venv/bin}
X=docs/experiments
OFF='{"shin_slope": 0, "climb_pitch": 0}'
case "${STEP:?set STEP}" in
  straight)
    for level in 5 6; do
      for params in "$OFF" '{}'; do
        OMP_NUM_THREADS=1 $B/python $X/stairs_straight_2026-12-14.py "$params" --level $level --speeds=-0.8,-0.5,0.8 \
          --yaws 0 --seeds 4 --seconds 6
      done
    done ;;
  tuning)
    E=${E:-runs/shin22b} EPISODES=40 SEEDS="959000 961000 969000" VARIANTS="$OFF
{\"shin_slope\": 0, \"climb_pitch\": 0.3}
{\"shin_slope\": 0, \"climb_pitch\": 0, \"terrain_pitch\": 0.7}
{\"climb_pitch\": 0, \"shin_slope\": 0.8}
{\"climb_pitch\": 0}
{\"climb_pitch\": 0, \"shin_slope\": 1.2}
{\"climb_pitch\": 0, \"terrain_pitch\": 0.55}
{\"climb_pitch\": 0, \"terrain_pitch\": 0.7}
{\"climb_pitch\": 0.15}
{}
{\"climb_pitch\": 0.45}
{\"climb_pitch\": 0.6}
{\"shin_slope\": 0.8}" bash $X/stairs_variants_2026-12-17.sh ;;
  types)
    E=${E:-runs/shin22c} EPISODES=40 SEEDS="965000 966000" \
      CELLS="flat:2,slope_up:5,slope_up:8,slope_down:7,steps:6,steps:8,stairs_up:3,stairs_down:7" VARIANTS="$OFF
{}" bash $X/stairs_variants_2026-12-17.sh ;;
  heldout)
    E=${E:-runs/experts40_22} bash $X/experts40_2026-12-15.sh ;;
  fresh)
    E=${E:-runs/fresh22}
    mkdir -p "$E"
    common="--levels 0-9 --episodes 40 --targets-per-episode 4 --seed 1700000"
    one() { OMP_NUM_THREADS=1 $B/tawbc-eval --policy loco --terrain "$2" $common --out "$E/$1_$2" > "$E/$1_$2.log" 2>&1; }
    if [[ -n "${OLD:-}" ]]; then
      PYTHONPATH="$OLD" one old stairs_up & PYTHONPATH="$OLD" one old stairs_down; wait
    else
      one new stairs_up & one new stairs_down; wait
    fi ;;
  level5)
    E=${E:-runs/rc22}
    mkdir -p "$E"
    tag=${OLD:+old}
    tag=${tag:-new}
    for seed in 1800000 1900000; do
      for kind in stairs_up stairs_down; do
        PYTHONPATH="${OLD:-}" OMP_NUM_THREADS=1 $B/tawbc-eval --policy loco --terrain $kind --levels 5-5 --episodes 40 \
          --targets-per-episode 4 --seed $seed --out "$E/${tag}_${kind}_$seed" > "$E/${tag}_${kind}_$seed.log" 2>&1 &
      done
      wait
    done ;;
  *) echo "unknown STEP $STEP" >&2; exit 2 ;;
esac
