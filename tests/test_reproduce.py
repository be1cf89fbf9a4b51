"""tawbc-reproduce: every experiment of the paper's tables runs, is logged, is tabulated, and resumes."""

from __future__ import annotations

import json

import pytest

from tawbc_data import paper
from tawbc_data.reproduce import COMPLEX, MIXED, SIMPLE, STUDENTS, main


def test_bad_input_is_one_clear_line_and_exit_code_2(capsys):
    assert main(["--workers", "0"]) == 2
    assert capsys.readouterr().err.strip() == "tawbc-reproduce: error: --scale must be > 0 and --workers >= 1"


def test_every_method_of_the_papers_tables_is_run():
    labels = {paper.DEFAULT_LABELS[name] for name in (*SIMPLE, *COMPLEX)}
    assert set(paper.TABLE2["simple"]) | set(paper.TABLE2["complex"]) | set(paper.TABLE3) <= labels


@pytest.mark.slow
def test_the_quick_reproduction_runs_every_stage_and_resumes(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["--quick", "--out", str(out), "--workers", "2"]) == 0
    for name in STUDENTS:
        assert (out / "students" / name / "student.onnx").exists(), name
    for suite, names in (("simple", SIMPLE), ("complex", COMPLEX)):
        for name in names:
            folder = out / "eval" / suite / name
            for path in ("metrics.json", "reach_tests.parquet", "episodes/meta/info.json"):
                assert (folder / path).exists(), f"{suite}/{name}/{path}"
            assert json.loads((folder / "metrics.json").read_text())["suite"] == suite
    for name in MIXED:
        assert "mixed_course" in json.loads((out / "eval" / "mixed" / name / "metrics.json").read_text())
    report = (out / "report" / "report.md").read_text()
    for method in paper.TABLE3:  # every ablation row, with the paper's figure beside ours
        assert f"| {method} | {'ta-wbc' if method == 'TA-WBC' else 'ablation-' + method[1]} |" in report, method
    assert "| simple | Blind WBC | blind-wbc |" in report and "| complex | PL+IK | loco |" in report
    # grid data for the grid student, base-frame goals for ablation d
    grid_meta = json.loads((out / "rollouts" / "wbc-grid" / "meta" / "tawbc.json").read_text())
    assert grid_meta["env_config"]["exteroception"] == "grid"
    base_meta = json.loads((out / "rollouts" / "wbc-base-goals" / "meta" / "tawbc.json").read_text())
    assert base_meta["env_config"]["goal_sampling"] == "base"

    before = {p: p.stat().st_mtime_ns for p in out.rglob("metrics.json")}
    assert main(["--quick", "--out", str(out), "--workers", "2"]) == 0  # everything done: only the report again
    assert {p: p.stat().st_mtime_ns for p in out.rglob("metrics.json")} == before
