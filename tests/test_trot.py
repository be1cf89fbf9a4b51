"""The model-based trot that the experts build on: it walks where the env commands."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

from tawbc_data.experts.trot import (
    _ORDERED_SHIFTS,
    SHIN_PROBES,
    BodyPosture,
    Trot,
    TrotParams,
    _off_edges_kernel,
    ground_under_body,
    step_residual,
)
from tawbc_data.sim import robot as R
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.leg_kinematics import foot_positions
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.observation import PROPRIO_SLICES
from tawbc_data.sim.rotations import rpy_from_mat
from tawbc_data.sim.terrain import FLAT_NOISE_MAX, STAIR_TREAD, Course, CourseSpec, slope_of, stair_riser


def _walk(terrain, level, command, seed, seconds=5.0, blind=False, params=TrotParams(), lateral=None):
    """(fell, E_v, E_yaw) after the first second; ``lateral``, a list, collects |v_lat| (heading frame)."""
    env = B2Z1Env(EnvConfig(terrain=terrain, level=level, base_command_interval_s=3600.0, episode_length_s=seconds))
    obs, info = env.reset(seed=seed)
    env.set_base_command(BaseCommand(*command))
    trot = Trot(None if blind else env.course, params)
    e_v, e_yaw, fell = [], [], False
    for t in range(int(seconds / 0.02)):
        q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
        target = trot.targets(info, np.array(command), info["gait_phase"], BodyPosture(), q)
        obs, _, terminated, truncated, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
        if t >= 50:  # after the first second
            c, s = np.cos(env.yaw), np.sin(env.yaw)
            v = info["base_lin_vel"]
            e_v.append(np.hypot(c * v[0] + s * v[1] - command[0], -s * v[0] + c * v[1]))
            e_yaw.append(abs(env.base_rot[2] @ info["base_ang_vel"] - command[1]))
            if lateral is not None:
                lateral.append(abs(-s * v[0] + c * v[1]))
        if terminated or truncated:
            fell = bool(terminated)
            break
    return fell, float(np.mean(e_v)), float(np.mean(e_yaw))


@pytest.mark.parametrize("command", [(0.0, 0.0), (0.6, 0.0), (-0.5, 0.0), (0.0, 0.6), (0.4, -0.4)])
def test_trots_on_flat_ground_at_the_commanded_velocity(command):
    for seed in (0, 1):  # random payload, friction and motor strength
        fell, e_v, e_yaw = _walk("flat", 5, command, seed)
        assert not fell
        assert e_v < 0.08 and e_yaw < 0.1, (command, seed, e_v, e_yaw)


def test_lateral_damping_cuts_the_sideways_drift_on_stairs():
    """Across the heading no command asks for speed: the trot damps lateral velocity harder
    (``lat_damping``), and walking up a flight with the ground plane of the feet alone
    (``map_ground`` 0) the base drifts sideways less than without. Half the plane from the
    terrain under the body (the default) cuts that drift by itself, and with both the base
    drifts less than with neither."""
    drift = {}
    feet_only = TrotParams(map_ground=0.0)
    for name, params in (
        ("damped", feet_only),
        ("undamped", dataclasses.replace(feet_only, lat_damping=0.0)),
        ("default", TrotParams()),
    ):
        lateral: list[float] = []
        for seed in (0, 1):
            fell, _, _ = _walk("stairs_up", 4, (0.5, 0.2), seed, lateral=lateral, params=params)
            assert not fell, (name, seed)
        drift[name] = float(np.mean(lateral))
    assert drift["damped"] < 0.85 * drift["undamped"], drift
    assert drift["default"] < 0.85 * drift["undamped"], drift


def test_climbs_and_descends_low_stairs():
    for terrain in ("stairs_up", "stairs_down"):
        fell, e_v, _ = _walk(terrain, 3, (0.4, 0.0), seed=0)
        assert not fell and e_v < 0.15, (terrain, e_v)


UNLIMITED = TrotParams(posture_rate=1e9, posture_rate_angle=1e9)


@pytest.mark.parametrize(("params", "smooth"), [(TrotParams(), True), (UNLIMITED, False)])
def test_a_posture_jump_is_approached_without_launching_the_body(params, smooth):
    """Standing low and pitched nose-down, then told to stand tall and level at once (what a
    whole-body posture does when a new EE goal starts at the arm): the base rises back to its
    height without being thrown up. Without the rate limit the stance legs kick it off the
    ground and it comes down in a heap."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, base_command_interval_s=3600.0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    env.set_base_command(BaseCommand(0.0, 0.0))
    trot = Trot(env.course, params)
    low = BodyPosture(height=BodyPosture().height - 0.15, pitch=0.3)
    v_up = 0.0
    for t in range(200):  # 2 s low, then 2 s to rise (0.15 m at posture_rate 0.12 m/s)
        posture = low if t < 100 else BodyPosture()
        q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
        target = trot.targets(info, np.zeros(2), info["gait_phase"], posture, q)
        obs, _, _, _, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
        if t >= 100:
            v_up = max(v_up, info["base_lin_vel"][2])
    tall = abs(env.base_pos[2] - BodyPosture().height) < 0.03
    assert (tall and v_up < 0.8) == smooth, (env.base_pos[2], v_up)


