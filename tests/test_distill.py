"""The student: encoder structure, the gated KL, training that learns, the run directory, export."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from conftest import SMALL_RUN

from distill.cli import export_onnx
from distill.cli import main as distill_main
from distill.data import DistillData, episode_draw, fall_mask
from distill.loss import distill_loss, gaussian_kl
from distill.networks import RingEncoder, Student, StudentConfig, TerrainEncoder
from distill.policy import RunDirError, StudentPolicy, load_student, save_student
from distill.train import TrainConfig, fit, init_student, validate
from tawbc_data.dataset import features as F
from tawbc_data.dataset import load
from tawbc_data.sim.env import RING_RULES
from tawbc_data.sim.sensing import RING_COUNTS


def test_gaussian_kl_matches_torch_distributions():
    g = torch.Generator().manual_seed(0)
    mu_p, mu_q = torch.randn(5, 12, generator=g), torch.randn(5, 12, generator=g)
    std_p, std_q = torch.rand(5, 12, generator=g) + 0.1, torch.rand(5, 12, generator=g) + 0.1
    want = torch.distributions.kl_divergence(
        torch.distributions.Normal(mu_p, std_p), torch.distributions.Normal(mu_q, std_q)
    ).sum(-1)
    torch.testing.assert_close(gaussian_kl(mu_p, std_p, mu_q, std_q), want)
    assert torch.allclose(gaussian_kl(mu_p, std_p, mu_p, std_p), torch.zeros(5), atol=1e-6)


def test_the_gate_picks_the_teacher():
    n, std = 4, torch.full((4, 12), 0.2)
    wbc, loco = (torch.zeros(n, 12), std), (torch.ones(n, 12), std)
    student_mean = torch.zeros(n, 12)  # agrees with pi_s, 1 away from pi_l
    on_flat = distill_loss(student_mean, std, torch.ones(n), wbc, loco)
    on_stairs = distill_loss(student_mean, std, torch.zeros(n), wbc, loco)
    assert float(on_flat) == pytest.approx(0.0, abs=1e-6)
    assert float(on_stairs) == pytest.approx(12 * 1.0 / (2 * 0.2**2), rel=1e-5)
    # ablation (e): pi_s labels everything, whatever the gate
    assert float(distill_loss(student_mean, std, torch.zeros(n), wbc, loco, mode="wbc")) == pytest.approx(0.0, abs=1e-6)
    # masked frames do not count
    w = torch.tensor([1.0, 0.0, 0.0, 0.0])
    gate = torch.tensor([1.0, 0.0, 0.0, 0.0])
    assert float(distill_loss(student_mean, std, gate, wbc, loco, weight=w)) == pytest.approx(0.0, abs=1e-6)


def test_a_walking_gate_between_0_and_1_pulls_the_student_between_the_experts():
    """With I(s) = w the loss is least where the student's mean is w mu_s + (1 - w) mu_l (equal stds)."""
    n, std, w = 3, torch.full((3, 12), 0.2), 0.25
    wbc, loco = (torch.zeros(n, 12), std), (torch.ones(n, 12), std)
    gate = torch.full((n,), w)
    between = torch.full((n, 12), w * 0.0 + (1 - w) * 1.0, requires_grad=True)
    distill_loss(between, std, gate, wbc, loco).backward()
    assert float(between.grad.abs().max()) == pytest.approx(0.0, abs=1e-6)
    for elsewhere in (0.5, 1.0):  # the gate rounded to either expert's labels is not the optimum
        mean = torch.full((n, 12), elsewhere, requires_grad=True)
        distill_loss(mean, std, gate, wbc, loco).backward()
        assert float(mean.grad.abs().min()) > 0.1


def test_ring_convolutions_are_circular_and_shift_equivariant():
    enc = RingEncoder(StudentConfig())
    conv = enc.convs[0]
    x = torch.randn(3, 1, RING_COUNTS[0])
    shifted = torch.roll(x, 1, dims=-1)
    torch.testing.assert_close(conv(shifted), torch.roll(conv(x), 1, dims=-1))


