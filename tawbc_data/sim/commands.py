"""Base velocity commands and end-effector goals (the paper's "End-Effector Goal Sampling"
and "Training Details").

Base: v_x ~ U(-0.8, 0.8) m/s and yaw rate ~ U(-0.6, 0.6) rad/s in the heading frame,
resampled every ``BASE_COMMAND_INTERVAL`` s, a share of them standing (both zero).

EE goal, by mode:

- ``fcp`` (the paper): position in spherical coordinates (l, p, y) around the centre of
  the sampling frame S, which has G's orientation and sits at the fixed offset p_c in G
  (the shoulder at the nominal stance); l in [0.4, 0.8] m, p (elevation) in
  [-pi/3, pi/4], y in [-1.2, 1.2]. Orientation (the paper gives none; we follow VBC,
  whose sampling it cites): the EE x axis points away from the sphere centre along the
  goal's direction, rpy (0, -p, y) in S, plus a delta in roll, pitch and yaw each
  ~ U(-0.5, 0.5) rad. Earlier each of roll, pitch, yaw was ~ U(-pi/2, pi/2) in
  S (our first choice), which put most goals out of the Z1's reach (docs/RESULTS.md).
- ``base`` (ablation d): the same sphere fixed in the base frame B, centred on the
  shoulder.
- ``arm_config`` (pi_l): the pose, in B, of forward kinematics of a random arm
  configuration within ``robot.ARM_SAMPLE_RANGE`` that keeps the arm off the trunk, head
  and lidar.

A goal is drawn every T_i s. Over the interval the command moves from the EE pose at the
draw to the goal, p_cmd(t) = (1 - t/T_i) p_cur + (t/T_i) p_end, with p in spherical
coordinates (l, p, y) about the sphere centre (the orientation by slerp), as VBC, which
the paper follows here, interpolates: a straight line between two goals on either side
cuts across the trunk and the lidar, where the arm cannot go (docs/RESULTS.md, "EE goals
interpolated on the sphere"). The paper's eq. (5) prints the two weights the other way
round, which would jump to the goal and drift back; we follow the text ("interpolated with
the current pose") and Deep WBC / VBC. A candidate is rejected and redrawn when the EE
point or the wrist comes within 5 cm of the terrain or of the trunk at the goal or at any
of ``PATH_CHECKS`` points along the way there (VBC checks the path too).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.rotations import mat_from_quat, mat_from_rpy, matmul3, matvec3, quat_from_mat, rpy_from_mat, slerp
from tawbc_data.sim.sensing import NOMINAL_HEIGHT

V_X_RANGE = (-0.8, 0.8)  # m/s
YAW_RATE_RANGE = (-0.6, 0.6)  # rad/s
STANDING_SHARE = 0.2
BASE_COMMAND_INTERVAL = 5.0  # s

EE_L_RANGE = (0.4, 0.8)  # m
EE_P_RANGE = (-np.pi / 3, np.pi / 4)  # rad, elevation
EE_Y_RANGE = (-1.2, 1.2)  # rad, azimuth
EE_DELTA_RPY_RANGE = (-0.5, 0.5)  # rad, each of roll, pitch, yaw, about the pointing-outward orientation
EE_PAPER_RPY_RANGE = (-np.pi / 2, np.pi / 2)  # rad, each of roll, pitch, yaw in S: the paper's Training Details
# "outward" (default): the EE points outward along the goal's direction, turned by EE_DELTA_RPY_RANGE
# (VBC's construction); "paper": rpy each in EE_PAPER_RPY_RANGE in S, as printed, which puts most
# goals out of the Z1's reach from this trunk (README, "Choices")
GOAL_ORIENTATIONS: tuple[str, ...] = ("outward", "paper")
EE_GOAL_INTERVAL = 3.0  # s, T_i
GOAL_MODES: tuple[str, ...] = ("fcp", "base", "arm_config")

SHOULDER_IN_BASE = np.array([R.ARM_MOUNT[0], R.ARM_MOUNT[1], R.ARM_MOUNT[2] + R.SHOULDER_HEIGHT])
SPHERE_CENTRE_IN_G = SHOULDER_IN_BASE + np.array([0.0, 0.0, NOMINAL_HEIGHT])  # p_c
GOAL_CLEARANCE = 0.05  # m from terrain and trunk
PATH_CHECKS = 10  # points of the path to a candidate goal checked for collisions (the goal is the last)
MAX_GOAL_TRIES = 100
WRIST_TO_EE = R.EE_OFFSET_FROM_JOINT6
ARM_MOUNT = np.array(R.ARM_MOUNT, dtype=np.float64)


# the paper's bottle: a grasp on the ground in front of the robot, gripper down (tawbc-eval --bottle,
# --mixed-reach bottle; EnvConfig.bottle_share draws such goals in training)
BOTTLE_HEIGHT = 0.10  # m above the ground
BOTTLE_AHEAD, BOTTLE_SIDE = (0.55, 0.85), (-0.25, 0.25)  # m from the base, heading frame
_GRIPPER_DOWN = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # EE x axis along -z


def bottle_goal(rng: np.random.Generator, base_pos: np.ndarray, yaw: float, height) -> tuple[np.ndarray, np.ndarray]:
    """A grasp ``BOTTLE_HEIGHT`` above the ground ``height(x, y)``, drawn ahead of the base in its heading
    frame, gripper down: (position, rotation) in the world."""
    c, s = np.cos(yaw), np.sin(yaw)
    ahead, side = rng.uniform(*BOTTLE_AHEAD), rng.uniform(*BOTTLE_SIDE)
    x, y = base_pos[0] + c * ahead - s * side, base_pos[1] + s * ahead + c * side
    pos = np.array([x, y, height(x, y) + BOTTLE_HEIGHT])
    return pos, np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ _GRIPPER_DOWN


def sampling_frame(g_pos: np.ndarray, g_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frame S: G's orientation, origin translated by p_c expressed in G (eq. (4) and text)."""
    return g_pos + g_rot @ SPHERE_CENTRE_IN_G, g_rot


