"""A model-based trot in the student's action space: the locomotion core of the experts.

Given the privileged state of one env step, the base command and the env's gait phase
(None while the env's gait is off: then all four feet stand), it returns 12 leg joint
targets. It follows the env's gait clock (stance for the first ``DUTY_FACTOR`` of each
foot's cycle; when to step under a standing command is the env's decision, ``sim.gait``)
and keeps a small memory updated from the observed
trajectory only — a pose reference held within a few centimetres / 0.05 rad of the
actual base, each foot's liftoff and touchdown points, the body posture it follows — so
that it can label states another policy visited:

- posture: the asked ``BodyPosture`` (from the EE command, for pi_s) is followed at a
  limited rate (``TrotParams.posture_rate``): a jump, as when a new EE goal starts at the
  arm, would jump the stance targets and throw the body off the ground;

- ground: the plane through the four latest touchdown points (the feet's own map of the
  ground); with the terrain known, a share ``map_ground`` of its height and pitch comes
  instead from a plane fitted to the terrain under the body, which moves with the body where
  the feet's plane jumps by a riser at each touchdown on a flight; the desired base sits
  ``BodyPosture.height`` above it, pitched with it by ``TrotParams.terrain_pitch`` on top of
  the posture's own pitch and roll, and by ``climb_pitch`` more where the ground rises ahead
  (the rear feet kept their reach climbing square-on); where the ground rises toward the
  rear (walking backward up a flight, forward down one) the base also rises and pitches
  further nose down with that slope (``behind_height``, ``behind_pitch``, low-passed): the
  knees bend backward, and the shins met the step behind;
- stance feet stay where they are in the world and are mapped into the desired base
  frame, which leads the actual one by the commanded motion over a short horizon (with
  velocity damping, stronger across the heading; the push capped at ``max_push`` and at
  ``push_per_friction`` x the foot friction, since the stance legs' horizontal force grows
  with it and a full push slid the feet on slippery ground; where the commanded motion climbs
  the ground under the body, at ``climb_push_per_friction``, since less push there cost
  velocity tracking; with ``slip_speed`` > 0 the friction the push reads is learnt from
  observed slips instead, which a student's history can show where the true one it cannot):
  leg IK of those points moves the body; a stance
  foot takes up the roll, pitch and height part of that frame gradually over its stance
  (``TrotParams.stance_ramp``: a foot just down, with little load yet, slipped or tipped
  the body when asked for the whole correction at once); each stance foot's weight share
  is folded into its targets as (J^T f) / Kp; a stance foot still in the air is pushed
  down until it finds the ground, on the foothold its swing aimed at (carried along by the
  body instead, late feet slid off the edges of lower steps);
- swing feet lift, move and set down toward a Raibert foothold (the foot's nominal place,
  ``sim.gait.NOMINAL_FEET``, at mid-stance plus a velocity-error term); with the terrain
  known the apex clears the highest terrain on the path and the foothold is moved off stair
  edges and, where it can be, to a spot whose ground behind (the knees' side) stays under the
  shin (``shin_slope``): walking backward up a flight, the shins of feet set down just in
  front of a riser caught on it.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass

import numba
import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.env import FRICTION_RANGE
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS, GAIT_PERIOD, NOMINAL_FEET
from tawbc_data.sim.leg_kinematics import ik_kernel, jacobian_kernel
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.rotations import mat_from_quat, mat_from_rpy, rpy_from_mat
from tawbc_data.sim.sensing import NOMINAL_HEIGHT, fit_plane
from tawbc_data.sim.terrain import Course, course_height_kernel

G = 9.81
R_FOOT = R.FOOT_RADIUS
STANCE_TIME = GAIT_PERIOD * DUTY_FACTOR
SWING_TIME = GAIT_PERIOD * (1 - DUTY_FACTOR)
LEG_KP = np.array([R.KP[p] for p in R.LEG_PARTS])
LEG_LO = np.tile([R.JOINT_RANGE[p][0] for p in R.LEG_PARTS], 4)
LEG_HI = np.tile([R.JOINT_RANGE[p][1] for p in R.LEG_PARTS], 4)
# foothold shifts tried to keep off edges: along the heading and across it (m)
_ALONG, _ACROSS = np.meshgrid(np.linspace(-0.16, 0.16, 17), np.linspace(-0.08, 0.08, 9), indexing="ij")
EDGE_SHIFTS = np.stack([_ALONG.ravel(), _ACROSS.ravel()], axis=1)
SHIN_PROBES = np.arange(1, 8) * 0.04  # m behind a foothold where its shin passes
EDGE_ORDER = np.argsort(np.hypot(EDGE_SHIFTS[:, 0], 2 * EDGE_SHIFTS[:, 1]), kind="stable")  # prefer small, along


@dataclass(frozen=True)
class TrotParams:
    swing_clearance: float = 0.14  # m above the highest terrain on the swing path (0.08: twice the stairs falls on tuning seeds)
    raibert_gain: float = 0.2  # s: foothold shift per m/s of velocity error
    max_push: float = 0.08  # m: the desired base leads the actual by at most this
    lead_time: float = 0.04  # s: how far ahead of the actual base the desired one is placed
    ref_gain: float = 0.3  # share of the position-reference error added to the lead
    yaw_gain: float = 1.0  # share of the heading-reference error added to the lead
    yaw_damping: float = 0.2  # s: heading lead taken off per rad/s of yaw-rate error (0.4 made the yaw loop oscillate)
    vel_damping: float = 0.1  # s: position lead taken off per m/s of velocity error
    xy_slack: float = 0.04  # m: the position reference stays this close to the base
    yaw_slack: float = 0.05  # rad: the heading reference stays this close to the base
    reach_down: float = 0.02  # m per step a late stance foot is pushed down
    edge_margin: float = 0.07  # m: footholds keep this far from a height step (terrain known)
    terrain_pitch: float = 0.4  # share of the ground plane's pitch (along the heading) the base follows
    path_samples: int = 8  # terrain samples along a swing path for its apex
    set_down_under_foot: bool = True  # the last third of a swing aims at the ground under the foot itself
    posture_rate: float = 0.12  # m/s: how fast the trot follows a change of the posture's height
    posture_rate_angle: float = 0.5  # rad/s: ... and of its pitch and roll
    late_start: float = 0.15  # share of a swing past which a foot waits for its next swing to start
    push_per_friction: float = 0.05  # m of push per unit of foot friction, up to max_push (0: max_push; 0.07 slid more feet)
    stance_ramp: float = 1.0  # share of a stance over which a foot takes up the roll, pitch and height correction (0: at once)
    behind_height: float = 0.12  # m of base height per unit of ground slope rising toward the rear (0: off)
    behind_pitch: float = 0.3  # extra share of that slope the base pitches with, nose down (0: off)
    behind_tau: float = 0.3  # s: time constant of the low-pass on that slope
    lat_damping: float = 0.1  # s: taken off on top of that per m/s of lateral velocity (heading frame)
    climb_pitch: float = 0.3  # extra share of the ground's pitch the base follows where it rises ahead (0: off)
    shin_slope: float = 1.0  # footholds keep the ground behind them (the knees' side) below this rise per m (0: off)
    step_turn_cap: float = 0.3  # rad/s: the most the trot turns over stepped ground (terrain known; 0: off)
    step_residual: float = 0.06  # m: stepped ground: a plane fitted under the body misses a sample by more than this
    climb_push_per_friction: float = 0.07  # push_per_friction where the command climbs over climb_grade (terrain known; 0: off)
    climb_grade: float = 0.1  # rise per m along the commanded motion, of the plane under the body
    map_ground: float = 0.5  # share of the ground plane's height and pitch from the terrain under the body (0: feet only)
    # the push's friction learnt from observed slips instead of read from the privileged state (0: off, the true one):
    # it starts at slip_start, each frame a held stance foot slides faster than slip_speed multiplies it by slip_cut
    # (down to the env's lowest friction), and it returns toward slip_start at slip_recover per s
    slip_speed: float = 0.0  # m/s
    slip_cut: float = 0.85
    slip_recover: float = 0.5  # friction units per s
    slip_start: float = 1.2

    @classmethod
    def overrides(cls, text: str) -> dict:
        """The fields a JSON object sets, e.g. '{"slip_speed": 0.1}' ("": none), each value
        checked against its field's type and given that type."""
        try:
            given = json.loads(text) if text.strip() else {}
        except json.JSONDecodeError:
            given = None
        if not isinstance(given, dict):
            raise ValueError(f"trot settings {text!r} are not a JSON object of TrotParams fields")
        kinds = {f.name: type(f.default) for f in dataclasses.fields(cls)}
        values = {}
        for name, value in given.items():
            if name not in kinds:
                raise ValueError(f"trot setting {name!r} is unknown; allowed: {', '.join(kinds)}")
            kind = kinds[name]
            number = isinstance(value, (int, float)) and not isinstance(value, bool)
            if not (isinstance(value, bool) if kind is bool else number and (kind is float or float(value).is_integer())):
                wanted = {bool: "true or false", int: "a whole number"}.get(kind, "a number")
                raise ValueError(f"trot setting {name!r} must be {wanted}, not {value!r}")
            values[name] = kind(value)
        return values

    @classmethod
    def from_json(cls, text: str) -> TrotParams:
        """The defaults with the fields ``text`` sets (``overrides``)."""
        return cls(**cls.overrides(text))

    @classmethod
    def settings_json(cls, text: str) -> str:
        """``text`` in one form (sorted keys, each value of its field's type; "" for none), so
        that equal settings compare equal when a collection or a run resumes."""
        values = cls.overrides(text)
        return json.dumps(values, sort_keys=True) if values else ""