def test_the_foot_encoder_is_shared_by_the_four_feet():
    enc = TerrainEncoder(StudentConfig())
    rings = torch.randn(2, 4, 50)
    z = enc(rings.reshape(2, 200)).reshape(2, 4, 20)
    swapped = enc(rings[:, [2, 0, 3, 1]].reshape(2, 200)).reshape(2, 4, 20)
    torch.testing.assert_close(swapped, z[:, [2, 0, 3, 1]])
    assert TerrainEncoder(StudentConfig(terrain="none"))(torch.randn(2, 200)).shape == (2, 0)
    assert TerrainEncoder(StudentConfig(terrain="flat"))(torch.randn(2, 200)).shape == (2, 80)


def test_fall_frames_are_masked(small_dataset):
    frames = load(small_dataset)
    keep = fall_mask(frames)
    for start, n in zip(frames.episode_start, frames.episode_length, strict=True):
        fell = frames[F.TERMINATED][start + n - 1]
        assert keep[start : start + n].all() != fell
        if fell:
            assert not keep[start + n - 1] and keep[start] == (n > 25)


def _tiny_student_and_data(dataset):
    data = DistillData.from_paths([dataset], 10)
    student = Student(StudentConfig(actor_hidden=(64, 64), adapt_hidden=(64,)))
    idx = torch.arange(len(data))
    student.set_normalization(data.normalization(idx))
    return student, data, idx


def test_distillation_learns_the_teacher(small_dataset):
    student, data, idx = _tiny_student_and_data(small_dataset)
    before = validate(student, data, idx, "gated")["val_kl"]
    fit(student, data, idx, idx, TrainConfig(epochs=40, batch_size=128, lr=3e-3), epochs=40, lr=3e-3)
    after = validate(student, data, idx, "gated")["val_kl"]
    assert after < 0.2 * before, (before, after)


def test_the_seed_fixes_the_initial_weights_and_the_training(small_dataset):
    cfg = StudentConfig(actor_hidden=(64, 64), adapt_hidden=(64,))
    data = DistillData.from_paths([small_dataset], 10)
    idx = torch.arange(len(data))
    state = torch.random.get_rng_state()
    trained = []
    for seed in (3, 3, 4):
        student = init_student(cfg, seed)
        student.set_normalization(data.normalization(idx))
        fit(student, data, idx, idx, TrainConfig(batch_size=256, seed=seed), epochs=1, lr=1e-3)
        trained.append(student.state_dict())
    assert torch.equal(torch.random.get_rng_state(), state)  # the global RNG is left alone
    assert all(torch.equal(trained[0][k], trained[1][k]) for k in trained[0])
    assert not all(torch.equal(trained[0][k], trained[2][k]) for k in trained[0])


def test_keep_best_epoch_ends_on_the_epoch_of_lowest_validation_kl(small_dataset, monkeypatch):
    import distill.train as T

    student, data, idx = _tiny_student_and_data(small_dataset)
    scripted = iter([3.0, 1.0, 2.0, 4.0])  # epoch 1 is the best; the last is the worst
    monkeypatch.setattr(T, "validate", lambda *a, **k: {"val_kl": next(scripted)})
    snapshots = []
    cfg = TrainConfig(batch_size=256, lr=3e-3, keep_best_epoch=True)
    rows = fit(student, data, idx, idx, cfg, epochs=4, lr=3e-3, on_epoch=lambda row: snapshots.append(
        {k: v.clone() for k, v in student.state_dict().items()}))  # fmt: skip
    assert [r["kept"] for r in rows] == [0, 1, 0, 0]
    assert all(torch.equal(student.state_dict()[k], snapshots[1][k]) for k in snapshots[1])
    assert not all(torch.equal(snapshots[3][k], snapshots[1][k]) for k in snapshots[1])
    # no finite validation KL (every validation frame masked): the last epoch stands, not the first
    scripted = iter([float("nan")] * 3)
    student, data, idx = _tiny_student_and_data(small_dataset)
    snapshots.clear()
    rows = fit(student, data, idx, idx, cfg, epochs=3, lr=3e-3, on_epoch=lambda row: snapshots.append(
        {k: v.clone() for k, v in student.state_dict().items()}))  # fmt: skip
    assert [r["kept"] for r in rows] == [0, 0, 1]
    assert all(torch.equal(student.state_dict()[k], snapshots[2][k]) for k in snapshots[2])
    with pytest.raises(ValueError, match="keep_best_epoch needs validation"):
        TrainConfig(keep_best_epoch=True, val_fraction=0.0)


