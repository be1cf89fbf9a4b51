"""LeRobot v3.0 writer: whole episodes to parquet with pyarrow, one atomic commit each.

Not lerobot's per-frame writer (``add_frame`` / ``save_episode``): an episode arrives as
column arrays, is validated once (names, dtypes, shapes, finite values), and is committed
as described in ``meta``: a SIGKILL at any moment leaves the dataset as of its last commit.
One writer per dataset at a time (an advisory lock on ``meta/.lock``).
"""

from __future__ import annotations

import fcntl
import io
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from tawbc_data.dataset import features as F
from tawbc_data.dataset import meta as M

# The keys of our meta file that must agree before an existing dataset takes more episodes.
SCHEMA_KEYS = ("env_config", "fps", "robot_type")
LOCK_PATH = "meta/.lock"


def to_arrow(col: np.ndarray, ft: F.Feature) -> pa.Array:
    """A feature of shape [1] is a scalar column, one of shape [N] a fixed_size_list[N]."""
    flat = pa.array(np.ascontiguousarray(col).reshape(-1))
    return flat if ft.shape == (1,) else pa.FixedSizeListArray.from_arrays(flat, ft.shape[0])


def _parquet_bytes(table: pa.Table) -> bytes:
    buf = io.BytesIO()
    # Dictionary encoding buys nothing on float samples: off, writes ran 4x faster and files
    # were smaller. LZ4 instead of snappy: the same size on these frames, writes 20 % and reads
    # 27 % faster (measured on a 5,500-frame file); lerobot and Rerun read it.
    pq.write_table(table, buf, compression="lz4", use_dictionary=False)
    return buf.getvalue()


def _read_parquet(path: Path) -> pa.Table:
    try:
        return pq.read_table(path)
    except (OSError, pa.ArrowException) as err:
        raise M.DatasetError(f"{path}: not a readable parquet file ({err})") from None


