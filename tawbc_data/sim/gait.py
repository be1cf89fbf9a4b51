"""The env's gait clock g_t in R^5: the timing reference every policy and expert follows.

A trot: diagonal pairs (FL, RR) and (FR, RL) half a period apart, stance for the
first half of each foot's cycle. g_t = [sin 2 pi phi_k for the four feet, cos 2 pi phi],
so that one frame determines the phase. The clock runs at all times; under a standing
command the desired contact is "all feet down".
"""

from __future__ import annotations

import numba
import numpy as np

GAIT_PERIOD = 0.6  # s
DUTY_FACTOR = 0.58  # share of a foot's cycle in stance: brief four-foot support at each switch
FOOT_PHASE_OFFSETS = np.array([0.0, 0.5, 0.5, 0.0])  # FL, FR, RL, RR


class GaitClock:
    def __init__(self, phase: float = 0.0):
        self.phase = phase % 1.0

    def advance(self, dt: float) -> None:
        self.phase = (self.phase + dt / GAIT_PERIOD) % 1.0

    def signal(self) -> np.ndarray:
        """g_t, shape (5,)."""
        return clock_signal(self.phase)


@numba.njit(cache=True)
def clock_signal(phase: float) -> np.ndarray:
    """g_t = [sin 2 pi phi_k (FL, FR, RL, RR), cos 2 pi phi]."""
    out = np.empty(5)
    for k in range(4):
        out[k] = np.sin(2 * np.pi * ((phase + FOOT_PHASE_OFFSETS[k]) % 1.0))
    out[4] = np.cos(2 * np.pi * phase)
    return out


def phase_from_signal(signal: np.ndarray) -> float:
    """Recover the clock phase from g_t (what a policy that sees only o^p can do)."""
    phase_fl = np.arctan2(signal[0], signal[4]) / (2 * np.pi)
    return float(phase_fl % 1.0)