def test_weight_decay_shrinks_the_weight_matrices(small_dataset):
    cfg = StudentConfig(actor_hidden=(64, 64), adapt_hidden=(64,))
    data = DistillData.from_paths([small_dataset], 10)
    idx = torch.arange(len(data))
    trained = {}
    for wd in (0.0, 0.9):
        student = init_student(cfg, 0)
        student.set_normalization(data.normalization(idx))
        fit(student, data, idx, idx, TrainConfig(batch_size=64, weight_decay=wd), epochs=12, lr=3e-3)
        trained[wd] = student
    norm = {wd: sum(float(p.norm()) for p in s.parameters() if p.dim() >= 2) for wd, s in trained.items()}
    assert norm[0.9] < 0.95 * norm[0.0], norm  # 0.93 measured
    with pytest.raises(ValueError, match="weight_decay"):
        TrainConfig(weight_decay=-0.1)


def test_checkpoints_round_trip_as_tensors_and_bad_files_get_one_error(small_dataset, tmp_path):
    student, data, idx = _tiny_student_and_data(small_dataset)
    run = tmp_path / "run"
    save_student(student, run / "model.safetensors")
    (run / "run.json").write_text(json.dumps({"student": student.cfg.as_json()}))
    loaded = load_student(run)
    b = data.batch(idx[:8])
    torch.testing.assert_close(loaded(b.proprio, b.extero, b.history), student.eval()(b.proprio, b.extero, b.history))
    (run / "model.safetensors").write_bytes(b"not a checkpoint")
    with pytest.raises(RunDirError, match="not a readable safetensors file"):
        load_student(run)
    with pytest.raises(RunDirError, match="missing"):
        load_student(tmp_path / "nothing")


def test_the_policy_keeps_the_observed_history(small_dataset):
    student, _, _ = _tiny_student_and_data(small_dataset)
    policy = StudentPolicy(student.eval())
    frames = load(small_dataset)
    obs = [{"proprio": frames[F.OBS_STATE][i : i + 1], "extero": frames[F.OBS_EXTERO][i : i + 1]} for i in range(12)]
    policy.reset(1)
    for i in range(12):
        mean, std = policy.act(obs[i], [{}])
    # the last call saw h = frames 1..10 (the 10 before frame 11) -> same as the dataset's history
    h = torch.from_numpy(frames.history(F.OBS_STATE, 10)[11:12])
    want, _ = student(torch.from_numpy(frames[F.OBS_STATE][11:12]), torch.from_numpy(frames[F.OBS_EXTERO][11:12]), h)
    np.testing.assert_allclose(mean, want.detach().numpy(), atol=1e-6)
    assert std.shape == (1, 12)


def test_a_run_dir_policy_runs_its_onnx_export_with_the_same_actions(small_dataset, tmp_path):
    student, _, _ = _tiny_student_and_data(small_dataset)
    run = tmp_path / "run"
    save_student(student, run / "model.safetensors")
    (run / "run.json").write_text(json.dumps({"student": student.cfg.as_json()}))
    assert StudentPolicy.from_run_dir(run)._session is None  # no export: eager PyTorch
    export_onnx(load_student(run), run / "student.onnx")
    fast, eager = StudentPolicy.from_run_dir(run), StudentPolicy(load_student(run))
    assert fast._session is not None
    frames = load(small_dataset)
    for policy in (fast, eager):
        policy.reset(1)
    for i in range(12):
        obs = {"proprio": frames[F.OBS_STATE][i : i + 1], "extero": frames[F.OBS_EXTERO][i : i + 1]}
        (m1, s1), (m2, s2) = fast.act(obs, [{}]), eager.act(obs, [{}])
        np.testing.assert_allclose(m1, m2, atol=1e-5)
        np.testing.assert_allclose(s1, s2, atol=1e-5)
    save_student(student, run / "model.safetensors")  # weights newer than the export: eager again
    assert StudentPolicy.from_run_dir(run)._session is None