@pytest.mark.parametrize(("params", "still"), [(TrotParams(), True), (TrotParams(yaw_damping=0.4), False)])
@pytest.mark.parametrize("posture", [BodyPosture(), BodyPosture(height=BodyPosture().height - 0.1)])
def test_a_standing_robot_stands_still(params, still, posture):
    """Told to stand (nominal or lowered 10 cm), the trot keeps all four feet down and within
    3 cm of where they were (the arm moving on) from 3 s to 5 s after the reset, with no step
    in place. With the old yaw damping
    (0.4 s) its yaw loop oscillated at the control rate, rocked the stance onto diagonal
    pairs and made it step in place most of the time (lowered, it now falls)."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, base_command_interval_s=3600.0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    env.set_base_command(BaseCommand(0.0, 0.0))
    trot = Trot(env.course, params)
    stepping, lifted, start = 0, 0, None
    for t in range(250):
        q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
        target = trot.targets(info, np.zeros(2), info["gait_phase"], posture, q)
        obs, _, terminated, _, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
        if terminated:
            assert not still, "the default trot fell while standing"
            return
        if t == 150:
            start = info["foot_pos"].copy()
        if t >= 150:
            stepping += int(env.clock.on)
            lifted += int(not info["contact"].all())
    drift = np.hypot(*(info["foot_pos"] - start)[:, :2].T).max()
    assert (stepping == 0 and lifted == 0 and drift < 0.03) == still, (stepping, lifted, drift)


def test_stopping_mid_stride_lands_the_swinging_feet_first_and_starting_waits_for_a_swing_start():
    """A standing command that comes while a pair swings lets that swing finish (the old trot
    put the feet down wherever they were, mid-air over a stair edge); a walking command that
    comes mid-swing keeps the feet down until their next swing begins, rather than snatching
    them up part way through the swing."""
    from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS

    env = B2Z1Env(EnvConfig(terrain="flat", level=0, base_command_interval_s=3600.0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    trot = Trot(env.course)

    def step(command):
        nonlocal obs, info
        env.set_base_command(BaseCommand(*command))
        q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
        target = trot.targets(info, np.array(command), info["gait_phase"], BodyPosture(), q)
        obs, _, terminated, _, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
        assert not terminated
        gait_swing = (env.clock.phase + FOOT_PHASE_OFFSETS) % 1.0 >= DUTY_FACTOR
        return ~trot._was_stance.copy(), gait_swing

    for _ in range(100):  # walk 2 s, slowly: the feet stay near their places (no step in place)
        swinging, _ = step((0.15, 0.0))
    while not swinging.any():
        swinging, _ = step((0.15, 0.0))
    swinging_at_stop = swinging.copy()
    # the swinging feet swing on until the gait sets them down (the trot may step in place
    # after that)
    gait_swing = swinging_at_stop
    while gait_swing[swinging_at_stop].all():
        swinging, gait_swing = step((0.0, 0.0))
        assert swinging[swinging_at_stop].all() or not gait_swing[swinging_at_stop].all()
    quiet = 0
    for _ in range(150):  # then it stands: no foot in the air for half a second
        swinging, _ = step((0.0, 0.0))
        quiet = 0 if swinging.any() else quiet + 1
        if quiet == 25:
            break
    assert quiet == 25
    # start walking with a pair part way through its gait swing: it waits for its next one
    for _ in range(40):
        _, gait_swing = step((0.0, 0.0))
        phase_in_swing = ((env.clock.phase + FOOT_PHASE_OFFSETS) % 1.0 - DUTY_FACTOR) / (1 - DUTY_FACTOR)
        if gait_swing.any() and phase_in_swing[gait_swing].min() > 0.4:
            break
    waiting = gait_swing.copy()
    swinging, gait_swing = step((0.6, 0.0))
    assert waiting.any() and not swinging[waiting].any()


_P = TrotParams()


@pytest.mark.parametrize(
    ("params", "expected"),
    [(_P, min(_P.max_push, 1.2 * _P.push_per_friction) - 0.4 * _P.push_per_friction), (TrotParams(push_per_friction=0.0), 0.0)],
)
def test_the_stance_push_shrinks_with_the_foot_friction(params, expected):
    """The desired base leads the actual by at most ``push_per_friction`` x mu (and
    ``max_push``): the stance legs' horizontal force grows with the push, and on slippery
    ground a full push slides the feet. Standing, with a large velocity error, the push is
    saturated, so the stance feet sit that much further back in the base frame at mu = 1.2
    than at mu = 0.4."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    feet = []
    for friction in (1.2, 0.4):
        backward = -3.0 * np.array([np.cos(env.yaw), np.sin(env.yaw), 0.0])  # m/s: the push is forward
        priv = {**info, "friction": friction, "base_lin_vel": backward}
        target = Trot(env.course, params).targets(priv, np.zeros(2), None, BodyPosture(), q)
        feet.append(foot_positions(target.reshape(4, 3)))
    np.testing.assert_allclose(feet[1][:, 0] - feet[0][:, 0], expected, atol=0.004)


