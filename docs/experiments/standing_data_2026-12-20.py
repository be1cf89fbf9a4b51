"""Where the student learns to stand on the stairs (docs/RESULTS.md, twenty-sixth session): for each
dataset a run trained on, the frames standing with the gait off (g_t = 0) on the stairs and on
flat ground, and how close the trained student's mean (deployed: the latent estimated from the
history) is to pi_s's label there, which the gate picks under a standing command.

Usage: .venv/bin/python docs/experiments/standing_data_2026-12-20.py RUN_DIR DATASET [DATASET ...]
(the twenty-sixth session: runs/s27/hard/ta-wbc/rounds/round_006 runs/s27/student10/rollouts/wbc
runs/s27/student10/rollouts/loco runs/s27/hard/ta-wbc/dagger)
"""

import sys

import numpy as np
import torch

from distill.data import DistillData
from distill.policy import load_student
from tawbc_data.dataset import features as F
from tawbc_data.dataset import load
from tawbc_data.sim.observation import PROPRIO_SLICES
from tawbc_data.sim.terrain import TERRAIN_TYPES

student = load_student(sys.argv[1]).eval()
torch.set_num_threads(1)
clock = PROPRIO_SLICES["gait_clock"]
for path in sys.argv[2:]:
    data = DistillData.from_paths([path], student.cfg.history)
    kind = np.asarray(load([path], (F.TERRAIN_TYPE,)).columns[F.TERRAIN_TYPE]).reshape(-1)  # index into TERRAIN_TYPES
    names = np.array(TERRAIN_TYPES)[kind.astype(int)]
    still = (data.proprio[:, clock].abs().sum(1) == 0).numpy() & (data.gate.numpy() == 1)
    print(f"{path}: {len(data)} frames")
    for label, where in (("flat", names == "flat"), ("stairs", np.char.startswith(names, "stairs"))):
        idx = np.flatnonzero(still & where)
        print(f"  standing, gait off, {label}: {len(idx)} frames ({len(idx) / len(data):.1%})", end="")
        if len(idx) == 0:
            print()
            continue
        idx = torch.from_numpy(np.random.default_rng(0).choice(idx, min(len(idx), 20000), replace=False))
        b = data.batch(idx)
        with torch.inference_mode():
            mean, _ = student(b.proprio, b.extero, b.history)
        print(f"; |student - pi_s label| {(mean - b.wbc[0]).abs().mean():.3f} rad, |pi_l - pi_s label| "
              f"{(b.loco[0] - b.wbc[0]).abs().mean():.3f} rad")  # fmt: skip
