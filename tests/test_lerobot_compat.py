"""Our datasets in the ecosystem's own readers: lerobot's LeRobotDataset and Rerun's LeRobotReader."""

from __future__ import annotations

import json
import os

import numpy as np
import pyarrow.parquet as pq
from lerobot_compat import lerobot_dataset_class

from tawbc_data.dataset import features as F
from tawbc_data.dataset import load


def test_lerobot_loads_the_same_values_we_wrote(small_dataset):
    LeRobotDataset = lerobot_dataset_class()
    ds = LeRobotDataset("local/tawbc-test", root=os.path.abspath(small_dataset))
    ours = load(small_dataset)
    assert len(ds) == len(ours)
    assert ds.num_episodes == len(ours.episode_length)
    assert ds.fps == F.FPS
    for i in range(len(ds)):
        item = ds[i]
        for name in ours.columns:
            got = item[name].numpy()
            want = ours[name][i]
            assert got.dtype == want.dtype, name
            np.testing.assert_array_equal(got.reshape(np.shape(want)), want, err_msg=f"{name} at frame {i}")
        assert item["task"] == ours.episode_meta[int(ours[F.EPISODE_INDEX][i])]["task"]
    # lerobot's view of the schema is the one we declared
    info = json.loads((small_dataset / "meta" / "info.json").read_text())
    for name, ft in ds.meta.features.items():
        assert list(ft["shape"]) == info["features"][name]["shape"]
        assert ft["dtype"] == info["features"][name]["dtype"]


def test_rerun_lerobot_reader_reads_every_episode(small_dataset, tmp_path):
    import rerun as rr

    os.environ.setdefault("RUST_LOG", "error")
    reader = rr.experimental.LeRobotReader(str(small_dataset))
    ours = load(small_dataset)
    assert list(reader.episodes()) == list(range(len(ours.episode_length)))
    ep = 1
    path = tmp_path / "ep.rrd"
    reader.stream(ep).write_rrd(str(path), application_id="tawbc-test", recording_id="ep1")
    start, n = ours.episode_start[ep], ours.episode_length[ep]
    rows = {}
    for chunk in rr.chunk.RrdReader(str(path)).stream():
        batch = chunk.to_record_batch()
        if chunk.entity_path == "/action" and "Scalars:scalars" in batch.schema.names:
            frame = batch.column("frame_index").to_numpy()
            values = np.array(batch.column("Scalars:scalars").to_pylist())
            rows.update(zip(frame.tolist(), values, strict=True))
    assert sorted(rows) == list(range(n))
    np.testing.assert_allclose(np.stack([rows[i] for i in range(n)]), ours[F.ACTION][start : start + n], rtol=1e-6)


def test_vector_features_are_fixed_size_lists(small_dataset):
    schema = pq.read_schema(small_dataset / "data" / "chunk-000" / "file-000.parquet")
    assert str(schema.field(F.ACTION).type) == "fixed_size_list<element: float>[12]"
    assert str(schema.field(F.GATE).type) == "float"
    assert str(schema.field(F.CONTACT).type) == "fixed_size_list<element: bool>[4]"


def test_lerobot_history_matches_ours(small_dataset):
    """lerobot's delta_timestamps history (clamped at episode starts) equals Frames.history."""
    LeRobotDataset = lerobot_dataset_class()
    deltas = {F.OBS_STATE: [-k / F.FPS for k in range(10, 0, -1)]}
    ds = LeRobotDataset("local/tawbc-test", root=os.path.abspath(small_dataset), delta_timestamps=deltas)
    ours = load(small_dataset).history(F.OBS_STATE, 10)
    for i in range(len(ds)):
        np.testing.assert_array_equal(ds[i][F.OBS_STATE].numpy(), ours[i], err_msg=f"frame {i}")
