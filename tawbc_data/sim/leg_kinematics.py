"""Analytic kinematics of the B2 legs in the base frame, batched over any leading axes.

Joint order per leg (hip, thigh, calf); legs FL, FR, RL, RR; positions are foot-sphere
centres. The hip rotates about x, thigh and calf about y; the knee bends backward
(calf < 0), the branch the joint ranges allow.
"""

from __future__ import annotations

import numpy as np

from tawbc_data.sim import robot as R

L1, L2 = R.THIGH_LENGTH, R.CALF_LENGTH
HIP_ORIGINS = np.array([[sx * R.HIP_OFFSET[0], sy * R.HIP_OFFSET[1], R.HIP_OFFSET[2]] for sx, sy in R.LEG_SIGNS.values()])
LATERAL = np.array([sy * R.THIGH_OFFSET_Y for _, sy in R.LEG_SIGNS.values()])  # hip -> thigh offset along y


def _sagittal(thigh, calf):
    x = -L1 * np.sin(thigh) - L2 * np.sin(thigh + calf)
    z = -L1 * np.cos(thigh) - L2 * np.cos(thigh + calf)
    return x, z


def foot_positions(q: np.ndarray) -> np.ndarray:
    """Foot centres (..., 4, 3) in the base frame for leg joint angles (..., 4, 3)."""
    q = np.asarray(q, dtype=np.float64)
    hip, thigh, calf = q[..., 0], q[..., 1], q[..., 2]
    x, zs = _sagittal(thigh, calf)
    c, s = np.cos(hip), np.sin(hip)
    y = c * LATERAL - s * zs
    z = s * LATERAL + c * zs
    return np.stack([x, y, z], axis=-1) + HIP_ORIGINS


def leg_ik(p: np.ndarray) -> np.ndarray:
    """Joint angles (..., 4, 3) that put the feet at base-frame positions p (..., 4, 3).

    Of the solutions it returns the one with the foot below the hip axis and the knee
    bent backward. Out-of-reach points are handled by clamping the knee to full extension
    (the foot goes as far as it can along the same direction); angles are not clipped to
    the joint ranges.
    """
    rel = np.asarray(p, dtype=np.float64) - HIP_ORIGINS
    x, y, z = rel[..., 0], rel[..., 1], rel[..., 2]
    zs = -np.sqrt(np.maximum(y * y + z * z - LATERAL**2, 1e-12))  # sagittal height, leg below the hip
    hip = np.arctan2(z, y) - np.arctan2(zs, LATERAL)
    hip = (hip + np.pi) % (2 * np.pi) - np.pi
    cos_knee = np.clip((x * x + zs * zs - L1 * L1 - L2 * L2) / (2 * L1 * L2), -1.0, 1.0)
    calf = -np.arccos(cos_knee)
    thigh = np.arctan2(-x, -zs) - np.arctan2(L2 * np.sin(calf), L1 + L2 * np.cos(calf))
    return np.stack([hip, thigh, calf], axis=-1)


def leg_jacobians(q: np.ndarray) -> np.ndarray:
    """d foot / d (hip, thigh, calf): (..., 4, 3, 3), rows x y z of the base frame."""
    q = np.asarray(q, dtype=np.float64)
    hip, thigh, calf = q[..., 0], q[..., 1], q[..., 2]
    x, zs = _sagittal(thigh, calf)
    c, s = np.cos(hip), np.sin(hip)
    dx_dt, dx_dc = zs, -L2 * np.cos(thigh + calf)
    dz_dt, dz_dc = -x, L2 * np.sin(thigh + calf)
    y = c * LATERAL - s * zs
    z = s * LATERAL + c * zs
    zero = np.zeros_like(x)
    rows = [
        [zero, dx_dt, dx_dc],
        [-z, -s * dz_dt, -s * dz_dc],
        [y, c * dz_dt, c * dz_dc],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)
