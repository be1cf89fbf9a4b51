"""tawbc/B2Z1-v0: the gymnasium contract, observation layout, privileged info, gate,
domain randomisation, termination, rewards and bad input."""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import tawbc_data  # noqa: F401  (registers the env)
from tawbc_data.sim import mjcf
from tawbc_data.sim import robot as R
from tawbc_data.sim.commands import GOAL_MODES, BaseCommand
from tawbc_data.sim.env import FRICTION_RANGE, MOTOR_STRENGTH_RANGE, PAYLOAD_RANGE, RING_RULES, B2Z1Env, EnvConfig, frame_gate
from tawbc_data.sim.gait import phase_from_signal
from tawbc_data.sim.observation import PROPRIO_DIM, PROPRIO_SLICES
from tawbc_data.sim.rewards import REWARD_WEIGHTS
from tawbc_data.sim.rotations import mat_from_quat
from tawbc_data.sim.sensing import RING_OFFSETS, ring_relief
from tawbc_data.sim.terrain import TERRAIN_TYPES

TABLE_I = {
    "base_yaw_rate": 2.0,
    "base_lin_vel": 1.5,
    "arm_pose": 1.8,
    "base_height": -5.0,
    "base_pitch": -0.1,
    "base_hip": -0.8,
    "feet_height": -4.5,
    "feet_drag": -0.25,
    "feet_gait": -3.0,
    "torque": -1e-7,
    "smoothness": -0.015,
    "dof_limit": -1.5,
}


@pytest.fixture(scope="module")
def flat_env():
    return B2Z1Env(terrain="flat", level=3)


def test_passes_gymnasiums_env_checker():
    env = gym.make("tawbc/B2Z1-v0", terrain="steps", level=2, episode_length_s=2.0)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.unwrapped.model.nu == 19 and env.unwrapped.data.qpos.shape == (env.unwrapped.model.nq,)


def test_observation_layout_matches_the_simulator(flat_env):
    env = flat_env
    obs, info = env.reset(seed=4)
    env.set_base_command(BaseCommand(0.3, 0.1))
    for _ in range(30):
        obs, *_, info = env.step(np.full(12, 0.1))
    p = obs["proprio"]
    assert p.shape == (PROPRIO_DIM,) == (70,) and p.dtype == np.float32 and obs["extero"].shape == (4, 50)
    d = env.data
    np.testing.assert_allclose(p[PROPRIO_SLICES["q"]], d.qpos[env._q_adr], atol=1e-6)
    np.testing.assert_allclose(p[PROPRIO_SLICES["dq"]], d.qvel[env._dq_adr], atol=1e-4)
    np.testing.assert_allclose(p[PROPRIO_SLICES["base_ang_vel"]], d.qvel[3:6], atol=1e-5)
    np.testing.assert_allclose(p[PROPRIO_SLICES["last_action"]], 0.1, atol=1e-7)
    np.testing.assert_allclose(p[PROPRIO_SLICES["base_cmd"]], info["base_command"], atol=1e-7)
    np.testing.assert_array_equal(p[PROPRIO_SLICES["foot_contact"]], info["contact_forces"][:, 2] > 5.0)
    assert phase_from_signal(p[PROPRIO_SLICES["gait_clock"]]) == pytest.approx(env.clock.phase, abs=1e-5)
    assert info["gait_phase"] == env.clock.phase
    # the EE command is the world goal seen from the arm base
    ee_cmd = p[PROPRIO_SLICES["ee_cmd"]].astype(np.float64)
    goal_w = env.base_pos + env.base_rot @ (np.array(R.ARM_MOUNT) + ee_cmd[:3])
    np.testing.assert_allclose(goal_w, info["ee_goal_pos"], atol=1e-5)
    # privileged state
    for key in (
        "friction",
        "payload",
        "motor_strength",
        "base_lin_vel",
        "contact_forces",
        "terrain_type",
        "terrain_level",
        "fcp_normal",
        "fcp_offset",
        "ee_pos",
        "ee_quat",
        "ee_goal_pos",
        "ee_goal_quat",
        "gate",
    ):
        assert key in info, key
    np.testing.assert_allclose(info["base_lin_vel"], d.qvel[:3])
    assert info["terrain_type"] == "flat" and info["terrain_level"] == 3


def test_deterministic_under_a_seed():
    runs = []
    for seed in (11, 11, 12):
        env = B2Z1Env(terrain="course", level=4)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        trace = [obs["proprio"].copy()]
        for _ in range(40):
            obs, reward, *_ = env.step(rng.uniform(-0.3, 0.3, 12))
            trace.append(np.append(obs["proprio"], reward))
        runs.append(np.concatenate(trace))
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])


