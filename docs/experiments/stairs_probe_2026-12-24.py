"""Is the student's poor fit on the stairs a matter of information, capacity or training? (docs/RESULTS.md,
twenty-eighth session, "The student's fit on the stairs".) Two probes on the frames of the given datasets,
with the distillation's train/validation split by episode:

``info TERRAIN DATASET...``: an MLP (512-256-128, 15 epochs, L1) fit to pi_l's label means on the gate-0 frames
of one terrain type, from (o^p, the foot rings, h_t), then with more inputs the student does not have: the
exact terrain on a dense grid around each foot (13 x 9 points, 3 cm x 2 cm, from the episode's course), each
foot's last contact point (a swing foot's liftoff point) and the base velocity, both in the heading frame, and
all of them together. ONLY_RINGS=1 stops after the first fit; EPOCHS and WIDTHS (e.g. 1024,1024,512) change
the MLP's training and hidden layers; BREAKDOWN=1 also prints the training error per joint in stance and swing
and by swing progress. Prints the mean |fit - label| per level band,
training / validation episodes. The course is rebuilt from each episode's seed, and the rings are recomputed
from it as a check (the largest difference from the logged ones is printed).

``specialist RUN_DIR EPOCHS DATASET...``: a fresh student (RUN_DIR's config and input normalisation) trained
with tawbc-distill's fit on the stairs-up frames alone for EPOCHS epochs; H=30 gives it a longer history,
CFG='{"foot_hidden": [256], "actor_hidden": [1024, 512, 256]}' a wider network. Prints the mean |student -
gated label| by level band and gate before and after, training / validation episodes.

Errors are in action units, as the datasets store the labels (1 action unit is 0.25 rad).

Usage: .venv/bin/python docs/experiments/stairs_probe_2026-12-24.py info stairs_up DATASET [DATASET ...]
       .venv/bin/python docs/experiments/stairs_probe_2026-12-24.py specialist RUN_DIR 40 DATASET [DATASET ...]
The twenty-eighth session ran both on runs/s30/student10/rollouts/loco, runs/s30/gated_stairs and
runs/s30/hard/ta-wbc/dagger (RUN_DIR runs/s30/hard/ta-wbc/rounds/round_006).
"""

import dataclasses
import json
import os
import sys

import numpy as np
import torch

from distill.data import COLUMNS, DistillData, episode_draw
from distill.networks import mlp
from distill.policy import load_student
from distill.train import TrainConfig, fit, init_student
from tawbc_data.dataset import features as F
from tawbc_data.dataset import load
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS
from tawbc_data.sim.observation import PROPRIO_SLICES
from tawbc_data.sim.sensing import FOOT_RADIUS, HEIGHT_CLIP, RING_OFFSETS, sample_heights
from tawbc_data.sim.terrain import TERRAIN_TYPES

BANDS = ((0, 2), (3, 4), (5, 5), (6, 9))
EPOCHS = int(os.environ.get("EPOCHS", 15))  # the info probe's training
WIDTHS = tuple(int(w) for w in os.environ.get("WIDTHS", "512,256,128").split(","))
CONTACT, CLOCK = PROPRIO_SLICES["foot_contact"], PROPRIO_SLICES["gait_clock"]
_gx, _gy = np.meshgrid(np.arange(-0.10, 0.27, 0.03), np.arange(-0.08, 0.081, 0.02), indexing="ij")
DENSE = np.stack([_gx.ravel(), _gy.ravel()], 1)  # (117, 2) in the heading frame


def yaw_of(quat: np.ndarray) -> np.ndarray:
    w, x, y, z = quat.T
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y**2 + z**2))


