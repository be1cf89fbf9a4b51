"""Small rotation helpers. Quaternions are (w, x, y, z), MuJoCo's order; rpy is ZYX
(R = Rz(yaw) Ry(pitch) Rx(roll)). Libraries that use (x, y, z, w) convert at their
boundary.

They run on every env step on 3-vectors and 3 x 3 matrices, where numpy's per-call
overhead is many times the arithmetic, so they are compiled with numba
(benchmarks/env_step.py shows the step cost they leave).
"""

from __future__ import annotations

import numba
import numpy as np

_jit = numba.njit(cache=True)


@_jit
def mat_from_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    m = np.empty((3, 3))
    m[0, 0], m[0, 1], m[0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    m[1, 0], m[1, 1], m[1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    m[2, 0], m[2, 1], m[2, 2] = -sp, cp * sr, cp * cr
    return m


@_jit
def rpy_from_mat(m: np.ndarray) -> np.ndarray:
    out = np.empty(3)
    out[0] = np.arctan2(m[2, 1], m[2, 2])
    out[1] = np.arcsin(min(max(-m[2, 0], -1.0), 1.0))
    out[2] = np.arctan2(m[1, 0], m[0, 0])
    return out


@_jit
def quat_from_mat(m: np.ndarray) -> np.ndarray:
    """Unit quaternion (w >= 0) of a rotation matrix (Shepperd's method)."""
    q = np.empty(4)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0.0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q[0], q[1], q[2], q[3] = 0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q[0], q[1], q[2], q[3] = (m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q[0], q[1], q[2], q[3] = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q[0], q[1], q[2], q[3] = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s
    if q[0] < 0.0:
        q = -q
    return q / np.sqrt(np.sum(q * q))


@_jit
def mat_from_quat(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q[0], q[1], q[2], q[3]
    m = np.empty((3, 3))
    m[0, 0], m[0, 1], m[0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    m[1, 0], m[1, 1], m[1, 2] = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    m[2, 0], m[2, 1], m[2, 2] = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    return m


@_jit
def matmul3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for 3 x 3 matrices (numba's @ would need SciPy's BLAS)."""
    out = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j]
    return out


@_jit
def matvec3(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    out = np.empty(3)
    for i in range(3):
        out[i] = a[i, 0] * v[0] + a[i, 1] * v[1] + a[i, 2] * v[2]
    return out


@_jit
def rotvec_from_mat(m: np.ndarray) -> np.ndarray:
    """Axis * angle of a rotation matrix, angle in [0, pi]."""
    q = quat_from_mat(m)
    s = np.sqrt(q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    if s < 1e-12:
        return 2.0 * q[1:]
    return q[1:] * (2.0 * np.arctan2(s, q[0]) / s)


@_jit
def geodesic_angle(a: np.ndarray, b: np.ndarray) -> float:
    """Rotation angle between two rotation matrices (the paper's E_eeo)."""
    c = (np.sum(a * b) - 1.0) / 2.0  # trace(a^T b) = sum of elementwise products
    return np.arccos(min(max(c, -1.0), 1.0))


@_jit
def slerp(q0: np.ndarray, q1: np.ndarray, t: float) -> np.ndarray:
    dot = np.sum(q0 * q1)
    if dot < 0.0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        q = q0 + t * (q1 - q0)
        return q / np.sqrt(np.sum(q * q))
    theta = np.arccos(dot)
    return (np.sin((1 - t) * theta) * q0 + np.sin(t * theta) * q1) / np.sin(theta)


def quat_xyzw(q_wxyz: np.ndarray) -> np.ndarray:
    """(..., 4) quaternions from MuJoCo's (w, x, y, z) to the (x, y, z, w) of Rerun and Foxglove."""
    q = np.asarray(q_wxyz)
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def yaw_from_quat(q_wxyz: np.ndarray) -> np.ndarray:
    """Heading (yaw of the x-axis projected on the ground) of (..., 4) wxyz quaternions."""
    w, x, y, z = np.moveaxis(np.asarray(q_wxyz, dtype=np.float64), -1, 0)
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
