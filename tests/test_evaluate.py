"""tawbc-eval end to end on a tiny scale, and its bad-input errors."""

from __future__ import annotations

import json

import pytest

from tawbc_data.evaluate import main


@pytest.mark.slow
def test_eval_writes_the_papers_metrics(tmp_path):
    out = tmp_path / "ev"
    code = main(["--policy", "wbc", "--terrain", "flat", "--levels", "0-1", "--episodes", "2", "--targets-per-episode", "1",
                 "--workspace", "--targets", "8", "--bottle", "3", "--out", str(out)])  # fmt: skip
    assert code == 0
    result = json.loads((out / "metrics.json").read_text())
    cell = result["cells"]["flat"]["0"]
    for key in ("E_v", "E_yaw", "E_eep", "E_eeo", "success", "r_c", "pitch_range"):
        assert key in cell and cell[key] >= 0
    assert cell["episodes"] == 2 and result["l_ter"]["flat"] in (-1, 0, 1)
    assert result["V_w_s"]["targets"] == 8 and result["V_w_s"]["volume"] >= 0
    assert result["bottle"]["targets"] == 3 and 0 <= result["bottle"]["reached"] <= 3
    assert "| flat | 0 |" in (out / "metrics.md").read_text()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--policy", "ppo"], "--policy 'ppo' is unknown"),
        (["--policy", "loco", "--terrain", "ice"], "--terrain 'ice' is unknown; allowed: mix, flat"),
        (["--policy", "loco", "--levels", "3-12"], "--levels '3-12' is out of range"),
        (["--policy", "loco", "--levels", "x"], "--levels 'x' is invalid"),
        (["--policy", "loco", "--episodes", "0"], "--episodes 0 is out of range"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(args, message, tmp_path, capsys):
    assert main([*args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
