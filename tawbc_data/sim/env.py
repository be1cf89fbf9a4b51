"""B2Z1Env: the paper's observation, commands and arm pipeline as a gymnasium env.

Action: 12 leg joint targets as offsets from the default stance, scaled by
``action_scale``; the arm follows the DLS IK toward the EE command. One control step
(50 Hz) holds the targets for 10 physics steps of 2 ms, during which MuJoCo's position
servos run the PD law (500 Hz).

Observation (a Dict): ``proprio`` = o^p_t laid out by ``observation.PROPRIO_PARTS``,
``extero`` = o^e_t (foot rings (4, 50), or the base grid (200,) for ablation b). The
history and the latent are the policy's business.

``info`` carries the privileged state (friction, payload, motor strength, base linear
velocity, foot contact forces, terrain type and level under the robot, FCP, EE pose
and goal), the gate I(s), and the reward terms of Table I by name.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar

import gymnasium as gym
import mujoco
import numba
import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.arm_ik import (
    ARM_SERVO_LAG,
    IK_DAMPING,
    IK_MAX_LEAD,
    IK_MAX_STEP,
    ArmKinematics,
    dls_targets_kernel,
    feed_forward,
)
from tawbc_data.sim.commands import (
    BASE_COMMAND_INTERVAL,
    EE_GOAL_INTERVAL,
    GOAL_MODES,
    GOAL_ORIENTATIONS,
    STANDING_SHARE,
    BaseCommand,
    EEGoal,
    EEGoalSampler,
    bottle_goal,
    sample_base_command,
)
from tawbc_data.sim.gait import GaitClock, foot_offset
from tawbc_data.sim.mjcf import CONTROL_DT, SUBSTEPS, compile_model
from tawbc_data.sim.observation import EXTERO_MODES, PROPRIO_DIM, assemble_proprio
from tawbc_data.sim.rewards import REWARD_NAMES, SOFT_LIMIT, WEIGHT_VECTOR, as_dict, reward_terms
from tawbc_data.sim.rotations import quat_from_mat
from tawbc_data.sim.sensing import (
    GRID_OFFSETS,
    NOMINAL_HEIGHT,
    POINTS_PER_FOOT,
    FootContactPlane,
    perceive,
    ring_relief,
)
from tawbc_data.sim.terrain import NUM_LEVELS, QUASI_LEVEL_TYPES, TERRAIN_TYPES, Course, CourseSpec

FRICTION_RANGE = (0.4, 1.2)
PAYLOAD_RANGE = (-1.0, 5.0)  # kg on the trunk
MOTOR_STRENGTH_RANGE = (0.9, 1.1)  # scale of leg servo gains and torque limits
NOMINAL_FRICTION, NOMINAL_PAYLOAD, NOMINAL_MOTOR_STRENGTH = 0.8, 0.0, 1.0
ROLL_LIMIT, PITCH_LIMIT = 0.8, 1.2  # rad: beyond either the episode ends as a fall
BLOWUP_VELOCITY = 1e3  # |qvel| beyond this is numerical instability
SETTLE_STEPS = 50  # physics steps on default targets after spawning
SPAWN_JITTER = 0.3  # m, uniform around the tile centre, inside its flat platform


@dataclass(frozen=True)
class EnvConfig:
    """Options of ``tawbc/B2Z1-v0``; each is validated on construction."""

    terrain: str = "course"  # "course" (every type x level) or one tile type
    level: int | None = None  # tile level; on the course, restricts spawning to one level
    seed: int = 0  # terrain layout seed (episodes are seeded by reset(seed=...))
    goal_sampling: str = "fcp"  # one of commands.GOAL_MODES
    goal_orientation: str = "outward"  # one of commands.GOAL_ORIENTATIONS
    domain_randomization: bool = True
    episode_length_s: float = 20.0
    exteroception: str = "rings"  # "rings" (foot-centric) or "grid" (base-centric, ablation b)
    action_scale: float = 0.25
    base_command_interval_s: float = BASE_COMMAND_INTERVAL
    standing_share: float = STANDING_SHARE  # of the base commands drawn: stand still (the rest walk)
    ee_goal_interval_s: float = EE_GOAL_INTERVAL
    # of the EE goals drawn while the base stands: the paper's bottle grasps (commands.bottle_goal), most
    # of them beyond the FCP sphere, instead of the sampler's (fcp goals only; 0, the paper's, by default)
    bottle_share: float = 0.0

    def __post_init__(self):
        allowed = ("course", *TERRAIN_TYPES)
        if self.terrain not in allowed:
            raise ValueError(f"terrain {self.terrain!r} is unknown; allowed: {', '.join(allowed)}")
        if self.level is not None and (
            isinstance(self.level, bool) or not isinstance(self.level, (int, np.integer)) or not 0 <= self.level < NUM_LEVELS
        ):
            raise ValueError(f"level {self.level!r} is out of range; allowed: None or an integer 0..{NUM_LEVELS - 1}")
        if not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool) or self.seed < 0:
            raise ValueError(f"seed {self.seed!r} is out of range; allowed: an integer >= 0")
        if self.goal_sampling not in GOAL_MODES:
            raise ValueError(f"goal_sampling {self.goal_sampling!r} is unknown; allowed: {', '.join(GOAL_MODES)}")
        if self.goal_orientation not in GOAL_ORIENTATIONS:
            allowed = ", ".join(GOAL_ORIENTATIONS)
            raise ValueError(f"goal_orientation {self.goal_orientation!r} is unknown; allowed: {allowed}")
        if not isinstance(self.domain_randomization, bool):
            raise ValueError(f"domain_randomization {self.domain_randomization!r} is invalid; allowed: True or False")
        for name, lo, hi in (
            ("episode_length_s", CONTROL_DT, 3600.0),
            ("action_scale", 0.01, 2.0),
            ("base_command_interval_s", CONTROL_DT, 3600.0),
            ("ee_goal_interval_s", CONTROL_DT, 3600.0),
            ("standing_share", 0.0, 1.0),
            ("bottle_share", 0.0, 1.0),
        ):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
                raise ValueError(f"{name} {value!r} is out of range; allowed: {lo} to {hi}")
        if self.bottle_share > 0 and self.goal_sampling != "fcp":
            raise ValueError(f"bottle_share is for fcp goals, not goal_sampling {self.goal_sampling!r}; allowed with it: 0")
        if self.exteroception not in EXTERO_MODES:
            raise ValueError(f"exteroception {self.exteroception!r} is unknown; allowed: {', '.join(EXTERO_MODES)}")

    @classmethod
    def from_options(cls, **options) -> EnvConfig:
        names = [f.name for f in dataclasses.fields(cls)]
        for key in options:
            if key not in names:
                raise ValueError(f"option {key!r} is unknown; allowed: {', '.join(names)}")
        return cls(**options)

    def course_spec(self) -> CourseSpec:
        if self.terrain == "course":
            return CourseSpec(seed=self.seed)
        return CourseSpec.tile(self.terrain, self.level or 0, seed=self.seed)


def _ids(model, kind, names) -> np.ndarray:
    return np.array([mujoco.mj_name2id(model, kind, n) for n in names])


@dataclass(frozen=True)
class _Views:
    qpos: np.ndarray
    qvel: np.ndarray
    ctrl: np.ndarray
    sensordata: np.ndarray
    site_xpos: np.ndarray
    site_xmat: np.ndarray
    trunk_xmat: np.ndarray
    actuator_force: np.ndarray  # legs
    qfrc_bias: np.ndarray
    qfrc_applied: np.ndarray


@numba.njit(cache=True)
def _apply_controls(
    action, default, scale, leg_lo, leg_hi, ctrl, jacp, jacr, dof_adr, ee_pos, ee_rot, goal_pos, goal_rot, qpos, qpos_adr,
    arm_lo, arm_hi, qfrc_bias, qfrc_applied, torque_limit, extra_jac, extra_err,
):  # fmt: skip
    """Everything that goes into the simulator for one control step, in one compiled call:
    leg targets (default stance + scale * action, clipped), arm targets by DLS IK, and the
    arm's feed-forward torques. Returns False, writing nothing, for a non-finite action."""
    for x in action:
        if not np.isfinite(x):
            return False
    for i in range(action.size):
        ctrl[i] = min(max(default[i] + scale * action[i], leg_lo[i]), leg_hi[i])
    ctrl[12:18] = dls_targets_kernel(
        jacp, jacr, dof_adr, ee_pos, ee_rot, goal_pos, goal_rot, qpos, qpos_adr, arm_lo, arm_hi, IK_DAMPING, IK_MAX_STEP,
        extra_jac, extra_err,
    )  # fmt: skip
    feed_forward(qfrc_bias, qfrc_applied, dof_adr, torque_limit)
    return True