@dataclass(frozen=True)
class BaseCommand:
    v_x: float = 0.0
    yaw_rate: float = 0.0

    @property
    def standing(self) -> bool:
        return self.v_x == 0.0 and self.yaw_rate == 0.0

    @staticmethod
    def standing_rows(commands: np.ndarray) -> np.ndarray:
        """Which rows of logged base commands ``(..., 2)`` (v_x, yaw rate) are standing ones."""
        return np.all(np.asarray(commands) == 0.0, axis=-1)

    def as_array(self) -> np.ndarray:
        return np.array([self.v_x, self.yaw_rate])


def sample_base_command(rng: np.random.Generator, standing_share: float = STANDING_SHARE) -> BaseCommand:
    """Standing with probability ``standing_share``, else v_x and yaw rate uniform in their ranges."""
    if rng.random() < standing_share:
        return BaseCommand()
    return BaseCommand(float(rng.uniform(*V_X_RANGE)), float(rng.uniform(*YAW_RATE_RANGE)))


@dataclass
class EEGoal:
    """A goal being interpolated, expressed in its frame ('G' or 'B'), on the sphere about
    ``centre`` (same frame): the sampling sphere's centre, or the shoulder."""

    frame: str
    start_pos: np.ndarray
    start_quat: np.ndarray
    end_pos: np.ndarray
    end_quat: np.ndarray
    duration: float  # of the interpolation
    centre: np.ndarray
    elapsed: float = 0.0
    hold: float = 0.0  # s the goal is held after the interpolation (reach tests)

    def advance(self, dt: float) -> None:
        self.elapsed = min(self.elapsed + dt, self.duration + self.hold)

    @property
    def done(self) -> bool:
        return self.elapsed >= self.duration + self.hold - 1e-9

    @property
    def progress(self) -> float:
        return min(self.elapsed / self.duration, 1.0)

    def velocity(self) -> np.ndarray:
        """Rate of the commanded position in the goal's frame (m/s) along the spherical
        interpolation, zero once it is done."""
        if self.elapsed >= self.duration - 1e-9:
            return np.zeros(3)
        return path_velocity(self.start_pos, self.end_pos, self.centre, self.progress) / self.duration

    def pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Commanded (position, rotation matrix) in the goal's frame now."""
        return interpolate_pose(self.start_pos, self.start_quat, self.end_pos, self.end_quat, self.centre, self.progress)

    def command(self, frame_pos, frame_rot, base_pos, base_rot):
        """The command now: (position, rotation) in the world, and the 6-D pose in the
        arm-base frame (position, rpy) that o^p carries."""
        return goal_command(
            self.start_pos,
            self.start_quat,
            self.end_pos,
            self.end_quat,
            self.centre,
            self.progress,
            frame_pos,
            frame_rot,
            base_pos,
            base_rot,
            ARM_MOUNT,
        )


@numba.njit(cache=True)
def spherical_offset(l: float, p: float, y: float) -> np.ndarray:
    """The point at distance l, elevation p and azimuth y from the origin."""
    return l * np.array([np.cos(p) * np.cos(y), np.cos(p) * np.sin(y), np.sin(p)])


