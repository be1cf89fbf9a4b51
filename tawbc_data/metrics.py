"""The paper's evaluation metrics ("Evaluation Metrics", section Experiments), from logged frames.

Definitions, as the paper states them, made precise where it is loose:

- E_v: mean over frames of |v_xy - (v_cmd, 0)|, base velocity in the heading frame (m/s).
- E_yaw: mean |w_z - w_cmd| (rad/s).
- E_eep: mean distance between the commanded and the actual EE position (m).
- E_eeo: mean geodesic angle between the commanded and the actual EE orientation (rad).
- V_w^s, V_w^w: volume of the convex hull of the reachable targets among those tried,
  reachable = E_eep <= 0.03 m and E_eeo <= 0.2 rad without collision (m^3).
- r_c: unexpected contact rate, in %: the share of foot contact phases (a foot touching
  the terrain without a break) that contain a horizontal impact (the contact force within
  18 degrees of horizontal) or a slip (the foot sliding faster than 0.15 m/s for three
  frames in a row once the first frame of the touchdown has passed).
- pitch range: max - min of the base pitch over an episode (rad).
- success: the share of episodes that end without a fall; ``success_interval`` gives its 95 %
  Wilson interval (with 20 episodes, 20 of 20 leaves the rate anywhere above 84 %).
- l_ter: the highest level such that it and every level below it have success > 95 % and
  E_v <= 0.1 m/s; -1 when level 0 already fails (the paper's range is 0..9). A run that
  starts above level 0 counts from its lowest level.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from tawbc_data.sim.rotations import yaw_from_quat

REACH_POS_TOL = 0.03  # m
REACH_ROT_TOL = 0.2  # rad
TRAVERSE_SUCCESS = 0.95
TRAVERSE_E_V = 0.1  # m/s
TOUCH_FORCE = 5.0  # N: below this a foot does not touch the terrain
# |F_xy| > 3 |F_z| (within 18 degrees of horizontal): no friction cone of the randomised
# friction (mu <= 1.2, 50 degrees) on ground tilted up to the steepest slope (20 degrees)
# reaches that far, so only a hit on a near-vertical face (a riser, a block side) does
HORIZONTAL_IMPACT_RATIO = 3.0
SLIP_SPEED = 0.15  # m/s
SLIP_FRAMES = 3


def velocity_errors(lin_vel_heading: np.ndarray, yaw_rate: np.ndarray, command: np.ndarray) -> tuple[float, float]:
    """(E_v, E_yaw) from (T, 2) heading-frame velocities, (T,) yaw rates and (T, 2) commands."""
    lin_vel_heading, yaw_rate, command = (np.asarray(a, dtype=np.float64) for a in (lin_vel_heading, yaw_rate, command))
    e_v = np.hypot(lin_vel_heading[:, 0] - command[:, 0], lin_vel_heading[:, 1])
    return float(e_v.mean()), float(np.abs(yaw_rate - command[:, 1]).mean())


def heading_velocities(
    base_quat: np.ndarray, lin_vel_world: np.ndarray, ang_vel_base: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """((T, 2) base velocity in the heading frame, (T,) yaw rate) from (T, 4) wxyz base
    quaternions, world-frame linear and base-frame angular velocities."""
    w, x, y, z = np.moveaxis(np.asarray(base_quat, dtype=np.float64), -1, 0)
    yaw = yaw_from_quat(base_quat)
    v = np.asarray(lin_vel_world, dtype=np.float64)
    c, s = np.cos(yaw), np.sin(yaw)
    heading = np.stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1]], axis=1)
    # world z-axis component of the base-frame angular velocity: the third row of R
    row = np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1)
    return heading, np.sum(row * np.asarray(ang_vel_base, dtype=np.float64), axis=1)


def tracking_errors(
    base_quat, lin_vel_world, ang_vel_base, command, ee_pos, ee_quat, goal_pos, goal_quat
) -> dict[str, np.ndarray]:
    """Per-frame E_v, E_yaw, E_eep, E_eeo: the paper's tracking errors before averaging."""
    heading, yaw_rate = heading_velocities(base_quat, lin_vel_world, ang_vel_base)
    command = np.asarray(command, dtype=np.float64)
    return {
        "E_v": np.hypot(heading[:, 0] - command[:, 0], heading[:, 1]),
        "E_yaw": np.abs(yaw_rate - command[:, 1]),
        "E_eep": np.linalg.norm(np.asarray(ee_pos) - np.asarray(goal_pos), axis=-1),
        "E_eeo": geodesic_angles(ee_quat, goal_quat),
    }