@dataclass
class BodyPosture:
    """Base pose relative to the ground plane under the feet."""

    height: float = NOMINAL_HEIGHT  # m above the ground plane, along world z
    pitch: float = 0.0
    roll: float = 0.0


# the kernel reads the parameters as one array, in TrotParams' field order
_PARAM_NAMES = tuple(f.name for f in dataclasses.fields(TrotParams))
_NO_TERRAIN = (np.zeros(5), np.zeros((0, 12)), np.zeros((0, 5)), np.zeros(0))


class Trot:
    """The gait controller for one env; ``course`` is the exact terrain, or None when blind."""

    def __init__(self, course: Course | None = None, params: TrotParams = TrotParams()):
        self.course_args = course.kernel_args if course is not None else _NO_TERRAIN
        self.perceptive = course is not None
        self.params = params
        self._p = np.array([float(getattr(params, n)) for n in _PARAM_NAMES])
        self.reset()

    def reset(self) -> None:
        self._ref = np.zeros(3)  # (x, y, yaw) pose reference
        self._liftoff = np.zeros((4, 3))
        self._touchdown = np.zeros((4, 3))  # soles at the latest touchdowns
        self._was_stance = np.ones(4, dtype=np.bool_)
        self._started = np.zeros(1, dtype=np.bool_)
        self._foothold = np.zeros((4, 2))  # each swing's planned foothold
        self._landed = np.ones(4, dtype=np.bool_)  # down since its stance began
        self._behind = np.zeros(1)  # low-passed ground slope rising toward the rear
        self._slip_mu = np.array([self.params.slip_start])  # the push's friction learnt from slips (slip_speed > 0)
        self._held = np.zeros(4, dtype=np.bool_)  # stance feet on the ground at the last step
        self._posture: np.ndarray | None = None  # the posture followed: the asked one, rate-limited

    def _follow(self, posture: BodyPosture) -> np.ndarray:
        """Rate-limit posture changes (a memory of the observed EE commands the posture comes
        from): a posture jump, as when a new EE goal starts at the arm, would jump the stance
        targets and throw the body off the ground."""
        asked = (posture.height, posture.pitch, posture.roll)
        if self._posture is None:  # from the nominal one, where the env starts the robot
            self._posture = np.array([NOMINAL_HEIGHT, 0.0, 0.0])
        rates = (self.params.posture_rate, self.params.posture_rate_angle, self.params.posture_rate_angle)
        for i, (a, rate) in enumerate(zip(asked, rates, strict=True)):  # plain floats: np.clip costs more
            step = rate * CONTROL_DT
            self._posture[i] += min(max(a - self._posture[i], -step), step)
        return self._posture

    def targets(
        self, priv: dict, command: np.ndarray, phase: float | None, posture: BodyPosture, q_leg: np.ndarray
    ) -> np.ndarray:
        """12 leg joint targets (rad) for this control step; ``phase`` None: the gait is off, stand."""
        return _trot_step(
            np.asarray(priv["base_pos"], np.float64),
            np.asarray(priv["base_quat"], np.float64),
            np.asarray(priv["base_lin_vel"], np.float64),
            np.asarray(priv["base_ang_vel"], np.float64),
            np.asarray(priv["foot_pos"], np.float64),
            np.asarray(priv["contact"], np.bool_),
            float(priv.get("payload", 0.0)),
            float(priv.get("friction", 1.0)),
            np.asarray(command, np.float64),
            phase is not None,
            0.0 if phase is None else float(phase),
            self._follow(posture),
            np.ascontiguousarray(q_leg, np.float64),
            self._p,
            self.perceptive,
            self.course_args,
            self._ref,
            self._liftoff,
            self._touchdown,
            self._was_stance,
            self._started,
            self._foothold,
            self._landed,
            self._behind,
            self._slip_mu,
            self._held,
        )


