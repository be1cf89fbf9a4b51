"""tawbc-run, the main job: every stage runs and leaves its outputs; bad input exits with 2."""

from __future__ import annotations

import json

import pytest

from tawbc_data.pipeline import main


def test_bad_input_is_one_clear_line_and_exit_code_2(capsys):
    assert main(["--scale", "0"]) == 2
    assert capsys.readouterr().err.strip() == "tawbc-run: error: --scale must be > 0 and --workers >= 1"


@pytest.mark.slow
def test_the_quick_main_job_runs_every_stage(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["--quick", "--out", str(out), "--workers", "1"]) == 0
    expected = [
        "rollouts/wbc/meta/info.json",
        "rollouts/loco/meta/info.json",
        "student/model.safetensors",
        "student/student.onnx",
    ]
    expected += [
        "eval/student/metrics.json",
        "eval/wbc/metrics.json",
        "eval/loco/metrics.json",
        "report.md",
        "student_episode.rrd",
    ]
    for path in expected:
        assert (out / path).exists(), path
    report = (out / "report.md").read_text()
    for name in ("| student |", "| wbc |", "| loco |"):
        assert name in report
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["results"]) == {"student", "wbc", "loco"}
    assert "tawbc-run: done" in capsys.readouterr().out