def _priv_row(frames, row: int, friction: float | None = None) -> dict:
    """The privileged state of the env's info at a logged frame, as a policy is given it."""
    friction_, payload, strength = (float(v) for v in frames[F.PHYSICS][row])
    pose, vel = np.asarray(frames[F.BASE_POSE][row], np.float64), np.asarray(frames[F.BASE_VEL][row], np.float64)
    return {"friction": friction_ if friction is None else friction, "payload": payload, "motor_strength": strength,
            "base_pos": pose[:3], "base_quat": pose[3:7], "base_lin_vel": vel[:3]}  # fmt: skip


@pytest.mark.parametrize("privileged", ["physics", "physics+velocity"])
def test_the_privileged_latent_gives_the_actor_z_p_of_the_true_state(small_dataset, tmp_path, privileged):
    data = DistillData.from_paths([small_dataset], 10, privileged=privileged)
    student = Student(StudentConfig(actor_hidden=(64, 64), adapt_hidden=(64,), privileged=privileged)).eval()
    student.set_normalization(data.normalization(torch.arange(len(data))))
    run = tmp_path / "run"
    save_student(student, run / "model.safetensors")
    (run / "run.json").write_text(json.dumps({"student": student.cfg.as_json()}))
    export_onnx(load_student(run), run / "student.onnx")
    oracle, deployed = StudentPolicy.from_run_dir(run, latent="privileged"), StudentPolicy.from_run_dir(run)
    assert oracle._session is None and deployed._session is not None  # the export is the deployed student only
    frames = load(small_dataset, [F.OBS_STATE, F.OBS_EXTERO, F.PHYSICS, F.BASE_POSE, F.BASE_VEL])
    row = 17
    obs = {"proprio": frames[F.OBS_STATE][row : row + 1], "extero": frames[F.OBS_EXTERO][row : row + 1]}
    for policy in (oracle, deployed):
        policy.reset(1)
    mean, std = oracle.act(obs, [_priv_row(frames, row)])
    # the same z^p as training reads from the dataset's columns for this frame
    b = data.batch(torch.tensor([row]))
    want = student.actor_mean(b.proprio, b.extero, student.latents(b.history, b.privileged)[1]).detach().numpy()
    np.testing.assert_allclose(mean, want, atol=1e-5)
    assert std.shape == (1, 12)
    # it reads the privileged state it is given; the deployed student ignores it
    other, _ = oracle.act(obs, [_priv_row(frames, row, friction=0.4)])
    assert np.abs(other - oracle.act(obs, [_priv_row(frames, row)])[0]).max() > 1e-4
    first, _ = deployed.act(obs, [_priv_row(frames, row)])
    deployed.reset(1)
    np.testing.assert_allclose(deployed.act(obs, [_priv_row(frames, row, friction=0.4)])[0], first, atol=1e-6)
    with pytest.raises(ValueError, match="latent 'oracle' is unknown; allowed: deployed, privileged"):
        StudentPolicy(student, latent="oracle")
    with pytest.raises(ValueError, match="the privileged latent runs in PyTorch"):
        StudentPolicy(student, onnx_path=run / "student.onnx", latent="privileged")


def test_onnx_export_matches_pytorch(small_dataset, tmp_path):
    import onnxruntime as ort

    student, data, idx = _tiny_student_and_data(small_dataset)
    export_onnx(student, tmp_path / "student.onnx")
    sess = ort.InferenceSession(str(tmp_path / "student.onnx"), providers=["CPUExecutionProvider"])
    b = data.batch(idx[:16])
    mean, std = sess.run(None, {"proprio": b.proprio.numpy(), "extero": b.extero.numpy(), "history": b.history.numpy()})
    want_mean, want_std = student.eval()(b.proprio, b.extero, b.history)
    np.testing.assert_allclose(mean, want_mean.detach().numpy(), atol=1e-5)
    np.testing.assert_allclose(std, want_std.detach().numpy(), atol=1e-5)