def test_the_slip_learnt_friction_ignores_the_true_one_and_drops_when_a_held_foot_slides():
    """With ``slip_speed`` > 0 the push reads a friction learnt from observed slips, which the
    student can see too, instead of the privileged one: a fresh trot pushes the same at
    mu = 0.4 and 1.2 (``slip_start``), and once a held stance foot slides faster than
    ``slip_speed`` the push shrinks by ``slip_cut`` at once: the other feet sit
    push_per_friction x slip_start x (1 - slip_cut) less far back in the base frame."""
    params = TrotParams(slip_speed=0.15)
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    assert info["contact"].all()
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    backward = -3.0 * np.array([np.cos(env.yaw), np.sin(env.yaw), 0.0])  # m/s: the push is forward and saturated
    feet = {}
    for friction, slide in ((1.2, 0.0), (0.4, 0.0), (1.2, 0.01)):
        priv = {**info, "friction": friction, "base_lin_vel": backward}
        trot = Trot(env.course, params)
        trot.targets(priv, np.zeros(2), None, BodyPosture(), q)
        moved = info["foot_pos"].copy()
        moved[0, 0] += slide  # FL slides 1 cm in one control step: 0.5 m/s
        target = trot.targets({**priv, "foot_pos": moved}, np.zeros(2), None, BodyPosture(), q)
        feet[friction, slide] = foot_positions(target.reshape(4, 3))
    np.testing.assert_allclose(feet[0.4, 0.0], feet[1.2, 0.0], atol=1e-9)
    expected = params.push_per_friction * params.slip_start * (1 - params.slip_cut)
    np.testing.assert_allclose(feet[1.2, 0.01][1:, 0] - feet[1.2, 0.0][1:, 0], expected, atol=0.002)


