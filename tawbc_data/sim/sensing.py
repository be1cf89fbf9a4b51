"""Exteroception and the foot contact plane (FCP), as the paper's method section defines them.

- Foot-centric multi-ring elevation samples: per foot 5 rings of radii
  {0.07, 0.14, 0.21, 0.30, 0.42} m with {6, 8, 10, 12, 14} points, centred on the
  foot's vertical projection, theta = 0 along the base heading projected on the
  horizontal plane: o^e in R^{4 x 50}. Each value is the terrain height at the
  sample minus the height of the sole (foot centre - foot radius), so that the
  samples do not depend on the base height.
- Base-centric grid (ablation b): the same 200 points as a 20 x 10 grid around the
  base, heading-aligned; values are terrain height minus (base height - nominal
  standing height).
- FCP: least-squares plane n_f . x + d_f = 0 through the four foot contact points,
  updated only when all four feet have valid contact; frames G and S of eqs. (3)-(4).
"""

from __future__ import annotations

import numba
import numpy as np

from tawbc_data.sim.robot import FOOT_RADIUS, default_standing_height
from tawbc_data.sim.rotations import rpy_from_mat
from tawbc_data.sim.terrain import Course, course_height_kernel

# the FCP and the samples run on every env step on a handful of 3-vectors, where
# numpy's per-call overhead dominates; compiled with numba (see benchmarks/env_step.py)
_jit = numba.njit(cache=True)

RING_RADII: tuple[float, ...] = (0.07, 0.14, 0.21, 0.30, 0.42)
RING_COUNTS: tuple[int, ...] = (6, 8, 10, 12, 14)
POINTS_PER_FOOT = sum(RING_COUNTS)  # 50
GRID_SHAPE = (20, 10)  # (along heading, across), 200 points like the four rings
GRID_HALF_EXTENT = (0.8, 0.5)  # m: covers the outer rings of all four feet at the stance
HEIGHT_CLIP = 1.0  # m, elevation values are clipped to +-1 m
# a foot's contact is valid for the FCP when its vertical force is this many times its
# horizontal force (a friction cone of about 27 degrees) and at least MIN_CONTACT_FORCE
VALID_CONTACT_RATIO = 2.0
MIN_CONTACT_FORCE = 5.0  # N; also the threshold of the binary foot contact state


def _ring_offsets() -> np.ndarray:
    pts = []
    for r, n in zip(RING_RADII, RING_COUNTS, strict=False):
        theta = 2 * np.pi * np.arange(n) / n
        pts.append(np.stack([r * np.cos(theta), r * np.sin(theta)], axis=1))
    return np.concatenate(pts)


def _grid_offsets() -> np.ndarray:
    gx = np.linspace(-GRID_HALF_EXTENT[0], GRID_HALF_EXTENT[0], GRID_SHAPE[0])
    gy = np.linspace(-GRID_HALF_EXTENT[1], GRID_HALF_EXTENT[1], GRID_SHAPE[1])
    x, y = np.meshgrid(gx, gy, indexing="ij")
    return np.stack([x.ravel(), y.ravel()], axis=1)


RING_OFFSETS = _ring_offsets()  # (50, 2) in the heading frame, ring by ring, theta ascending
GRID_OFFSETS = _grid_offsets()  # (200, 2)
NOMINAL_HEIGHT = default_standing_height()


def heading_yaw(base_rot: np.ndarray) -> float:
    """Yaw of the base x-axis projected on the horizontal plane."""
    return float(np.arctan2(base_rot[1, 0], base_rot[0, 0]))


@_jit
def sample_heights(origins, offsets, yaw, course_args):
    """Terrain heights at origins[k] + R(yaw) offsets[i], shape (len(origins), len(offsets))."""
    c, s = np.cos(yaw), np.sin(yaw)
    n_o, n_p = origins.shape[0], offsets.shape[0]
    xs, ys = np.empty(n_o * n_p), np.empty(n_o * n_p)
    for k in range(n_o):
        for i in range(n_p):
            xs[k * n_p + i] = origins[k, 0] + c * offsets[i, 0] - s * offsets[i, 1]
            ys[k * n_p + i] = origins[k, 1] + s * offsets[i, 0] + c * offsets[i, 1]
    out = np.empty(n_o * n_p)
    course_height_kernel(xs, ys, out, *course_args)
    return out.reshape(n_o, n_p)


@_jit
def terrain_observation(foot_pos, base_pos, yaw, foot_centric, course_args):
    """One pass over the terrain for an env step.

    Returns o^e (foot rings (4, 50), or the base grid as (1, 200)), each sole's clearance
    above the terrain under it (4,), and the terrain height under the base.
    """
    if foot_centric:
        h = sample_heights(foot_pos[:, :2].copy(), RING_OFFSETS, yaw, course_args)
        for k in range(4):
            h[k] -= foot_pos[k, 2] - FOOT_RADIUS
    else:
        h = sample_heights(base_pos[:2].copy().reshape(1, 2), GRID_OFFSETS, yaw, course_args)
        h -= base_pos[2] - NOMINAL_HEIGHT
    extero = np.minimum(np.maximum(h, -HEIGHT_CLIP), HEIGHT_CLIP)
    xs, ys, under = np.empty(5), np.empty(5), np.empty(5)
    xs[:4], ys[:4] = foot_pos[:, 0], foot_pos[:, 1]
    xs[4], ys[4] = base_pos[0], base_pos[1]
    course_height_kernel(xs, ys, under, *course_args)
    clearance = foot_pos[:, 2] - FOOT_RADIUS - under[:4]
    return extero, clearance, under[4]