@pytest.mark.slow
def test_offline_then_dagger_run_resumes_and_is_a_policy_everywhere(small_dataset, tmp_path):
    from tawbc_data.collect import main as collect_main
    from tawbc_data.evaluate import main as eval_main

    out = tmp_path / "run"
    common = ["--dataset", str(small_dataset), "--out", str(out), "--epochs", "2", "--round-epochs", "1", "--batch-size", "256"]
    common += [
        "--episodes-per-round",
        "1",
        "--episode-seconds",
        "2",
        "--eval-episodes",
        "1",
        "--eval-levels",
        "0-0",
        "--eval-seconds",
        "2",
    ]
    assert distill_main([*common, "--dagger-rounds", "1"]) == 0
    run = json.loads((out / "run.json").read_text())
    assert [r["round"] for r in run["rounds"]] == [0, 1]
    first = (out / "rounds" / "round_000" / "model.safetensors").read_bytes()
    assert distill_main([*common, "--dagger-rounds", "2"]) == 1  # exists: needs --resume
    assert distill_main([*common, "--dagger-rounds", "2", "--resume", "--actor-latent", "deployed"]) == 1  # other settings
    # a run made before a training option existed resumes with the option's default
    old = json.loads((out / "run.json").read_text())
    del old["training"]["actor_latent"]
    (out / "run.json").write_text(json.dumps(old))
    # round 2 on one terrain type and level (DAgger where the student falls), all standing, judged on two
    # types; its episodes join the same aggregate as round 1's
    hard = ["--dagger-terrain", "steps", "--dagger-levels", "3", "--eval-terrain", "stairs_up,steps"]
    hard += ["--dagger-standing-share", "1"]
    assert distill_main([*common, "--dagger-rounds", "2", "--resume", *hard]) == 0
    run = json.loads((out / "run.json").read_text())
    assert [r["round"] for r in run["rounds"]] == [0, 1, 2]
    assert [r["eval"]["episodes"] for r in run["rounds"]] == [6, 6, 2]  # six types, then two, at level 0
    assert (out / "rounds" / "round_000" / "model.safetensors").read_bytes() == first  # finished rounds untouched
    best = max(run["rounds"], key=lambda r: (r["score"], r["round"]))
    assert run["best_round"] == best["round"]
    assert (out / "model.safetensors").read_bytes() == (
        out / "rounds" / f"round_{best['round']:03d}" / "model.safetensors"
    ).read_bytes()
    dagger = load(out / "dagger")
    assert [m["round"] for m in dagger.episode_meta] == [1, 2]
    assert (dagger.episode_meta[1]["terrain"], dagger.episode_meta[1]["level"]) == ("steps", 3)
    assert [m["standing_share"] for m in dagger.episode_meta] == [0.2, 1.0]
    start = dagger.episode_start[1]
    assert np.all(dagger[F.BASE_COMMAND][start : start + dagger.episode_length[1]] == 0)  # every command stands
    from viz.cli import main as viz_main

    assert viz_main([str(out / "dagger"), "--episode", "1", "--out", str(tmp_path / "dagger.rrd")]) == 0  # DAgger data replays
    assert (out / "curves.csv").exists() and (out / "curves.png").exists() and (out / "student.onnx").exists()
    # the run directory is a policy for tawbc-eval and tawbc-collect
    assert eval_main(["--policy", str(out), "--terrain", "flat", "--levels", "0", "--episodes", "1", "--targets-per-episode", "1",
                      "--out", str(tmp_path / "eval")]) == 0  # fmt: skip
    assert json.loads((tmp_path / "eval" / "metrics.json").read_text())["cells"]["flat"]["0"]["episodes"] == 1
    assert collect_main(["--policy", str(out), "--episodes", "1", "--episode-seconds", "1", "--out", str(tmp_path / "c")]) == 0
    assert load(tmp_path / "c").episode_meta[0]["driver"] == "run"