_BAD_STATE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)


def _clear_bad_state_warnings(d: mujoco.MjData) -> None:
    for w in _BAD_STATE_WARNINGS:
        d.warning[w].number = 0


def _bad_state_found(d: mujoco.MjData) -> bool:
    """Whether MuJoCo found a NaN or huge state (and reset the data: its autoreset) since the
    counts were cleared; a reset clears them itself and counts 1 again, so they are cleared
    before each control step's physics rather than compared."""
    return any(d.warning[w].number for w in _BAD_STATE_WARNINGS)


@numba.njit(cache=True)
def _state_ok(qpos, qvel, limit):
    """Finite positions and velocities, no speed beyond ``limit``."""
    for x in qpos:
        if not np.isfinite(x):
            return False
    for x in qvel:
        if not np.isfinite(x) or abs(x) > limit:
            return False
    return True


class B2Z1Env(gym.Env):
    metadata: ClassVar[dict] = {"render_modes": [], "render_fps": round(1 / CONTROL_DT)}

    def __init__(self, config: EnvConfig | None = None, **options):
        if config is not None and options:
            raise ValueError("pass either an EnvConfig or keyword options, not both")
        self.config = config if config is not None else EnvConfig.from_options(**options)
        self.course = Course(self.config.course_spec())
        self.model = compile_model(self.course)
        self.data = mujoco.MjData(self.model)
        self.arm = ArmKinematics(self.model)
        self._index_model()
        d = self.data
        # views into MjData (stable for its lifetime): attribute access on MjData builds a
        # new array object each time, which the step path would pay dozens of times
        self._views = _Views(
            d.qpos,
            d.qvel,
            d.ctrl,
            d.sensordata,
            d.site_xpos,
            d.site_xmat,
            d.xmat[self._trunk],
            d.actuator_force[: len(R.LEG_JOINTS)],
            d.qfrc_bias,
            d.qfrc_applied,
        )

        lo = np.array([R.JOINT_RANGE[R.joint_kind(j)][0] for j in R.LEG_JOINTS])
        hi = np.array([R.JOINT_RANGE[R.joint_kind(j)][1] for j in R.LEG_JOINTS])
        self._leg_lo, self._leg_hi = lo, hi
        scale = self.config.action_scale
        self.action_space = gym.spaces.Box(
            ((lo - R.DEFAULT_LEG_Q) / scale).astype(np.float32), ((hi - R.DEFAULT_LEG_Q) / scale).astype(np.float32)
        )
        extero_shape = (4, POINTS_PER_FOOT) if self.config.exteroception == "rings" else (len(GRID_OFFSETS),)
        self.observation_space = gym.spaces.Dict(
            {
                "proprio": gym.spaces.Box(-np.inf, np.inf, (PROPRIO_DIM,), np.float32),
                "extero": gym.spaces.Box(-np.inf, np.inf, extero_shape, np.float32),
            }
        )
        self.goal_sampler = EEGoalSampler(
            self.config.goal_sampling, self.course.height, self.arm, self.config.ee_goal_interval_s, self.config.goal_orientation
        )
        self.max_steps = round(self.config.episode_length_s / CONTROL_DT)
        self._spawn_tiles = [
            t
            for t in self.course.tiles
            if self.config.level is None or self.config.terrain != "course" or t.level == self.config.level
        ]

    # ------------------------------------------------------------------ model
    def _index_model(self) -> None:
        m = self.model
        J = mujoco.mjtObj.mjOBJ_JOINT
        obs_joints = _ids(m, J, R.OBS_JOINTS)
        self._q_adr = m.jnt_qposadr[obs_joints]
        self._dq_adr = m.jnt_dofadr[obs_joints]
        self._leg_q_adr = self._q_adr[:12]
        self._arm_q_adr = self._q_adr[12:]
        self._hip_idx = np.array([i for i, j in enumerate(R.LEG_JOINTS) if j.endswith("hip_joint")])
        lo, hi = m.jnt_range[obs_joints].T
        mid, half = (lo + hi) / 2, (hi - lo) / 2
        self._soft_lo, self._soft_hi = mid - SOFT_LIMIT * half, mid + SOFT_LIMIT * half
        self._gripper_q_adr = m.jnt_qposadr[mujoco.mj_name2id(m, J, R.GRIPPER_JOINT)]
        self._trunk = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self._foot_sites = _ids(m, mujoco.mjtObj.mjOBJ_SITE, [f"{leg}_foot" for leg in R.LEGS])
        self._foot_geoms = _ids(m, mujoco.mjtObj.mjOBJ_GEOM, [f"{leg}_foot" for leg in R.LEGS])
        adr = np.array([m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{leg}_foot")] for leg in R.LEGS])
        self._force_adr = adr  # contact sensor data: found, force (3), pos (3)
        self._trunk_contact_adr = m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, "trunk_contact")]
        self._mount = np.asarray(R.ARM_MOUNT, dtype=np.float64)
        self._foot_centric = self.config.exteroception == "rings"
        self._leg_actuators = _ids(m, mujoco.mjtObj.mjOBJ_ACTUATOR, R.LEG_JOINTS)
        self._nominal = {
            "friction": m.geom_friction[self._foot_geoms, 0].copy(),
            "mass": m.body_mass[self._trunk],
            "inertia": m.body_inertia[self._trunk].copy(),
            "gain": m.actuator_gainprm[self._leg_actuators, 0].copy(),
            "bias": m.actuator_biasprm[self._leg_actuators, :3].copy(),
            "force": m.actuator_forcerange[self._leg_actuators].copy(),
        }

    def _apply_physics_params(self, friction: float, payload: float, strength: float) -> None:
        m, nom = self.model, self._nominal
        m.geom_friction[self._foot_geoms, 0] = friction
        m.body_mass[self._trunk] = nom["mass"] + payload
        m.body_inertia[self._trunk] = nom["inertia"] * (nom["mass"] + payload) / nom["mass"]
        m.actuator_gainprm[self._leg_actuators, 0] = nom["gain"] * strength
        m.actuator_biasprm[self._leg_actuators, :3] = nom["bias"] * strength
        m.actuator_forcerange[self._leg_actuators] = nom["force"] * strength
        self.physics_params = {"friction": friction, "payload": payload, "motor_strength": strength}

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """``options``: ``spawn`` (x, y, yaw) places the robot there, ``base_command`` (v_x,
        yaw rate) replaces the first drawn command (the mixed-course protocol); by default it
        spawns on a random tile's platform with a random heading and command."""
        super().reset(seed=seed)
        options = dict(options or {})
        spawn, first_command = options.pop("spawn", None), options.pop("base_command", None)
        if options:
            raise ValueError(f"reset options {sorted(options)} are unknown; allowed: spawn, base_command")
        rng = self.np_random
        if self.config.domain_randomization:
            self._apply_physics_params(
                float(rng.uniform(*FRICTION_RANGE)), float(rng.uniform(*PAYLOAD_RANGE)), float(rng.uniform(*MOTOR_STRENGTH_RANGE))
            )
        else:
            self._apply_physics_params(NOMINAL_FRICTION, NOMINAL_PAYLOAD, NOMINAL_MOTOR_STRENGTH)

        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        tile = self._spawn_tiles[int(rng.integers(len(self._spawn_tiles)))]
        xy = np.array(tile.centre) + rng.uniform(-SPAWN_JITTER, SPAWN_JITTER, 2)
        yaw = float(rng.uniform(-np.pi, np.pi))
        if spawn is not None:
            x, y, yaw = (float(v) for v in spawn)
            xy = np.array([x, y])
        d.qpos[:3] = (xy[0], xy[1], self.course.height(xy[0], xy[1]) + NOMINAL_HEIGHT + 0.005)
        d.qpos[3:7] = (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2))
        d.qpos[self._leg_q_adr] = R.DEFAULT_LEG_Q
        d.qpos[self._arm_q_adr] = R.DEFAULT_ARM_Q
        d.ctrl[:] = np.concatenate([R.DEFAULT_LEG_Q, R.DEFAULT_ARM_Q, [0.0]])
        mujoco.mj_step(m, d, nstep=SETTLE_STEPS)
        d.time = 0.0
        self._good_state = (d.qpos.copy(), d.qvel.copy(), d.time)
        mujoco.mj_forward(m, d)

        self.steps = 0
        self.clock = GaitClock()
        zero = np.zeros(12)
        self._actions = (zero, zero, zero)
        foot_pos = d.site_xpos[self._foot_sites]
        self._foot_prev = foot_pos.copy()
        self.fcp = FootContactPlane(foot_pos - np.array([0.0, 0.0, R.FOOT_RADIUS]))
        self._base_timer = 0.0
        self.set_base_command(sample_base_command(rng, self.config.standing_share))
        if first_command is not None:
            self.set_base_command(BaseCommand(*(float(v) for v in first_command)))
        self._sense()
        self._update_gait()
        self._new_goal()
        self._sense_goal()
        self.reward_terms = np.zeros(len(REWARD_NAMES))
        return self._observation(), self._info(unstable=False)

    def step(self, action):
        a = np.array(action, dtype=np.float64)
        if a.shape != (12,):
            raise ValueError(f"action must have shape (12,), got {a.shape}")
        m, d, v, arm = self.model, self.data, self._views, self.arm
        mujoco.mj_jacSite(m, d, arm.jacp, arm.jacr, arm.ee_site)
        extra_jac, extra_err = arm.keep_out(d)
        if not _apply_controls(
            a,
            R.DEFAULT_LEG_Q,
            self.config.action_scale,
            self._leg_lo,
            self._leg_hi,
            v.ctrl,
            arm.jacp,
            arm.jacr,
            arm.dof_adr,
            v.site_xpos[arm.ee_site],
            v.site_xmat[arm.ee_site].reshape(3, 3),
            self._arm_goal_w,
            self.goal_rot_w,
            v.qpos,
            arm.qpos_adr,
            arm.lo,
            arm.hi,
            v.qfrc_bias,
            v.qfrc_applied,
            arm.torque_limit,
            extra_jac,
            extra_err,
        ):
            raise ValueError("action contains NaN or inf")
        _clear_bad_state_warnings(d)
        self._physics()
        unstable = _bad_state_found(d) or not _state_ok(v.qpos, v.qvel, BLOWUP_VELOCITY)
        if unstable:  # keep the caller's arrays finite: back to the end of the last good step
            v.qpos[:], v.qvel[:], d.time = self._good_state
            d.qacc_warmstart[:] = 0.0
            mujoco.mj_forward(m, d)
        else:
            self._good_state = (v.qpos.copy(), v.qvel.copy(), d.time)

        self.steps += 1
        self._actions = (a, self._actions[0], self._actions[1])
        self.clock.advance(CONTROL_DT)
        self._base_timer += CONTROL_DT
        if self._base_timer >= self.config.base_command_interval_s - 1e-9:
            self._base_timer = 0.0
            self.set_base_command(sample_base_command(self.np_random, self.config.standing_share))
        self._sense()
        self._update_gait()
        self.goal.advance(CONTROL_DT)
        if self.goal.done:
            self._new_goal()
        self._sense_goal()

        self.reward_terms = self._reward_terms()
        fell = self._fell()
        terminated = fell or unstable
        truncated = not terminated and (self.steps >= self.max_steps or self._off_course)
        info = self._info(unstable=unstable)
        info["fall"] = fell
        return self._observation(), float(self.reward_terms @ WEIGHT_VECTOR), terminated, truncated, info

    # ------------------------------------------------------------------ internals
    def _physics(self) -> None:
        """SUBSTEPS physics steps, split so that a control step ends after mj_step1.

        mj_step leaves poses, Jacobians and bias forces computed for the state before its
        last integration. Ending on mj_step1 (position and velocity stages of the current
        state) and starting the next control step with mj_step2 (acceleration and
        integration, with the new controls) runs exactly SUBSTEPS steps and leaves
        everything the observation, the IK and the feed-forward read current. After editing
        ``data`` by hand, call ``mujoco.mj_forward`` before the next step.
        """
        m, d = self.model, self.data
        mujoco.mj_step2(m, d)
        mujoco.mj_step(m, d, nstep=SUBSTEPS - 1)
        mujoco.mj_step1(m, d)

    def _update_gait(self) -> None:
        self.clock.update(self.base_command.standing, foot_offset(self.base_pos, self.yaw, self.foot_pos))

    def _sense(self) -> None:
        """Base state, contacts, FCP and exteroception from the current MuJoCo data."""
        v, fcp = self._views, self.fcp
        (
            self.base_pos,
            self.base_rot,
            self.rpy,
            self.foot_force,
            self.contact,
            self.foot_pos,
            fcp.normal,
            fcp.offset,
            fcp.updated,
            extero,
            self.foot_clearance,
            self.ground_under_base,
            self.g_pos,
            self.g_rot,
        ) = perceive(
            v.qpos,
            v.trunk_xmat,
            v.site_xpos,
            self._foot_sites,
            v.sensordata,
            self._force_adr,
            fcp.normal,
            fcp.offset,
            self._foot_centric,
            self.course.kernel_args,
        )
        self.yaw = self.rpy[2]
        self.extero = extero if self._foot_centric else extero[0]
        self._trunk_contact = v.sensordata[self._trunk_contact_adr] > 0
        tile = self.course.tile_index(self.base_pos[0], self.base_pos[1])
        self._off_course = tile == -2
        if tile >= 0:
            self.terrain_type, self.terrain_level = self.course.tiles[tile].kind, self.course.tiles[tile].level
        else:
            self.terrain_type, self.terrain_level = "flat", 0

    def set_base_command(self, command: BaseCommand) -> None:
        """Command the base now (until the env's next draw, ``base_command_interval_s`` on)."""
        self.base_command = command
        self._base_cmd_array = command.as_array()

    def _goal_frame(self) -> tuple[np.ndarray, np.ndarray]:
        if self.goal_sampler.frame == "G":
            return self.g_pos, self.g_rot
        return self.base_pos, self.base_rot

    def set_ee_goal(self, pos_world: np.ndarray, rot_world: np.ndarray, duration: float, hold: float) -> None:
        """Command an EE goal given in the world now: expressed in the goal sampler's frame
        (so it moves with that frame), reached over ``duration`` s from the current EE pose,
        then held for ``hold`` s before the env draws the next one. For reach tests."""
        frame_pos, frame_rot = self._goal_frame()
        ee_pos, ee_rot = self.arm.ee_pose(self.data)
        self.goal = EEGoal(
            self.goal_sampler.frame,
            frame_rot.T @ (ee_pos - frame_pos),
            quat_from_mat(frame_rot.T @ ee_rot),
            frame_rot.T @ (np.asarray(pos_world, float) - frame_pos),
            quat_from_mat(frame_rot.T @ np.asarray(rot_world, float)),
            duration,
            self.goal_sampler.centre,
            hold=hold,
        )
        self._sense_goal()

    def _new_goal(self) -> None:
        share = self.config.bottle_share  # the coin is drawn only where it can land: 0 keeps the stream as it was
        if share > 0 and self.base_command.standing and self.np_random.random() < share:
            pos, rot = bottle_goal(self.np_random, self.base_pos, self.yaw, self.course.height)
            self.set_ee_goal(pos, rot, self.config.ee_goal_interval_s, 0.0)
            return
        ee_pos, ee_rot = self.arm.ee_pose(self.data)
        frame_pos, frame_rot = self._goal_frame()
        self.goal = self.goal_sampler.sample(self.np_random, frame_pos, frame_rot, self.base_pos, self.base_rot, ee_pos, ee_rot)

    def _sense_goal(self) -> None:
        """The EE command in the world and in the arm-base frame, and the EE pose."""
        frame_pos, frame_rot = self._goal_frame()
        self.goal_pos_w, self.goal_rot_w, self.ee_cmd = self.goal.command(frame_pos, frame_rot, self.base_pos, self.base_rot)
        self.ee_pos, self.ee_rot = self.arm.ee_pose(self.data)
        lead = frame_rot @ self.goal.velocity() * ARM_SERVO_LAG
        n = float(np.linalg.norm(lead))
        self._arm_goal_w = self.goal_pos_w + (lead * (IK_MAX_LEAD / n) if n > IK_MAX_LEAD else lead)

    def _observation(self) -> dict[str, np.ndarray]:
        v = self._views
        proprio = assemble_proprio(
            self.rpy,
            v.qpos,
            v.qvel,
            self._q_adr,
            self._dq_adr,
            self._actions[0],
            self._base_cmd_array,
            self.ee_cmd,
            self.contact,
            self.clock.phase,
            self.clock.on,
        )
        return {"proprio": proprio, "extero": self.extero.astype(np.float32)}

    @property
    def gate(self) -> int:
        """I(s): 1 on quasi-level terrain or under a standing base command (the paper's rule)."""
        return int(self.gate_by("paper"))

    def gate_by(self, rule: str, walking_gate: float = 0.0) -> float:
        """I(s) of the current state by one of ``GATE_RULES`` (see ``gate_rule`` for ``walking_gate``)."""
        planar = None  # the relief only where the rule reads it: env.gate runs on every step
        if rule in RING_RULES and self._foot_centric:
            planar = bool(ring_relief(self.extero) < PLANAR_RELIEF)
        quasi_level = self.terrain_type in QUASI_LEVEL_TYPES
        return float(gate_rule(quasi_level, self.base_command.standing, rule, planar, walking_gate))

    def _fell(self) -> bool:
        return bool(self._trunk_contact or abs(self.rpy[0]) > ROLL_LIMIT or abs(self.rpy[1]) > PITCH_LIMIT)

    def _reward_terms(self) -> np.ndarray:
        v = self._views
        a0, a1, a2 = self._actions
        terms = reward_terms(
            v.qvel,
            self.base_rot,
            self._base_cmd_array,
            self.ee_pos,
            self.ee_rot,
            self.goal_pos_w,
            self.goal_rot_w,
            self.base_pos[2] - self.ground_under_base,
            self.g_rot,
            v.qpos,
            self._q_adr,
            self._hip_idx,
            R.DEFAULT_LEG_Q,
            self.foot_clearance,
            self.clock.phase,
            not self.clock.on,
            self.contact,
            self.foot_pos,
            self._foot_prev,
            CONTROL_DT,
            v.actuator_force,
            a0,
            a1,
            a2,
            self._soft_lo,
            self._soft_hi,
        )
        self._foot_prev = self.foot_pos
        return terms

    def _info(self, unstable: bool) -> dict:
        params = self.physics_params
        return {
            "friction": params["friction"],
            "payload": params["payload"],
            "motor_strength": params["motor_strength"],
            "base_pos": self.base_pos,
            "base_quat": self._views.qpos[3:7].copy(),
            "base_lin_vel": self._views.qvel[:3].copy(),  # world frame
            "base_ang_vel": self._views.qvel[3:6].copy(),  # base frame
            "foot_pos": self.foot_pos,  # world, foot-sphere centres
            "contact_forces": self.foot_force,
            "contact": self.contact.copy(),
            "terrain_type": self.terrain_type,
            "terrain_level": self.terrain_level,
            "fcp_normal": self.fcp.normal.copy(),
            "fcp_offset": self.fcp.offset,
            "fcp_updated": self.fcp.updated,
            "ee_pos": self.ee_pos,
            "ee_quat": quat_from_mat(self.ee_rot),
            "ee_goal_pos": self.goal_pos_w,
            "ee_goal_quat": quat_from_mat(self.goal_rot_w),
            "base_command": self._base_cmd_array.copy(),
            "gait_phase": self.clock.phase if self.clock.on else None,  # None: the gait is off, all feet down
            "gate": self.gate,
            "reward_terms": as_dict(self.reward_terms),
            "numerical_instability": unstable,
        }