# the least-squares plane through one foot's 50 ring samples, as a projection matrix
_RING_PLANE = np.c_[RING_OFFSETS, np.ones(len(RING_OFFSETS))]
RING_PLANE_PROJECTION = _RING_PLANE @ np.linalg.pinv(_RING_PLANE)  # (50, 50)


def ring_relief(extero: np.ndarray, chunk: int = 65536) -> np.ndarray:
    """How far the ground around the feet is from planar: per frame the largest height of an
    elevation sample above or below the least-squares plane through its foot's 50 samples, m.
    (..., 4, 50) foot rings -> (...). 0 on any plane (flat ground, a slope), a share of the riser
    where a ring crosses a step edge. In chunks of frames, so that a dataset needs little memory."""
    e = np.asarray(extero, np.float32)
    if e.shape[-2:] != (4, POINTS_PER_FOOT):
        raise ValueError(f"ring_relief needs the foot rings (..., 4, {POINTS_PER_FOOT}); got shape {e.shape}")
    flat = e.reshape(-1, 4, POINTS_PER_FOOT)
    projection = RING_PLANE_PROJECTION.T.astype(np.float32)
    out = np.empty(len(flat), np.float32)
    for i in range(0, len(flat), chunk):
        part = flat[i : i + chunk]
        out[i : i + chunk] = np.abs(part - part @ projection).max(axis=(-2, -1))
    return out.reshape(e.shape[:-2])


def sample_points(origins: np.ndarray, offsets: np.ndarray, yaw: float) -> np.ndarray:
    """World xy of the samples around each origin: (len(origins), len(offsets), 2)."""
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    return origins[:, None, :2] + (offsets @ rot.T)[None]


def extero_points(
    extero: np.ndarray, foot_pos: np.ndarray, base_pos: np.ndarray, yaw: np.ndarray, foot_centric: bool
) -> np.ndarray:
    """World positions of logged elevation samples, for viewers: (T, 4, 50, 3) foot rings
    from (T, 200) o^e, (T, 4, 3) foot centres and (T,) headings; or (T, 1, 200, 3) for the
    base grid (``foot_centric`` False, from (T, 3) base positions). Clipped samples sit at the clip."""
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (T, 2, 2)
    if foot_centric:
        origins, offsets = np.asarray(foot_pos), RING_OFFSETS
        ref = origins[..., 2] - FOOT_RADIUS  # heights are relative to each sole
    else:
        origins, offsets = np.asarray(base_pos)[:, None, :], GRID_OFFSETS
        ref = origins[..., 2] - NOMINAL_HEIGHT
    xy = origins[:, :, None, :2] + np.einsum("tij,pj->tpi", rot, offsets)[:, None]
    h = np.asarray(extero).reshape(len(yaw), origins.shape[1], -1) + ref[..., None]
    return np.concatenate([xy, h[..., None]], axis=-1)


def foot_ring_heights(course: Course, foot_pos: np.ndarray, yaw: float) -> np.ndarray:
    """o^e: (4, 50) terrain heights at the ring samples relative to each sole."""
    base = np.zeros(3)
    return terrain_observation(np.ascontiguousarray(foot_pos, dtype=np.float64), base, yaw, True, course.kernel_args)[0]


def base_grid_heights(course: Course, base_pos: np.ndarray, yaw: float) -> np.ndarray:
    """(200,) terrain heights of the grid relative to the nominal ground under the base."""
    feet = np.zeros((4, 3))
    return terrain_observation(feet, np.asarray(base_pos, dtype=np.float64), yaw, False, course.kernel_args)[0][0]