def heading_frame(v: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """(T, ..., 3) world vectors in the heading frame."""
    c, s = np.cos(yaw).reshape(-1, *[1] * (v.ndim - 2)), np.sin(yaw).reshape(-1, *[1] * (v.ndim - 2))
    return np.stack([c * v[..., 0] + s * v[..., 1], -s * v[..., 0] + c * v[..., 1], v[..., 2]], -1)


def extra_inputs(fr, terrain: str):
    """Frame rows of the type, and per row the dense grid (468), last contact points (12), base velocity (3)."""
    rows, dense, contact_pts, vel, check = [], [], [], [], 0.0
    for e, meta in enumerate(fr.episode_meta):
        if meta["terrain"] != terrain:
            continue
        s, n = fr.episode_start[e], fr.episode_length[e]
        env = B2Z1Env(EnvConfig(terrain=meta["terrain"], level=meta["level"]))
        env.reset(seed=meta["seed"])
        args = env.course.kernel_args
        yaw = yaw_of(fr[F.BASE_POSE][s : s + n, 3:7].astype(np.float64))
        feet = fr[F.FOOT_POS][s : s + n].reshape(n, 4, 3).astype(np.float64)
        d = np.empty((n, 4, len(DENSE)), np.float32)
        for t in range(n):
            sole = feet[t, :, 2:3] - FOOT_RADIUS
            d[t] = np.clip(sample_heights(feet[t, :, :2].copy(), DENSE, yaw[t], args) - sole, -HEIGHT_CLIP, HEIGHT_CLIP)
            if t % 97 == 0:
                rings = np.clip(
                    sample_heights(feet[t, :, :2].copy(), RING_OFFSETS, yaw[t], args) - sole, -HEIGHT_CLIP, HEIGHT_CLIP
                )
                check = max(check, float(np.abs(rings.ravel() - fr[F.OBS_EXTERO][s + t]).max()))
        down = fr[F.OBS_STATE][s : s + n, CONTACT] > 0.5
        last = feet.copy()
        for t in range(1, n):
            last[t, ~down[t]] = last[t - 1, ~down[t]]
        base = fr[F.BASE_POSE][s : s + n, :3].astype(np.float64)
        rows.append(np.arange(s, s + n))
        dense.append(d.reshape(n, -1))
        contact_pts.append(heading_frame(last - base[:, None], yaw).reshape(n, -1))
        vel.append(heading_frame(fr[F.BASE_VEL][s : s + n, :3].astype(np.float64), yaw))
    print(f"rings recomputed from the courses: largest difference from the logged ones {check:.5f} m")
    return np.concatenate(rows), *(np.concatenate(x).astype(np.float32) for x in (dense, contact_pts, vel))


def band(err: np.ndarray, val: np.ndarray, sel: np.ndarray, tag: str) -> str:
    """``tag`` training mean / validation mean of ``err`` over ``sel``."""
    return f"{tag} {err[~val & sel].mean():.3f}/{err[val & sel].mean():.3f}"


def info_probe(terrain: str, paths: list[str]) -> None:
    cols = (F.OBS_STATE, F.OBS_EXTERO, F.GATE, F.LABEL_MEAN["loco"], F.FOOT_POS, F.BASE_POSE, F.BASE_VEL, F.TERRAIN_LEVEL)
    fr = load(paths, cols)
    rows, dense, contact_pts, vel = extra_inputs(fr, terrain)
    proprio = np.asarray(fr[F.OBS_STATE], np.float32)
    first = np.repeat(fr.episode_start, fr.episode_length)
    hist = np.maximum(rows[:, None] + np.arange(-10, 0)[None], first[rows][:, None])
    base = np.concatenate([proprio[rows], np.asarray(fr[F.OBS_EXTERO])[rows], proprio[hist].reshape(len(rows), -1)], 1)
    keep = np.asarray(fr[F.GATE]).reshape(-1)[rows] == 0
    label = np.asarray(fr[F.LABEL_MEAN["loco"]], np.float32)[rows][keep]
    episode = fr.frame_episode()[rows][keep]
    val = np.array([episode_draw(fr.episode_meta[i], 0) < TrainConfig().val_fraction for i in episode])
    level = np.asarray(fr[F.TERRAIN_LEVEL]).reshape(-1)[rows][keep]
    print(f"{terrain}: {keep.sum()} gate-0 frames, {val.mean():.2f} of them in validation episodes")
    variants = [("rings", [])]
    if not os.environ.get("ONLY_RINGS"):
        variants += [
            ("rings + dense grid", [dense]),
            ("rings + base velocity", [vel]),
            ("rings + last contact points", [contact_pts]),
        ]
        variants += [("rings + all three", [dense, contact_pts, vel])]
    for tag, more in variants:
        torch.manual_seed(0)
        x = torch.tensor(np.concatenate([base, *more], 1)[keep])
        y, v = torch.tensor(label), torch.tensor(val)
        x = (x - x[~v].mean(0)) / x[~v].std(0).clamp_min(1e-3)
        net = mlp([x.shape[1], *WIDTHS, 12])
        opt = torch.optim.Adam(net.parameters(), 1e-3)
        train = torch.nonzero(~v).ravel()
        epochs, batch = EPOCHS, 1024
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, epochs * (len(train) // batch + 1))
        for _ in range(epochs):
            perm = train[torch.randperm(len(train))]
            for i in range(0, len(perm), batch):
                b = perm[i : i + batch]
                loss = (net(x[b]) - y[b]).abs().mean()
                opt.zero_grad()
                loss.backward()
                opt.step()
                sched.step()
        with torch.no_grad():
            full = (net(x) - y).abs().numpy()
        err = full.mean(1)
        if os.environ.get("BREAKDOWN"):
            breakdown(full[~val], proprio[rows][keep][~val])

        cells = [band(err, val, (level >= lo) & (level <= hi), f"{lo}-{hi}") for lo, hi in BANDS]
        print(f"  {tag}: all {err[~val].mean():.3f}/{err[val].mean():.3f}; levels " + ", ".join(cells), flush=True)


def breakdown(full: np.ndarray, proprio: np.ndarray) -> None:
    """The training error per joint (hip, thigh, calf) in stance and swing (the contact flag of o^p), and a
    swing leg's by swing progress (the gait clock of o^p)."""
    e = full.reshape(-1, 4, 3)
    down = proprio[:, CONTACT] > 0.5
    for name, m in (("stance", down), ("swing", ~down)):
        joints = " / ".join(f"{e[m][:, j].mean():.3f}" for j in range(3))
        print(f"    {name} legs ({m.mean():.2f} of legs): hip / thigh / calf {joints}")
    g = proprio[:, CLOCK]
    phase = (np.arctan2(g[:, 0], g[:, 4]) / (2 * np.pi)) % 1.0
    prog = ((phase[:, None] + FOOT_PHASE_OFFSETS[None]) % 1.0 - DUTY_FACTOR) / (1 - DUTY_FACTOR)
    prog[np.abs(g).sum(1) == 0] = np.nan
    cells = []
    for lo in np.arange(-1.4, 1, 0.2):  # stance runs from -DUTY_FACTOR / (1 - DUTY_FACTOR) = -1.38 to 0
        s = (prog >= lo) & (prog < lo + 0.2)
        if s.any():
            cells.append(f"{lo:+.1f}: {e[s].mean():.3f}")
    print("    by swing progress (negative: stance): " + "  ".join(cells))


def specialist(run: str, epochs: int, paths: list[str]) -> None:
    base = load_student(run)
    history = int(os.environ.get("H", base.cfg.history))
    extra = {k: tuple(v) if isinstance(v, list) else v for k, v in json.loads(os.environ.get("CFG", "{}")).items()}
    fr = load(paths, (*COLUMNS, F.TERRAIN_LEVEL))
    data = DistillData(fr, history, base.cfg.privileged)
    cfg = TrainConfig()
    train_idx, val_idx = data.episode_split(cfg.val_fraction, cfg.seed)
    ttype = np.asarray(fr[F.TERRAIN_TYPE]).reshape(-1)
    level = np.asarray(fr[F.TERRAIN_LEVEL]).reshape(-1)
    ours = torch.from_numpy(ttype == TERRAIN_TYPES.index("stairs_up"))
    train_idx, val_idx = train_idx[ours[train_idx]], val_idx[ours[val_idx]]
    student = init_student(dataclasses.replace(base.cfg, history=history, **extra), cfg.seed)
    norm = {k: v for k, v in base.state_dict().items() if k.endswith(("_mean", "_std"))}
    student.load_state_dict(norm, strict=False)
    print(f"stairs-up specialist: H {history}, {sum(p.numel() for p in student.parameters())} parameters, {epochs} epochs")
    is_val = np.zeros(len(data), bool)
    is_val[val_idx.numpy()] = True
    rows = torch.cat([train_idx, val_idx])

    @torch.no_grad()
    def report(tag: str) -> None:
        student.eval()
        err = np.full(len(data), np.nan)
        for chunk in rows.split(16384):
            b = data.batch(chunk)
            mean, _ = student(b.proprio, b.extero, b.history)
            g = b.gate[:, None]
            err[chunk.numpy()] = (mean - (g * b.wbc[0] + (1 - g) * b.loco[0])).abs().mean(1).numpy()
        ok = (data.weight.numpy() > 0) & ~np.isnan(err)
        cells = []
        for lo, hi in BANDS:
            for g in (0, 1):
                sel = ok & (level >= lo) & (level <= hi) & (data.gate.numpy() == g)
                cells.append(band(err, is_val, sel, f"{lo}-{hi} gate {g}"))
        print(f"  {tag}: " + ", ".join(cells), flush=True)

    report("before")
    fit(student, data, train_idx, val_idx, cfg, epochs, cfg.lr)
    report(f"after {epochs} epochs")


if __name__ == "__main__":
    if sys.argv[1] == "info":
        info_probe(sys.argv[2], sys.argv[3:])
    elif sys.argv[1] == "specialist":
        specialist(sys.argv[2], int(sys.argv[3]), sys.argv[4:])
    else:
        sys.exit(f"unknown probe {sys.argv[1]!r}; allowed: info, specialist")