@pytest.mark.parametrize(("params", "new_foot_drop"), [(TrotParams(), 0.05), (TrotParams(stance_ramp=0.0), 0.0)])
def test_a_stance_foot_takes_up_the_height_correction_as_its_stance_goes_on(params, new_foot_drop):
    """With the base 5 cm above its desired height, a foot late in its stance is aimed at
    the desired height at once, while a foot just down (``stance_ramp``) is first aimed
    where it is: the correction would load it before it carries weight, and on stairs such
    feet slipped or tipped the body."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    phase = 0.01  # FL and RR have just begun their stance, FR and RL are at 88 % of theirs
    feet = []
    for lift in (0.0, 0.05):
        priv = {**info, "base_pos": info["base_pos"] + np.array([0.0, 0.0, lift])}
        target = Trot(env.course, params).targets(priv, np.zeros(2), phase, BodyPosture(), q)
        feet.append(foot_positions(target.reshape(4, 3)))
    drop = feet[0][:, 2] - feet[1][:, 2]  # how much further down the base frame each foot is aimed
    np.testing.assert_allclose(drop[[0, 3]], new_foot_drop, atol=0.004)
    np.testing.assert_allclose(drop[[1, 2]], 0.0, atol=0.004)


def test_a_late_stance_foot_is_put_down_on_its_planned_foothold():
    """A stance foot still in the air is aimed at the foothold its swing planned, wherever the
    body has carried it since: aimed where it hung, late feet slid off the edges of lower steps.
    FL swings and then, its stance begun, hangs 5 cm ahead of or behind where it was: its
    target is the same both times."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    heading = np.array([np.cos(env.yaw), np.sin(env.yaw), 0.0])
    aimed = []
    for shift in (-0.05, 0.05):
        trot = Trot(env.course)
        for phase in (0.6, 0.9):  # FL's swing begins, then is under way (its foothold planned)
            trot.targets(info, np.array([0.4, 0.0]), phase, BodyPosture(), q)
        feet = np.array(info["foot_pos"], dtype=np.float64)
        feet[0] += shift * heading + np.array([0.0, 0.0, 0.06])
        contact = np.array(info["contact"], dtype=bool)
        contact[0] = False
        priv = {**info, "foot_pos": feet, "contact": contact}
        target = trot.targets(priv, np.array([0.4, 0.0]), 0.02, BodyPosture(), q)
        aimed.append(foot_positions(target.reshape(4, 3))[0])
    np.testing.assert_allclose(aimed[0][:2], aimed[1][:2], atol=0.005)
    assert aimed[0][2] - aimed[1][2] == pytest.approx(0.0, abs=0.005)


