"""Layout of the proprioceptive observation o^p_t (the paper's eq. (1), without the latent).

One place names the parts and their sizes; the env fills them in this order, and the
dataset, the experts and the student slice them by name.
"""

from __future__ import annotations

import numba
import numpy as np

from tawbc_data.sim.gait import clock_signal

PROPRIO_PARTS: tuple[tuple[str, int], ...] = (
    ("base_rp", 2),  # roll, pitch (gravity-relative), rad
    ("base_ang_vel", 3),  # base-frame angular velocity, rad/s
    ("q", 18),  # 12 leg + 6 arm joint positions, rad
    ("dq", 18),  # their velocities, rad/s
    ("last_action", 12),  # a_{t-1}
    ("base_cmd", 2),  # v_x (m/s), yaw rate (rad/s)
    ("ee_cmd", 6),  # EE goal in the arm-base frame: position (m), rpy (rad)
    ("foot_contact", 4),  # 1 = contact, FL FR RL RR
    ("gait_clock", 5),  # g_t; zero while the gait is off (sim.gait)
)
PROPRIO_DIM = sum(n for _, n in PROPRIO_PARTS)  # 70


def _slices() -> dict[str, slice]:
    out, start = {}, 0
    for name, n in PROPRIO_PARTS:
        out[name] = slice(start, start + n)
        start += n
    return out


PROPRIO_SLICES: dict[str, slice] = _slices()
EXTERO_MODES: tuple[str, ...] = ("rings", "grid")


@numba.njit(cache=True)
def assemble_proprio(rpy, qpos, qvel, q_adr, dq_adr, last_action, base_cmd, ee_cmd, contact, phase, gait_on):
    """o^p_t as float32 in the order of ``PROPRIO_PARTS`` (compiled: one call per env step)."""
    out = np.empty(PROPRIO_DIM, dtype=np.float32)
    out[0:2] = rpy[:2]
    out[2:5] = qvel[3:6]  # the free joint's angular velocity is in the base frame
    for i in range(18):
        out[5 + i] = qpos[q_adr[i]]
        out[23 + i] = qvel[dq_adr[i]]
    out[41:53] = last_action
    out[53:55] = base_cmd
    out[55:61] = ee_cmd
    out[61:65] = contact
    out[65:70] = clock_signal(phase) if gait_on else np.zeros(5)
    return out
