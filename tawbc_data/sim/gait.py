"""The env's gait clock g_t in R^5: the timing reference every policy and expert follows.

A trot: diagonal pairs (FL, RR) and (FR, RL) half a period apart, stance for the
first ``DUTY_FACTOR`` of each foot's cycle. g_t = [sin 2 pi phi_k for the four feet,
cos 2 pi phi], so that one frame determines the phase.

The phase runs at all times; the gait is *on* (the feet step by the clock) under a walking
command, and under a standing command only while it must be: until the swing under way
has landed (the next moment the clock puts all four feet down), and for one whole cycle
of stepping in place when a foot stands more than ``RESTEP_DISTANCE`` from its nominal
place. While the gait is off, o^p carries g_t = 0 and every foot should be down. The env
decides this, not an expert, so that a student sees in g_t exactly what the experts
follow: with the clock always in view a distilled student trotted in place when told to
stand, and with it dark under every standing command it could not land the swing under
way at a stop (docs/RESULTS.md).
"""

from __future__ import annotations

import numba
import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.leg_kinematics import foot_positions

GAIT_PERIOD = 0.6  # s
DUTY_FACTOR = 0.58  # share of a foot's cycle in stance: brief four-foot support at each switch
FOOT_PHASE_OFFSETS = np.array([0.0, 0.5, 0.5, 0.0])  # FL, FR, RL, RR
DEFAULT_FEET = foot_positions(R.DEFAULT_LEG_Q.reshape(4, 3))  # foot centres in the base frame, default pose
# the feet's nominal places (base frame): the default pose's, moved horizontally so that
# their centre lies under the robot's centre of mass, 3 cm ahead of the default one. Then
# both diagonal pairs' support lines pass under it and gravity does not tip the body about
# them at each half stride: on flat ground the trot's lateral sway and E_v dropped by
# about 13 % (docs/RESULTS.md, "The feet centred under the centre of mass")
NOMINAL_FEET = DEFAULT_FEET.copy()
NOMINAL_FEET[:, :2] += np.array(R.DEFAULT_COM[:2]) - DEFAULT_FEET[:, :2].mean(axis=0)
RESTEP_DISTANCE = 0.08  # m: standing, a foot this far from its nominal place turns the gait on for a cycle


class GaitClock:
    """The phase, and whether the gait is on (see the module docstring)."""

    def __init__(self, phase: float = 0.0, on: bool = False):
        self.phase = phase % 1.0
        self.on = on
        self._restep_left = 0.0  # share of a cycle left of a step in place

    def advance(self, dt: float) -> None:
        self.phase = (self.phase + dt / GAIT_PERIOD) % 1.0
        self._restep_left = max(self._restep_left - dt / GAIT_PERIOD, 0.0)

    def update(self, standing: bool, foot_offset: float) -> None:
        """Decide ``on`` for the current phase, base command and feet (``foot_offset``: the
        largest horizontal distance of a foot from its nominal place, from ``foot_offset``)."""
        if not standing:
            self.on, self._restep_left = True, 0.0
        elif self._restep_left > 1e-9:  # a step in place, once begun, lasts a whole cycle
            self.on = True
        elif self.on and not all_feet_in_stance(self.phase):  # the swing under way lands first
            self.on = True
        elif foot_offset > RESTEP_DISTANCE:  # step in place to put the feet back under the body
            self.on, self._restep_left = True, 1.0
        else:
            self.on = False

    def signal(self) -> np.ndarray:
        """g_t, shape (5,): zero while the gait is off."""
        return clock_signal(self.phase) if self.on else np.zeros(5)


@numba.njit(cache=True)
def clock_signal(phase: float) -> np.ndarray:
    """g_t = [sin 2 pi phi_k (FL, FR, RL, RR), cos 2 pi phi] of a gait that is on."""
    out = np.empty(5)
    for k in range(4):
        out[k] = np.sin(2 * np.pi * ((phase + FOOT_PHASE_OFFSETS[k]) % 1.0))
    out[4] = np.cos(2 * np.pi * phase)
    return out


def all_feet_in_stance(phase: float) -> bool:
    """Whether the clock puts all four feet down at this phase (the four-foot support at each switch)."""
    return bool(np.all((phase + FOOT_PHASE_OFFSETS) % 1.0 < DUTY_FACTOR))


@numba.njit(cache=True)
def foot_offset(base_pos: np.ndarray, yaw: float, feet_w: np.ndarray) -> float:
    """Largest horizontal distance (m) of a foot from its nominal place, in the heading frame
    (a pitched or rolled body, a reach posture or a slope, moves the feet in its own frame,
    not from under it)."""
    c, s = np.cos(yaw), np.sin(yaw)
    far = 0.0
    for k in range(4):
        rx, ry = feet_w[k, 0] - base_pos[0], feet_w[k, 1] - base_pos[1]
        far = max(far, np.hypot(c * rx + s * ry - NOMINAL_FEET[k, 0], -s * rx + c * ry - NOMINAL_FEET[k, 1]))
    return far


def phase_from_signal(signal: np.ndarray) -> float | None:
    """The clock phase from g_t (what a policy that sees only o^p can do); None while the gait is off."""
    if not np.any(signal):
        return None
    phase_fl = np.arctan2(signal[0], signal[4]) / (2 * np.pi)
    return float(phase_fl % 1.0)