# one compiled call per control step: the numpy version spent some 70 small array
# operations a step, several times the arithmetic (benchmarks/experts.py)
_P = {name: i for i, name in enumerate(_PARAM_NAMES)}
_SWING_CLEARANCE, _RAIBERT, _MAX_PUSH, _LEAD = _P["swing_clearance"], _P["raibert_gain"], _P["max_push"], _P["lead_time"]
_REF_GAIN, _YAW_GAIN, _YAW_DAMP, _VEL_DAMP = _P["ref_gain"], _P["yaw_gain"], _P["yaw_damping"], _P["vel_damping"]
_XY_SLACK, _YAW_SLACK, _REACH_DOWN, _EDGE = _P["xy_slack"], _P["yaw_slack"], _P["reach_down"], _P["edge_margin"]
_TERRAIN_PITCH, _SAMPLES, _UNDER = _P["terrain_pitch"], _P["path_samples"], _P["set_down_under_foot"]
_LATE_START, _PUSH_MU, _RAMP = _P["late_start"], _P["push_per_friction"], _P["stance_ramp"]
_BEHIND_H, _BEHIND_P, _BEHIND_TAU = _P["behind_height"], _P["behind_pitch"], _P["behind_tau"]
_LAT_DAMP, _SHIN, _CLIMB_P = _P["lat_damping"], _P["shin_slope"], _P["climb_pitch"]
_TURN_CAP, _STEP_RES, _MAP_GROUND = _P["step_turn_cap"], _P["step_residual"], _P["map_ground"]
_CLIMB_PUSH_MU, _CLIMB_GRADE = _P["climb_push_per_friction"], _P["climb_grade"]
_SLIP_SPEED, _SLIP_CUT, _SLIP_RECOVER, _SLIP_START = _P["slip_speed"], _P["slip_cut"], _P["slip_recover"], _P["slip_start"]
_MU_LOW = FRICTION_RANGE[0]
_ORDERED_SHIFTS = np.ascontiguousarray(EDGE_SHIFTS[EDGE_ORDER])
_TOTAL_MASS = R.total_mass()


