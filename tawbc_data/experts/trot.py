"""A model-based trot in the student's action space: the locomotion core of the experts.

Given the privileged state of one env step, the base command and the env's gait phase,
it returns 12 leg joint targets. It follows the env's gait clock (stance for the first
``DUTY_FACTOR`` of each foot's cycle) and keeps a small memory updated from the observed
trajectory only — a pose reference held within a few centimetres / 0.05 rad of the
actual base, each foot's liftoff and touchdown points — so that it can label states
another policy visited:

- ground: the plane through the four latest touchdown points (the feet's own map of the
  ground); the desired base sits ``BodyPosture.height`` above it, pitched with it by
  ``TrotParams.terrain_pitch`` on top of the posture's own pitch and roll;
- stance feet stay where they are in the world and are mapped into the desired base
  frame, which leads the actual one by the commanded motion over a short horizon (the
  push capped, with velocity damping): leg IK of those points moves the body; each
  stance foot's weight share is folded into its targets as (J^T f) / Kp; a stance foot
  still in the air is pushed down until it finds the ground;
- swing feet lift, move and set down toward a Raibert foothold (the hip's position at
  mid-stance plus a velocity-error term); with the terrain known the apex clears the
  highest terrain on the path and the foothold is moved off stair edges.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.gait import DUTY_FACTOR, FOOT_PHASE_OFFSETS, GAIT_PERIOD
from tawbc_data.sim.leg_kinematics import foot_positions, leg_ik, leg_jacobians
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.rotations import mat_from_quat, mat_from_rpy
from tawbc_data.sim.sensing import NOMINAL_HEIGHT, fit_plane
from tawbc_data.sim.terrain import Course, course_height_kernel

G = 9.81
STANCE_TIME = GAIT_PERIOD * DUTY_FACTOR
SWING_TIME = GAIT_PERIOD * (1 - DUTY_FACTOR)
LEG_KP = np.array([R.KP[p] for p in R.LEG_PARTS])
LEG_LO = np.tile([R.JOINT_RANGE[p][0] for p in R.LEG_PARTS], 4)
LEG_HI = np.tile([R.JOINT_RANGE[p][1] for p in R.LEG_PARTS], 4)
FOOT_LINE = foot_positions(R.DEFAULT_LEG_Q.reshape(4, 3))  # nominal feet in the base frame
# foothold shifts tried to keep off edges: along the heading and across it (m)
_ALONG, _ACROSS = np.meshgrid(np.linspace(-0.16, 0.16, 17), np.linspace(-0.08, 0.08, 9), indexing="ij")
EDGE_SHIFTS = np.stack([_ALONG.ravel(), _ACROSS.ravel()], axis=1)
EDGE_ORDER = np.argsort(np.hypot(EDGE_SHIFTS[:, 0], 2 * EDGE_SHIFTS[:, 1]), kind="stable")  # prefer small, along


@dataclass(frozen=True)
class TrotParams:
    swing_clearance: float = 0.08  # m above the highest terrain on the swing path
    raibert_gain: float = 0.2  # s: foothold shift per m/s of velocity error
    max_push: float = 0.08  # m: the desired base leads the actual by at most this
    lead_time: float = 0.04  # s: how far ahead of the actual base the desired one is placed
    ref_gain: float = 0.3  # share of the position-reference error added to the lead
    yaw_gain: float = 1.0  # share of the heading-reference error added to the lead
    yaw_damping: float = 0.4  # s: heading lead taken off per rad/s of yaw-rate error
    vel_damping: float = 0.05  # s: position lead taken off per m/s of velocity error
    xy_slack: float = 0.04  # m: the position reference stays this close to the base
    yaw_slack: float = 0.05  # rad: the heading reference stays this close to the base
    reach_down: float = 0.02  # m per step a late stance foot is pushed down
    edge_margin: float = 0.07  # m: footholds keep this far from a height step (terrain known)
    terrain_pitch: float = 0.4  # share of the ground plane's pitch (along the heading) the base follows
    path_samples: int = 8  # terrain samples along a swing path for its apex
    restep: float = 0.08  # m: standing, a foot this far from its nominal place makes the legs step in place
    set_down_under_foot: bool = True  # the last third of a swing aims at the ground under the foot itself


@dataclass
class BodyPosture:
    """Base pose relative to the ground plane under the feet."""

    height: float = NOMINAL_HEIGHT  # m above the ground plane, along world z
    pitch: float = 0.0
    roll: float = 0.0


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


class Trot:
    """The gait controller for one env; ``course`` is the exact terrain, or None when blind."""

    def __init__(self, course: Course | None = None, params: TrotParams = TrotParams()):
        self.height_fn = course.height if course is not None else None
        self.course_args = course.kernel_args if course is not None else None
        self.params = params
        self.reset()

    def reset(self) -> None:
        self._ref = None  # (x, y, yaw) pose reference
        self._liftoff = np.zeros((4, 3))
        self._touchdown = None  # (4, 3) soles at the latest touchdowns
        self._was_stance = np.ones(4, dtype=bool)

    # ------------------------------------------------------------------ ground
    def ground_plane(self) -> tuple[np.ndarray, float]:
        """(normal, offset) of the plane through the latest touchdown points."""
        return fit_plane(self._touchdown)

    def _update_memory(self, feet_w: np.ndarray, stance: np.ndarray, contact: np.ndarray) -> None:
        soles = feet_w - np.array([0.0, 0.0, R.FOOT_RADIUS])
        if self._touchdown is None:
            self._touchdown = soles.copy()
        for k in range(4):
            if not stance[k] and self._was_stance[k]:
                self._liftoff[k] = feet_w[k]
            if stance[k] and contact[k]:
                self._touchdown[k] = soles[k]
        self._was_stance = stance.copy()

    # ------------------------------------------------------------------ the step
    def targets(self, priv: dict, command: np.ndarray, phase: float, posture: BodyPosture, q_leg: np.ndarray) -> np.ndarray:
        """12 leg joint targets (rad) for this control step."""
        p = self.params
        base_pos, base_rot = priv["base_pos"], mat_from_quat(priv["base_quat"])
        yaw = np.arctan2(base_rot[1, 0], base_rot[0, 0])
        vel_w, feet_w = priv["base_lin_vel"], priv["foot_pos"]
        standing = command[0] == 0.0 and command[1] == 0.0
        foot_phase = (phase + FOOT_PHASE_OFFSETS) % 1.0
        offsets = (feet_w - base_pos) @ base_rot - FOOT_LINE  # feet away from their nominal places
        if standing and np.hypot(offsets[:, 0], offsets[:, 1]).max() > p.restep:
            standing = False  # step in place to put the feet back under the body
        stance = np.ones(4, dtype=bool) if standing else foot_phase < DUTY_FACTOR
        self._update_memory(feet_w, stance, priv["contact"])

        # pose reference: integrated from the commands, kept near the actual base
        if self._ref is None:
            self._ref = np.array([base_pos[0], base_pos[1], yaw])
        v_cmd_w = command[0] * np.array([np.cos(self._ref[2]), np.sin(self._ref[2])])
        self._ref[:2] += v_cmd_w * CONTROL_DT
        self._ref[2] += command[1] * CONTROL_DT
        d_xy = self._ref[:2] - base_pos[:2]
        dist = np.linalg.norm(d_xy)
        if dist > p.xy_slack:
            self._ref[:2] = base_pos[:2] + d_xy * (p.xy_slack / dist)
        yaw_err = np.clip((self._ref[2] - yaw + np.pi) % (2 * np.pi) - np.pi, -p.yaw_slack, p.yaw_slack)
        self._ref[2] = yaw + yaw_err

        # desired base frame
        if standing:  # over the feet: where the stance would put them at their nominal places
            centre = self._touchdown[:, :2].mean(axis=0) - base_rot[:2, :2] @ FOOT_LINE[:, :2].mean(axis=0)
            self._ref[:2] = base_pos[:2] + np.clip(centre - base_pos[:2], -p.xy_slack, p.xy_slack)
        lead = base_pos[:2] + v_cmd_w * p.lead_time + p.ref_gain * (self._ref[:2] - base_pos[:2])
        lead -= p.vel_damping * (vel_w[:2] - v_cmd_w)
        push = lead - base_pos[:2]
        n_push = np.linalg.norm(push)
        if n_push > p.max_push:
            lead = base_pos[:2] + push * (p.max_push / n_push)
        yaw_rate = base_rot[2] @ priv["base_ang_vel"]
        des_yaw = yaw + command[1] * p.lead_time + p.yaw_gain * yaw_err - p.yaw_damping * (yaw_rate - command[1])
        normal, offset = self.ground_plane()
        ground_z = -(offset + normal[0] * lead[0] + normal[1] * lead[1]) / normal[2]
        des_pos = np.array([lead[0], lead[1], ground_z + posture.height])
        # the ground plane's slope along and across the desired heading
        c, s = np.cos(des_yaw), np.sin(des_yaw)
        slope_fwd = -(normal[0] * c + normal[1] * s) / normal[2]
        pitch = posture.pitch - p.terrain_pitch * np.arctan(slope_fwd)
        des_rot = mat_from_rpy(posture.roll, pitch, des_yaw)

        targets_w = feet_w.copy()
        late = stance & ~priv["contact"]
        targets_w[late, 2] -= p.reach_down
        swing = np.flatnonzero(~stance)
        if swing.size:
            targets_w[swing] = self._swing_targets(
                swing, foot_phase[swing], base_pos, yaw, vel_w, v_cmd_w, command[1], feet_w[swing]
            )

        # stance feet into the desired base frame, swing feet into the actual one
        targets_b = np.where(stance[:, None], (targets_w - des_pos) @ des_rot, (targets_w - base_pos) @ base_rot)
        q = leg_ik(targets_b)
        n_stance = int(stance.sum())
        if n_stance:  # weight share of each stance foot as joint torques folded into the targets
            mass = R.total_mass() + priv.get("payload", 0.0)
            f_base = base_rot.T @ np.array([0.0, 0.0, -mass * G / n_stance])  # what a foot pushes on the ground
            tau = np.einsum("kij,i->kj", leg_jacobians(q_leg.reshape(4, 3)), f_base)
            q[stance] += tau[stance] / LEG_KP
        return np.clip(q.ravel(), LEG_LO, LEG_HI)

    def _swing_targets(self, swing, foot_phase, base_pos, yaw, vel_w, v_cmd_w, yaw_cmd, feet_now) -> np.ndarray:
        p = self.params
        progress = (foot_phase - DUTY_FACTOR) / (1 - DUTY_FACTOR)
        remaining = (1 - progress) * SWING_TIME
        ahead = remaining + STANCE_TIME / 2
        yaw_at = yaw + yaw_cmd * ahead
        ca, sa = np.cos(yaw_at), np.sin(yaw_at)
        nominal = FOOT_LINE[swing, :2]
        hip_w = np.stack([ca * nominal[:, 0] - sa * nominal[:, 1], sa * nominal[:, 0] + ca * nominal[:, 1]], axis=1)
        foothold = base_pos[:2] + v_cmd_w * ahead[:, None] + hip_w + p.raibert_gain * (vel_w[:2] - v_cmd_w)
        start = self._liftoff[swing]
        if self.height_fn is None:  # blind: flat ground at the touchdown plane, fixed clearance
            normal, offset = self.ground_plane()
            ground_td = -(offset + foothold @ normal[:2]) / normal[2]
            apex = np.maximum(start[:, 2], ground_td + R.FOOT_RADIUS) + p.swing_clearance
        else:
            foothold = self._off_edges(foothold, np.array([np.cos(yaw), np.sin(yaw)]))
            ground_td = np.asarray(self.height_fn(foothold[:, 0], foothold[:, 1]))
            t = np.linspace(0.0, 1.0, p.path_samples)
            xs = start[:, None, 0] + t[None] * (foothold[:, None, 0] - start[:, None, 0])
            ys = start[:, None, 1] + t[None] * (foothold[:, None, 1] - start[:, None, 1])
            apex = np.asarray(self.height_fn(xs, ys)).max(axis=1) + R.FOOT_RADIUS + p.swing_clearance
        # lift, move, set down: horizontal motion between 15 % and 85 % of the swing
        w = _smoothstep((progress - 0.15) / 0.7)
        xy = start[:, :2] + w[:, None] * (foothold - start[:, :2])
        if self.height_fn is not None and p.set_down_under_foot:  # the ground under the foot itself
            under = np.asarray(self.height_fn(feet_now[:, 0], feet_now[:, 1]))
            ground_td = np.where(progress > 0.65, under, ground_td)
        z_td = ground_td + R.FOOT_RADIUS
        up = _smoothstep(progress / 0.35)
        down = _smoothstep((progress - 0.65) / 0.35)
        z = (1 - down) * (start[:, 2] + up * (apex - start[:, 2])) + down * z_td
        return np.column_stack([xy, z])

    def _off_edges(self, foothold: np.ndarray, heading: np.ndarray) -> np.ndarray:
        """Move each foothold to the nearest spot whose ground is level within the edge margin."""
        return _off_edges_kernel(foothold, heading, self.params.edge_margin, EDGE_SHIFTS[EDGE_ORDER], self.course_args)


# compiled: candidates are tried nearest first and the search stops at the first level
# spot, where the vectorised numpy version had to test all 153 x 5 probes per foot
@numba.njit(cache=True)
def _off_edges_kernel(foothold, heading, margin, shifts, course_args):
    side = np.array([-heading[1], heading[0]])
    probe = np.array([[0.0, 0.0], [margin, 0.0], [-margin, 0.0], [0.0, margin], [0.0, -margin]])
    out = foothold.copy()
    xs, ys, h = np.empty(5), np.empty(5), np.empty(5)
    for f in range(foothold.shape[0]):
        for c in range(shifts.shape[0]):
            cx = foothold[f, 0] + shifts[c, 0] * heading[0] + shifts[c, 1] * side[0]
            cy = foothold[f, 1] + shifts[c, 0] * heading[1] + shifts[c, 1] * side[1]
            for j in range(5):
                xs[j] = cx + probe[j, 0] * heading[0] + probe[j, 1] * side[0]
                ys[j] = cy + probe[j, 0] * heading[1] + probe[j, 1] * side[1]
            course_height_kernel(xs, ys, h, *course_args)
            if h.max() - h.min() < 0.01:
                out[f, 0], out[f, 1] = cx, cy
                break
    return out
