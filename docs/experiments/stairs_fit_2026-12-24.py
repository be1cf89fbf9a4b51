"""How well the student fits its own training labels, terrain by terrain (docs/RESULTS.md, twenty-eighth
session, "The student's fit on the stairs"). On the frames of the given datasets (a run's DAgger aggregate
and the offline datasets), with the run's train/validation split by episode, it prints:

1. the mean |student mean - gated label| over the 12 targets (the deployed student: z_hat from the history),
   by terrain type, level band and gate value, for training and validation episodes;
2. on the gate-0 frames (pi_l's labels) of levels 3-6: the same error with z_hat, with the privileged
   latent z^p and with a zero latent;
3. the tail of that error: per leg, the worst joint's error in swing and in stance (median, 90th and 99th
   percentile), the share of legs off by more than 0.5, and the share of the error from legs off by
   more than 0.3;
4. the error of the swing legs by swing progress (from the gait clock in o^p);
5. how the labels themselves move in mid-swing: the worst joint's |second difference| over three frames.

Every error and label change is in action units, as the datasets store the labels (target = default + 0.25 x
action, so 1 action unit is 0.25 rad); the twenty-eighth session recorded them as rad.

Usage: .venv/bin/python docs/experiments/stairs_fit_2026-12-24.py RUN_DIR DATASET [DATASET ...]
The twenty-eighth session ran it on runs/s30/hard/ta-wbc/rounds/round_006 with runs/s30/hard/ta-wbc/dagger,
runs/s30/student10/rollouts/loco and runs/s30/gated_stairs.
"""

import sys

import numpy as np
import torch

from distill.data import COLUMNS, DistillData
from distill.policy import load_student
from distill.train import TrainConfig
from tawbc_data.dataset import features as F
from tawbc_data.dataset import load
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS
from tawbc_data.sim.observation import PROPRIO_SLICES
from tawbc_data.sim.terrain import TERRAIN_TYPES

CONTACT, CLOCK = PROPRIO_SLICES["foot_contact"], PROPRIO_SLICES["gait_clock"]
run, paths = sys.argv[1], sys.argv[2:]
student = load_student(run)
frames = load(paths, (*COLUMNS, F.TERRAIN_LEVEL))
data = DistillData(frames, student.cfg.history, student.cfg.privileged)
train_idx, val_idx = data.episode_split(TrainConfig().val_fraction, TrainConfig().seed)
ttype = np.asarray(frames[F.TERRAIN_TYPE]).reshape(-1)
level = np.asarray(frames[F.TERRAIN_LEVEL]).reshape(-1)
gate = data.gate.numpy()
counted = data.weight.numpy() > 0  # the last 0.5 s of a fall is not trained on
is_val = np.zeros(len(data), bool)
is_val[val_idx.numpy()] = True


@torch.no_grad()
def errors(rows: np.ndarray, latent: str = "hat") -> np.ndarray:
    """(N, 12) |student mean - gated label| on these frame rows."""
    out = []
    for chunk in torch.from_numpy(rows).split(16384):
        b = data.batch(chunk)
        z_hat, z_p = student.latents(b.history, b.privileged)
        z = {"hat": z_hat, "privileged": z_p, "zero": torch.zeros_like(z_hat)}[latent]
        g = b.gate[:, None]
        label = g * b.wbc[0] + (1 - g) * b.loco[0]
        out.append((student.actor_mean(b.proprio, b.extero, z) - label).abs().numpy())
    return np.concatenate(out) if out else np.zeros((0, 12))


def rows_of(name: str, lo: int, hi: int, g: int | None = None, val: bool | None = None) -> np.ndarray:
    sel = counted & (ttype == TERRAIN_TYPES.index(name)) & (level >= lo) & (level <= hi)
    if g is not None:
        sel &= gate == g
    if val is not None:
        sel &= is_val == val
    return np.flatnonzero(sel)