def test_a_just_landed_stance_foot_turns_the_body_at_once():
    """The heading is not part of the gradual correction: under a turning command the feet
    that have just come down are aimed as far round as those late in their stance (taken up
    gradually too, the yaw lagged: E_yaw 0.096 against 0.069 rad/s on the tuning cells)."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, domain_randomization=False))
    obs, info = env.reset(seed=0)
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    angles = []
    for yaw_rate in (0.0, 0.6):
        target = Trot(env.course).targets(info, np.array([0.0, yaw_rate]), 0.01, BodyPosture(), q)
        feet = foot_positions(target.reshape(4, 3))
        angles.append(np.arctan2(feet[:, 1], feet[:, 0]))
    turn = np.angle(np.exp(1j * (angles[1] - angles[0])))  # FL and RR just down, FR and RL late
    assert np.all(turn < -0.05)  # the feet swept back against the turn: the body turns left
    np.testing.assert_allclose(turn[[0, 3]], turn[[1, 2]].mean(), rtol=0.2)


@pytest.mark.parametrize(
    ("params", "fast"), [(TrotParams(), True), (TrotParams(behind_height=0.0, behind_pitch=0.0, shin_slope=0.0), False)]
)
def test_walking_backward_up_a_flight_the_base_rises_and_keeps_its_speed(params, fast):
    """Backward up level-5 stairs, square-on from the tile's centre: the knees bend backward,
    so with the base at its usual height the shins meet the step behind and the robot barely
    moves (about -0.16 m/s of -0.5); raised and pitched where the ground rises toward the
    rear, with footholds whose ground behind stays under the shins, it keeps most of its speed."""
    env = B2Z1Env(EnvConfig(terrain="stairs_up", level=5, base_command_interval_s=3600.0, domain_randomization=False))
    speeds = []
    for seed in (0, 1):
        obs, info = env.reset(seed=seed, options={"spawn": (0.0, 0.0, 0.0)})
        env.set_base_command(BaseCommand(-0.5, 0.0))
        trot = Trot(env.course, params)
        start = None
        for t in range(300):
            q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
            target = trot.targets(info, np.array([-0.5, 0.0]), info["gait_phase"], BodyPosture(), q)
            obs, _, terminated, _, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
            assert not terminated
            if t == 50:
                start = env.base_pos.copy()
        speeds.append(-(env.base_pos[0] - start[0]) / (250 * CONTROL_DT))  # heading 0: backward is -x
    assert (min(speeds) > 0.3) if fast else (max(speeds) < 0.3), speeds


@pytest.mark.parametrize("shin_slope", [0.0, 0.3, 1.0])
def test_footholds_keep_the_step_behind_under_the_shins(shin_slope):
    """Facing down a level-6 flight (the knees point up it), a foothold 9 cm in front of the
    riser behind is level and clear of edges, and stays put without the shin rule; with it,
    the foothold moves forward on its tread until every probe behind it lies under a line
    rising 1 m per m: the riser (0.158 m) then lies at least 0.12 m behind (the probes are
    0.04 m apart), and the foothold still keeps the edge margin of the tread's front. A line
    rising 0.3 m per m no spot on the tread can clear: the nearest level spot stands."""
    course = Course(CourseSpec.tile("stairs_up", 6, seed=0))
    xs = np.linspace(1.0, 3.0, 4001)
    rise = np.diff(course.height(xs, np.zeros_like(xs)))
    risers = xs[1:][rise > 0.1]  # x of the risers climbing toward +x
    riser, step = risers[2], float(rise[rise > 0.1][2])
    assert step == pytest.approx(0.158, abs=1e-6)
    foothold = np.array([[riser - 0.09, 0.0]])
    heading = np.array([-1.0, 0.0])
    out = _off_edges_kernel(foothold, heading, 0.07, shin_slope, _ORDERED_SHIFTS, course.kernel_args)
    if shin_slope < 0.5:
        np.testing.assert_allclose(out, foothold)
        return
    behind = riser - out[0, 0]
    assert 0.12 <= behind <= STAIR_TREAD - 0.07 + 1e-9, behind
    assert abs(out[0, 1]) < 1e-9  # moved along the heading only
    probes = out[0, 0] + SHIN_PROBES
    ground = course.height(probes, np.zeros_like(probes)) - course.height(out[0, 0], 0.0)
    assert np.all(ground <= shin_slope * SHIN_PROBES + 1e-9)


def _climb_pitch(params, seed, seconds=4.0):
    """Mean base pitch walking forward up a level-6 flight square-on at 0.8 m/s, from the
    tile's centre, after the first second."""
    env = B2Z1Env(EnvConfig(terrain="stairs_up", level=6, base_command_interval_s=3600.0, domain_randomization=False))
    obs, info = env.reset(seed=seed, options={"spawn": (0.0, 0.0, 0.0)})
    env.set_base_command(BaseCommand(0.8, 0.0))
    trot = Trot(env.course, params)
    pitch = []
    for t in range(round(seconds / CONTROL_DT)):
        q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
        target = trot.targets(info, np.array([0.8, 0.0]), info["gait_phase"], BodyPosture(), q)
        obs, _, terminated, _, info = env.step((target - R.DEFAULT_LEG_Q) / env.config.action_scale)
        assert not terminated
        if t >= 50:
            pitch.append(rpy_from_mat(env.base_rot)[1])
    return float(np.mean(pitch))


def test_climbing_a_flight_the_base_pitches_further_with_it():
    """Facing up a level-6 flight the base follows ``climb_pitch`` more of the ground's pitch,
    nose up (negative pitch), than ``terrain_pitch`` alone gives: 0.06-0.11 rad more on these
    steps; climbing square-on at 0.8 m/s the rear feet then kept their reach (docs/RESULTS.md,
    twentieth session: stairs-up E_v and r_c fell on the tuning cells)."""
    for seed in (0, 1):
        with_climb = _climb_pitch(TrotParams(), seed)
        without = _climb_pitch(TrotParams(climb_pitch=0.0), seed)
        assert with_climb < without - 0.04, (seed, with_climb, without)


