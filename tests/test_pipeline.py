"""tawbc-run, the main job: runs and reports; bad input gets one line and exit code 2."""

from __future__ import annotations

from tawbc_data.pipeline import main


def test_main_job_runs_a_short_episode_and_reports(capsys):
    assert main(["--episodes", "1", "--seconds", "0.5", "--terrain", "stairs_up", "--level", "3"]) == 0
    out = capsys.readouterr().out
    assert "falls                                   0" in out
    assert "control steps                           25" in out


def test_bad_input_is_one_clear_line_and_exit_code_2(capsys):
    assert main(["--terrain", "lava"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "tawbc-run: error: terrain 'lava' is unknown; allowed: course, flat, slope_up, slope_down, stairs_up, stairs_down, steps"
    ]
    assert main(["--episodes", "0"]) == 2