print("1. mean |student - label| (action units: 0.25 rad), training / validation episodes (frames)")
for name in TERRAIN_TYPES:
    for lo, hi in ((0, 2), (3, 4), (5, 5), (6, 9)):
        for g in (0, 1):
            cells = []
            for val in (False, True):
                r = rows_of(name, lo, hi, g, val)
                cells.append(f"{errors(r).mean():.3f} ({len(r)})" if len(r) else "-")
            if cells != ["-", "-"]:
                print(f"  {name:11s} levels {lo}-{hi} gate {g}: {cells[0]:16s} / {cells[1]}")

print("2. gate 0, levels 3-6: mean |student - pi_l| with z_hat / z^p / a zero latent")
for name in ("slope_up", "steps", "stairs_up", "stairs_down"):
    for val in (False, True):
        r = rows_of(name, 3, 6, 0, val)
        e = [errors(r, latent).mean() for latent in ("hat", "privileged", "zero")]
        print(f"  {name:11s} {'val' if val else 'train':5s} ({len(r)}): {e[0]:.3f} / {e[1]:.3f} / {e[2]:.3f}")


def swing_progress(proprio: np.ndarray) -> np.ndarray:
    """(N, 4) share of each foot's swing done (negative in stance; nan while the gait is off)."""
    g = proprio[:, CLOCK]
    phase = (np.arctan2(g[:, 0], g[:, 4]) / (2 * np.pi)) % 1.0  # FL's phase offset is 0
    prog = ((phase[:, None] + FOOT_PHASE_OFFSETS[None]) % 1.0 - DUTY_FACTOR) / (1 - DUTY_FACTOR)
    prog[np.abs(g).sum(1) == 0] = np.nan
    return prog


print("3. gate 0, levels 3-6, per leg the worst joint's error: swing p50/p90/p99, stance p50/p90/p99")
proprio = data.proprio.numpy()
for name in ("slope_up", "steps", "stairs_up", "stairs_down"):
    r = rows_of(name, 3, 6, 0)
    e = errors(r).reshape(-1, 4, 3)
    contact = proprio[r][:, CONTACT] > 0.5
    worst = e.max(2)
    q = lambda x: "/".join(f"{v:.3f}" for v in np.percentile(x, [50, 90, 99]))  # noqa: E731
    share = e[worst > 0.3].sum() / e.sum()
    big_swing, big_stance = (worst[~contact] > 0.5).mean(), (worst[contact] > 0.5).mean()
    head = f"  {name:11s}: swing {q(worst[~contact])}, stance {q(worst[contact])}"
    print(f"{head}; legs > 0.5: swing {big_swing:.3f}, stance {big_stance:.3f}; error share of legs > 0.3 {share:.2f}")

print("4. gate 0, levels 3-6: mean |error| of a swing leg's joints by swing progress (share of legs > 0.5)")
for name in ("slope_up", "stairs_up"):
    r = rows_of(name, 3, 6, 0)
    e = errors(r).reshape(-1, 4, 3)
    prog = swing_progress(proprio[r])
    cells = []
    for lo in np.arange(0, 1, 0.1):
        s = (prog >= lo) & (prog < lo + 0.1)
        cells.append(f"{lo:.1f}: {e[s].mean():.3f} ({(e[s].max(1) > 0.5).mean():.2f})")
    print(f"  {name}: " + "  ".join(cells))

print("5. pi_l's labels in mid-swing (20-70 %), levels 3-6: the worst joint's |second difference| p50/p90/p99")
labels = data.loco[0].numpy().reshape(-1, 4, 3)
episode = frames.frame_episode()
inner = np.zeros(len(episode), bool)
inner[1:-1] = (episode[2:] == episode[1:-1]) & (episode[:-2] == episode[1:-1])
d2 = np.zeros_like(labels)
d2[1:-1] = np.abs(labels[2:] - 2 * labels[1:-1] + labels[:-2])
prog_all = swing_progress(proprio)
for name in ("flat", "slope_up", "steps", "stairs_up", "stairs_down"):
    sel = inner & (ttype == TERRAIN_TYPES.index(name)) & (level >= 3) & (level <= 6)
    mid = (prog_all >= 0.2) & (prog_all < 0.7) & sel[:, None]
    v = d2.max(2)[mid]
    print(f"  {name:11s}: {'/'.join(f'{x:.3f}' for x in np.percentile(v, [50, 90, 99]))}")