# which expert labels a frame in the terrain-gated KL: I(s) = 1 (pi_s) or 0 (pi_l), by rule.
# Frames log the terrain type and the base command, so any rule applies to any dataset.
# "paper" is the paper's indicator and what the env logs as the gate; the others are experiments on
# it (docs/RESULTS.md, thirty-second, thirty-third and thirty-sixth sessions). Only "planar" and "standing"
# look at the ground itself, so that a flat spawn platform on a stairs tile gets the labels of flat ground.
GATE_RULES: dict[str, str] = {
    "paper": "quasi-level ground or a standing base command",
    "terrain": "quasi-level ground alone: pi_l labels standing on the stairs, slopes and steps",
    "planar": "quasi-level ground, or a standing command where the ground around every foot is planar: pi_l labels "
    "standing among step edges, pi_s standing on slopes and on the flat platforms of any terrain",
    "standing": "a standing command where the ground around every foot is planar: pi_l labels all walking, on "
    "quasi-level ground too, and standing among step edges",
}
RING_RULES = ("planar", "standing")  # the rules that read the foot rings (sensing.ring_relief)
GATE_RULES_HELP = "; ".join(f"{name}: {text}" for name, text in GATE_RULES.items())
# who teaches a frame: the gated expert (pi_s where I(s) = 1, pi_l elsewhere), or one expert for every
# frame (the paper's ablation (e), no distillation): the labels of tawbc-distill and the DAgger mixing
TEACHERS = ("gated", "wbc", "loco")
PLANAR_RELIEF = 0.03  # m: ground is planar for the RING_RULES below this sensing.ring_relief (flat noise: 0.01)
# the rules that give walking on quasi-level ground to pi_l; a walking gate W in (0, 1] gives those frames
# I(s) = W instead: the loss weighs pi_s's KL by W and pi_l's by 1 - W, and the DAgger mixing lets pi_s act
# with probability W (docs/RESULTS.md, thirty-eighth session)
WALKING_GATE_RULES = ("standing",)
WALKING_GATE_HELP = (
    "I(s) of walking frames on quasi-level ground under --gate standing (default 0: pi_l labels them; 1: pi_s, as the "
    "paper's rule; between: both experts' KLs weighed, and on the DAgger mixed steps pi_s acts with that probability)"
)


