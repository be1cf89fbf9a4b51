"""tawbc-collect: what every frame holds, determinism, resume, and the CLI's errors."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from conftest import SMALL_RUN

from tawbc_data.collect import CollectConfig, EpisodeSpec, collect, main, plan_episode
from tawbc_data.dataset import DatasetError, load
from tawbc_data.dataset import features as F
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import PLANAR_RELIEF, RING_RULES, B2Z1Env, frame_gate
from tawbc_data.sim.sensing import ring_relief
from tawbc_data.sim.terrain import TERRAIN_TYPES


def test_frames_hold_the_driver_action_noise_and_both_labels(small_dataset):
    fr = load(small_dataset)
    assert len(fr.episode_length) == 3
    np.testing.assert_array_equal(fr[F.ACTION_MEAN], fr[F.LABEL_MEAN["wbc"]])  # wbc drives
    np.testing.assert_allclose(fr[F.ACTION], fr[F.ACTION_MEAN] + fr[F.ACTION_NOISE], atol=1e-6)
    # pi_l labels the same states differently (pi_s bends the base toward the EE goal)
    assert np.abs(fr[F.LABEL_MEAN["wbc"]] - fr[F.LABEL_MEAN["loco"]]).max() > 0.01
    assert (fr[F.LABEL_STD["wbc"]] > 0).all() and (fr[F.LABEL_STD["loco"]] > 0).all()
    # the noise varies slowly: an OU process with tau 0.5 s has lag-1 correlation exp(-0.02 / 0.5)
    n = fr[F.ACTION_NOISE][: fr.episode_length[0]]
    lag1 = np.corrcoef(n[:-1].ravel(), n[1:].ravel())[0, 1]
    assert lag1 > 0.9
    assert 0.02 < n.std() < 0.16  # 0.02 rad / action scale 0.25 = 0.08 action units
    # one done flag per episode, on its last frame
    ends = fr.episode_start + fr.episode_length - 1
    assert np.flatnonzero(fr[F.DONE]).tolist() == ends.tolist()
    # the proprioceptive observation carries the previous executed action
    last = fr[F.OBS_STATE][1 : fr.episode_length[0], 41:53]
    np.testing.assert_allclose(last, fr[F.ACTION][: fr.episode_length[0] - 1], atol=1e-6)


def test_with_beta_one_and_one_beta_expert_that_expert_drives_everywhere(tmp_path):
    """The no-distillation ablation's DAgger mixing: pi_s acts on every mixed step, on the stairs too."""
    assert main(["--expert", "loco", "--terrain", "stairs_up", "--levels", "3", "--seed", "6", "--episode-seconds", "4",
                 "--episodes", "1", "--beta", "1", "--beta-expert", "wbc", "--out", str(tmp_path / "ds")]) == 0  # fmt: skip
    fr = load(tmp_path / "ds")
    wbc, loco = np.asarray(fr[F.LABEL_MEAN["wbc"]]), np.asarray(fr[F.LABEL_MEAN["loco"]])
    np.testing.assert_array_equal(fr[F.ACTION_MEAN], wbc)
    assert np.abs(wbc - loco).max() > 0.01  # the experts part on these frames: pi_l did not drive
    assert json.loads((tmp_path / "ds" / "meta" / "tawbc.json").read_text())["collect"]["beta_expert"] == "wbc"


def test_pi_l_trot_settings_reach_its_labels_in_the_workers_and_are_recorded(tmp_path, capsys):
    """--loco-trot changes pi_l's labels (here a higher swing), in forked workers too, leaves
    pi_s's alone, and is recorded in meta/tawbc.json; a bad setting gets one clear error."""
    base = ["--expert", "wbc", "--terrain", "flat", "--levels", "0", "--seed", "4", "--episode-seconds", "2",
            "--episodes", "2", "--standing-share", "0"]  # fmt: skip
    high = '{"swing_clearance": 0.3}'  # as it is stored; given as the user may write it
    assert main([*base, "--out", str(tmp_path / "a")]) == 0
    assert main([*base, "--workers", "2", "--loco-trot", '{"swing_clearance":0.3}', "--out", str(tmp_path / "b")]) == 0
    a, b = load(tmp_path / "a"), load(tmp_path / "b")
    np.testing.assert_array_equal(a[F.LABEL_MEAN["wbc"]], b[F.LABEL_MEAN["wbc"]])  # the same states: pi_s drives
    assert np.abs(np.asarray(a[F.LABEL_MEAN["loco"]]) - np.asarray(b[F.LABEL_MEAN["loco"]])).max() > 0.05
    assert json.loads((tmp_path / "b" / "meta" / "tawbc.json").read_text())["collect"]["loco_trot"] == high
    assert main([*base, "--workers", "2", "--loco-trot", high, "--episodes", "3", "--resume", "--out", str(tmp_path / "b")]) == 0
    assert load(tmp_path / "b").episode_length.size == 3  # the same settings, written otherwise, resume
    capsys.readouterr()
    for bad, message in (('{"swing": 1}', "trot setting 'swing' is unknown"), ("0.3", "are not a JSON object"),
                         ('{"path_samples": 2.5}', "trot setting 'path_samples' must be a whole number")):  # fmt: skip
        assert main([*base, "--loco-trot", bad, "--out", str(tmp_path / "c")]) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1, err
    assert not (tmp_path / "c").exists()


