"""tawbc-viz: the Rerun recording of an episode, read back with Rerun's own reader."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from tawbc_data.dataset import features as F
from tawbc_data.dataset import load
from tawbc_data.sim import robot as R
from tawbc_data.sim.rotations import yaw_from_quat
from tawbc_data.sim.sensing import extero_points
from viz.cli import main


def _read(path: Path) -> dict[str, dict[str, list]]:
    """entity -> column -> values over the rows that carry a frame index (static rows left out)."""
    import rerun as rr

    out: dict[str, dict[str, list]] = {}
    for chunk in rr.chunk.RrdReader(str(path)).stream():
        batch = chunk.to_record_batch()
        if "step" not in batch.schema.names:
            continue
        cols = out.setdefault(chunk.entity_path, {})
        for name in batch.schema.names:
            cols.setdefault(name, []).extend(batch.column(name).to_pylist())
    return out


@pytest.fixture(scope="module")
def recording(small_dataset, tmp_path_factory):
    path = tmp_path_factory.mktemp("viz") / "ep1.rrd"
    assert main([str(small_dataset), "--episode", "1", "--out", str(path)]) == 0
    return path


def test_every_entity_has_one_row_per_frame(recording, small_dataset):
    frames = load(small_dataset)
    n = int(frames.episode_length[1])
    data = _read(recording)
    expected = [
        "/world/robot/trunk",
        *(f"/world/foot_rings/{leg}" for leg in R.LEGS),
        "/world/fcp",
        "/world/frame_G",
        "/world/frame_S",
        "/world/ee",
        "/world/ee_goal",
        "/world/ee_error",
        "/world/base_velocity/command",
        "/world/base_velocity/actual",
        "/world/contact_forces",
        *(f"/plots/{m}" for m in ("E_v", "E_yaw", "E_eep", "E_eeo", "gate", "reward")),
        *(f"/plots/joints/{j}" for j in R.OBS_JOINTS),
        *(f"/plots/contact/{leg}" for leg in R.LEGS),
    ]
    for entity in expected:
        assert entity in data, entity
        assert sorted(data[entity]["step"]) == list(range(n)), entity
    assert len([e for e in data if e.startswith("/world/robot/")]) == 30


def test_recorded_values_equal_the_dataset(recording, small_dataset):
    frames = load(small_dataset)
    s, n = int(frames.episode_start[1]), int(frames.episode_length[1])
    data = _read(recording)
    order = np.argsort(data["/plots/E_eep"]["step"])
    e_eep = np.array([v[0] if isinstance(v, list) else v for v in data["/plots/E_eep"]["Scalars:scalars"]])[order]
    want = np.linalg.norm(frames[F.EE_POSE][s : s + n, :3] - frames[F.EE_GOAL_WORLD][s : s + n, :3], axis=1)
    np.testing.assert_allclose(e_eep, want, atol=1e-5)
    gate = np.array([v[0] if isinstance(v, list) else v for v in data["/plots/gate"]["Scalars:scalars"]])[
        np.argsort(data["/plots/gate"]["step"])
    ]
    np.testing.assert_array_equal(gate, frames[F.GATE][s : s + n])
    # foot rings: 50 points per frame where the dataset's samples lie in the world
    fl = data["/world/foot_rings/FL"]
    t = n // 2
    row = fl["step"].index(t)
    got = np.array(fl["Points3D:positions"][row])
    base = frames[F.BASE_POSE][s + t : s + t + 1].astype(np.float64)
    feet = frames[F.FOOT_POS][s + t].reshape(1, 4, 3)
    want = extero_points(frames[F.OBS_EXTERO][s + t][None], feet, base[:, :3], yaw_from_quat(base[:, 3:]), True)[0, 0]
    np.testing.assert_allclose(got, want, atol=1e-5)
    ee = data["/world/ee"]
    got = np.array(ee["Transform3D:translation"][ee["step"].index(t)]).reshape(3)
    np.testing.assert_allclose(got, frames[F.EE_POSE][s + t, :3], atol=1e-6)


def test_rerun_verifies_the_file(recording):
    import shutil

    rerun = shutil.which("rerun") or str(Path(__import__("sys").executable).parent / "rerun")
    out = subprocess.run([rerun, "rrd", "verify", str(recording)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr


def test_a_missing_episode_gets_one_clear_error(small_dataset, tmp_path, capsys):
    assert main([str(small_dataset), "--episode", "99", "--out", str(tmp_path / "x.rrd")]) == 1
    assert "has no episode 99" in capsys.readouterr().err
    assert main([str(tmp_path), "--out", str(tmp_path / "x.rrd")]) == 1


def test_collect_streams_each_finished_episode_live(tmp_path):
    from tawbc_data.collect import main as collect_main

    live = tmp_path / "live"
    args = ["--expert", "wbc", "--episodes", "2", "--episode-seconds", "1", "--out", str(tmp_path / "ds"), "--rerun", str(live)]
    assert collect_main(args) == 0
    frames = load(tmp_path / "ds")
    for ep, n in enumerate(frames.episode_length):
        data = _read(live / f"episode_{ep:06d}.rrd")
        assert sorted(data["/plots/E_eep"]["step"]) == list(range(n))
        assert "/world/foot_rings/RR" in data


def test_eval_streams_each_episode_live(tmp_path):
    from tawbc_data.evaluate import main as eval_main

    live = tmp_path / "live"
    args = ["--policy", "loco", "--terrain", "stairs_up", "--levels", "2", "--episodes", "2", "--targets-per-episode", "1"]
    assert eval_main([*args, "--out", str(tmp_path / "eval"), "--rerun", str(live)]) == 0
    for ep in range(2):
        data = _read(live / f"episode_{ep:06d}.rrd")
        assert len(data["/plots/E_v"]["step"]) > 0
        assert "/world/robot/trunk" in data and "/world/fcp" in data
