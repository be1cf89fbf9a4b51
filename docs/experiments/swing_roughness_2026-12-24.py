"""Where pi_l's swing labels jump in mid-swing (docs/RESULTS.md, twenty-ninth session): pi_l drives one
terrain cell (20 s episodes, the training command and goal distributions) and, for each swing leg between
20 % and 70 % of its swing, the worst joint's |second difference| of the label over three frames is taken,
with what moved at the middle frame: the planned foothold (over 3 cm), the swing apex (over 2 cm, recomputed
as the trot does: the highest terrain on the path from liftoff to foothold), or neither. Prints the share of
mid-swing frames and of large second differences (over 0.3 rad) each carries, and the 99th percentile.

Usage: .venv/bin/python docs/experiments/swing_roughness_2026-12-24.py TYPE:LEVEL EPISODES SEED
"""

import sys

import numpy as np

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS

cell, episodes, seed0 = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
terrain, level = cell.split(":")
env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=20.0))
pol = load_policy("loco", env.course)
path = np.linspace(0, 1, pol.params.path_samples)  # the trot's samples along a swing path
rows = []  # per mid-swing leg-frame: second difference, foothold change, apex change
for i in range(episodes):
    obs, info = env.reset(seed=seed0 + i)
    pol.reset(1)
    labels, footholds, apexes, progress = [], [], [], []
    for _ in range(env.max_steps):
        mean, _ = pol.act(batch_obs([obs]), [info])
        trot = pol._trots[0]
        fh, lo = trot._foothold.copy(), trot._liftoff.copy()
        apex = np.empty(4)
        for k in range(4):
            xs, ys = lo[k, 0] + path * (fh[k, 0] - lo[k, 0]), lo[k, 1] + path * (fh[k, 1] - lo[k, 1])
            apex[k] = np.max(env.course.height(xs, ys))
        prog = np.full(4, np.nan)
        if env.clock.on:
            prog = ((env.clock.phase + FOOT_PHASE_OFFSETS) % 1.0 - DUTY_FACTOR) / (1 - DUTY_FACTOR)
        labels.append(mean[0].reshape(4, 3) * pol.action_scale)
        footholds.append(fh)
        apexes.append(apex)
        progress.append(prog)
        obs, _, term, trunc, info = env.step(mean[0])
        if term or trunc:
            break
    lab, fhs, apx, prg = map(np.array, (labels, footholds, apexes, progress))
    d2 = np.abs(lab[2:] - 2 * lab[1:-1] + lab[:-2]).max(2)  # (T-2, 4)
    dfh = np.hypot(*(fhs[1:-1] - fhs[:-2]).transpose(2, 0, 1))
    dap = np.abs(apx[1:-1] - apx[:-2])
    p = prg[1:-1]
    # the same swing over the three frames: progress rises
    same = (prg[:-2] < prg[1:-1]) & (prg[1:-1] < prg[2:])
    mid = same & (p >= 0.2) & (p < 0.7)
    rows.append(np.stack([d2[mid], dfh[mid], dap[mid]], 1))
r = np.concatenate(rows)
d2, dfh, dap = r.T
big = d2 > 0.3
print(
    f"{cell}: {len(r)} mid-swing leg-frames; |second difference| p50/p90/p99 "
    f"{'/'.join(f'{v:.3f}' for v in np.percentile(d2, [50, 90, 99]))} rad; over 0.3 rad {big.mean():.3f}"
)
for name, m in (
    ("foothold moved > 3 cm", dfh > 0.03),
    ("apex moved > 2 cm", dap > 0.02),
    ("neither", (dfh <= 0.03) & (dap <= 0.02)),
):
    print(
        f"  {name:22s}: share of frames {m.mean():.3f}, of those over 0.3 rad {(m & big).sum() / max(big.sum(), 1):.2f}, "
        f"p99 there {np.percentile(d2[m], 99) if m.any() else float('nan'):.3f}"
    )
