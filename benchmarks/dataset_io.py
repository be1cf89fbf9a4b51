"""Dataset write and read speed: ours against lerobot's, on the same frames, in one run.

Frames come from a real collection (wbc drives on quasi-level ground, both experts label).
Write: our DatasetWriter (whole episodes, one atomic commit each) against lerobot 0.4.4's
``LeRobotDataset.create`` / ``add_frame`` / ``save_episode`` / ``finalize``.
Read: our ``tawbc_data.dataset.load`` of every feature into numpy plus the H = 10 history
of o^p, against iterating lerobot's ``LeRobotDataset`` with the same history
(``delta_timestamps``) through a torch DataLoader (batch 256, no worker processes: the
machine has 2 cores); the two histories are checked equal. Medians over repeats, then:

    ratio write: lerobot time / our time          (target >= 20)
    ratio read, lerobot without history: lerobot DataLoader (frames only) / ours (with history)
    ratio read: lerobot DataLoader with the history / ours   (target >= 30)

Usage: python benchmarks/dataset_io.py [--episodes 8] [--seconds 20] [--repeats 3]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from lerobot_compat import lerobot_dataset_class, patch_writer_for_numpy2

from tawbc_data.collect import CollectConfig, collect
from tawbc_data.dataset import Dataset, DatasetWriter, load
from tawbc_data.dataset import features as F
from tawbc_data.dataset.episode import WRITER_COLUMNS
from tawbc_data.dataset.reader import HISTORY


def episodes_of(frames) -> list[tuple[dict, str, dict]]:
    out = []
    for i, (s, n) in enumerate(zip(frames.episode_start, frames.episode_length, strict=True)):
        cols = {k: v[s : s + n] for k, v in frames.columns.items() if k not in WRITER_COLUMNS}
        out.append((cols, frames.episode_meta[i]["task"], {"seed": frames.episode_meta[i]["seed"]}))
    return out


def write_ours(root: Path, episodes, dataset_meta) -> float:
    start = time.perf_counter()
    with DatasetWriter(root, F.features(), dataset_meta) as w:
        for cols, task, meta in episodes:
            w.append_episode(cols, task, meta)
    return time.perf_counter() - start


def write_lerobot(root: Path, episodes) -> float:
    LeRobotDataset = lerobot_dataset_class()
    patch_writer_for_numpy2()
    feats = {k: f.as_info() for k, f in F.features().items() if k not in WRITER_COLUMNS}
    for ft in feats.values():
        ft["shape"] = tuple(ft["shape"])
    start = time.perf_counter()
    ds = LeRobotDataset.create("local/bench", fps=F.FPS, features=feats, root=root, use_videos=False)
    for cols, task, _ in episodes:
        n = len(cols[F.ACTION])
        for i in range(n):
            frame = {k: v[i : i + 1] if v.ndim == 1 else v[i] for k, v in cols.items()}
            frame["task"] = task
            ds.add_frame(frame)
        ds.save_episode()
    ds.finalize()
    return time.perf_counter() - start


def read_ours(root: Path) -> float:
    start = time.perf_counter()
    frames = load(root)
    frames.history()
    return time.perf_counter() - start


def read_lerobot(root: Path, ours: np.ndarray | None) -> float:
    """lerobot's DataLoader; with ``ours`` (our history) it also builds the H = 10 history
    (delta_timestamps on o^p) and checks it against ours on the way."""
    import torch

    LeRobotDataset = lerobot_dataset_class()
    deltas = None if ours is None else {F.OBS_STATE: [-k / F.FPS for k in range(HISTORY, 0, -1)] + [0.0]}
    start = time.perf_counter()
    ds = LeRobotDataset("local/bench", root=root, delta_timestamps=deltas)
    n = 0
    for batch in torch.utils.data.DataLoader(ds, batch_size=256, num_workers=0):
        if n == 0 and ours is not None:
            np.testing.assert_array_equal(batch[F.OBS_STATE][:, :-1].numpy(), ours[: len(batch[F.ACTION])])
        n += len(batch[F.ACTION])
    assert n == len(ds)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="tawbc-bench-"))
    try:
        source = tmp / "source"
        config = CollectConfig(driver="wbc", terrain="flat", levels=(0, 4), seed=1, episode_length_s=args.seconds)
        collect(config, source, args.episodes, progress=False)
        frames = load(source)
        history = frames.history(F.OBS_STATE, HISTORY)
        episodes = episodes_of(frames)
        dataset_meta = {k: v for k, v in Dataset(source).meta.items() if k not in ("episodes", "version")}
        n = len(frames)
        rows = {"write ours": [], "write lerobot": [], "read ours": [], "read lerobot": [], "read lerobot, no history": []}
        for r in range(args.repeats):
            for name in ("ours", "lerobot"):
                root = tmp / f"{name}{r}"
                rows[f"write {name}"].append(
                    write_ours(root, episodes, dataset_meta) if name == "ours" else write_lerobot(root, episodes)
                )
            rows["read ours"].append(read_ours(tmp / f"ours{r}"))
            rows["read lerobot"].append(read_lerobot((tmp / f"ours{r}").resolve(), history))
            rows["read lerobot, no history"].append(read_lerobot((tmp / f"ours{r}").resolve(), None))
            for name in ("ours", "lerobot"):
                shutil.rmtree(tmp / f"{name}{r}")
        print(f"{n} frames in {len(episodes)} episodes, {len(F.features())} features; medians of {args.repeats} repeats")
        print(f"{'':24s} {'s':>8s} {'frames/s':>10s}")
        med = {k: statistics.median(v) for k, v in rows.items()}
        for k, v in med.items():
            print(f"{k:24s} {v:8.3f} {n / v:10.0f}")
        print(f"ratio write: {med['write lerobot'] / med['write ours']:.1f}")
        print(f"ratio read, lerobot without history: {med['read lerobot, no history'] / med['read ours']:.1f}")
        print(f"ratio read: {med['read lerobot'] / med['read ours']:.1f}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