def test_an_episode_keeps_its_side_of_the_split_when_episodes_are_added(small_dataset, tmp_path):
    import shutil

    more = tmp_path / "dagger"  # the same three episodes under another name: new episodes to the split
    shutil.copytree(small_dataset, more)

    def val_episodes(paths, fraction, seed):
        data = DistillData.from_paths(paths, 10)
        _, val = data.episode_split(fraction, seed)
        return {
            (m["dataset"], m["episode_index"])
            for m in np.array(data.frames.episode_meta)[np.unique(data.frames.frame_episode()[val])]
        }

    checked = 0
    for seed in range(20):
        alone = val_episodes([small_dataset], 0.5, seed)
        assert alone and len(alone) < 3  # one episode at least on each side, however the draws fall
        drawn = {
            (str(small_dataset), i)
            for i in range(3)
            if episode_draw({"dataset": str(small_dataset), "episode_index": i}, seed) < 0.5
        }
        if drawn in (set(), {(str(small_dataset), i) for i in range(3)}):
            continue  # three episodes drawn to one side: the fallback chose, a larger aggregate need not
        both = val_episodes([small_dataset, more], 0.5, seed)
        assert {e for e in both if e[0] == str(small_dataset)} == alone == drawn  # appending moved none
        checked += 1
    assert checked >= 5
    # the split depends on the seed
    assert len({frozenset(val_episodes([small_dataset, more], 0.5, seed)) for seed in range(6)}) > 1


def test_batch_history_equals_the_dataset_history(small_dataset):
    data = DistillData.from_paths([small_dataset], 10)
    want = load(small_dataset).history(F.OBS_STATE, 10)
    idx = torch.arange(len(data))
    np.testing.assert_array_equal(data.history(idx).numpy(), want)


def test_a_grid_student_trains_on_grid_data_and_is_given_the_grid(small_dataset, tmp_path, capsys):
    """Ablation (b): the foot rings and the base grid are both 200 wide, so only the metadata
    keeps a grid student off ring data, and off ring observations when it drives."""
    from tawbc_data.collect import CollectConfig, collect
    from tawbc_data.experts import policy_exteroception

    grid = tmp_path / "grid"
    collect(CollectConfig(driver="wbc", exteroception="grid", **SMALL_RUN), grid, episodes=1, progress=False)
    assert load(grid).episode_meta[0]["exteroception"] == "grid"
    # ring data for a grid student, and grid data for a ring student: one error naming the dataset
    assert distill_main(["--dataset", str(small_dataset), "--out", str(tmp_path / "a"), "--terrain-encoder", "grid"]) == 1
    err = capsys.readouterr().err
    assert str(small_dataset / "meta/tawbc.json") in err and "exteroception 'rings'" in err
    assert distill_main(["--dataset", str(grid), "--out", str(tmp_path / "b"), "--epochs", "1"]) == 1
    assert "exteroception 'grid'" in capsys.readouterr().err

    run = tmp_path / "run"
    args = ["--dataset", str(grid), "--out", str(run), "--terrain-encoder", "grid", "--epochs", "1", "--eval-episodes", "0"]
    args += ["--dagger-rounds", "1", "--episodes-per-round", "1", "--episode-seconds", "1", "--round-epochs", "1"]
    assert distill_main([*args, "--goal-sampling", "base"]) == 0  # ablations b and d together
    dagger = json.loads((run / "dagger" / "meta" / "tawbc.json").read_text())["env_config"]
    assert dagger["exteroception"] == "grid" and dagger["goal_sampling"] == "base"  # the DAgger round's envs too
    assert policy_exteroception(str(run)) == "grid" and policy_exteroception("loco") == "rings"
    config = CollectConfig(driver=str(run), **SMALL_RUN)
    assert config.exteroception == "grid"  # the driver decides
    with pytest.raises(ValueError, match="reads 'grid'"):
        CollectConfig(driver=str(run), exteroception="rings", **SMALL_RUN)
    collect(config, tmp_path / "driven", episodes=1, progress=False)
    assert load(tmp_path / "driven").episode_meta[0]["exteroception"] == "grid"