@numba.njit(cache=True)
def _smooth(x):
    x = min(max(x, 0.0), 1.0)
    return x * x * (3 - 2 * x)


@numba.njit(cache=True)
def _height1(x, y, course_args):
    xs, ys, out = np.array([x]), np.array([y]), np.empty(1)
    course_height_kernel(xs, ys, out, *course_args)
    return out[0]


_GRID_ALONG, _GRID_ACROSS = np.meshgrid(np.linspace(-0.45, 0.45, 7), np.linspace(-0.3, 0.3, 5), indexing="ij")
STEP_GRID = np.stack([_GRID_ALONG.ravel(), _GRID_ACROSS.ravel()], axis=1)  # heading frame, under the body
# the least-squares plane through heights on the fixed grid is one matrix product with its pseudo-inverse
_STEP_DESIGN = np.column_stack([np.ones(len(STEP_GRID)), STEP_GRID])
_STEP_PINV = np.ascontiguousarray(np.linalg.pinv(_STEP_DESIGN))


@numba.njit(cache=True)
def ground_under_body(base_pos, yaw, course_args):
    """The plane fitted by least squares to the ground under the body (``STEP_GRID``), as
    (height under the base, rise per m along the heading, rise per m across it), and its
    largest miss (m): 0 on a plane or a slope's face, 4.5-13 cm on a level-6 flight."""
    n = STEP_GRID.shape[0]
    c, s = np.cos(yaw), np.sin(yaw)
    xs, ys, hs = np.empty(n), np.empty(n), np.empty(n)
    for j in range(n):
        xs[j] = base_pos[0] + c * STEP_GRID[j, 0] - s * STEP_GRID[j, 1]
        ys[j] = base_pos[1] + s * STEP_GRID[j, 0] + c * STEP_GRID[j, 1]
    course_height_kernel(xs, ys, hs, *course_args)
    coef = _STEP_PINV @ hs
    worst = 0.0
    for j in range(n):
        worst = max(worst, abs(hs[j] - coef[0] - coef[1] * STEP_GRID[j, 0] - coef[2] * STEP_GRID[j, 1]))
    return coef, worst