def geodesic_angles(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Rotation angles between unit quaternions (..., 4) (w, x, y, z), in [0, pi]."""
    dot = np.abs(np.sum(np.asarray(q1, dtype=np.float64) * np.asarray(q2, dtype=np.float64), axis=-1))
    return 2.0 * np.arccos(np.clip(dot, 0.0, 1.0))


def ee_errors(ee_pos, ee_quat, goal_pos, goal_quat) -> tuple[float, float]:
    """(E_eep, E_eeo): mean position distance and mean geodesic angle over frames."""
    e_p = np.linalg.norm(np.asarray(ee_pos) - np.asarray(goal_pos), axis=-1)
    return float(e_p.mean()), float(geodesic_angles(ee_quat, goal_quat).mean())


def pitch_range(pitch: np.ndarray) -> float:
    pitch = np.asarray(pitch)
    return float(pitch.max() - pitch.min())


def convex_hull_volume(points: np.ndarray) -> float:
    """Volume of the convex hull of (N, 3) points; 0 for fewer than 4 or coplanar points."""
    from scipy.spatial import ConvexHull, QhullError

    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(points) < 4:
        return 0.0
    try:
        return float(ConvexHull(points).volume)
    except QhullError:  # all points on a plane or a line
        return 0.0


def reachable(pos_error: np.ndarray, rot_error: np.ndarray, collided: np.ndarray) -> np.ndarray:
    return (np.asarray(pos_error) <= REACH_POS_TOL) & (np.asarray(rot_error) <= REACH_ROT_TOL) & ~np.asarray(collided, bool)


def workspace_volume(targets: np.ndarray, pos_error: np.ndarray, rot_error: np.ndarray, collided: np.ndarray) -> float:
    """V_w: the hull volume of the targets (N, 3) that were reached."""
    return convex_hull_volume(np.asarray(targets)[reachable(pos_error, rot_error, collided)])


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) of each run of True in a 1-D boolean array."""
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(padded[1:] != padded[:-1])
    return list(zip(edges[::2], edges[1::2], strict=True))


def contact_phases(foot_force: np.ndarray, foot_vel: np.ndarray) -> tuple[int, int]:
    """(unexpected, total) contact phases over (T, 4, 3) foot forces and velocities (world)."""
    force, vel = np.asarray(foot_force, float), np.asarray(foot_vel, float)
    touching = np.linalg.norm(force, axis=-1) > TOUCH_FORCE
    horizontal = np.hypot(force[..., 0], force[..., 1])
    impact = touching & (horizontal > HORIZONTAL_IMPACT_RATIO * np.abs(force[..., 2]))
    sliding = touching & (np.hypot(vel[..., 0], vel[..., 1]) > SLIP_SPEED)
    unexpected = total = 0
    for k in range(force.shape[1]):
        for start, end in _runs(touching[:, k]):
            total += 1
            slip_run = max((e - s for s, e in _runs(sliding[start + 1 : end, k])), default=0)
            unexpected += bool(impact[start:end, k].any() or slip_run >= SLIP_FRAMES)
    return unexpected, total


def contact_rate(foot_force: np.ndarray, foot_vel: np.ndarray) -> float:
    """r_c in % (0 when no foot ever touched)."""
    unexpected, total = contact_phases(foot_force, foot_vel)
    return 100.0 * unexpected / total if total else 0.0


def success_rate(fell: Iterable[bool]) -> float:
    fell = np.asarray(list(fell), dtype=bool)
    return float(1.0 - fell.mean()) if fell.size else float("nan")


def success_interval(successes: int, episodes: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval of a success rate (95 % for the default z); (nan, nan) without episodes."""
    if episodes <= 0:
        return float("nan"), float("nan")
    if not 0 <= successes <= episodes:
        raise ValueError(f"successes {successes} is out of range; allowed: 0..{episodes}")
    p, n = successes / episodes, episodes
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return float(max(centre - half, 0.0)), float(min(centre + half, 1.0))


def terrain_level(per_level: Mapping[int, tuple[float, float]]) -> int:
    """l_ter from {level: (success rate, E_v)}: the highest level passing with all the
    evaluated levels below it (counted from the lowest one evaluated, normally 0)."""
    best = min(per_level) - 1
    for level in sorted(per_level):
        success, e_v = per_level[level]
        if level != best + 1 or not (success > TRAVERSE_SUCCESS and e_v <= TRAVERSE_E_V):
            break
        best = level
    return best


def terrain_level_stop(per_level: Mapping[int, tuple[float, float]]) -> int | None:
    """The evaluated level that ends ``terrain_level``'s count (it fails success > 95 % or
    E_v <= 0.1 m/s), or None when the count ends at the highest level evaluated or at a gap."""
    stop = terrain_level(per_level) + 1
    return stop if stop in per_level else None