def check_gate(rule: str, walking_gate: float = 0.0) -> None:
    """One clear ValueError for a gate rule and walking gate that do not go together."""
    if rule not in GATE_RULES:
        raise ValueError(f"gate rule {rule!r} is unknown; allowed: {', '.join(GATE_RULES)}")
    if not 0.0 <= walking_gate <= 1.0:
        raise ValueError(f"walking gate {walking_gate} is out of range; allowed: 0 to 1")
    if walking_gate and rule not in WALKING_GATE_RULES:
        raise ValueError(
            f"a walking gate needs a rule that gives walking on quasi-level ground to pi_l ({', '.join(WALKING_GATE_RULES)}); "
            f"gate rule {rule!r} gives it to pi_s"
        )


def gate_rule(quasi_level, standing, rule: str = "paper", planar=None, walking_gate: float = 0.0):
    """I(s) from whether the ground is quasi-level, whether the base command stands and, for the
    rules of ``RING_RULES``, whether the ground around the feet is planar: bools, or bool arrays of frames.
    A ``walking_gate`` above 0 (``WALKING_GATE_RULES`` only) makes it a float: that value on walking frames
    on quasi-level ground."""
    check_gate(rule, walking_gate)
    if rule == "paper":
        return quasi_level | standing
    if rule == "terrain":
        return quasi_level
    if rule in RING_RULES and planar is None:
        raise ValueError(f"gate rule {rule!r} needs the foot rings (exteroception 'rings')")
    if rule == "planar":
        return quasi_level | (standing & planar)
    gate = standing & planar  # rule == "standing"
    if not walking_gate:
        return gate
    walking = np.logical_and(quasi_level, np.logical_not(standing))  # not ~: the bools may be Python's
    return np.where(gate, 1.0, np.where(walking, walking_gate, 0.0))


