"""tawbc-eval end to end on a tiny scale, and its bad-input errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tawbc_data.dataset import features as F
from tawbc_data.dataset import reach_tests
from tawbc_data.evaluate import _markdown, fallen_episodes, main, run_episode
from tawbc_data.sim.env import B2Z1Env, EnvConfig


@pytest.mark.slow
def test_eval_writes_the_papers_metrics(tmp_path):
    out = tmp_path / "ev"
    code = main(["--policy", "wbc", "--terrain", "flat", "--levels", "0-1", "--episodes", "2", "--targets-per-episode", "1",
                 "--workspace", "--targets", "8", "--bottle", "3", "--log", "--out", str(out)])  # fmt: skip
    assert code == 0
    result = json.loads((out / "metrics.json").read_text())
    cell = result["cells"]["flat"]["0"]
    for key in ("E_v", "E_yaw", "E_eep", "E_eeo", "success", "r_c", "pitch_range", "E_v_se", "E_eep_se"):
        assert key in cell and cell[key] >= 0
    assert cell["episodes"] == 2 and result["l_ter"]["flat"] in (-1, 0, 1)
    assert result["V_w_s"]["targets"] == 8 and result["V_w_s"]["volume"] >= 0
    assert result["bottle"]["targets"] == 3 and 0 <= result["bottle"]["reached"] <= 3
    assert "| flat | 0 |" in (out / "metrics.md").read_text()

    # the reach tests are logged: their rows give V_w again, and no goal swap counts as a hit
    cols = reach_tests.read(out / reach_tests.FILE_NAME)
    assert list(cols["mode"]).count("standing") == 8 and list(cols["mode"]).count("bottle") == 3
    standing = cols["mode"] == "standing"
    assert reach_tests.workspace(cols, standing) == result["V_w_s"]
    assert np.all(cols["pos_error"] > 1e-6)  # the error of the last frame is to the test's own goal
    # the episodes are logged: tawbc-report finds the same numbers, l_ter and V_w from the files alone
    # (the frames logged are those the metrics read; the dataset stores them as float32, which moves
    # the geodesic angles of small EE errors by a few 1e-6 rad)
    from tawbc_data.report import episode_records, method_rows, reach_records, tables

    records, problems = episode_records([out])
    assert problems == [] and len(records) == 4 and {r["suite"] for r in records} == {"simple"}
    t = tables(records)["wbc"]
    assert t["l_ter"]["flat"] == result["l_ter"]["flat"]
    for level in ("0", "1"):
        live, logged = result["cells"]["flat"][level], t["cells"]["flat"][int(level)]
        for key in ("success", "E_v", "E_yaw", "E_eep", "E_eeo", "r_c", "pitch_range"):
            assert logged[key] == pytest.approx(live[key], rel=1e-5, abs=1e-5), (level, key)
    row = method_rows(records, reach_records([out]), "simple")["wbc"]
    assert row["V_w_s"] == result["V_w_s"]["volume"] and row["V_w_w"] == result["V_w_w"]["volume"]
    assert main(["--policy", "wbc", "--terrain", "flat", "--levels", "0", "--episodes", "1", "--log", "--out", str(out)]) == 2


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--policy", "ppo"], "--policy 'ppo' is unknown"),
        (["--policy", "loco", "--terrain", "ice"], "--terrain 'ice' is unknown; allowed: mix, flat"),
        (["--policy", "loco", "--levels", "3-12"], "--levels '3-12' is out of range"),
        (["--policy", "loco", "--levels", "x"], "--levels 'x' is invalid"),
        (["--policy", "loco", "--episodes", "-1"], "--episodes -1 is out of range"),
        (["--policy", "loco", "--mixed-level", "10"], "--mixed-level 10 is out of range"),
        (["--policy", "wbc", "--student-latent", "privileged"], "--student-latent privileged is for a tawbc-distill run"),
        (["--policy", "wbc", "--loco-trot", '{"slip_speed":0.1}'], "--loco-trot sets pi_l's trot: it is for --policy loco"),
        (["--policy", "loco", "--loco-trot", '{"nope":1}'], "trot setting 'nope' is unknown"),
        (["--policy", "loco", "--loco-trot", '{"slip_speed":true}'], "trot setting 'slip_speed' must be a number"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(args, message, tmp_path, capsys):
    assert main([*args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


def test_loco_trot_reaches_every_pi_l_tawbc_eval_runs(tmp_path):
    """--loco-trot (here a higher swing) changes pi_l's episodes and its walking reach tests, and
    is recorded in metrics.json, metrics.md and the log; the same settings written another way
    give the same figures."""
    args = ["--policy", "loco", "--terrain", "flat", "--levels", "0", "--episodes", "1", "--targets-per-episode", "1"]
    high = '{"swing_clearance": 0.3}'
    assert main([*args, "--out", str(tmp_path / "own")]) == 0
    assert main([*args, "--loco-trot", high, "--log", "--out", str(tmp_path / "high")]) == 0
    assert main([*args, "--loco-trot", '{ "swing_clearance":0.30 }', "--out", str(tmp_path / "same")]) == 0
    own, hi, same = (json.loads((tmp_path / d / "metrics.json").read_text()) for d in ("own", "high", "same"))
    assert "loco_trot" not in own and hi["loco_trot"] == same["loco_trot"] == high
    assert own["cells"]["flat"]["0"]["E_v_se"] is None  # one episode has no spread: null, not a NaN token
    assert hi["cells"]["flat"]["0"]["E_v"] != own["cells"]["flat"]["0"]["E_v"]
    assert hi["cells"] == same["cells"]
    assert "swing_clearance" in (tmp_path / "high" / "metrics.md").read_text()
    log_meta = json.loads((tmp_path / "high" / "episodes" / "meta" / "tawbc.json").read_text())
    assert log_meta["evaluate"]["loco_trot"] == high

    from tawbc_data.evaluate import reach_test
    from tawbc_data.experts.trot import TrotParams

    walk = [reach_test("loco", 1, 7, "walking", loco_trot=t) for t in (None, TrotParams(swing_clearance=0.3))]
    assert walk[0][0]["pos_error"] != walk[1][0]["pos_error"]


@pytest.mark.slow
def test_the_mixed_course_reaches_then_crosses_every_terrain_type(tmp_path):
    out = tmp_path / "mixed"
    args = ["--policy", "loco", "--terrain", "flat", "--levels", "0", "--episodes", "1", "--targets-per-episode", "1"]
    assert main([*args, "--mixed-course", "1", "--mixed-level", "1", "--log", "--out", str(out)]) == 0
    mc = json.loads((out / "metrics.json").read_text())["mixed_course"]
    assert mc["episodes"] == 1 and mc["level"] == 1
    assert mc["success"] == 1.0 and mc["progress"] == 1.0  # pi_l crosses the level-1 row
    assert mc["reach"]["E_eep"] > 0 and mc["traverse"]["E_v"] > 0
    from tawbc_data.dataset import load

    frames = load(out / "episodes")
    mixed = [m for m in frames.episode_meta if m["suite"] == "mixed"]
    assert len(mixed) == 1 and mixed[0]["finished"]
    first = int(frames.episode_start[-1])
    x = frames[F.BASE_POSE][first:, 0]
    assert x[-1] - x[0] > 5 * 8.0 - 1.0  # five tiles of 8 m after the flat one's half
    assert "Mixed course (level 1" in (out / "metrics.md").read_text()
    # tawbc-report splits the logged episode into the same two segments
    from tawbc_data.report import main as report_main

    assert report_main([str(out), "--out", str(tmp_path / "rep")]) == 0
    row = next(
        line for line in (tmp_path / "rep" / "report.md").read_text().splitlines() if line.startswith("| PL+IK | loco | 1 |")
    )
    cells = [c.strip() for c in row.split("|")[1:-1]]
    assert cells[3] == "1.00"  # the table rounds to three decimals
    assert float(cells[4]) == pytest.approx(mc["reach"]["E_eep"], abs=5e-4)
    assert float(cells[6]) == pytest.approx(mc["traverse"]["E_v"], abs=5e-4)
    assert float(cells[10]) == pytest.approx(mc["traverse"]["r_c"], abs=5e-3)


@pytest.mark.slow
def test_the_mixed_course_can_start_with_the_bottle_grasps(tmp_path):
    """--mixed-reach bottle: each of the reach segment's goals lies 0.10 m above the ground in
    front of the robot once reached, and the segment's E_eep is against those goals."""
    out = tmp_path / "bottle"
    args = ["--policy", "wbc", "--terrain", "flat", "--levels", "0", "--episodes", "1", "--targets-per-episode", "1"]
    assert main([*args, "--mixed-course", "1", "--mixed-level", "1", "--mixed-reach", "bottle", "--log", "--out", str(out)]) == 0
    mc = json.loads((out / "metrics.json").read_text())["mixed_course"]
    assert mc["reach_goals"] == "bottle" and mc["reach"]["E_eep"] > 0
    assert "bottle grasps reach goals" in (out / "metrics.md").read_text()
    from tawbc_data.dataset import load
    from tawbc_data.sim.commands import BOTTLE_HEIGHT

    frames = load(out / "episodes")
    first = int(frames.episode_start[-1])
    goal, base = frames[F.EE_GOAL_WORLD][first:, :3], frames[F.BASE_POSE][first:, :3]
    course = B2Z1Env(EnvConfig(terrain="course", level=1)).course
    for t in (140, 290, 440):  # late in each of the three 3-s goals, after its 1.5 s of approach
        assert goal[t, 2] == pytest.approx(course.height(goal[t, 0], goal[t, 1]) + BOTTLE_HEIGHT, abs=0.02)
        assert 0.4 < np.hypot(*(goal[t, :2] - base[t, :2])) < 1.0  # in front, within the grasps' 0.55-0.85 m
    assert len({round(float(goal[t, 0]), 3) for t in (140, 290, 440)}) == 3  # three different grasps