def test_domain_randomisation_is_seeded_and_can_be_switched_off():
    env = B2Z1Env(terrain="flat")
    seen = []
    for seed in range(8):
        _, info = env.reset(seed=seed)
        assert FRICTION_RANGE[0] <= info["friction"] <= FRICTION_RANGE[1]
        assert PAYLOAD_RANGE[0] <= info["payload"] <= PAYLOAD_RANGE[1]
        assert MOTOR_STRENGTH_RANGE[0] <= info["motor_strength"] <= MOTOR_STRENGTH_RANGE[1]
        foot = env.model.geom("FL_foot").id
        assert env.model.geom_friction[foot, 0] == info["friction"]
        seen.append(info["friction"])
    assert len(set(seen)) == 8
    env = B2Z1Env(terrain="flat", domain_randomization=False)
    _, info = env.reset(seed=3)
    assert (info["friction"], info["payload"], info["motor_strength"]) == (0.8, 0.0, 1.0)


def test_gate_is_one_on_quasi_level_ground_or_when_standing():
    env = B2Z1Env(terrain="stairs_up", level=5, domain_randomization=False)
    env.reset(seed=0)
    env.set_base_command(BaseCommand(0.5, 0.0))
    assert env.gate == 0
    env.set_base_command(BaseCommand())
    assert env.gate == 1
    flat = B2Z1Env(terrain="flat", domain_randomization=False)
    flat.reset(seed=0)
    flat.set_base_command(BaseCommand(0.5, 0.2))
    assert flat.gate == 1


def test_ring_relief_is_zero_on_planes_and_sees_a_step():
    x, y = RING_OFFSETS[:, 0], RING_OFFSETS[:, 1]
    plane = np.stack([0.3 * x - 0.1 * y + c for c in (0.0, 0.1, -0.2, 0.05)])  # a slope, each foot at its own height
    np.testing.assert_allclose(ring_relief(plane), 0.0, atol=1e-6)
    step = plane.copy()
    step[2] += 0.15 * (x > 0.1)  # a riser of 0.15 m crossing the rings of one foot
    assert 0.05 < ring_relief(step) < 0.15
    both = np.stack([plane, step, step, plane])
    np.testing.assert_array_equal(ring_relief(both, chunk=3), ring_relief(both))  # chunked as whole
    assert ring_relief(both).shape == (4,)
    with pytest.raises(ValueError, match="needs the foot rings"):
        ring_relief(np.zeros(200))


def test_the_gate_rules_of_logged_frames():
    flat, stairs, slope = (TERRAIN_TYPES.index(t) for t in ("flat", "stairs_down", "slope_up"))
    terrain = np.array([[flat], [flat], [stairs], [stairs], [slope], [slope], [stairs]])
    command = np.array([[0.3, 0.0], [0.0, 0.0], [0.0, 0.0], [0.3, 0.0], [0.0, 0.1], [0.0, 0.0], [0.0, 0.0]], np.float32)
    x = RING_OFFSETS[:, 0]
    rings = np.zeros((7, 4, 50))
    rings[2, 0] = 0.2 * (x > 0)  # standing among step edges
    rings[3, 1] = 0.2 * (x > 0)
    rings[5] = 0.4 * x  # standing on the slope: planar; the last frame stands on a stairs tile's flat platform
    assert frame_gate(terrain, command, "paper").tolist() == [True, True, True, False, False, True, True]
    assert frame_gate(terrain, command, "terrain").tolist() == [True, True, False, False, False, False, False]
    assert frame_gate(terrain, command, "planar", rings).tolist() == [True, True, False, False, False, True, True]
    assert frame_gate(terrain, command, "planar", rings.reshape(7, 200)).tolist() == [True, True, False, False, False, True, True]
    # walking on flat ground goes to pi_l as well
    assert frame_gate(terrain, command, "standing", rings).tolist() == [False, True, False, False, False, True, True]
    # a walking gate: walking on quasi-level ground (the first frame) gets I(s) = w, the rest is the rule's
    soft = frame_gate(terrain, command, "standing", rings, walking_gate=0.3)
    assert soft.tolist() == pytest.approx([0.3, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0])
    assert frame_gate(terrain, command, "standing", rings, walking_gate=1.0).tolist() == [1, 1, 0, 0, 0, 1, 1]
    with pytest.raises(ValueError, match="a walking gate needs a rule that gives walking on quasi-level ground to pi_l"):
        frame_gate(terrain, command, "paper", walking_gate=0.3)
    with pytest.raises(ValueError, match=r"walking gate 1\.5 is out of range; allowed: 0 to 1"):
        frame_gate(terrain, command, "standing", rings, walking_gate=1.5)
    for rule in RING_RULES:
        with pytest.raises(ValueError, match=f"gate rule '{rule}' needs the foot rings"):
            frame_gate(terrain, command, rule)
    with pytest.raises(ValueError, match="gate rule 'x' is unknown"):
        frame_gate(terrain, command, "x")