def frame_gate(
    terrain_type: np.ndarray, base_command: np.ndarray, rule: str = "paper", rings=None, walking_gate: float = 0.0
) -> np.ndarray:
    """I(s) of logged frames, (N,), from their terrain type indices, base commands and, for the
    rules of ``RING_RULES``, their foot rings (N, 200) or (N, 4, 50) (None for frames of the base grid):
    bool, or float with a ``walking_gate``."""
    quasi_level = np.isin(np.asarray(terrain_type).reshape(-1), [TERRAIN_TYPES.index(t) for t in QUASI_LEVEL_TYPES])
    standing = BaseCommand.standing_rows(np.asarray(base_command).reshape(-1, 2))
    planar = None  # the relief only where the rule reads it: every dataset load calls this
    if rule in RING_RULES and rings is not None:
        planar = ring_relief(np.asarray(rings).reshape(-1, 4, POINTS_PER_FOOT)) < PLANAR_RELIEF
    return gate_rule(quasi_level, standing, rule, planar, walking_gate)


__all__ = [
    "GATE_RULES",
    "GATE_RULES_HELP",
    "PLANAR_RELIEF",
    "RING_RULES",
    "TEACHERS",
    "WALKING_GATE_HELP",
    "WALKING_GATE_RULES",
    "B2Z1Env",
    "EnvConfig",
    "check_gate",
    "frame_gate",
    "gate_rule",
]