def test_bottle_share_reaches_the_episodes_and_is_recorded(tmp_path):
    """--bottle-share: pi_s standing, every goal a bottle grasp 0.10 m above the ground (the
    final goal in G sits at that height over flat level 0); recorded per episode and in the
    run's settings. pi_l's goals are arm configurations: the option is refused for it."""
    out = tmp_path / "ds"
    assert main(["--expert", "wbc", "--terrain", "flat", "--levels", "0", "--seed", "2", "--episode-seconds", "4",
                 "--episodes", "1", "--standing-share", "1", "--bottle-share", "1", "--out", str(out)]) == 0  # fmt: skip
    fr = load(out)
    assert fr.episode_meta[0]["bottle_share"] == 1.0
    assert json.loads((out / "meta" / "tawbc.json").read_text())["collect"]["bottle_share"] == 1.0
    goal_z = np.asarray(fr[F.EE_GOAL_FRAME])[:, 2]  # G's origin is on the ground plane under the base
    np.testing.assert_allclose(goal_z, 0.10, atol=0.02)
    with pytest.raises(ValueError, match="bottle_share is for fcp goals"):
        CollectConfig(driver="loco", bottle_share=0.5)


def test_under_a_walking_gate_pi_s_acts_on_that_share_of_the_mixed_walking_steps(tmp_path):
    """Walking on flat ground with beta 1 and the standing rule: pi_l acts on every step at walking gate 0,
    pi_s on about half of them at 0.5, drawn per step."""
    shares = {}
    for w in (0.0, 0.5):
        config = CollectConfig(driver="loco", terrain="flat", levels=(0, 0), seed=5, episode_length_s=4.0,
                               standing_share=0.0, beta=1.0, gate="standing", walking_gate=w)  # fmt: skip
        collect(config, tmp_path / f"ds{w}", episodes=1, progress=False)
        fr = load(tmp_path / f"ds{w}")
        wbc, loco = np.asarray(fr[F.LABEL_MEAN["wbc"]]), np.asarray(fr[F.LABEL_MEAN["loco"]])
        differ = np.abs(wbc - loco).max(1) > 1e-3  # the frames that tell who acted
        assert differ.mean() > 0.9
        by_wbc = (np.asarray(fr[F.ACTION_MEAN]) == wbc).all(1)[differ]
        assert (by_wbc | (np.asarray(fr[F.ACTION_MEAN]) == loco).all(1)[differ]).all()  # one expert or the other
        assert not BaseCommand.standing_rows(np.asarray(fr[F.BASE_COMMAND])).any()
        shares[w] = by_wbc.mean()
        assert json.loads((tmp_path / f"ds{w}" / "meta" / "tawbc.json").read_text())["collect"]["walking_gate"] == w
    assert shares[0.0] == 0.0
    assert 0.3 < shares[0.5] < 0.7  # 196 draws: about 4 standard deviations either side of 0.5