def test_a_fall_terminates_the_episode():
    env = B2Z1Env(terrain="flat", domain_randomization=False)
    env.reset(seed=0)
    env.data.qpos[3:7] = (np.cos(0.75), np.sin(0.75), 0.0, 0.0)  # rolled 1.5 rad
    _, _, terminated, truncated, info = env.step(np.zeros(12))
    assert terminated and not truncated and info["fall"] and not info["numerical_instability"]


def test_numerical_instability_ends_the_episode_without_crashing():
    env = B2Z1Env(terrain="flat", domain_randomization=False)
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros(12))
    env.data.qvel[8] = np.nan
    obs, reward, terminated, _, info = env.step(np.zeros(12))
    assert terminated and info["numerical_instability"]
    assert np.isfinite(obs["proprio"]).all() and np.isfinite(obs["extero"]).all() and np.isfinite(reward)
    env.data.qvel[:] = 1e9  # blow-up
    _, _, terminated, _, info = env.step(np.zeros(12))
    assert terminated and info["numerical_instability"]
    obs, _ = env.reset(seed=1)
    assert np.isfinite(obs["proprio"]).all()


def test_reward_terms_are_table_i_by_name():
    assert REWARD_WEIGHTS == TABLE_I
    env = B2Z1Env(terrain="flat", domain_randomization=False)
    env.reset(seed=0)
    _, reward, _, _, info = env.step(np.zeros(12))
    terms = info["reward_terms"]
    assert set(terms) == set(TABLE_I)
    assert reward == pytest.approx(sum(TABLE_I[k] * v for k, v in terms.items()))
    for k in ("base_yaw_rate", "base_lin_vel", "arm_pose"):
        assert 0.0 < terms[k] <= 1.0
    assert all(terms[k] >= 0 for k in TABLE_I)


def test_episode_length_truncates():
    env = B2Z1Env(terrain="flat", episode_length_s=0.2, domain_randomization=False)
    env.reset(seed=0)
    for i in range(10):
        _, _, terminated, truncated, _ = env.step(np.zeros(12))
        assert not terminated
        assert truncated == (i == 9)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"terrian": "flat"}, "option 'terrian' is unknown; allowed: terrain, level"),
        ({"terrain": "ice"}, "terrain 'ice' is unknown; allowed: course, flat"),
        ({"level": 12}, r"level 12 is out of range; allowed: None or an integer 0\.\.9"),
        ({"goal_sampling": "box"}, "goal_sampling 'box' is unknown"),
        ({"episode_length_s": -1.0}, "episode_length_s -1.0 is out of range"),
        ({"exteroception": "camera"}, "exteroception 'camera' is unknown; allowed: rings, grid"),
        ({"domain_randomization": "yes"}, "domain_randomization 'yes' is invalid"),
        ({"standing_share": 1.5}, "standing_share 1.5 is out of range; allowed: 0.0 to 1.0"),
        ({"bottle_share": -0.1}, "bottle_share -0.1 is out of range; allowed: 0.0 to 1.0"),
        ({"bottle_share": 0.5, "goal_sampling": "arm_config"}, "bottle_share is for fcp goals, not goal_sampling 'arm_config'"),
    ],
)
def test_bad_options_raise_one_clear_error(options, message):
    with pytest.raises(ValueError, match=message):
        gym.make("tawbc/B2Z1-v0", **options)


@pytest.mark.parametrize("share", [0.0, 1.0])
def test_standing_share_sets_the_base_commands_drawn(share):
    env = B2Z1Env(terrain="flat", base_command_interval_s=0.04, standing_share=share, domain_randomization=False)
    standing = []
    for seed in range(3):
        _, info = env.reset(seed=seed)
        standing.append(not np.any(info["base_command"]))
        for _ in range(6):  # a new command every other step
            *_, info = env.step(np.zeros(12))
            standing.append(not np.any(info["base_command"]))
    assert all(standing) if share == 1.0 else not any(standing)


