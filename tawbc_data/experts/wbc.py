"""pi_s (``wbc``) and the Blind WBC baseline (``blind-wbc``): the trot with a whole-body posture.

On quasi-level ground the base helps the arm: it lowers and pitches nose-down toward a
low EE goal in front (the paper's bottle on the ground), rises and pitches nose-up
toward a high one, and rolls toward a goal to the side, so that the goal comes within
the arm's comfortable reach from the shoulder. ``blind-wbc`` does the same without
knowing the terrain.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.trot import BodyPosture
from tawbc_data.sim.commands import SHOULDER_IN_BASE
from tawbc_data.sim.rotations import mat_from_quat
from tawbc_data.sim.sensing import NOMINAL_HEIGHT


@dataclass(frozen=True)
class ReachPosture:
    """How far the base may move to help the arm, standing and walking."""

    comfort_reach: float = 0.55  # m from the shoulder the arm reaches without help
    max_lower: float = 0.15  # m the base may lower (standing)
    max_raise: float = 0.05  # m it may rise
    max_pitch_down: float = 0.6  # rad nose-down (standing)
    max_pitch_up: float = 0.35  # rad nose-up
    max_roll: float = 0.25  # rad toward a goal to the side
    walking_share: float = 0.5  # share of those ranges used while walking


def reach_posture(goal_w: np.ndarray, base_pos: np.ndarray, base_rot: np.ndarray, ground_z: float, walking: bool,
                  limits: ReachPosture = ReachPosture()) -> BodyPosture:  # fmt: skip
    """Base height, pitch and roll that bring the shoulder toward an EE goal (world)."""
    yaw = np.arctan2(base_rot[1, 0], base_rot[0, 0])
    c, s = np.cos(yaw), np.sin(yaw)
    d = goal_w - base_pos
    fwd, side = c * d[0] + s * d[1], -s * d[0] + c * d[1]
    shoulder_z = ground_z + NOMINAL_HEIGHT + SHOULDER_IN_BASE[2]
    dz = goal_w[2] - shoulder_z  # below the nominal shoulder: < 0
    horizontal = np.hypot(fwd - SHOULDER_IN_BASE[0], side)
    excess = max(np.hypot(horizontal, dz) - limits.comfort_reach, 0.0)
    share = limits.walking_share if walking else 1.0
    gain = min(excess / 0.3, 1.0) * share  # full help 30 cm beyond the comfortable reach
    elevation = np.arctan2(dz, max(horizontal, 0.15))  # < 0 for low goals
    if dz < 0:  # low: lower, nose down, and tip the side of the goal down
        pitch = gain * limits.max_pitch_down * min(-elevation / (np.pi / 3), 1.0)
        height = NOMINAL_HEIGHT - gain * limits.max_lower * min(-elevation / (np.pi / 4), 1.0)
        roll = -gain * limits.max_roll * np.clip(side / 0.6, -1.0, 1.0)
    else:  # high: rise and lift the nose
        pitch = -gain * limits.max_pitch_up * min(elevation / (np.pi / 4), 1.0)
        height = NOMINAL_HEIGHT + gain * limits.max_raise
        roll = 0.0
    return BodyPosture(height=height, pitch=pitch, roll=roll)


class WbcExpert(LocoExpert):
    def __init__(self, course, *args, limits: ReachPosture = ReachPosture(), **kwargs):
        super().__init__(course, *args, **kwargs)
        self.name = "wbc" if course is not None else "blind-wbc"
        self.limits = limits

    def posture(self, obs_row: Mapping[str, np.ndarray], priv: Mapping) -> BodyPosture:
        base_rot = mat_from_quat(priv["base_quat"])
        normal, offset, base = priv["fcp_normal"], priv["fcp_offset"], priv["base_pos"]
        ground_z = -(offset + normal[0] * base[0] + normal[1] * base[1]) / normal[2]  # the FCP under the base
        walking = bool(np.any(priv["base_command"] != 0.0))
        return reach_posture(priv["ee_goal_pos"], priv["base_pos"], base_rot, ground_z, walking, self.limits)