class DatasetWriter:
    """Appends episodes to the dataset at ``root``, creating it if it does not exist.

    ``dataset_meta`` (env config, fps, robot type, versions, MJCF hashes) goes into
    ``meta/tawbc.json``; an existing dataset must have the same features and the same
    ``SCHEMA_KEYS``, or opening fails with a DatasetError before anything is changed.
    """

    def __init__(self, root: str | Path, features: Mapping[str, F.Feature], dataset_meta: Mapping):
        self.root = Path(root)
        self.features = dict(features)
        self.fps = int(dataset_meta["fps"])
        self.robot_type = str(dataset_meta["robot_type"])
        if self.root.exists() and not self.root.is_dir():
            raise M.DatasetError(f"{self.root}: exists and is not a folder")
        exists = (self.root / M.INFO_PATH).exists()
        ours = (self.root / LOCK_PATH).exists()  # a writer of ours was here, maybe killed before its first commit
        if not exists and not ours and self.root.exists() and any(self.root.iterdir()):
            raise M.DatasetError(f"{self.root}: not empty and not a dataset (no {M.INFO_PATH}); choose another folder")
        if exists:
            self._check_compatible(dataset_meta)
        (self.root / "meta").mkdir(parents=True, exist_ok=True)
        self._lock = open(self.root / LOCK_PATH, "a")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise M.DatasetError(f"{self.root}: another writer is using this dataset") from None
        if exists:
            self._recover()
        else:
            for leftover in ("data", "meta/episodes"):
                self._remove_files_after(leftover, None)
            self.meta = {"version": M.TAWBC_META_VERSION, **dataset_meta, "episodes": []}
            self.tasks: list[str] = []
            self.total_frames = 0
            self.data_file, self.episodes_file = (0, 0), (0, 0)
            self.data_table: pa.Table | None = None
            self.episodes_table: pa.Table | None = None
            self.stats = None

    # ------------------------------------------------------------------ open
    def _check_compatible(self, dataset_meta: Mapping) -> None:
        info = M.read_json(self.root / M.INFO_PATH)
        M.check_info(info, self.root / M.INFO_PATH)
        want = {name: f.as_info() for name, f in self.features.items()}
        have = info["features"]
        if have != want:
            diff = sorted(set(have) ^ set(want)) or sorted(k for k in want if have[k] != want[k])
            raise M.DatasetError(
                f"{self.root / M.INFO_PATH}: the dataset has a different schema (features {', '.join(diff[:5])} differ); "
                "write to another folder"
            )
        ours = M.read_json(self.root / M.TAWBC_PATH)
        if isinstance(ours.get("env_config"), dict):  # datasets written before standing_share left env_config
            ours["env_config"] = {k: v for k, v in ours["env_config"].items() if k not in M.PER_EPISODE_ENV_KEYS}
        for key in SCHEMA_KEYS:
            if ours.get(key) != dataset_meta.get(key):
                raise M.DatasetError(
                    f"{self.root / M.TAWBC_PATH}: the dataset was collected with {key} {ours.get(key)!r}, "
                    f"this run uses {dataset_meta.get(key)!r}; write to another folder"
                )

    def _recover(self) -> None:
        """Load the committed state and drop whatever a killed writer left past it."""
        info = M.read_json(self.root / M.INFO_PATH)
        n_eps, n_frames = info["total_episodes"], info["total_frames"]
        self.meta = M.read_json(self.root / M.TAWBC_PATH)
        if len(self.meta.get("episodes", [])) < n_eps:
            raise M.DatasetError(f"{self.root / M.TAWBC_PATH}: lists fewer episodes than info.json's {n_eps}")
        self.meta["episodes"] = self.meta["episodes"][:n_eps]
        tasks_path = self.root / M.TASKS_PATH
        self.tasks = list(_read_parquet(tasks_path).to_pandas().index) if tasks_path.exists() else []
        self.total_frames = n_frames
        self.stats = None
        self.data_file, self.episodes_file = (0, 0), (0, 0)
        self.data_table = self.episodes_table = None
        if n_eps == 0:
            self._remove_files_after("data", None)
            self._remove_files_after("meta/episodes", None)
            return
        ep_files = sorted((self.root / "meta" / "episodes").glob("*/*.parquet"))
        tables = [_read_parquet(p) for p in ep_files]
        episodes = pa.concat_tables(tables).to_pydict() if tables else {"episode_index": []}
        if episodes["episode_index"][:n_eps] != list(range(n_eps)):
            raise M.DatasetError(f"{self.root / 'meta/episodes'}: episode rows do not match info.json's {n_eps} episodes")
        last = {k: v[n_eps - 1] for k, v in episodes.items()}
        if last["dataset_to_index"] != n_frames:
            raise M.DatasetError(
                f"{self.root / 'meta/episodes'}: the last episode ends at frame {last['dataset_to_index']}, "
                f"info.json says {n_frames}"
            )
        for i in range(n_eps):
            ep = {k: {s: np.asarray(episodes[f"stats/{k}/{s}"][i]) for s in M.STATS_KEYS} for k in self.features}
            self.stats = M.merge_stats(self.stats, ep)
        self.data_file = (last["data/chunk_index"], last["data/file_index"])
        self.episodes_file = (last["meta/episodes/chunk_index"], last["meta/episodes/file_index"])
        data_path = self.root / M.file_path(M.DATA_PATH, *self.data_file)
        table = _read_parquet(data_path)
        keep = np.asarray(table.column(F.INDEX)) < n_frames
        self.data_table = table.filter(pa.array(keep))
        if not keep.all():
            M.atomic_write_bytes(data_path, _parquet_bytes(self.data_table))
        ep_path = self.root / M.file_path(M.EPISODES_PATH, *self.episodes_file)
        table = _read_parquet(ep_path)
        keep = np.asarray(table.column("episode_index")) < n_eps
        self.episodes_table = table.filter(pa.array(keep))
        if not keep.all():
            M.atomic_write_bytes(ep_path, _parquet_bytes(self.episodes_table))
        self._remove_files_after("data", self.data_file)
        self._remove_files_after("meta/episodes", self.episodes_file)

    def _remove_files_after(self, folder: str, current: tuple[int, int] | None) -> None:
        for path in sorted((self.root / folder).glob("chunk-*/file-*.parquet")):
            index = (int(path.parent.name[6:]), int(path.stem[5:]))
            if current is None or index > current:
                path.unlink()

    # ------------------------------------------------------------------ write
    @property
    def total_episodes(self) -> int:
        return len(self.meta["episodes"])

    def _validate(self, columns: Mapping[str, np.ndarray]) -> int:
        given = {k for k in columns}
        expected = set(self.features) - {F.EPISODE_INDEX, F.INDEX, F.TASK_INDEX, F.TIMESTAMP, F.FRAME_INDEX}
        if given != expected:
            missing, extra = sorted(expected - given), sorted(given - expected)
            raise ValueError(f"episode columns do not match the features: missing {missing}, unexpected {extra}")
        lengths = {len(c) for c in columns.values()}
        if len(lengths) != 1 or 0 in lengths:
            raise ValueError(f"episode columns must have one non-zero length, got {sorted(lengths)}")
        n = lengths.pop()
        for name, col in columns.items():
            ft = self.features[name]
            col = np.asarray(col)
            if col.dtype != np.dtype(ft.dtype) or col.reshape(n, -1).shape[1] != int(np.prod(ft.shape)):
                shape = ", ".join(map(str, ft.shape))
                raise ValueError(f"column {name!r}: expected {ft.dtype} of shape (n, {shape}), got {col.dtype} {col.shape}")
            if col.dtype.kind == "f" and not np.isfinite(col).all():
                raise ValueError(f"column {name!r} holds NaN or inf")
        return n

    def append_episode(self, columns: Mapping[str, np.ndarray], task: str, episode_meta: Mapping) -> int:
        """Validate and commit one episode; returns its episode index."""
        n = self._validate(columns)
        ep_index, start = self.total_episodes, self.total_frames
        if task not in self.tasks:
            self.tasks.append(task)
        frame_index = np.arange(n, dtype=np.int64)
        full = {
            **columns,
            F.TIMESTAMP: (frame_index / self.fps).astype(np.float32),
            F.FRAME_INDEX: frame_index,
            F.EPISODE_INDEX: np.full(n, ep_index, np.int64),
            F.INDEX: np.arange(start, start + n, dtype=np.int64),
            F.TASK_INDEX: np.full(n, self.tasks.index(task), np.int64),
        }
        new = pa.table({name: to_arrow(np.asarray(full[name]), ft) for name, ft in self.features.items()})

        # data: append to the last file, or start the next one past the size limit
        if self.data_table is not None and self._too_big(M.DATA_PATH, self.data_file, self.data_table, new, M.DATA_FILE_SIZE_MB):
            self.data_file, self.data_table = M.next_file(*self.data_file), None
        data = new if self.data_table is None else pa.concat_tables([self.data_table, new])
        M.atomic_write_bytes(self.root / M.file_path(M.DATA_PATH, *self.data_file), _parquet_bytes(data))

        stats = M.episode_stats(full)
        row = {
            "episode_index": [ep_index],
            "tasks": [[task]],
            "length": [n],
            "data/chunk_index": [self.data_file[0]],
            "data/file_index": [self.data_file[1]],
            "dataset_from_index": [start],
            "dataset_to_index": [start + n],
        }
        if self.episodes_table is not None:
            rows = self.episodes_table
            if self._too_big(M.EPISODES_PATH, self.episodes_file, rows, None, M.EPISODES_FILE_SIZE_MB):
                self.episodes_file, self.episodes_table = M.next_file(*self.episodes_file), None
        row["meta/episodes/chunk_index"] = [self.episodes_file[0]]
        row["meta/episodes/file_index"] = [self.episodes_file[1]]
        for name, s in stats.items():
            for key in M.STATS_KEYS:
                row[f"stats/{name}/{key}"] = [s[key].tolist()]
        ep_row = pa.table(row)
        episodes = ep_row if self.episodes_table is None else pa.concat_tables([self.episodes_table, ep_row])
        M.atomic_write_bytes(self.root / M.file_path(M.EPISODES_PATH, *self.episodes_file), _parquet_bytes(episodes))

        tasks = pd.DataFrame({"task_index": np.arange(len(self.tasks), dtype=np.int64)}, index=pd.Index(self.tasks))
        buf = io.BytesIO()
        tasks.to_parquet(buf)
        M.atomic_write_bytes(self.root / M.TASKS_PATH, buf.getvalue())
        entry = {"episode_index": ep_index, "length": n, "task": task, **episode_meta}
        meta = {**self.meta, "episodes": [*self.meta["episodes"], entry]}
        M.atomic_write_json(self.root / M.TAWBC_PATH, meta)
        merged = M.merge_stats(self.stats, stats)
        M.atomic_write_json(self.root / M.STATS_PATH, M.stats_json(merged))
        info = M.make_info(self.features, self.fps, ep_index + 1, start + n, len(self.tasks), self.robot_type)
        M.atomic_write_json(self.root / M.INFO_PATH, info)  # the commit point

        self.data_table, self.episodes_table, self.meta, self.stats = data, episodes, meta, merged
        self.total_frames = start + n
        return ep_index

    def _too_big(self, template: str, index: tuple[int, int], table: pa.Table, new: pa.Table | None, limit_mb: float) -> bool:
        """lerobot's rule: roll over when the file plus the new rows would reach the limit."""
        size_mb = (self.root / M.file_path(template, *index)).stat().st_size / 1e6
        extra = 0.0 if new is None else size_mb / max(table.num_rows, 1) * new.num_rows
        return size_mb + extra >= limit_mb

    def close(self) -> None:
        if not self._lock.closed:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()

    def __enter__(self) -> DatasetWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