MIN_RADIUS = 1e-6  # m: a path end this close to the centre has no direction; the path is a straight line


@numba.njit(cache=True)
def _spherical(v):
    l = np.sqrt(np.sum(v * v))
    return l, np.arcsin(min(max(v[2] / max(l, MIN_RADIUS), -1.0), 1.0)), np.arctan2(v[1], v[0])


@numba.njit(cache=True)
def _path_coordinates(start_pos, end_pos, centre):
    """(l, p, y) of the start and the change to the end, the yaw the short way round;
    False where an end sits on the centre (then the path is a straight line)."""
    l0, p0, y0 = _spherical(start_pos - centre)
    l1, p1, y1 = _spherical(end_pos - centre)
    dy = (y1 - y0 + np.pi) % (2.0 * np.pi) - np.pi
    return np.array([l0, p0, y0]), np.array([l1 - l0, p1 - p0, dy]), min(l0, l1) > MIN_RADIUS


@numba.njit(cache=True)
def interpolate_position(start_pos, end_pos, centre, s):
    """The point a share ``s`` along the path: (1 - s) start + s end in (l, p, y) about ``centre``."""
    a, d, spherical = _path_coordinates(start_pos, end_pos, centre)
    if not spherical:
        return (1.0 - s) * start_pos + s * end_pos
    l, p, y = a + s * d
    return centre + spherical_offset(l, p, y)


@numba.njit(cache=True)
def path_velocity(start_pos, end_pos, centre, s):
    """d(position)/ds of ``interpolate_position`` (m per unit of s)."""
    a, d, spherical = _path_coordinates(start_pos, end_pos, centre)
    if not spherical:
        return end_pos - start_pos
    l, p, y = a + s * d
    cp, sp, cy, sy = np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return (
        d[0] * np.array([cp * cy, cp * sy, sp])
        + d[1] * l * np.array([-sp * cy, -sp * sy, cp])
        + d[2] * l * np.array([-cp * sy, cp * cy, 0.0])
    )


@numba.njit(cache=True)
def interpolate_pose(start_pos, start_quat, end_pos, end_quat, centre, s):
    """``interpolate_position`` for the position, slerp for the orientation."""
    return interpolate_position(start_pos, end_pos, centre, s), mat_from_quat(slerp(start_quat, end_quat, s))


@numba.njit(cache=True)
def goal_command(start_pos, start_quat, end_pos, end_quat, centre, s, frame_pos, frame_rot, base_pos, base_rot, mount):
    pos, rot = interpolate_pose(start_pos, start_quat, end_pos, end_quat, centre, s)
    pos_w, rot_w = frame_pos + matvec3(frame_rot, pos), matmul3(frame_rot, rot)
    rot_t = base_rot.T.copy()
    cmd = np.empty(6)
    cmd[:3] = matvec3(rot_t, pos_w - base_pos) - mount
    cmd[3:] = rpy_from_mat(matmul3(rot_t, rot_w))
    return pos_w, rot_w, cmd


def goal_orientation(p: float, y: float, delta_rpy: np.ndarray) -> np.ndarray:
    """The EE x axis along the direction (p, y) from the sphere centre, turned by ``delta_rpy``
    (added to the Euler angles, as VBC does)."""
    return mat_from_rpy(delta_rpy[0], -p + delta_rpy[1], y + delta_rpy[2])


def _inside_box(p_local: np.ndarray, centre, half, margin: float) -> bool:
    return bool(np.all(np.abs(p_local - np.asarray(centre)) <= np.asarray(half) + margin))


def collides_with_trunk(p_base: np.ndarray, margin: float = GOAL_CLEARANCE) -> bool:
    """Is a point (base frame) within ``margin`` of the trunk, head, tail or lidar."""
    if _inside_box(p_base, (0, 0, 0), R.TRUNK_HALF, margin):
        return True
    if _inside_box(p_base, R.HEAD_POS, R.HEAD_HALF, margin) or _inside_box(p_base, R.TAIL_POS, R.TAIL_HALF, margin):
        return True
    d = p_base - np.asarray(R.LIDAR_POS)
    return bool(np.hypot(d[0], d[1]) <= R.LIDAR_RADIUS + margin and abs(d[2]) <= R.LIDAR_HALF_LENGTH + margin)


