"""Read collected datasets into column arrays for training and analysis.

``load(paths)`` takes dataset folders, or folders holding datasets at any depth (for
example ``rollouts/``), and returns one ``Frames``: each requested feature as a numpy array
over all committed frames of all datasets, and an episode table. Everything is checked
against ``meta/info.json`` on the way in (files present and readable, column types and
shapes, contiguous indices); a problem raises one DatasetError that names the file.

Reading is pyarrow column reads straight into numpy, with no per-frame Python work:
``benchmarks/dataset_io.py`` times it against lerobot's DataLoader.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from tawbc_data.dataset import features as F
from tawbc_data.dataset import meta as M

HISTORY = 10  # H: proprioceptive frames the adaptation encoder sees


def find_datasets(path: str | Path) -> list[Path]:
    """``path`` itself if it is a dataset, else every dataset below it (sorted)."""
    path = Path(path)
    if not path.exists():
        raise M.DatasetError(f"{path}: no such folder")
    if (path / M.INFO_PATH).exists():
        return [path]
    found = sorted(p.parent.parent for p in path.rglob("meta/info.json"))
    if not found:
        raise M.DatasetError(f"{path}: holds no dataset (no meta/info.json below it)")
    return found


def _feature_type(ft: dict) -> pa.DataType:
    base = pa.from_numpy_dtype(np.dtype(ft["dtype"]))
    shape = ft["shape"]
    return base if shape == [1] else pa.list_(base, int(np.prod(shape)))


def column_to_numpy(col: pa.ChunkedArray, ft: dict) -> np.ndarray:
    arr = col.combine_chunks()
    if ft["shape"] == [1]:
        return arr.to_numpy(zero_copy_only=False)
    return arr.flatten().to_numpy(zero_copy_only=False).reshape(len(arr), *ft["shape"])


class Dataset:
    """One dataset on disk: its metadata, and its committed frames on request."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        self.info = M.read_json(self.root / M.INFO_PATH)
        M.check_info(self.info, self.root / M.INFO_PATH)
        self.features: dict[str, dict] = self.info["features"]
        self.total_episodes, self.total_frames = self.info["total_episodes"], self.info["total_frames"]
        tawbc_path = self.root / M.TAWBC_PATH
        self.meta = M.read_json(tawbc_path) if tawbc_path.exists() else {}
        if self.meta and len(self.meta.get("episodes", [])) < self.total_episodes:
            raise M.DatasetError(f"{tawbc_path}: lists fewer episodes than info.json's {self.total_episodes}")
        self.episodes = self._episodes()

    def _episodes(self) -> dict[str, np.ndarray]:
        """The committed rows of meta/episodes, checked for contiguity."""
        n = self.total_episodes
        cols = ["episode_index", "length", "dataset_from_index", "dataset_to_index", "data/chunk_index", "data/file_index"]
        paths = sorted((self.root / "meta" / "episodes").glob("*/*.parquet"))
        if n and not paths:
            raise M.DatasetError(f"{self.root / 'meta/episodes'}: missing; info.json lists {n} episodes")
        tables = []
        for p in paths:
            try:
                tables.append(pq.read_table(p, columns=cols))
            except (OSError, pa.ArrowException, KeyError) as err:
                raise M.DatasetError(f"{p}: not a readable episodes file ({err})") from None
        table = pa.concat_tables(tables) if tables else None
        out = {c: (np.asarray(table.column(c))[:n] if table else np.zeros(0, np.int64)) for c in cols}
        if len(out["episode_index"]) < n or not np.array_equal(out["episode_index"], np.arange(n)):
            raise M.DatasetError(f"{self.root / 'meta/episodes'}: episode rows do not match info.json's {n} episodes")
        starts = np.concatenate([[0], out["dataset_to_index"][:-1]]) if n else out["dataset_from_index"]
        if n and (
            not np.array_equal(out["dataset_from_index"], starts)
            or not np.array_equal(out["dataset_to_index"] - out["dataset_from_index"], out["length"])
            or out["dataset_to_index"][-1] != self.total_frames
        ):
            raise M.DatasetError(f"{self.root / 'meta/episodes'}: frame ranges are not contiguous or disagree with info.json")
        return out

    def data_files(self) -> list[Path]:
        """The data files that hold committed frames, in order."""
        ep = self.episodes
        pairs = sorted(set(zip(ep["data/chunk_index"].tolist(), ep["data/file_index"].tolist(), strict=True)))
        return [self.root / M.file_path(M.DATA_PATH, c, f) for c, f in pairs]

    def read(self, names: Sequence[str] | None = None) -> dict[str, np.ndarray]:
        """Columns over all committed frames; every feature when ``names`` is None."""
        names = list(self.features) if names is None else list(names)
        for name in names:
            if name not in self.features:
                raise M.DatasetError(f"{self.root / M.INFO_PATH}: has no feature {name!r}")
        want = list(dict.fromkeys([*names, F.INDEX, F.EPISODE_INDEX, F.FRAME_INDEX]))
        parts: dict[str, list[np.ndarray]] = {n: [] for n in want}
        got = 0
        for path in self.data_files():
            table = self._read_file(path, want)
            index = np.asarray(table.column(F.INDEX))
            keep = int(np.searchsorted(index, self.total_frames))  # rows past the commit point are ignored
            table = table.slice(0, keep)
            for n in want:
                parts[n].append(column_to_numpy(table.column(n), self.features[n]))
            got += keep
        if got != self.total_frames:
            raise M.DatasetError(f"{self.root / 'data'}: holds {got} committed frames, info.json says {self.total_frames}")
        cols = {n: _join(p) if p else np.zeros((0, *self.features[n]["shape"])) for n, p in parts.items()}
        self._check_indices(cols)
        return {n: cols[n] for n in names}

    def _read_file(self, path: Path, names: list[str]) -> pa.Table:
        try:
            pf = pq.ParquetFile(path, pre_buffer=False)
        except FileNotFoundError:
            raise M.DatasetError(f"{path}: missing; meta/episodes refers to it") from None
        except (OSError, pa.ArrowException) as err:
            raise M.DatasetError(f"{path}: not a readable parquet file ({err})") from None
        schema = pf.schema_arrow
        for n in names:
            if n not in schema.names:
                raise M.DatasetError(f"{path}: column {n!r} is missing")
            want = _feature_type(self.features[n])
            if not schema.field(n).type.equals(want):
                raise M.DatasetError(f"{path}: column {n!r} is {schema.field(n).type}, info.json declares {want}")
        try:
            return pf.read(columns=names)
        except (OSError, pa.ArrowException) as err:
            raise M.DatasetError(f"{path}: not a readable parquet file ({err})") from None

    def _check_indices(self, cols: dict[str, np.ndarray]) -> None:
        n = self.total_frames
        ep = self.episodes
        expected_ep = np.repeat(np.arange(self.total_episodes), ep["length"])
        expected_frame = np.arange(n) - np.repeat(ep["dataset_from_index"], ep["length"])
        for name, want in ((F.INDEX, np.arange(n)), (F.EPISODE_INDEX, expected_ep), (F.FRAME_INDEX, expected_frame)):
            if not np.array_equal(cols[name], want):
                raise M.DatasetError(f"{self.root / 'data'}: column {name!r} is not contiguous with meta/episodes")