@pytest.mark.parametrize("rule", ["paper", "terrain", "planar", "standing"])
def test_with_beta_one_the_gated_expert_drives(rule, tmp_path, capsys):
    """pi_l drives, but with beta 1 every applied mean is the gated expert's label. By the
    paper's rule that is pi_s's under a standing command (I(s) = 1 on any ground) and pi_l's
    while walking on the stairs; by the terrain rule pi_l's wherever the ground is not flat; by the
    planar rule pi_s's also when standing on the stairs tile's flat platform, pi_l's among its steps;
    by the standing rule pi_s's only when standing on planar ground."""
    assert main(["--expert", "loco", "--terrain", "stairs_up", "--levels", "3", "--seed", "6", "--episode-seconds", "11",
                 "--episodes", "2", "--standing-share", "0.5", "--beta", "1", "--gate", rule,
                 "--out", str(tmp_path / "ds")]) == 0  # fmt: skip
    fr = load(tmp_path / "ds")
    logged = np.asarray(fr[F.GATE]).reshape(-1) == 1  # the env logs the paper's I(s) under either rule
    flat = np.asarray(fr[F.TERRAIN_TYPE]).reshape(-1) == TERRAIN_TYPES.index("flat")
    wbc, loco = np.asarray(fr[F.LABEL_MEAN["wbc"]]), np.asarray(fr[F.LABEL_MEAN["loco"]])
    standing = BaseCommand.standing_rows(np.asarray(fr[F.BASE_COMMAND]))
    planar = ring_relief(np.asarray(fr[F.OBS_EXTERO]).reshape(-1, 4, 50)) < PLANAR_RELIEF
    gate = {"paper": logged, "terrain": flat, "planar": flat | (standing & planar), "standing": standing & planar}[rule]
    if rule in RING_RULES:  # the episodes stand both on the platform and among the steps
        assert (standing & planar & ~flat).any() and (standing & ~planar & ~flat).any()
    np.testing.assert_array_equal(fr[F.ACTION_MEAN][gate], wbc[gate])
    np.testing.assert_array_equal(fr[F.ACTION_MEAN][~gate], loco[~gate])
    differ = logged & ~flat  # standing on the stairs: where the rules part, and so do the labels
    assert differ.any() and (~logged).any()
    assert np.abs(wbc[differ] - loco[differ]).max() > 0.01
    # the gate the trainer derives from the logged terrain and command: the one that drove
    np.testing.assert_array_equal(frame_gate(fr[F.TERRAIN_TYPE], fr[F.BASE_COMMAND], rule, fr[F.OBS_EXTERO]), gate)
    assert json.loads((tmp_path / "ds" / "meta" / "tawbc.json").read_text())["collect"]["gate"] == rule
    assert main(["--expert", "loco", "--episodes", "1", "--beta", "1.5", "--out", str(tmp_path / "x")]) == 2
    assert "beta 1.5 is out of range" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
    with pytest.raises(ValueError, match="gate rule 'stairs' is unknown"):
        CollectConfig(driver="loco", gate="stairs")
    for ring_rule in RING_RULES:
        with pytest.raises(ValueError, match=f"gate rule '{ring_rule}' needs the foot rings"):
            CollectConfig(driver="loco", gate=ring_rule, exteroception="grid")


def test_a_frame_restores_from_its_simulator_state(small_dataset):
    fr = load(small_dataset)
    meta = fr.episode_meta[1]
    row = fr.episode_start[1] + 30
    env = B2Z1Env(CollectConfig(driver="wbc", **SMALL_RUN).env_config(meta["terrain"], meta["level"]))
    env.reset(seed=meta["seed"])
    env.data.qpos[:] = fr[F.QPOS][row]
    env.data.qvel[:] = fr[F.QVEL][row]
    mujoco.mj_forward(env.model, env.data)
    foot = env.data.site_xpos[env._foot_sites].reshape(-1)
    np.testing.assert_allclose(foot, fr[F.FOOT_POS][row], atol=1e-4)
    np.testing.assert_allclose(fr[F.BASE_POSE][row], fr[F.QPOS][row][:7], atol=1e-6)
    assert TERRAIN_TYPES[fr[F.TERRAIN_TYPE][row]] == meta["terrain"]
    assert fr[F.TERRAIN_LEVEL][row] == meta["level"]


def test_episode_plans_depend_on_seed_and_index_only():
    config = CollectConfig(driver="wbc", **SMALL_RUN)
    assert plan_episode(config, 5) == plan_episode(config, 5)
    assert plan_episode(config, 5) != plan_episode(config, 6)
    assert all(0 <= plan_episode(config, i).level <= 4 for i in range(50))
    assert {plan_episode(config, i).terrain for i in range(60)} == set(TERRAIN_TYPES)


def test_a_terrain_list_draws_only_its_types_and_one_type_draws_none():
    config = CollectConfig(driver="loco", terrain="stairs_up,steps", levels=(2, 9), seed=4)
    plans = [plan_episode(config, i) for i in range(40)]
    assert {p.terrain for p in plans} == {"stairs_up", "steps"}
    assert all(2 <= p.level <= 9 for p in plans)
    # one type: no terrain draw, so the plans of datasets collected before lists existed hold
    one = CollectConfig(driver="loco", terrain="steps", levels=(2, 9), seed=4)
    for i in range(5):
        rng = np.random.default_rng([4, i])
        level = int(rng.integers(2, 10))
        assert plan_episode(one, i) == EpisodeSpec(i, int(rng.integers(2**31)), "steps", level)
    for bad in ("stairs", "steps,steps", "mix,steps", ""):
        with pytest.raises(ValueError, match="unknown or repeats a type"):
            CollectConfig(driver="loco", terrain=bad)