BAD_OPTIONS = [
    ("--threads", "0", "threads 0 is out of range"),
    ("--epochs", "0", "epochs 0 is out of range"),
    ("--dagger-terrain", "0", "--dagger-terrain: terrain '0' is unknown"),
    ("--eval-terrain", "0", "--eval-terrain: terrain '0' is unknown"),
    ("--dagger-standing-share", "1.5", "--dagger-standing-share 1.5 is out of range"),
    ("--dagger-bottle-share", "-1", "--dagger-bottle-share -1.0 is out of range"),
    ("--walking-gate", "0.5", "a walking gate needs a rule that gives walking on quasi-level ground to pi_l"),
    ("--actor-hidden", "64,x", "--actor-hidden '64,x' is invalid"),
    ("--actor-hidden", "64,0", "actor_hidden (64, 0) is invalid"),
    ("--loco-trot", '{"nope": 1}', "trot setting 'nope' is unknown"),
]


def test_the_actor_width_is_kept_by_the_run_and_checked_on_resume(small_dataset, tmp_path):
    from distill.policy import load_student

    out = tmp_path / "wide"
    args = ["--dataset", str(small_dataset), "--out", str(out), "--epochs", "1", "--eval-episodes", "0"]
    assert distill_main([*args, "--actor-hidden", "48,24"]) == 0
    linear = [m for m in load_student(out).actor if isinstance(m, torch.nn.Linear)]
    assert [m.out_features for m in linear] == [48, 24, 12]
    assert distill_main([*args, "--resume"]) == 1  # the default width is another setting


def test_the_gate_rule_is_kept_by_the_run_reaches_its_dagger_rounds_and_is_checked_on_resume(small_dataset, tmp_path, capsys):
    out = tmp_path / "terrain_gate"
    args = ["--dataset", str(small_dataset), "--out", str(out), "--epochs", "1", "--eval-episodes", "0"]
    dagger = ["--dagger-rounds", "1", "--episodes-per-round", "1", "--episode-seconds", "2", "--round-epochs", "1"]
    assert distill_main([*args, *dagger, "--gate", "terrain"]) == 0
    assert json.loads((out / "run.json").read_text())["training"]["gate"] == "terrain"
    assert json.loads((out / "dagger" / "meta" / "tawbc.json").read_text())["collect"]["gate"] == "terrain"
    capsys.readouterr()
    assert distill_main([*args, *dagger, "--resume"]) == 1  # the paper's rule is another setting
    assert "the run was started with other settings" in capsys.readouterr().err
    soft = tmp_path / "walking_gate"  # the walking gate travels with the rule
    assert distill_main([*args[:3], str(soft), *args[4:], *dagger, "--gate", "standing", "--walking-gate", "0.5"]) == 0
    assert json.loads((soft / "run.json").read_text())["training"]["walking_gate"] == 0.5
    assert json.loads((soft / "dagger" / "meta" / "tawbc.json").read_text())["collect"]["walking_gate"] == 0.5
    capsys.readouterr()
    assert distill_main([*args[:3], str(soft), *args[4:], *dagger, "--gate", "standing", "--resume"]) == 1
    assert "the run was started with other settings" in capsys.readouterr().err
    one = tmp_path / "one_teacher"  # ablation e: the one teacher also acts on the DAgger round's mixed steps
    slips = '{"slip_speed": 0.1}'  # and pi_l's trot settings reach the round's labels
    assert distill_main([*args[:3], str(one), *args[4:], *dagger, "--labels", "wbc", "--loco-trot", slips]) == 0
    stored = json.loads((one / "dagger" / "meta" / "tawbc.json").read_text())["collect"]
    assert stored["beta_expert"] == "wbc" and stored["loco_trot"] == slips
    assert json.loads((one / "run.json").read_text())["training"]["loco_trot"] == slips
    capsys.readouterr()
    assert distill_main([*args[:3], str(one), *args[4:], *dagger, "--labels", "wbc", "--resume"]) == 1
    assert "the run was started with other settings" in capsys.readouterr().err


