"""tawbc-report: the paper's metrics from the logs alone, and what happens with missing features."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tawbc_data import metrics as M
from tawbc_data.dataset import DatasetWriter, load
from tawbc_data.dataset import features as F
from tawbc_data.dataset.episode import WRITER_COLUMNS
from tawbc_data.report import main, tables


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
    assert "| wbc | complex | 3 |" in (tmp_path / "rep" / "report.md").read_text()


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
    assert "E_eeo not computed" in text and "| wbc | complex | 3 |" in text


def test_no_dataset_is_one_clear_error(tmp_path, capsys):
    assert main([str(tmp_path), "--out", str(tmp_path / "rep")]) == 1
    assert "holds no dataset" in capsys.readouterr().err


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


def _reach_rows(policy: str, suite: str, mode: str, points, reached) -> list[dict]:
    rows = []
    for i, (p, ok) in enumerate(zip(points, reached, strict=True)):
        row = {"policy": policy, "suite": suite, "mode": mode, "terrain": "flat", "level": 0, "seed": i}
        row.update({f"target_s_{a}": float(v) for a, v in zip("xyz", p, strict=True)})
        row.update({f"target_w_{a}": float(v) for a, v in zip("xyz", p, strict=True)})
        row.update(pos_error=0.01 if ok else 0.2, rot_error=0.1, hit=bool(ok), arm_contact=False, fell=False)
        rows.append(row)
    return rows


def test_workspace_from_reach_logs_is_the_hull_of_the_reached_targets(tmp_path):
    """Known geometry: the reached targets are the corners and centre of a 0.5 m cube, the
    missed ones lie far outside it; V_w must be the cube's volume, whatever the misses."""
    from tawbc_data.dataset import reach_tests
    from tawbc_data.report import method_rows, reach_records

    corners = np.array([[x, y, z] for x in (0, 0.5) for y in (0, 0.5) for z in (0, 0.5)])
    far = np.array([[3.0, 0, 0], [0, -4.0, 0], [0, 0, 5.0]])
    points = np.concatenate([corners, [[0.25, 0.25, 0.25]], far])
    ok = [True] * 9 + [False] * 3
    rows = _reach_rows("ta-wbc", "simple", "standing", points, ok)
    rows += _reach_rows("ta-wbc", "simple", "walking", corners[:4] * [1, 1, 0] + [0, 0, 0.1], [True] * 4)  # flat: no volume
    (tmp_path / "ev").mkdir()
    reach_tests.write(tmp_path / "ev" / reach_tests.FILE_NAME, rows)
    reach = reach_records([tmp_path])
    assert set(reach) == {("ta-wbc", "simple", "standing"), ("ta-wbc", "simple", "walking")}
    row = method_rows([], reach, "simple")["ta-wbc"]
    assert row["V_w_s"] == pytest.approx(0.125) and row["V_w_s_reached"] == "9/12"
    assert row["V_w_w"] == 0.0
    # an evaluation folder without episodes still reports its reach tests, in the paper's layout
    assert main([str(tmp_path / "ev"), "--out", str(tmp_path / "rep")]) == 0
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "| simple | TA-WBC | ta-wbc | 0.125 (0.884) | 0.000 (0.847) |" in text
    assert (tmp_path / "rep" / "reach_hulls_simple.png").exists()
    assert "simple,TA-WBC,ta-wbc,0.125" in (tmp_path / "rep" / "paper_tables.csv").read_text()


def test_labels_name_the_papers_rows_and_bad_labels_get_one_error(small_dataset, tmp_path, capsys):
    assert main([str(small_dataset), "--out", str(tmp_path / "rep"), "--label", "wbc=PL+IK"]) == 0
    text = (tmp_path / "rep" / "report.md").read_text()
    assert "| complex | PL+IK | wbc |" in text and "(0.082)" in text  # the paper's E_v of PL+IK, complex terrain
    assert main([str(small_dataset), "--out", str(tmp_path / "rep"), "--label", "wbc"]) == 2
    assert "--label 'wbc' is invalid" in capsys.readouterr().err


def test_datasets_of_different_format_versions_are_one_error(small_dataset, tmp_path, capsys):
    import shutil

    from tawbc_data.dataset.meta import TAWBC_PATH, read_json

    other = tmp_path / "old"
    shutil.copytree(small_dataset, other)
    meta = read_json(other / TAWBC_PATH)
    (other / TAWBC_PATH).write_text(json.dumps({**meta, "version": 0}))
    assert main([str(small_dataset), str(other), "--out", str(tmp_path / "rep")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(other / TAWBC_PATH) in err[0] and "format versions" in err[0]


def test_a_damaged_reach_log_is_one_error_naming_it(tmp_path, capsys):
    from tawbc_data.dataset import reach_tests

    (tmp_path / "ev").mkdir()
    (tmp_path / "ev" / reach_tests.FILE_NAME).write_bytes(b"PAR1 not really")
    assert main([str(tmp_path / "ev"), "--out", str(tmp_path / "rep")]) == 1
    assert f"{tmp_path / 'ev' / reach_tests.FILE_NAME}: not a readable reach-test log" in capsys.readouterr().err


def test_a_mixed_course_fall_counts_in_the_segment_it_ended():
    from tawbc_data.report import _mixed_segments

    def columns(n: int, walk_from: int | None) -> dict[str, np.ndarray]:
        command = np.zeros((n, 2))
        if walk_from is not None:
            command[walk_from:, 0] = 0.5
        still = np.tile([0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0], (n, 1))
        return {F.BASE_COMMAND: command, F.BASE_POSE: still, F.BASE_VEL: np.zeros((n, 6))}

    fell_reaching = _mixed_segments(columns(40, None), {"fell": True}, finished=False)
    assert fell_reaching["reach"]["fell"] and "traverse" not in fell_reaching
    fell_walking = _mixed_segments(columns(40, 25), {"fell": True}, finished=False)
    assert not fell_walking["reach"]["fell"] and fell_walking["traverse"]["fell"]
    assert fell_walking["reach"]["frames"] == 25 and fell_walking["traverse"]["frames"] == 15
    assert fell_walking["traverse"]["sum_E_v"] == pytest.approx(15 * 0.5)  # standing still against 0.5 m/s
