"""pi_s (``wbc``) and the Blind WBC baseline (``blind-wbc``): the trot with a whole-body posture.

On quasi-level ground the base helps the arm: its height, pitch and roll come from a
reachability map (``experts.reach_map``), built offline with the env's own arm IK, which
holds for each EE goal around the shoulder the least-moving base posture that brings the
goal within the arm's reach (for a low goal in front, the paper's bottle: lower and pitch
nose-down). Walking, the base takes less of it the faster it goes: all of it at rest, and
``walking_share`` of it at the fastest commanded speed or turn. The goal looked up is the EE
command of the moment (as o^p carries it). ``blind-wbc`` does the same without knowing
the terrain.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache

import numpy as np

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.reach_map import ReachMap
from tawbc_data.experts.trot import BodyPosture
from tawbc_data.sim.commands import V_X_RANGE, YAW_RATE_RANGE
from tawbc_data.sim.rotations import mat_from_quat

WALKING_SHARE = 0.25  # share of the map's posture the base takes at the fastest commanded speed or turn


@cache
def _shared_map() -> ReachMap:
    return ReachMap()


class WbcExpert(LocoExpert):
    def __init__(self, course, *args, walking_share: float = WALKING_SHARE, reach_map: ReachMap | None = None, **kwargs):
        super().__init__(course, *args, **kwargs)
        if not 0.0 <= walking_share <= 1.0:
            raise ValueError(f"walking_share {walking_share} is out of range; allowed: 0..1")
        self.name = "wbc" if course is not None else "blind-wbc"
        self.walking_share = walking_share
        self.reach_map = reach_map if reach_map is not None else _shared_map()

    def posture(self, obs_row: Mapping[str, np.ndarray], priv: Mapping) -> BodyPosture:
        rot = mat_from_quat(priv["base_quat"])
        normal, offset, base = priv["fcp_normal"], priv["fcp_offset"], priv["base_pos"]
        ground_z = -(offset + normal[0] * base[0] + normal[1] * base[1]) / normal[2]  # the FCP under the base
        v_x, yaw_rate = priv["base_command"]
        speed = min(max(abs(v_x) / V_X_RANGE[1], abs(yaw_rate) / YAW_RATE_RANGE[1]), 1.0)
        share = 1.0 - (1.0 - self.walking_share) * speed
        yaw = float(np.arctan2(rot[1, 0], rot[0, 0]))
        return self.reach_map.posture(priv["ee_goal_pos"], base, yaw, ground_z, share)
