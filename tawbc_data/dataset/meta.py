"""LeRobot v3.0 metadata: the layout, info.json, stats, and the toolkit's own meta file.

Layout (what lerobot 0.4 writes and reads)::

    meta/info.json                              codebase_version, fps, totals, features, chunking
    meta/stats.json                             per-feature min / max / mean / std / count
    meta/tasks.parquet                          task string (index) -> task_index
    meta/episodes/chunk-XXX/file-YYY.parquet    one row per episode: length, frame range, file, stats
    data/chunk-XXX/file-YYY.parquet             the frames, episodes back to back
    meta/tawbc.json                             ours (lerobot ignores it): env config, MJCF hashes,
                                                versions, per-episode seed, driver, terrain

Commit protocol (what makes a kill at any moment harmless): a completed episode is written
as new versions of the last data and episodes files (each to a temporary file, fsynced,
then renamed over the old one), then the tasks, our meta and the stats, and last info.json,
whose totals are the commit point. Rows past those totals belong to an episode that was
never committed: readers (ours, and lerobot, which stops at ``total_frames``) ignore them,
and the writer drops them when it opens the dataset again.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

CODEBASE_VERSION = "v3.0"
TAWBC_META_VERSION = 1
CHUNKS_SIZE = 1000  # files per chunk folder, as lerobot
# A data file rolls over past this size (lerobot's default is 100 MB). Each commit rewrites
# the last file, so the write amplification is about half the file size over the episode
# size: 8 MB keeps it near 2x for 1000-frame episodes (about 2 MB each).
DATA_FILE_SIZE_MB = 8
EPISODES_FILE_SIZE_MB = 8

INFO_PATH = "meta/info.json"
STATS_PATH = "meta/stats.json"
TASKS_PATH = "meta/tasks.parquet"
TAWBC_PATH = "meta/tawbc.json"
# env settings each episode's metadata records, so they may differ within a dataset (a DAgger aggregate holds
# rounds drawn with other command shares) and stay out of its env_config
PER_EPISODE_ENV_KEYS = ("terrain", "level", "seed", "standing_share")
DATA_PATH = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
EPISODES_PATH = "meta/episodes/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
STATS_KEYS = ("min", "max", "mean", "std", "count")


class DatasetError(Exception):
    """A dataset that cannot be read or written as asked: the message names the file and the problem."""


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that a crash leaves either the old or the new file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)


def atomic_write_json(path: Path, obj) -> None:
    atomic_write_bytes(path, (json.dumps(obj, indent=2) + "\n").encode())


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def read_json(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise DatasetError(f"{path}: missing") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise DatasetError(f"{path}: not valid JSON ({err})") from None


def file_path(template: str, chunk_index: int, file_index: int) -> str:
    return template.format(chunk_index=chunk_index, file_index=file_index)


def next_file(chunk_index: int, file_index: int) -> tuple[int, int]:
    """The (chunk, file) after this one, CHUNKS_SIZE files per chunk as lerobot numbers them."""
    file_index += 1
    if file_index >= CHUNKS_SIZE:
        return chunk_index + 1, 0
    return chunk_index, file_index


def make_info(features: dict, fps: int, total_episodes: int, total_frames: int, total_tasks: int, robot_type: str) -> dict:
    return {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": robot_type,
        "total_episodes": total_episodes,
        "total_frames": total_frames,
        "total_tasks": total_tasks,
        "chunks_size": CHUNKS_SIZE,
        "data_files_size_in_mb": DATA_FILE_SIZE_MB,
        "video_files_size_in_mb": 0,
        "fps": fps,
        "splits": {"train": f"0:{total_episodes}"},
        "data_path": DATA_PATH,
        "video_path": None,
        "features": {name: f.as_info() for name, f in features.items()},
    }


def check_info(info: dict, path: Path) -> None:
    """The fields a reader relies on, each with its type."""
    version = str(info.get("codebase_version", ""))
    if not version.startswith("v3."):
        raise DatasetError(f"{path}: codebase_version {version!r} is not supported; allowed: v3.x")
    for key in ("fps", "total_episodes", "total_frames", "total_tasks"):
        if not isinstance(info.get(key), int) or info[key] < 0:
            raise DatasetError(f"{path}: {key!r} is missing or not a non-negative integer")
    feats = info.get("features")
    if not isinstance(feats, dict) or not feats:
        raise DatasetError(f"{path}: 'features' is missing")
    for name, ft in feats.items():
        if not isinstance(ft, dict) or "dtype" not in ft or not isinstance(ft.get("shape"), list):
            raise DatasetError(f"{path}: feature {name!r} lacks a dtype or a shape")


def episode_stats(columns: dict[str, np.ndarray]) -> dict[str, dict[str, np.ndarray]]:
    """min / max / mean / std / count over the frames, per feature (lerobot's episode stats)."""
    out = {}
    for name, col in columns.items():
        x = col.reshape(len(col), -1).astype(np.float64)
        out[name] = {
            "min": x.min(axis=0),
            "max": x.max(axis=0),
            "mean": x.mean(axis=0),
            "std": x.std(axis=0),
            "count": np.array([len(x)]),
        }
    return out


def merge_stats(a: dict | None, b: dict) -> dict:
    """Pool two sets of stats exactly: count-weighted means and the parallel variance formula."""
    if a is None:
        return b
    out = {}
    for name, sb in b.items():
        sa = a[name]
        na, nb = float(sa["count"][0]), float(sb["count"][0])
        n = na + nb
        mean = (na * sa["mean"] + nb * sb["mean"]) / n
        var = (na * (sa["std"] ** 2 + (sa["mean"] - mean) ** 2) + nb * (sb["std"] ** 2 + (sb["mean"] - mean) ** 2)) / n
        out[name] = {
            "min": np.minimum(sa["min"], sb["min"]),
            "max": np.maximum(sa["max"], sb["max"]),
            "mean": mean,
            "std": np.sqrt(np.maximum(var, 0.0)),
            "count": np.array([int(n)]),
        }
    return out


def stats_json(stats: dict | None) -> dict:
    return {} if stats is None else {name: {k: np.asarray(v).tolist() for k, v in s.items()} for name, s in stats.items()}