def _goals(env: B2Z1Env, seed: int, goals: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """The world pose of each of the first ``goals`` EE goals of an episode (zero actions: the default stance)."""
    env.reset(seed=seed)
    out, steps = [], round(env.config.ee_goal_interval_s / mjcf.CONTROL_DT)
    for _ in range(goals):
        frame_pos, frame_rot = env._goal_frame()
        out.append((frame_pos + frame_rot @ env.goal.end_pos, frame_rot @ mat_from_quat(env.goal.end_quat)))
        for _ in range(steps):
            env.step(np.zeros(12))
    return out


def test_bottle_share_draws_the_bottle_grasps_while_standing_only():
    """bottle_share 1 with every command standing: each goal is a grasp 0.10 m above the ground,
    0.55-0.85 m ahead, gripper down. With every command walking the coin is never drawn, so the
    goals are those of bottle_share 0, one for one."""
    from tawbc_data.sim.commands import BOTTLE_HEIGHT

    env = B2Z1Env(terrain="flat", level=0, standing_share=1.0, bottle_share=1.0, domain_randomization=False)
    for pos, rot in _goals(env, seed=3, goals=3):
        assert pos[2] == pytest.approx(env.course.height(pos[0], pos[1]) + BOTTLE_HEIGHT, abs=1e-6)
        np.testing.assert_allclose(rot[:, 0], [0.0, 0.0, -1.0], atol=1e-9)  # the gripper points down
        assert 0.55 <= np.hypot(*(pos[:2] - env.base_pos[:2])) <= np.hypot(0.85, 0.25) + 0.05
    walking = [B2Z1Env(terrain="flat", level=0, standing_share=0.0, bottle_share=b) for b in (0.0, 0.7)]
    (plain, shared) = (_goals(e, seed=4, goals=2) for e in walking)
    for (p0, r0), (p1, r1) in zip(plain, shared, strict=True):
        np.testing.assert_array_equal(p0, p1)
        np.testing.assert_array_equal(r0, r1)
        assert abs(r0[2, 0] + 1.0) > 1e-3  # a sampler's goal, not a grasp


def test_bad_actions_raise_before_the_simulator(flat_env):
    env = flat_env
    env.reset(seed=0)
    t, qpos = env.data.time, env.data.qpos.copy()
    for action, message in ((np.zeros(11), r"shape \(12,\)"), (np.full(12, np.nan), "NaN"), (np.full(12, np.inf), "NaN or inf")):
        with pytest.raises(ValueError, match=message):
            env.step(action)
    assert env.data.time == t
    np.testing.assert_array_equal(env.data.qpos, qpos)
    with pytest.raises(ValueError, match="reset options"):
        env.reset(options={"tile": 3})


@pytest.mark.parametrize("terrain", TERRAIN_TYPES)
@pytest.mark.parametrize("goal_sampling", GOAL_MODES)
def test_smoke_every_terrain_and_goal_mode(terrain, goal_sampling):
    exteroception = "grid" if goal_sampling == "base" else "rings"
    env = B2Z1Env(EnvConfig(terrain=terrain, level=7, goal_sampling=goal_sampling, exteroception=exteroception))
    obs, _ = env.reset(seed=5)
    assert env.observation_space.contains(obs)
    rng = np.random.default_rng(1)
    for _ in range(25):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-0.2, 0.2, 12))
        assert env.observation_space.contains(obs) and np.isfinite(reward)
        assert not info["numerical_instability"]
        if terminated or truncated:
            break
    assert obs["extero"].shape == ((200,) if exteroception == "grid" else (4, 50))


@pytest.mark.parametrize("stiff", [True, False])
def test_loaded_feet_hold_below_the_friction_limit(stiff):
    """A horizontal push of 0.1 m g on the standing robot at foot friction 0.4 (a quarter of
    the limit) leaves the feet where they stand with the model's contact options; MuJoCo's
    default soft friction (pyramidal cones, impratio 1), the second case, lets them creep
    several mm in a second."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, domain_randomization=False))
    m, d = env.model, env.data
    assert m.opt.cone == getattr(mujoco.mjtCone, f"mjCONE_{mjcf.FRICTION_CONE.upper()}")
    assert m.opt.impratio == mjcf.IMPRATIO
    if not stiff:
        m.opt.cone, m.opt.impratio = mujoco.mjtCone.mjCONE_PYRAMIDAL, 1.0
    env.reset(seed=0, options={"spawn": (0.0, 0.0, 0.0), "base_command": (0.0, 0.0)})
    m.geom_friction[env._foot_geoms, 0] = 0.4
    for _ in range(25):
        env.step(np.zeros(12))
    feet = d.site_xpos[env._foot_sites].copy()
    d.xfrc_applied[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk"), 0] = 0.1 * m.body_mass.sum() * 9.81
    for _ in range(50):
        env.step(np.zeros(12))
    slide = np.hypot(*(d.site_xpos[env._foot_sites] - feet)[:, :2].T)
    if stiff:
        assert slide.max() < 0.002, slide
    else:
        assert slide.max() > 0.004, slide
