"""The gate rules on collected datasets: whether the paper's rule, derived from the logged terrain type
and base command (sim.env.frame_gate), gives back the gate the env logged, and which expert labels the
standing frames under each rule, of all and of those on planar ground (sensing.ring_relief under
env.PLANAR_RELIEF: flat tiles, slopes, the flat platforms of any tile), and the share of the frames that a
walking gate reaches (--walking-gate: walking on quasi-level ground; docs/RESULTS.md, thirty-eighth session). Usage:
  .venv/bin/python docs/experiments/gate_rules_on_data_2026-12-24.py DATASET...
"""

import sys

import numpy as np

from tawbc_data.dataset import features as F
from tawbc_data.dataset import load
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import GATE_RULES, PLANAR_RELIEF, frame_gate
from tawbc_data.sim.sensing import ring_relief
from tawbc_data.sim.terrain import TERRAIN_TYPES

fr = load(sys.argv[1:], (F.GATE, F.TERRAIN_TYPE, F.BASE_COMMAND, F.OBS_EXTERO))
logged = np.asarray(fr[F.GATE]).reshape(-1) == 1
standing = BaseCommand.standing_rows(np.asarray(fr[F.BASE_COMMAND]))
paper = frame_gate(fr[F.TERRAIN_TYPE], fr[F.BASE_COMMAND], "paper")
print(f"{len(logged)} frames; the paper's rule equals the logged gate on {int((paper == logged).sum())}")
planar = ring_relief(np.asarray(fr[F.OBS_EXTERO]).reshape(-1, 4, 50)) < PLANAR_RELIEF
print(f"{int(standing.sum())} standing frames, {int((standing & planar).sum())} of them on planar ground")
kind = np.asarray(fr[F.TERRAIN_TYPE]).reshape(-1)
for k, name in enumerate(TERRAIN_TYPES):
    on = standing & (kind == k)
    if on.any():
        print(f"  {name}: {int(on.sum())} standing frames, {(planar[on]).mean():.2f} of them on planar ground")
for rule in GATE_RULES:
    g = frame_gate(fr[F.TERRAIN_TYPE], fr[F.BASE_COMMAND], rule, fr[F.OBS_EXTERO])
    on = standing & planar
    print(
        f"{rule}: I(s) = 1 on {g.mean():.3f} of the frames; standing frames with pi_s's labels "
        f"{int((standing & g).sum())}, with pi_l's {int((standing & ~g).sum())}; on planar ground "
        f"{int((on & g).sum())} and {int((on & ~g).sum())}"
    )
walking = frame_gate(fr[F.TERRAIN_TYPE], fr[F.BASE_COMMAND], "standing", fr[F.OBS_EXTERO], walking_gate=0.5) == 0.5
print(f"a walking gate reaches {walking.mean():.3f} of the frames")