@numba.njit(cache=True)
def step_residual(base_pos, yaw, course_args):
    """The largest miss (m) of the plane under the body (``ground_under_body``)."""
    return ground_under_body(base_pos, yaw, course_args)[1]


@numba.njit(cache=True)
def _trot_step(base_pos, base_quat, vel_w, ang_vel_b, feet_w, contact, payload, friction, command, gait_on, phase, posture,
               q_leg, p, perceptive, course_args, ref, liftoff, touchdown, was_stance, started, foothold, landed,
               behind_f, slip_mu, held):  # fmt: skip
    base_rot = mat_from_quat(base_quat)
    yaw = np.arctan2(base_rot[1, 0], base_rot[0, 0])
    standing = not gait_on
    cap = p[_TURN_CAP]
    map_plane, miss = np.zeros(3), 0.0
    if perceptive and (p[_MAP_GROUND] > 0 or p[_CLIMB_PUSH_MU] > 0 or 0 < cap < abs(command[1])):
        map_plane, miss = ground_under_body(base_pos, yaw, course_args)
    push_mu = p[_PUSH_MU]
    if perceptive and p[_CLIMB_PUSH_MU] > 0 and map_plane[1] * command[0] > p[_CLIMB_GRADE] * abs(command[0]):
        push_mu = p[_CLIMB_PUSH_MU]  # climbing: the lower push cost velocity tracking
    if perceptive and 0 < cap < abs(command[1]) and miss > p[_STEP_RES]:
        command = command.copy()  # turning over stepped ground: every fall traced on high stairs came in a turn
        command[1] = min(max(command[1], -cap), cap)
    foot_phase = np.empty(4)
    for k in range(4):
        foot_phase[k] = (phase + FOOT_PHASE_OFFSETS[k]) % 1.0
    stance = np.empty(4, dtype=np.bool_)
    for k in range(4):
        stance[k] = standing or foot_phase[k] < DUTY_FACTOR
        # a swing begins at its start: a foot whose swing the gait began while it stood
        # (walking starts, a step in place) waits for its next one
        late = (foot_phase[k] - DUTY_FACTOR) / (1 - DUTY_FACTOR) > p[_LATE_START]
        if not stance[k] and was_stance[k] and late:
            stance[k] = True

    # memory: the push's friction from observed slips: a held stance foot is where the last step saw it
    if p[_SLIP_SPEED] > 0:
        slipped = False
        for k in range(4):
            if held[k] and stance[k] and contact[k]:
                dx, dy = feet_w[k, 0] - touchdown[k, 0], feet_w[k, 1] - touchdown[k, 1]
                slipped = slipped or np.hypot(dx, dy) > p[_SLIP_SPEED] * CONTROL_DT
        if slipped:
            slip_mu[0] = max(slip_mu[0] * p[_SLIP_CUT], _MU_LOW)
        else:
            slip_mu[0] = min(slip_mu[0] + p[_SLIP_RECOVER] * CONTROL_DT, p[_SLIP_START])
        friction = slip_mu[0]

    # memory: liftoff and touchdown points from the observed feet
    if not started[0]:
        for k in range(4):
            touchdown[k] = feet_w[k]
            touchdown[k, 2] -= R_FOOT
        ref[0], ref[1], ref[2] = base_pos[0], base_pos[1], yaw
        started[0] = True
    for k in range(4):
        if not stance[k] and was_stance[k]:
            liftoff[k] = feet_w[k]
        if not stance[k]:
            landed[k] = False
        if stance[k] and contact[k]:
            landed[k] = True
            touchdown[k] = feet_w[k]
            touchdown[k, 2] -= R_FOOT
        held[k] = stance[k] and contact[k]
        was_stance[k] = stance[k]

    # pose reference: integrated from the commands, kept near the actual base
    v_cmd = np.array([command[0] * np.cos(ref[2]), command[0] * np.sin(ref[2])])
    ref[0] += v_cmd[0] * CONTROL_DT
    ref[1] += v_cmd[1] * CONTROL_DT
    ref[2] += command[1] * CONTROL_DT
    dx, dy = ref[0] - base_pos[0], ref[1] - base_pos[1]
    dist = np.hypot(dx, dy)
    if dist > p[_XY_SLACK]:
        ref[0], ref[1] = base_pos[0] + dx * p[_XY_SLACK] / dist, base_pos[1] + dy * p[_XY_SLACK] / dist
    yaw_err = min(max((ref[2] - yaw + np.pi) % (2 * np.pi) - np.pi, -p[_YAW_SLACK]), p[_YAW_SLACK])
    ref[2] = yaw + yaw_err

    # desired base frame
    if standing:  # over the feet: where the stance would put them at their nominal places
        mx = my = fx = fy = 0.0
        for k in range(4):
            mx += touchdown[k, 0] / 4
            my += touchdown[k, 1] / 4
            fx += NOMINAL_FEET[k, 0] / 4
            fy += NOMINAL_FEET[k, 1] / 4
        cx = mx - (base_rot[0, 0] * fx + base_rot[0, 1] * fy)
        cy = my - (base_rot[1, 0] * fx + base_rot[1, 1] * fy)
        ref[0] = base_pos[0] + min(max(cx - base_pos[0], -p[_XY_SLACK]), p[_XY_SLACK])
        ref[1] = base_pos[1] + min(max(cy - base_pos[1], -p[_XY_SLACK]), p[_XY_SLACK])
    # velocity damping, harder across the heading, where no command asks for speed: with the
    # feet centred under the centre of mass this cut the drift on the stairs (docs/RESULTS.md)
    v_lat = -np.sin(yaw) * vel_w[0] + np.cos(yaw) * vel_w[1]
    damp = np.empty(2)
    damp[0] = p[_VEL_DAMP] * (vel_w[0] - v_cmd[0]) - p[_LAT_DAMP] * v_lat * np.sin(yaw)
    damp[1] = p[_VEL_DAMP] * (vel_w[1] - v_cmd[1]) + p[_LAT_DAMP] * v_lat * np.cos(yaw)
    lead = np.empty(2)
    for i in range(2):
        lead[i] = base_pos[i] + v_cmd[i] * p[_LEAD] + p[_REF_GAIN] * (ref[i] - base_pos[i]) - damp[i]
    px, py = lead[0] - base_pos[0], lead[1] - base_pos[1]
    n_push = np.hypot(px, py)
    max_push = min(p[_MAX_PUSH], push_mu * friction) if push_mu > 0 else p[_MAX_PUSH]
    if n_push > max_push:
        lead[0], lead[1] = base_pos[0] + px * max_push / n_push, base_pos[1] + py * max_push / n_push
    yaw_rate = base_rot[2, 0] * ang_vel_b[0] + base_rot[2, 1] * ang_vel_b[1] + base_rot[2, 2] * ang_vel_b[2]
    des_yaw = yaw + command[1] * p[_LEAD] + p[_YAW_GAIN] * yaw_err - p[_YAW_DAMP] * (yaw_rate - command[1])
    normal, offset = fit_plane(touchdown)
    ground_z = -(offset + normal[0] * lead[0] + normal[1] * lead[1]) / normal[2]
    c, s = np.cos(des_yaw), np.sin(des_yaw)
    slope_fwd = -(normal[0] * c + normal[1] * s) / normal[2]
    share = p[_MAP_GROUND] if perceptive else 0.0
    if share > 0:  # the feet's plane jumps by a riser as a foot lands a step lower; the map's moves with the body
        ax, ay = lead[0] - base_pos[0], lead[1] - base_pos[1]
        cy, sy = np.cos(yaw), np.sin(yaw)
        map_z = map_plane[0] + map_plane[1] * (cy * ax + sy * ay) + map_plane[2] * (cy * ay - sy * ax)
        ground_z += share * (map_z - ground_z)
        slope_fwd += share * (map_plane[1] - slope_fwd)
    behind_f[0] += CONTROL_DT / (p[_BEHIND_TAU] + CONTROL_DT) * (max(-slope_fwd, 0.0) - behind_f[0])
    behind = behind_f[0]  # the ground rises toward the rear: the shins meet the step behind
    des_pos = np.array([lead[0], lead[1], ground_z + posture[0] + p[_BEHIND_H] * behind])
    des_roll = posture[2]
    des_pitch = (posture[1] - p[_TERRAIN_PITCH] * np.arctan(slope_fwd) + p[_BEHIND_P] * np.arctan(behind)
                 - p[_CLIMB_P] * np.arctan(max(slope_fwd, 0.0)))  # fmt: skip
    des_rot = mat_from_rpy(des_roll, des_pitch, des_yaw)
    rpy = rpy_from_mat(base_rot)

    # foot targets in the world
    targets_w = feet_w.copy()
    heading = np.array([np.cos(yaw), np.sin(yaw)])
    for k in range(4):
        if stance[k]:
            if not contact[k]:
                targets_w[k, 2] -= p[_REACH_DOWN]  # a stance foot still in the air: put it down,
                if not landed[k]:  # on its planned foothold: carried along by the body, late feet slid off steps
                    targets_w[k, 0], targets_w[k, 1] = foothold[k, 0], foothold[k, 1]
            continue
        progress = (foot_phase[k] - DUTY_FACTOR) / (1 - DUTY_FACTOR)
        ahead = (1 - progress) * SWING_TIME + STANCE_TIME / 2
        yaw_at = yaw + command[1] * ahead
        ca, sa = np.cos(yaw_at), np.sin(yaw_at)
        fh = np.empty((1, 2))
        fh[0, 0] = (base_pos[0] + v_cmd[0] * ahead + ca * NOMINAL_FEET[k, 0] - sa * NOMINAL_FEET[k, 1]
                    + p[_RAIBERT] * (vel_w[0] - v_cmd[0]))  # fmt: skip
        fh[0, 1] = (base_pos[1] + v_cmd[1] * ahead + sa * NOMINAL_FEET[k, 0] + ca * NOMINAL_FEET[k, 1]
                    + p[_RAIBERT] * (vel_w[1] - v_cmd[1]))  # fmt: skip
        start = liftoff[k]
        if perceptive:
            fh = _off_edges_kernel(fh, heading, p[_EDGE], p[_SHIN], _ORDERED_SHIFTS, course_args)
            ground_td = _height1(fh[0, 0], fh[0, 1], course_args)
            n_s = int(p[_SAMPLES])
            xs, ys, hs = np.empty(n_s), np.empty(n_s), np.empty(n_s)
            for j in range(n_s):
                t = j / (n_s - 1)
                xs[j] = start[0] + t * (fh[0, 0] - start[0])
                ys[j] = start[1] + t * (fh[0, 1] - start[1])
            course_height_kernel(xs, ys, hs, *course_args)
            apex = hs.max() + R_FOOT + p[_SWING_CLEARANCE]
            if p[_UNDER] > 0.5 and progress > 0.65:  # set down on the ground under the foot itself
                ground_td = _height1(feet_w[k, 0], feet_w[k, 1], course_args)
        else:  # blind: flat ground at the touchdown plane, fixed clearance
            ground_td = -(offset + normal[0] * fh[0, 0] + normal[1] * fh[0, 1]) / normal[2]
            apex = max(start[2], ground_td + R_FOOT) + p[_SWING_CLEARANCE]
        # lift, move, set down: horizontal motion between 15 % and 85 % of the swing
        w = _smooth((progress - 0.15) / 0.7)
        up, down = _smooth(progress / 0.35), _smooth((progress - 0.65) / 0.35)
        foothold[k, 0], foothold[k, 1] = fh[0, 0], fh[0, 1]
        targets_w[k, 0] = start[0] + w * (fh[0, 0] - start[0])
        targets_w[k, 1] = start[1] + w * (fh[0, 1] - start[1])
        targets_w[k, 2] = (1 - down) * (start[2] + up * (apex - start[2])) + down * (ground_td + R_FOOT)

    # stance feet into the desired base frame, swing feet into the actual one; IK
    targets_b = np.empty((1, 4, 3))
    for k in range(4):
        if not stance[k]:
            d = targets_w[k] - base_pos
            for i in range(3):
                targets_b[0, k, i] = d[0] * base_rot[0, i] + d[1] * base_rot[1, i] + d[2] * base_rot[2, i]
            continue
        # a stance foot takes up the roll, pitch and height correction as its stance goes on: at
        # once, a foot just down (often on a new step, with little load yet) slipped or tipped
        # the body; the heading and the push it takes at once (ramped too, they cost tracking)
        b = 1.0 if standing or p[_RAMP] <= 0 else _smooth(foot_phase[k] / DUTY_FACTOR / p[_RAMP])
        d = targets_w[k] - np.array([des_pos[0], des_pos[1], base_pos[2] + b * (des_pos[2] - base_pos[2])])
        rot = des_rot if b >= 1.0 else mat_from_rpy(rpy[0] + b * (des_roll - rpy[0]), rpy[1] + b * (des_pitch - rpy[1]), des_yaw)
        for i in range(3):
            targets_b[0, k, i] = d[0] * rot[0, i] + d[1] * rot[1, i] + d[2] * rot[2, i]
    q = ik_kernel(targets_b)[0]
    n_stance = stance.sum()
    if n_stance > 0:  # weight share of each stance foot as joint torques folded into the targets
        f_z = -(_TOTAL_MASS + payload) * G / n_stance  # what a foot pushes on the ground (world z)
        f_base = f_z * base_rot[2]  # = R^T (0, 0, f_z)
        jac = jacobian_kernel(q_leg.reshape(1, 4, 3))[0]
        for k in range(4):
            if stance[k]:
                for j in range(3):
                    tau = jac[k, 0, j] * f_base[0] + jac[k, 1, j] * f_base[1] + jac[k, 2, j] * f_base[2]
                    q[k, j] += tau / LEG_KP[j]
    out = q.ravel().copy()
    for i in range(12):
        out[i] = min(max(out[i], LEG_LO[i]), LEG_HI[i])
    return out


