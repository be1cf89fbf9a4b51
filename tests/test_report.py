"""tawbc-report: the paper's metrics from the logs alone, and what happens with missing features."""

from __future__ import annotations

import numpy as np
import pytest

from tawbc_data import metrics as M
from tawbc_data.dataset import DatasetWriter, load
from tawbc_data.dataset import features as F
from tawbc_data.dataset.episode import WRITER_COLUMNS
from tawbc_data.report import main, pool, tables


def test_report_numbers_equal_direct_computation(small_dataset, tmp_path):
    from tawbc_data.report import episode_records

    records, problems = episode_records([small_dataset])
    assert problems == []
    result = tables(records)
    assert set(result) == {"wbc"}
    fr = load(small_dataset)
    e_eep = np.linalg.norm(fr[F.EE_POSE][:, :3].astype(np.float64) - fr[F.EE_GOAL_WORLD][:, :3], axis=1).mean()
    assert result["wbc"]["all"]["E_eep"] == pytest.approx(e_eep, rel=1e-6)
    fell = [m["fell"] for m in fr.episode_meta]
    assert result["wbc"]["all"]["success"] == pytest.approx(1 - np.mean(fell))
    # r_c pooled over contact phases of all episodes, from forces and foot velocities
    unexpected = total = 0
    for s, n in zip(fr.episode_start, fr.episode_length, strict=True):
        feet = fr[F.FOOT_POS][s : s + n].astype(np.float64).reshape(n, 4, 3)
        u, t = M.contact_phases(
            fr[F.CONTACT_FORCE][s + 1 : s + n].astype(np.float64).reshape(n - 1, 4, 3), np.diff(feet, axis=0) * F.FPS
        )
        unexpected, total = unexpected + u, total + t
    assert result["wbc"]["all"]["r_c"] == pytest.approx(100 * unexpected / total)
    assert main([str(small_dataset), "--out", str(tmp_path / "rep")]) == 0
    for name in ("report.md", "table.csv", "cells.csv", "success_vs_level.png", "tracking_errors.png", "base_pitch.png"):
        assert (tmp_path / "rep" / name).exists(), name
    assert "| wbc | 3 |" in (tmp_path / "rep" / "report.md").read_text()


def test_a_missing_feature_is_named_and_the_other_metrics_still_computed(small_dataset, tmp_path, capsys):
    fr = load(small_dataset)
    feats = {k: v for k, v in F.features().items() if k not in (F.EE_POSE,)}
    meta = {"fps": F.FPS, "robot_type": "test", "env_config": {}}
    with DatasetWriter(tmp_path / "partial", feats, meta) as w:
        for i, (s, n) in enumerate(zip(fr.episode_start, fr.episode_length, strict=True)):
            cols = {k: v[s : s + n] for k, v in fr.columns.items() if k in feats and k not in WRITER_COLUMNS}
            w.append_episode(cols, "t", {k: fr.episode_meta[i][k] for k in ("driver", "terrain", "level", "fell")})
    assert main([str(tmp_path / "partial"), "--out", str(tmp_path / "rep")]) == 0
    err = capsys.readouterr().err
    assert "E_eep not computed: feature(s) state.ee_pose missing" in err
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "E_eeo not computed" in text and "| wbc | 3 |" in text


def test_no_dataset_is_one_clear_error(tmp_path, capsys):
    assert main([str(tmp_path), "--out", str(tmp_path / "rep")]) == 1
    assert "holds no dataset" in capsys.readouterr().err


def test_pool_weights_frames_not_episodes():
    a = {"frames": 10, "fell": False, "sum_E_v": 1.0}
    b = {"frames": 30, "fell": True, "sum_E_v": 9.0}
    p = pool([a, b])
    assert p["E_v"] == pytest.approx(10.0 / 40)
    assert p["success"] == pytest.approx(0.5)
    assert np.isnan(p["r_c"])


def test_mcap_logs_give_the_same_numbers_as_the_dataset(tmp_path):
    from tawbc_data.collect import CollectConfig, collect
    from tawbc_data.report import episode_records, mcap_records

    root = tmp_path / "ds"
    collect(
        CollectConfig(driver="loco", terrain="mix", levels=(0, 3), seed=5, episode_length_s=2.0),
        root,
        2,
        mcap=True,
        progress=False,
    )
    from_dataset = tables(episode_records([root])[0])
    from_mcap = tables(mcap_records([root / "mcap"])[0])
    assert from_dataset.keys() == from_mcap.keys() == {"loco"}
    for key in ("success", "E_v", "E_yaw", "E_eep", "E_eeo", "r_c", "pitch_range", "frames", "episodes"):
        assert from_mcap["loco"]["all"][key] == pytest.approx(from_dataset["loco"]["all"][key], rel=1e-9, abs=1e-12), key
    assert from_mcap["loco"]["l_ter"] == from_dataset["loco"]["l_ter"]
    assert main([str(root / "mcap"), "--mcap", "--out", str(tmp_path / "rep")]) == 0
    assert (tmp_path / "rep" / "base_pitch.png").exists()
    assert main([str(tmp_path / "rep"), "--mcap", "--out", str(tmp_path / "rep2")]) == 1