def test_the_step_residual_is_near_zero_on_planes_and_flags_most_poses_on_a_flight():
    """The plane fitted under the body misses quasi-level noise by under 2 cm and a slope's face
    not at all; on a level-6 flight (0.158 m risers) it misses by more than the cap's threshold
    at most poses (square-on, where the grid's rows fall evenly on the treads, by less), and
    never by a whole riser."""
    rng = np.random.default_rng(0)
    flat = Course(CourseSpec.tile("flat", 9, seed=0))
    for x, y, yaw in rng.uniform([-3, -3, -np.pi], [3, 3, np.pi], (20, 3)):
        assert step_residual(np.array([x, y, 0.5]), yaw, flat.kernel_args) < FLAT_NOISE_MAX
    slope = Course(CourseSpec.tile("slope_down", 9, seed=0))
    for x in (1.8, 2.5, 3.0):  # on the +x face, clear of the pyramid's ridges
        assert step_residual(np.array([x, 0.0, 0.5]), 0.3, slope.kernel_args) < 1e-9
    stairs = Course(CourseSpec.tile("stairs_up", 6, seed=0))
    poses = rng.uniform([1.5, -3.0, -np.pi], [3.5, 3.0, np.pi], (200, 3))
    poses = poses[np.abs(poses[:, 1]) < poses[:, 0] - 0.5]  # on the +x flight, clear of its corners
    misses = np.array([step_residual(np.array([x, y, 0.5]), yaw, stairs.kernel_args) for x, y, yaw in poses])
    assert np.mean(misses > TrotParams().step_residual) > 0.7 and misses.max() < stair_riser(6), misses


def test_the_plane_under_the_body_recovers_a_slope_face_and_the_pitch_of_a_flight():
    """On a slope's face the fitted plane is the face: its height under the base and its rise
    along and across any heading; on a flight its rise along the flight is riser / tread."""
    slope = Course(CourseSpec.tile("slope_down", 9, seed=0))
    for x, yaw in ((1.8, 0.3), (2.5, -2.0), (3.0, 1.2)):  # on the +x face, which falls with x
        plane, _ = ground_under_body(np.array([x, 0.0, 0.5]), yaw, slope.kernel_args)
        rise = -slope_of(9)
        expected = (slope.height(x, 0.0), rise * np.cos(yaw), -rise * np.sin(yaw))
        np.testing.assert_allclose(plane, expected, atol=1e-9)
    stairs = Course(CourseSpec.tile("stairs_down", 6, seed=0))
    rises = [ground_under_body(np.array([x, 0.0, 0.5]), 0.0, stairs.kernel_args)[0][1] for x in np.linspace(2.0, 3.0, 11)]
    assert abs(np.mean(rises) + stair_riser(6) / STAIR_TREAD) < 0.1 * stair_riser(6) / STAIR_TREAD, rises


def _targets(terrain, level, yaw_rate, params=TrotParams(), spawn=(2.5, 0.3, 0.5), speed=0.3):
    env = B2Z1Env(EnvConfig(terrain=terrain, level=level, domain_randomization=False))
    obs, info = env.reset(seed=0, options={"spawn": spawn})
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    return Trot(env.course, params).targets(info, np.array([speed, yaw_rate]), 0.01, BodyPosture(), q)


def test_over_stepped_ground_the_trot_turns_no_faster_than_the_cap():
    """On a level-6 flight, at a pose where the plane under the body misses by more than the
    threshold, a 0.6 rad/s turn command is walked as the cap's 0.3 (every fall traced on the
    high stairs came in a turn, most of 0.4 rad/s or more); a turn the other way is capped at
    -0.3; on flat ground, and with the cap off, the command stands."""
    stairs = Course(CourseSpec.tile("stairs_up", 6, seed=0))
    assert step_residual(np.array([2.5, 0.3, 0.5]), 0.5, stairs.kernel_args) > TrotParams().step_residual
    cap = TrotParams().step_turn_cap
    np.testing.assert_allclose(_targets("stairs_up", 6, 0.6), _targets("stairs_up", 6, cap))
    np.testing.assert_allclose(_targets("stairs_up", 6, -0.6), _targets("stairs_up", 6, -cap))
    off = TrotParams(step_turn_cap=0.0)
    assert np.abs(_targets("stairs_up", 6, 0.6, off) - _targets("stairs_up", 6, cap, off)).max() > 0.005
    assert np.abs(_targets("flat", 5, 0.6) - _targets("flat", 5, cap)).max() > 0.005