# compiled: candidates are tried nearest first and the search stops at the first level
# spot, where the vectorised numpy version had to test all 153 x 5 probes per foot. With
# ``shin_slope`` > 0 it goes on to the first level spot that also keeps the ground behind
# under the shin (a line rising ``shin_slope`` per m behind the foothold); where none does,
# the first level spot stands
@numba.njit(cache=True)
def _off_edges_kernel(foothold, heading, margin, shin_slope, shifts, course_args):
    side = np.array([-heading[1], heading[0]])
    probe = np.array([[0.0, 0.0], [margin, 0.0], [-margin, 0.0], [0.0, margin], [0.0, -margin]])
    out = foothold.copy()
    xs, ys, h = np.empty(5), np.empty(5), np.empty(5)
    bx, by, hb = np.empty(SHIN_PROBES.shape[0]), np.empty(SHIN_PROBES.shape[0]), np.empty(SHIN_PROBES.shape[0])
    for f in range(foothold.shape[0]):
        found = False
        for c in range(shifts.shape[0]):
            cx = foothold[f, 0] + shifts[c, 0] * heading[0] + shifts[c, 1] * side[0]
            cy = foothold[f, 1] + shifts[c, 0] * heading[1] + shifts[c, 1] * side[1]
            for j in range(5):
                xs[j] = cx + probe[j, 0] * heading[0] + probe[j, 1] * side[0]
                ys[j] = cy + probe[j, 0] * heading[1] + probe[j, 1] * side[1]
            course_height_kernel(xs, ys, h, *course_args)
            if h.max() - h.min() >= 0.01:
                continue
            if not found:  # the nearest level spot: the answer unless a spot also clears the shins
                out[f, 0], out[f, 1] = cx, cy
                found = True
                if shin_slope <= 0:
                    break
            # the knees bend backward: the ground behind a foot must stay below its shin
            for j in range(SHIN_PROBES.shape[0]):
                bx[j] = cx - SHIN_PROBES[j] * heading[0]
                by[j] = cy - SHIN_PROBES[j] * heading[1]
            course_height_kernel(bx, by, hb, *course_args)
            clear = True
            for j in range(SHIN_PROBES.shape[0]):
                if hb[j] - h[0] > shin_slope * SHIN_PROBES[j]:
                    clear = False
                    break
            if clear:
                out[f, 0], out[f, 1] = cx, cy
                break
    return out