def test_resume_continues_to_the_same_dataset(tmp_path, small_dataset):
    config = CollectConfig(driver="wbc", **SMALL_RUN)
    collect(config, tmp_path / "ds", episodes=1, progress=False)
    summary = collect(config, tmp_path / "ds", episodes=3, resume=True, progress=False)
    assert summary["new_episodes"] == 2
    a, b = load(tmp_path / "ds"), load(small_dataset)
    for name in a.columns:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_a_dataset_from_before_the_standing_share_moved_to_the_episodes_resumes(tmp_path, small_dataset):
    config = CollectConfig(driver="wbc", **SMALL_RUN)
    collect(config, tmp_path / "ds", episodes=1, progress=False)
    meta_path = tmp_path / "ds" / "meta" / "tawbc.json"
    meta = json.loads(meta_path.read_text())
    meta["env_config"]["standing_share"] = config.standing_share  # as the earlier version wrote it
    meta_path.write_text(json.dumps(meta))
    assert collect(config, tmp_path / "ds", episodes=2, resume=True, progress=False)["new_episodes"] == 1
    assert [e["standing_share"] for e in load(tmp_path / "ds").episode_meta] == [config.standing_share] * 2


def test_a_dataset_from_before_the_gate_rule_resumes(tmp_path):
    """Settings added since a dataset was written count at their defaults, which it was collected with."""
    config = CollectConfig(driver="wbc", **SMALL_RUN)
    collect(config, tmp_path / "ds", episodes=1, progress=False)
    meta_path = tmp_path / "ds" / "meta" / "tawbc.json"
    meta = json.loads(meta_path.read_text())
    del meta["collect"]["gate"]  # as the earlier version wrote it
    meta_path.write_text(json.dumps(meta))
    assert collect(config, tmp_path / "ds", episodes=2, resume=True, progress=False)["new_episodes"] == 1
    other = CollectConfig(driver="wbc", gate="terrain", **SMALL_RUN)
    with pytest.raises(DatasetError, match="--resume needs the same options"):
        collect(other, tmp_path / "ds", episodes=3, resume=True, progress=False)


def test_cli_errors(tmp_path, small_dataset, capsys):
    assert main(["--expert", "nope", "--episodes", "1", "--out", str(tmp_path / "x")]) == 2
    assert "--expert 'nope' is unknown" in capsys.readouterr().err
    assert main(["--expert", "loco", "--episodes", "1", "--levels", "3-12", "--out", str(tmp_path / "x")]) == 2
    assert "--levels '3-12' is out of range" in capsys.readouterr().err
    assert main(["--expert", "loco", "--episodes", "1", "--action-noise", "a:b", "--out", str(tmp_path / "x")]) == 2
    same = ["--expert", "wbc", "--terrain", "mix", "--levels", "0-4", "--seed", "3", "--episode-seconds", "2", "--episodes", "5"]
    assert main([*same, "--out", str(small_dataset)]) == 1
    assert "pass --resume" in capsys.readouterr().err
    assert main([*same, "--seed", "9", "--resume", "--out", str(small_dataset)]) == 1
    assert "--resume needs the same options" in capsys.readouterr().err
    assert load(small_dataset).episode_length.size == 3  # nothing was added
    assert not (tmp_path / "x").exists()


def test_resuming_a_corrupt_dataset_fails_naming_the_file_and_changes_nothing(tmp_path, small_dataset, capsys):
    import shutil

    root = tmp_path / "ds"
    shutil.copytree(small_dataset, root)
    data = root / "data" / "chunk-000" / "file-000.parquet"
    data.write_bytes(data.read_bytes()[:-100])  # truncated
    before = {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}
    args = ["--expert", "wbc", "--terrain", "mix", "--levels", "0-4", "--seed", "3", "--episode-seconds", "2", "--episodes", "5"]
    assert main([*args, "--resume", "--out", str(root)]) == 1
    err = capsys.readouterr().err
    assert "file-000.parquet: not a readable parquet file" in err and err.count("\n") == 1
    assert {p: p.read_bytes() for p in root.rglob("*") if p.is_file()} == before


@pytest.mark.slow
def test_two_workers_write_the_same_dataset_as_one(tmp_path, small_dataset):
    config = CollectConfig(driver="wbc", **SMALL_RUN)
    collect(config, tmp_path / "ds", episodes=3, workers=2, progress=False)
    a, b = load(tmp_path / "ds"), load(small_dataset)
    for name in a.columns:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