def test_the_map_share_of_the_ground_moves_the_perceptive_trot_only():
    """``map_ground`` blends the terrain under the body into the ground plane the base follows:
    on a flight the perceptive trot's targets change with it; the blind trot, which has no map,
    ignores it."""
    feet_only = TrotParams(map_ground=0.0)
    assert np.abs(_targets("stairs_up", 6, 0.0) - _targets("stairs_up", 6, 0.0, feet_only)).max() > 0.005
    env = B2Z1Env(EnvConfig(terrain="stairs_up", level=6, domain_randomization=False))
    obs, info = env.reset(seed=0, options={"spawn": (2.5, 0.3, 0.5)})
    q = obs["proprio"][PROPRIO_SLICES["q"]][:12].astype(np.float64)
    blind = [Trot(None, p).targets(info, np.array([0.3, 0.0]), 0.01, BodyPosture(), q) for p in (TrotParams(), feet_only)]
    np.testing.assert_array_equal(blind[0], blind[1])


def test_the_push_is_smaller_except_where_the_command_climbs():
    """The stance push is capped at ``push_per_friction`` x the friction (0.07 slid more feet on
    the stairs), and at ``climb_push_per_friction`` where the commanded motion climbs the
    ground under the body (less push there cost velocity tracking climbing): on a slope's face a
    fast command's targets depend on the climbing cap walking uphill, forward or backward, and
    not walking downhill."""
    same = TrotParams(climb_push_per_friction=TrotParams().push_per_friction)
    for yaw, speed, climbs in ((0.0, 0.8, True), (np.pi, -0.8, True), (np.pi, 0.8, False), (0.0, -0.8, False)):
        spawn = (2.5, 0.0, yaw)  # on the +x face of a pit: the ground rises with x
        default = _targets("slope_up", 9, 0.0, spawn=spawn, speed=speed)
        gap = np.abs(default - _targets("slope_up", 9, 0.0, same, spawn, speed)).max()
        assert (gap > 1e-3) == climbs, (yaw, speed, gap)


def test_trot_settings_parse_from_json_with_one_clear_error_each():
    """``TrotParams.from_json`` (tawbc-collect and tawbc-distill --loco-trot): the defaults with
    the given fields replaced, each value checked against its field's type; ``settings_json``
    writes equal settings alike."""
    assert TrotParams.from_json("") == TrotParams() == TrotParams.from_json("{}")
    params = TrotParams.from_json('{"slip_speed": 0.1, "path_samples": 6, "set_down_under_foot": false, "max_push": 1}')
    assert (params.slip_speed, params.path_samples, params.set_down_under_foot, params.max_push) == (0.1, 6, False, 1.0)
    assert isinstance(params.path_samples, int) and isinstance(params.max_push, float)
    # one written form, so that equal settings compare equal on resume
    assert TrotParams.settings_json('{"slip_speed":0.1,  "max_push": 1}') == '{"max_push": 1.0, "slip_speed": 0.1}'
    assert TrotParams.settings_json("{}") == TrotParams.settings_json(" ") == ""
    for bad, message in (
        ("[1]", "are not a JSON object"),
        ("{slip", "are not a JSON object"),
        ('{"slip": 1}', "trot setting 'slip' is unknown; allowed: swing_clearance,"),
        ('{"max_push": "0.1"}', "trot setting 'max_push' must be a number"),
        ('{"max_push": true}', "trot setting 'max_push' must be a number"),
        ('{"set_down_under_foot": 1}', "must be true or false"),
    ):
        with pytest.raises(ValueError, match=re.escape(message)):
            TrotParams.from_json(bad)
