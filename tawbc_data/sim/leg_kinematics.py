"""Analytic kinematics of the B2 legs in the base frame, batched over any leading axes.

Joint order per leg (hip, thigh, calf); legs FL, FR, RL, RR; positions are foot-sphere
centres. The hip rotates about x, thigh and calf about y; the knee bends backward
(calf < 0), the branch the joint ranges allow. Compiled with numba: the experts call
these every control step on four legs, where numpy's per-call overhead dominated.
"""

from __future__ import annotations

import numba
import numpy as np

from tawbc_data.sim import robot as R

L1, L2 = R.THIGH_LENGTH, R.CALF_LENGTH
HIP_ORIGINS = np.array([[sx * R.HIP_OFFSET[0], sy * R.HIP_OFFSET[1], R.HIP_OFFSET[2]] for sx, sy in R.LEG_SIGNS.values()])
LATERAL = np.array([sy * R.THIGH_OFFSET_Y for _, sy in R.LEG_SIGNS.values()])  # hip -> thigh offset along y

_jit = numba.njit(cache=True)


def _batched(kernel, a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64)
    flat = np.ascontiguousarray(a.reshape(-1, 4, 3))
    out = kernel(flat)
    return out.reshape(a.shape[:-2] + out.shape[1:])


@_jit
def _sagittal(thigh, calf):
    """Foot position in the thigh's x-z plane (before the hip roll)."""
    return -L1 * np.sin(thigh) - L2 * np.sin(thigh + calf), -L1 * np.cos(thigh) - L2 * np.cos(thigh + calf)


@_jit
def fk_kernel(q):
    """Compiled FK on (N, 4, 3) joint angles."""
    out = np.empty_like(q)
    for n in range(q.shape[0]):
        for k in range(4):
            hip, thigh, calf = q[n, k, 0], q[n, k, 1], q[n, k, 2]
            x, zs = _sagittal(thigh, calf)
            c, s = np.cos(hip), np.sin(hip)
            out[n, k, 0] = x + HIP_ORIGINS[k, 0]
            out[n, k, 1] = c * LATERAL[k] - s * zs + HIP_ORIGINS[k, 1]
            out[n, k, 2] = s * LATERAL[k] + c * zs + HIP_ORIGINS[k, 2]
    return out


@_jit
def ik_kernel(p):
    """Compiled IK on (N, 4, 3) foot positions."""
    out = np.empty_like(p)
    for n in range(p.shape[0]):
        for k in range(4):
            x = p[n, k, 0] - HIP_ORIGINS[k, 0]
            y = p[n, k, 1] - HIP_ORIGINS[k, 1]
            z = p[n, k, 2] - HIP_ORIGINS[k, 2]
            zs = -np.sqrt(max(y * y + z * z - LATERAL[k] ** 2, 1e-12))  # sagittal height, below the hip
            hip = np.arctan2(z, y) - np.arctan2(zs, LATERAL[k])
            hip = (hip + np.pi) % (2 * np.pi) - np.pi
            cos_knee = min(max((x * x + zs * zs - L1 * L1 - L2 * L2) / (2 * L1 * L2), -1.0), 1.0)
            calf = -np.arccos(cos_knee)
            thigh = np.arctan2(-x, -zs) - np.arctan2(L2 * np.sin(calf), L1 + L2 * np.cos(calf))
            out[n, k, 0], out[n, k, 1], out[n, k, 2] = hip, thigh, calf
    return out


@_jit
def jacobian_kernel(q):
    """Compiled Jacobians on (N, 4, 3) joint angles."""
    out = np.zeros((q.shape[0], 4, 3, 3))
    for n in range(q.shape[0]):
        for k in range(4):
            hip, thigh, calf = q[n, k, 0], q[n, k, 1], q[n, k, 2]
            x, zs = _sagittal(thigh, calf)
            c, s = np.cos(hip), np.sin(hip)
            dz_dt, dz_dc = -x, L2 * np.sin(thigh + calf)
            y = c * LATERAL[k] - s * zs
            z = s * LATERAL[k] + c * zs
            out[n, k, 0, 1], out[n, k, 0, 2] = zs, -L2 * np.cos(thigh + calf)
            out[n, k, 1, 0], out[n, k, 1, 1], out[n, k, 1, 2] = -z, -s * dz_dt, -s * dz_dc
            out[n, k, 2, 0], out[n, k, 2, 1], out[n, k, 2, 2] = y, c * dz_dt, c * dz_dc
    return out


def foot_positions(q: np.ndarray) -> np.ndarray:
    """Foot centres (..., 4, 3) in the base frame for leg joint angles (..., 4, 3)."""
    return _batched(fk_kernel, q)


def leg_ik(p: np.ndarray) -> np.ndarray:
    """Joint angles (..., 4, 3) that put the feet at base-frame positions p (..., 4, 3).

    Of the solutions it returns the one with the foot below the hip axis and the knee
    bent backward. Out-of-reach points are handled by clamping the knee to full extension
    (the foot goes as far as it can along the same direction); angles are not clipped to
    the joint ranges.
    """
    return _batched(ik_kernel, p)


def leg_jacobians(q: np.ndarray) -> np.ndarray:
    """d foot / d (hip, thigh, calf): (..., 4, 3, 3), rows x y z of the base frame."""
    return _batched(jacobian_kernel, q)
