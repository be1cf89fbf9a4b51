"""pi_l (``loco``) and the BL+IK baseline (``blind-loco``): the trot with the nominal posture.

The arm is not theirs: the env's DLS IK follows the EE command (for pi_l, the FK of random
arm configurations: ``goal_sampling="arm_config"``). ``loco`` knows the terrain (the exact
height query stands in for the elevation map): swing apexes clear it, footholds keep off
edges, the base pitches with the ground, turns are capped over stepped ground. ``blind-loco``
assumes flat ground at its feet.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from tawbc_data.experts.protocol import ACTION_DIM, DEFAULT_STD_RAD, check_batch
from tawbc_data.experts.trot import BodyPosture, Trot, TrotParams
from tawbc_data.sim import robot as R
from tawbc_data.sim.env import EnvConfig
from tawbc_data.sim.gait import phase_from_signal
from tawbc_data.sim.observation import PROPRIO_SLICES
from tawbc_data.sim.terrain import Course

_Q_LEGS = slice(PROPRIO_SLICES["q"].start, PROPRIO_SLICES["q"].start + 12)
_BASE_CMD = PROPRIO_SLICES["base_cmd"]
_CLOCK = PROPRIO_SLICES["gait_clock"]


class LocoExpert:
    """Trot-based expert; ``course`` None makes it blind."""

    def __init__(
        self,
        course: Course | None,
        std_rad: float = DEFAULT_STD_RAD,
        action_scale: float = EnvConfig().action_scale,
        params: TrotParams = TrotParams(),
    ):
        if std_rad <= 0:
            raise ValueError(f"std_rad {std_rad} is out of range; allowed: > 0")
        self.name = "loco" if course is not None else "blind-loco"
        self.course, self.params = course, params
        self.action_scale = action_scale
        self.std = np.full(ACTION_DIM, std_rad / action_scale)
        self.reset()

    def reset(self, batch: int = 1) -> None:
        self._trots = [Trot(self.course, self.params) for _ in range(batch)]

    def posture(self, obs_row: Mapping[str, np.ndarray], priv: Mapping) -> BodyPosture:
        return BodyPosture()

    def act(self, obs: Mapping[str, np.ndarray], priv: Sequence[Mapping]) -> tuple[np.ndarray, np.ndarray]:
        check_batch(obs, priv, len(self._trots))
        mean = np.empty((len(self._trots), ACTION_DIM))
        for i, (trot, info) in enumerate(zip(self._trots, priv, strict=True)):
            row = {k: v[i] for k, v in obs.items()}
            proprio = row["proprio"].astype(np.float64)
            command = proprio[_BASE_CMD]
            phase = phase_from_signal(proprio[_CLOCK])  # the env's clock, as o^p carries it
            targets = trot.targets(info, command, phase, self.posture(row, info), proprio[_Q_LEGS])
            mean[i] = (targets - R.DEFAULT_LEG_Q) / self.action_scale
        return mean, np.broadcast_to(self.std, mean.shape).copy()