def test_markdown_names_the_falls_and_what_stops_l_ter():
    def cell(success, falls, e_v, episodes=20):
        return {"E_v": e_v, "E_yaw": 0.05, "E_eep": 0.03, "E_eeo": 0.1, "success": success, "r_c": 1.0, "pitch_range": 0.2,
                "episodes": episodes, "falls": falls, "success_ci95": [0.76, 0.99]}  # fmt: skip

    results = {"policy": "loco", "seed": 1, "episodes": 20, "cells": {
        "stairs_up": {"0": {**cell(1.0, 0, 0.05), "E_v_se": 0.0042, "E_eep_se": 0.0011},
                      "1": {**cell(0.95, 1, 0.06), "fallen": [{"seed": 9, "friction": 0.4512}]},
                      "2": cell(1.0, 0, 0.05)},
        "steps": {"0": cell(1.0, 0, 0.05), "1": cell(1.0, 0, 0.104)},
        "flat": {"0": cell(1.0, 0, 0.05)},
    }, "l_ter": {"stairs_up": 0, "steps": 0, "flat": 0}}  # fmt: skip
    md = _markdown(results)
    assert "| stairs_up | 1 | 0.060 | 0.050 | 0.030 | 0.100 | 0.95 | 1 of 20 | 0.76-0.99 |" in md  # no s.e. recorded
    assert "| stairs_up | 0 | 0.050 ± 0.004 | 0.050 | 0.030 ± 0.001 | 0.100 | 1.00 | 0 of 20 |" in md
    assert "| stairs_up | 0 | level 1: 1 of 20 fell (friction 0.45) |" in md
    assert "| steps | 0 | level 1: E_v 0.104 |" in md
    assert "| flat | 0 | - |" in md


class _Policy:
    """Zero actions (the default posture) or, with ``flail``, full-scale targets switching every 10 steps."""

    name = "scripted"

    def __init__(self, flail: bool):
        self.flail, self.t = flail, 0

    def reset(self, n):
        self.t = 0

    def act(self, obs, infos):
        self.t += 1
        a = np.full((1, 12), 4.0 * (1 if (self.t // 10) % 2 else -1) * self.flail, np.float32)
        return a, np.ones_like(a)


def test_fallen_episodes_name_their_seed_and_physics():
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, episode_length_s=0.5))
    logs = [run_episode(env, _Policy(flail=True), 3), run_episode(env, _Policy(flail=False), 4)]
    assert [lg.fell for lg in logs] == [True, False] and len(logs[0].command) < env.max_steps
    env.reset(seed=3)
    assert fallen_episodes(logs) == [{"seed": 3, "frames": len(logs[0].command), **env.physics_params}]