class EEGoalSampler:
    """Draws EE goals in one of ``GOAL_MODES``, rejecting terrain and trunk collisions."""

    def __init__(self, mode: str, height_fn, arm, interval: float = EE_GOAL_INTERVAL, orientation: str = "outward"):
        """``arm``: the model's ``ArmKinematics`` (forward kinematics, self-contact check);
        ``orientation``: one of ``GOAL_ORIENTATIONS`` (the sphere modes)."""
        if mode not in GOAL_MODES:
            raise ValueError(f"goal_sampling {mode!r} is unknown; allowed: {', '.join(GOAL_MODES)}")
        if orientation not in GOAL_ORIENTATIONS:
            raise ValueError(f"goal_orientation {orientation!r} is unknown; allowed: {', '.join(GOAL_ORIENTATIONS)}")
        self.mode, self.height_fn, self.arm, self.interval = mode, height_fn, arm, interval
        self.orientation = orientation
        self.frame = "G" if mode == "fcp" else "B"
        self.centre = SPHERE_CENTRE_IN_G if mode == "fcp" else SHOULDER_IN_BASE  # of the sphere, in the frame
        lo = np.array([R.ARM_SAMPLE_RANGE[j][0] for j in R.ARM_JOINTS])
        hi = np.array([R.ARM_SAMPLE_RANGE[j][1] for j in R.ARM_JOINTS])
        self._arm_range = (lo, hi)
        self._home = arm.fk_in_base(np.array(R.ARM_HOME))
        self.rejected = 0  # candidates rejected so far (for diagnostics)

    def _candidate(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray] | None:
        if self.mode == "arm_config":  # a configuration that keeps the arm off the robot's body
            q = rng.uniform(*self._arm_range)
            return None if self.arm.touches_body(q) else self.arm.fk_in_base(q)
        l, p, y = rng.uniform(*EE_L_RANGE), rng.uniform(*EE_P_RANGE), rng.uniform(*EE_Y_RANGE)
        if self.orientation == "paper":
            return self.centre + spherical_offset(l, p, y), mat_from_rpy(*rng.uniform(*EE_PAPER_RPY_RANGE, 3))
        return self.centre + spherical_offset(l, p, y), goal_orientation(p, y, rng.uniform(*EE_DELTA_RPY_RANGE, 3))

    def collides(self, pos_w, rot_w, base_pos, base_rot) -> bool:
        wrist_w = pos_w - WRIST_TO_EE * rot_w[:, 0]
        for p in (pos_w, wrist_w):
            if p[2] < float(self.height_fn(p[0], p[1])) + GOAL_CLEARANCE:
                return True
            if collides_with_trunk(base_rot.T @ (p - base_pos)):
                return True
        return False

    def path_collides(self, start_pos, start_quat, end_pos, end_quat, frame_pos, frame_rot, base_pos, base_rot) -> bool:
        """Does the interpolated path (poses in the frame) collide at any of its ``PATH_CHECKS``
        points after the start? From a start that collides itself (the arm pressed against
        something) only the goal is checked, so that the arm can always move away."""
        start_w = frame_pos + frame_rot @ start_pos, frame_rot @ mat_from_quat(start_quat)
        points = range(1, PATH_CHECKS + 1) if not self.collides(*start_w, base_pos, base_rot) else (PATH_CHECKS,)
        for k in points:
            pos, rot = interpolate_pose(start_pos, start_quat, end_pos, end_quat, self.centre, k / PATH_CHECKS)
            if self.collides(frame_pos + frame_rot @ pos, frame_rot @ rot, base_pos, base_rot):
                return True
        return False

    def sample(self, rng, frame_pos, frame_rot, base_pos, base_rot, ee_pos_w, ee_rot_w) -> EEGoal:
        """A new goal in the frame (frame_pos, frame_rot), starting from the current EE pose."""
        start_pos = frame_rot.T @ (ee_pos_w - frame_pos)
        start_quat = quat_from_mat(frame_rot.T @ ee_rot_w)
        for _ in range(MAX_GOAL_TRIES):
            candidate = self._candidate(rng)
            if candidate is not None:
                pos, rot = candidate
                quat = quat_from_mat(rot)
                if not self.path_collides(start_pos, start_quat, pos, quat, frame_pos, frame_rot, base_pos, base_rot):
                    break
            self.rejected += 1
        else:  # nothing collision-free drawn: back to the default arm pose
            home_pos, rot = self._home
            pos = base_rot @ home_pos + base_pos  # world
            pos, quat = frame_rot.T @ (pos - frame_pos), quat_from_mat(frame_rot.T @ base_rot @ rot)
        return EEGoal(self.frame, start_pos, start_quat, pos, quat, self.interval, self.centre)