@dataclass
class Frames:
    """Columns over the frames of one or more datasets, and where each episode lies in them."""

    columns: dict[str, np.ndarray]
    episode_start: np.ndarray  # first row of each episode
    episode_length: np.ndarray
    episode_meta: list[dict] = field(default_factory=list)  # meta/tawbc.json's entry, plus "dataset"
    datasets: list[Path] = field(default_factory=list)

    def __len__(self) -> int:
        return int(self.episode_length.sum())

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def frame_episode(self) -> np.ndarray:
        """Row -> episode number (in ``episode_meta``) of every frame."""
        return np.repeat(np.arange(len(self.episode_length)), self.episode_length)

    def history(self, name: str = F.OBS_STATE, length: int = HISTORY) -> np.ndarray:
        """(N, length, D): the paper's h_t = [x_{t-H}, ..., x_{t-1}] for every frame t, oldest
        first, without frame t itself. Before an episode's first frame the history repeats
        that frame (the state the robot started in), so no history crosses episodes."""
        x = self.columns[name]
        rows = np.arange(len(x))[:, None] + np.arange(-length, 0)[None, :]
        first = np.repeat(self.episode_start, self.episode_length)[:, None]
        return x[np.maximum(rows, first)]


def _join(parts: list[np.ndarray]) -> np.ndarray:
    """Concatenate, without a copy when there is one part."""
    return parts[0] if len(parts) == 1 else np.concatenate(parts)


def load(paths: str | Path | Iterable[str | Path], names: Sequence[str] | None = None) -> Frames:
    """Every committed frame of every dataset under ``paths``; all must share one schema."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    roots = [r for p in paths for r in find_datasets(p)]
    datasets = [Dataset(r) for r in roots]
    first = datasets[0]
    for ds in datasets[1:]:
        if ds.features != first.features:
            diff = sorted(k for k in set(ds.features) | set(first.features) if ds.features.get(k) != first.features.get(k))
            raise M.DatasetError(
                f"{ds.root / M.INFO_PATH}: schema differs from {first.root / M.INFO_PATH} (features {', '.join(diff[:5])})"
            )
    parts = [ds.read(names) for ds in datasets]
    columns = {k: _join([p[k] for p in parts]) for k in parts[0]}
    lengths = np.concatenate([ds.episodes["length"] for ds in datasets]).astype(np.int64)
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)
    episode_meta = []
    for ds in datasets:
        entries = ds.meta.get("episodes", [{}] * ds.total_episodes)[: ds.total_episodes]
        episode_meta += [{**e, "dataset": str(ds.root)} for e in entries]
    return Frames(columns, starts, lengths, episode_meta, roots)
