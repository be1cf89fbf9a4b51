"""tawbc-eval on MuJoCo's default soft friction (pyramidal cones, impratio 1) instead of the
model's stiff friction (sim.mjcf.FRICTION_CONE, IMPRATIO), for comparisons across the change
(docs/RESULTS.md, fourteenth session). Takes tawbc-eval's arguments:

    .venv/bin/python docs/experiments/soft_friction_2026-12-17.py --policy loco --terrain slope_down --levels 7 \
        --episodes 20 --targets-per-episode 4 --seed 962000 --out runs/soft/slope_down_7

The first look of that section ran slope_down 7, slope_up 7, stairs_up 6 and stairs_down 5 so, and plain tawbc-eval
with the same arguments for the stiff column.
"""

import sys

from tawbc_data.sim import mjcf

_build = mjcf.build_mjcf


def _soft(course):
    text = _build(course)
    stiff = f'cone="{mjcf.FRICTION_CONE}" impratio="{mjcf.IMPRATIO}"'
    assert stiff in text, "the MJCF's contact options moved"
    return text.replace(stiff, 'cone="pyramidal" impratio="1"', 1)


mjcf.build_mjcf = _soft  # compile_model looks it up at call time

from tawbc_data.evaluate import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
