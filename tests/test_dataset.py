"""The LeRobot v3.0 writer and reader on synthetic episodes: round trip, commits, bad input."""

from __future__ import annotations

import json
import os

import numpy as np
import pyarrow.parquet as pq
import pytest

from tawbc_data.dataset import Dataset, DatasetError, DatasetWriter, load
from tawbc_data.dataset import features as F
from tawbc_data.dataset import meta as M
from tawbc_data.dataset.episode import WRITER_COLUMNS

FEATURES = F.features("rings")
META = {"fps": F.FPS, "robot_type": "test_robot", "env_config": {"action_scale": 0.25}}


def synthetic_episode(n: int, seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    cols = {}
    for name, ft in FEATURES.items():
        if name in WRITER_COLUMNS:
            continue
        shape = (n,) if ft.shape == (1,) else (n, *ft.shape)
        if ft.dtype == "bool":
            cols[name] = rng.random(shape) < 0.5
        elif ft.dtype == "int64":
            cols[name] = rng.integers(0, 10, shape)
        else:
            cols[name] = rng.normal(size=shape).astype(ft.dtype)
    cols[F.DONE][:] = False
    cols[F.DONE][-1] = True
    return cols


def write(root, lengths, seed=0):
    with DatasetWriter(root, FEATURES, META) as w:
        for i, n in enumerate(lengths):
            w.append_episode(synthetic_episode(n, seed + i), f"task {i % 2}", {"seed": seed + i})


def test_round_trip_values_indices_and_meta(tmp_path):
    lengths = [30, 1, 17]
    write(tmp_path / "ds", lengths)
    frames = load(tmp_path / "ds")
    assert len(frames) == sum(lengths)
    assert frames.episode_length.tolist() == lengths
    assert frames.episode_start.tolist() == [0, 30, 31]
    start = 0
    for i, n in enumerate(lengths):
        ep = synthetic_episode(n, i)
        for name, col in ep.items():
            np.testing.assert_array_equal(frames[name][start : start + n], col, err_msg=name)
        np.testing.assert_array_equal(frames[F.FRAME_INDEX][start : start + n], np.arange(n))
        assert (frames[F.EPISODE_INDEX][start : start + n] == i).all()
        start += n
    np.testing.assert_array_equal(frames[F.INDEX], np.arange(sum(lengths)))
    np.testing.assert_allclose(frames[F.TIMESTAMP][:30], np.arange(30) / F.FPS, rtol=1e-6)
    assert [m["seed"] for m in frames.episode_meta] == [0, 1, 2]
    info = json.loads((tmp_path / "ds" / M.INFO_PATH).read_text())
    assert (info["total_episodes"], info["total_frames"], info["total_tasks"]) == (3, 48, 2)
    assert info["features"][F.ACTION]["names"] == list(F.features()[F.ACTION].names)
    # the tasks file is indexed by the task string, as lerobot reads it
    import pandas as pd

    tasks = pd.read_parquet(tmp_path / "ds" / M.TASKS_PATH)
    assert tasks.loc["task 1", "task_index"] == 1


def test_stats_pool_exactly_over_episodes(tmp_path):
    write(tmp_path / "ds", [40, 25])
    stats = json.loads((tmp_path / "ds" / M.STATS_PATH).read_text())
    x = load(tmp_path / "ds")[F.OBS_STATE].astype(np.float64)
    np.testing.assert_allclose(stats[F.OBS_STATE]["mean"], x.mean(axis=0), atol=1e-9)
    np.testing.assert_allclose(stats[F.OBS_STATE]["std"], x.std(axis=0), atol=1e-9)
    np.testing.assert_allclose(stats[F.OBS_STATE]["min"], x.min(axis=0))
    assert stats[F.OBS_STATE]["count"] == [65]


def test_history_holds_the_previous_frames_padded_with_the_first_and_never_crosses_episodes(tmp_path):
    write(tmp_path / "ds", [5, 12])
    frames = load(tmp_path / "ds")
    h = frames.history(F.OBS_STATE, 10)
    x = frames[F.OBS_STATE]
    assert h.shape == (17, 10, 70)
    np.testing.assert_array_equal(h[0], np.repeat(x[:1], 10, axis=0))
    np.testing.assert_array_equal(h[4, -4:], x[0:4])  # h_t ends with frame t-1
    np.testing.assert_array_equal(h[4, :6], np.repeat(x[:1], 6, axis=0))
    np.testing.assert_array_equal(h[5], np.repeat(x[5:6], 10, axis=0))  # second episode starts fresh
    np.testing.assert_array_equal(h[16], x[6:16])


def test_files_roll_over_by_size(tmp_path, monkeypatch):
    monkeypatch.setattr(M, "DATA_FILE_SIZE_MB", 0.1)
    write(tmp_path / "ds", [100] * 5)
    files = sorted((tmp_path / "ds" / "data" / "chunk-000").glob("*.parquet"))
    assert len(files) > 1
    assert len(load(tmp_path / "ds")) == 500


def test_reopening_appends_and_uncommitted_rows_are_dropped(tmp_path):
    root = tmp_path / "ds"
    write(root, [20, 10])
    # what a writer killed after writing its data file (before info.json) leaves behind
    info = (root / M.INFO_PATH).read_text()
    with DatasetWriter(root, FEATURES, META) as w:
        w.append_episode(synthetic_episode(7, 99), "task 0", {})
    (root / M.INFO_PATH).write_text(info)
    assert len(load(root)) == 30  # readers stop at the commit point
    with DatasetWriter(root, FEATURES, META) as w:
        assert w.total_episodes == 2
        w.append_episode(synthetic_episode(5, 2), "task 0", {"seed": 2})
    frames = load(root)
    assert frames.episode_length.tolist() == [20, 10, 5]
    assert pq.read_metadata(root / "data/chunk-000/file-000.parquet").num_rows == 35
    np.testing.assert_array_equal(frames[F.ACTION][30:], synthetic_episode(5, 2)[F.ACTION])


def test_a_different_schema_or_config_fails_and_changes_nothing(tmp_path):
    root = tmp_path / "ds"
    write(root, [10])
    before = {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}
    with pytest.raises(DatasetError, match="different schema"):
        DatasetWriter(root, F.features("grid"), META)
    with pytest.raises(DatasetError, match="env_config"):
        DatasetWriter(root, FEATURES, {**META, "env_config": {"action_scale": 0.5}})
    after = {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}
    assert after == before


def test_a_second_writer_is_refused(tmp_path):
    with DatasetWriter(tmp_path / "ds", FEATURES, META):
        with pytest.raises(DatasetError, match="another writer"):
            DatasetWriter(tmp_path / "ds", FEATURES, META)


def test_bad_episode_columns_get_one_clear_error(tmp_path):
    with DatasetWriter(tmp_path / "ds", FEATURES, META) as w:
        ep = synthetic_episode(4, 0)
        with pytest.raises(ValueError, match="missing \\['action'\\]"):
            w.append_episode({k: v for k, v in ep.items() if k != F.ACTION}, "t", {})
        with pytest.raises(ValueError, match="column 'action'"):
            w.append_episode({**ep, F.ACTION: ep[F.ACTION][:, :11]}, "t", {})
        with pytest.raises(ValueError, match="NaN"):
            w.append_episode({**ep, F.ACTION: np.full((4, 12), np.nan, np.float32)}, "t", {})
        assert w.total_episodes == 0


def test_corrupt_truncated_or_missing_files_name_the_file(tmp_path):
    root = tmp_path / "ds"
    write(root, [10, 10])
    data = root / "data/chunk-000/file-000.parquet"
    good = data.read_bytes()
    data.write_bytes(good[: len(good) // 2])
    with pytest.raises(DatasetError, match=r"file-000\.parquet: not a readable parquet"):
        load(root)
    data.write_bytes(b"garbage" * 100)
    with pytest.raises(DatasetError, match=r"file-000\.parquet"):
        load(root)
    data.unlink()
    with pytest.raises(DatasetError, match=r"file-000\.parquet: missing"):
        load(root)
    data.write_bytes(good)
    info = json.loads((root / M.INFO_PATH).read_text())
    (root / M.INFO_PATH).write_text(json.dumps({**info, "total_frames": 25}))
    with pytest.raises(DatasetError, match=r"info\.json"):
        load(root)
    (root / M.INFO_PATH).write_text("{not json")
    with pytest.raises(DatasetError, match=r"info\.json: not valid JSON"):
        load(root)
    info["features"][F.ACTION]["shape"] = [11]
    (root / M.INFO_PATH).write_text(json.dumps(info))
    with pytest.raises(DatasetError, match="column 'action'"):
        load(root)
    with pytest.raises(DatasetError, match="holds no dataset"):
        load(tmp_path / "ds" / "data")


def test_load_finds_datasets_below_a_folder_and_checks_one_schema(tmp_path):
    write(tmp_path / "rollouts" / "a", [3])
    write(tmp_path / "rollouts" / "b", [4, 5], seed=10)
    frames = load(tmp_path / "rollouts")
    assert frames.episode_length.tolist() == [3, 4, 5]
    assert [os.path.basename(m["dataset"]) for m in frames.episode_meta] == ["a", "b", "b"]
    sub = load(tmp_path / "rollouts", names=[F.ACTION])
    assert set(sub.columns) == {F.ACTION}
    grid = F.features("grid")
    with DatasetWriter(tmp_path / "rollouts" / "c", grid, META) as w:
        ep = synthetic_episode(3, 0)
        ep[F.OBS_EXTERO] = np.zeros((3, 200), np.float32)
        w.append_episode(ep, "t", {})
    with pytest.raises(DatasetError, match="schema differs"):
        load(tmp_path / "rollouts")


def test_the_dataset_class_reports_counts(tmp_path):
    write(tmp_path / "ds", [6, 4])
    ds = Dataset(tmp_path / "ds")
    assert (ds.total_episodes, ds.total_frames) == (2, 10)
    assert ds.episodes["length"].tolist() == [6, 4]