@pytest.mark.parametrize(("option", "value", "message"), BAD_OPTIONS)
def test_bad_training_options_exit_with_one_clear_error(option, value, message, tmp_path, capsys):
    assert distill_main(["--dataset", str(tmp_path), "--out", str(tmp_path / "run"), option, value]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("rule", RING_RULES)
def test_a_gate_on_the_ground_without_foot_rings_exits_with_one_clear_error(rule, tmp_path, capsys):
    args = ["--dataset", str(tmp_path), "--out", str(tmp_path / "run"), "--gate", rule, "--terrain-encoder", "grid"]
    assert distill_main(args) == 2
    assert f"--gate {rule} needs the foot rings" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("flag", ["--dagger-levels", "--eval-levels"])
def test_levels_out_of_range_exit_with_one_clear_error(flag, tmp_path, capsys):
    assert distill_main(["--dataset", str(tmp_path), "--out", str(tmp_path / "run"), flag, "3-12"]) == 2
    err = capsys.readouterr().err
    assert f"{flag} '3-12' is out of range" in err and err.count("\n") == 1
    assert not (tmp_path / "run").exists()


def test_the_privileged_velocity_is_the_logged_velocity_in_the_base_frame(small_dataset):
    from distill.data import base_frame_velocity
    from tawbc_data.sim.rotations import mat_from_quat, mat_from_rpy, quat_from_mat

    # a base turned 90 degrees left moving along world +x moves to its right: base -y
    pose = np.array([[0, 0, 0.5, *quat_from_mat(mat_from_rpy(0.0, 0.0, np.pi / 2))]])
    v = base_frame_velocity(pose, np.array([[1.0, 0.0, 0.2, 0.0, 0.0, 0.0]]))
    assert v == pytest.approx(np.array([[0.0, -1.0, 0.2]]), abs=1e-6)

    plain = DistillData.from_paths([small_dataset], 10)
    data = DistillData.from_paths([small_dataset], 10, privileged="physics+velocity")
    assert data.privileged.shape == (len(plain), 6)
    assert torch.equal(data.privileged[:, :3], plain.privileged)
    frames = load(small_dataset, [F.BASE_POSE, F.BASE_VEL])
    row = 17
    rot = mat_from_quat(np.asarray(frames[F.BASE_POSE][row, 3:7], np.float64))
    assert data.privileged[row, 3:].numpy() == pytest.approx(rot.T @ frames[F.BASE_VEL][row, :3], abs=1e-4)

    student = Student(StudentConfig(privileged="physics+velocity", actor_hidden=(32,), adapt_hidden=(32,)))
    idx = torch.arange(len(data))
    student.set_normalization(data.normalization(idx))
    z_hat, z_p = student.latents(data.history(idx[:4]), data.privileged[:4])
    assert z_hat.shape == z_p.shape == (4, student.cfg.latent_dim)
    with pytest.raises(ValueError, match="privileged state 'velocity' is unknown"):
        StudentConfig(privileged="velocity")


def test_only_the_deployed_latent_lets_the_actor_learn_from_the_history(small_dataset):
    # One o^p channel made white noise and labels that are its value three frames back: nothing
    # the actor sees at t predicts them, the history holds them. Trained on z^p (physics) the
    # actor cannot follow them; trained on z_hat it can.
    data = DistillData.from_paths([small_dataset], 10)
    idx = torch.arange(len(data))
    data.proprio[:, 0] = torch.randn(len(data), generator=torch.Generator().manual_seed(0))
    past = data.proprio[torch.maximum(idx - 3, data.first_row), :1].expand(-1, 12)
    label = 0.2 * past  # in units of the student's initial std, so the KL is the mean error's
    data.wbc = data.loco = (label, torch.full_like(label, StudentConfig().init_std))
    data.weight = torch.ones(len(data))
    kl = {}
    for mode in ("privileged", "deployed"):
        student = init_student(StudentConfig(actor_hidden=(64, 64), adapt_hidden=(64,)), 0)
        student.set_normalization(data.normalization(idx))
        cfg = TrainConfig(batch_size=128, lr=3e-3, actor_latent=mode)
        fit(student, data, idx, idx, cfg, epochs=30, lr=3e-3)
        kl[mode] = validate(student, data, idx, "gated")["val_kl"]
    assert kl["deployed"] < 0.5 * kl["privileged"], kl
    with pytest.raises(ValueError, match="actor_latent 'both' is unknown"):
        TrainConfig(actor_latent="both")