# ------------------------------------------------------------------- the FCP
@_jit
def fit_plane(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares plane through points (N >= 3, 3): unit normal (z >= 0) and offset d.

    The normal is the eigenvector of the smallest eigenvalue of the scatter matrix,
    found by cyclic Jacobi rotations (accurate to machine precision on 3 x 3).
    """
    n_pts = points.shape[0]
    centroid = np.zeros(3)
    for i in range(n_pts):
        centroid += points[i]
    centroid /= n_pts
    a = np.zeros((3, 3))
    for i in range(n_pts):
        d = points[i] - centroid
        for r in range(3):
            for c in range(3):
                a[r, c] += d[r] * d[c]
    v = np.eye(3)
    scale = a[0, 0] ** 2 + a[1, 1] ** 2 + a[2, 2] ** 2 + 1e-300
    for _ in range(64):
        if a[0, 1] ** 2 + a[0, 2] ** 2 + a[1, 2] ** 2 <= 1e-32 * scale:
            break
        for p, q in ((0, 1), (0, 2), (1, 2)):
            if a[p, q] == 0.0:
                continue
            # rotation in the (p, q) plane that zeroes a[p, q]
            theta = (a[q, q] - a[p, p]) / (2.0 * a[p, q])
            t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + np.sqrt(theta * theta + 1.0))
            c = 1.0 / np.sqrt(t * t + 1.0)
            s = t * c
            for k in range(3):  # a <- a g  (columns p, q)
                akp, akq = a[k, p], a[k, q]
                a[k, p], a[k, q] = c * akp - s * akq, s * akp + c * akq
            for k in range(3):  # a <- g^T a  (rows p, q)
                apk, aqk = a[p, k], a[q, k]
                a[p, k], a[q, k] = c * apk - s * aqk, s * apk + c * aqk
            for k in range(3):  # v <- v g
                vkp, vkq = v[k, p], v[k, q]
                v[k, p], v[k, q] = c * vkp - s * vkq, s * vkp + c * vkq
    k = 0
    if a[1, 1] < a[k, k]:
        k = 1
    if a[2, 2] < a[k, k]:
        k = 2
    n = v[:, k].copy()
    n /= np.sqrt(np.sum(n * n))
    if n[2] < 0:
        n = -n
    return n, -np.sum(n * centroid)


@_jit
def valid_contacts(forces: np.ndarray) -> np.ndarray:
    """Per foot: vertical force markedly greater than horizontal (forces (4, 3), on the foot)."""
    out = np.empty(forces.shape[0], dtype=np.bool_)
    for k in range(forces.shape[0]):
        fz = forces[k, 2]
        out[k] = fz > MIN_CONTACT_FORCE and fz > VALID_CONTACT_RATIO * np.hypot(forces[k, 0], forces[k, 1])
    return out


@_jit
def ground_frame(normal: np.ndarray, offset: float, base_pos: np.ndarray, base_rot: np.ndarray):
    """Frame G: origin = base projected on the FCP along n_f, z = n_f, x = base x projected."""
    p_g = base_pos - (np.sum(normal * base_pos) + offset) * normal
    x_b = base_rot[:, 0].copy()
    v = x_b - np.sum(x_b * normal) * normal
    x_g = v / np.sqrt(np.sum(v * v))
    y_g = np.cross(normal, x_g)
    rot = np.empty((3, 3))
    rot[:, 0], rot[:, 1], rot[:, 2] = x_g, y_g, normal
    return p_g, rot


@_jit
def update_fcp(normal, offset, contact_pos, foot_force):
    """The FCP update rule: refit through the contact points only if all four feet have
    valid contact. Returns (normal, offset, updated)."""
    if valid_contacts(foot_force).all():
        n, d = fit_plane(contact_pos)
        return n, d, True
    return normal, offset, False


class FootContactPlane:
    """The FCP with its update rule: refit only when all four feet have valid contact."""

    def __init__(self, points: np.ndarray):
        self.normal, self.offset = fit_plane(np.ascontiguousarray(points, dtype=np.float64))
        self.updated = True

    def update(self, points: np.ndarray, forces: np.ndarray) -> bool:
        """Refit through ``points`` (4, 3) if every foot's contact ``forces`` is valid."""
        self.normal, self.offset, self.updated = update_fcp(self.normal, self.offset, points, forces)
        return self.updated


@_jit
def perceive(qpos, trunk_xmat, site_xpos, foot_sites, sensordata, force_adr, fcp_normal, fcp_offset, foot_centric, course_args):
    """Everything the env reads off the simulator after a control step, in one compiled pass.

    ``force_adr`` is the sensordata address of each foot's contact sensor (found, force,
    pos). Returns base position and rotation, roll-pitch-yaw, foot contact forces (on the
    foot, world frame), binary contacts, the FCP (normal, offset, updated), o^e, sole
    clearances, terrain height under the base and the frame G (origin, rotation).
    """
    base_pos = qpos[:3].copy()
    base_rot = trunk_xmat.copy().reshape(3, 3)
    rpy = rpy_from_mat(base_rot)
    force = np.empty((4, 3))
    contact_pos = np.empty((4, 3))
    contact = np.empty(4, dtype=np.bool_)
    for k in range(4):
        a = force_adr[k]
        force[k] = -sensordata[a + 1 : a + 4]
        contact_pos[k] = sensordata[a + 4 : a + 7]
        contact[k] = force[k, 2] > MIN_CONTACT_FORCE
    normal, offset, updated = update_fcp(fcp_normal, fcp_offset, contact_pos, force)
    feet = np.empty((4, 3))
    for k in range(4):
        feet[k] = site_xpos[foot_sites[k]]
    extero, clearance, ground = terrain_observation(feet, base_pos, rpy[2], foot_centric, course_args)
    g_pos, g_rot = ground_frame(normal, offset, base_pos, base_rot)
    return base_pos, base_rot, rpy, force, contact, feet, normal, offset, updated, extero, clearance, ground, g_pos, g_rot
