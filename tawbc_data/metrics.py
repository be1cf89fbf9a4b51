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

from tawbc_data.sim.rotations import mat_from_quat, rpy_from_mat, yaw_from_quat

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


def velocity_errors(base_quat, lin_vel_world, ang_vel_base, command) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame (E_v, E_yaw) from (T, 4) wxyz base quaternions, world-frame linear and
    base-frame angular velocities and (T, 2) commands (v_x in the heading frame, yaw rate)."""
    heading, yaw_rate = heading_velocities(base_quat, lin_vel_world, ang_vel_base)
    command = np.asarray(command, dtype=np.float64)
    return np.hypot(heading[:, 0] - command[:, 0], heading[:, 1]), np.abs(yaw_rate - command[:, 1])


def ee_errors(ee_pos, ee_quat, goal_pos, goal_quat) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame (E_eep, E_eeo): position distance and geodesic angle to the goal."""
    e_p = np.linalg.norm(np.asarray(ee_pos, dtype=np.float64) - np.asarray(goal_pos, dtype=np.float64), axis=-1)
    return e_p, geodesic_angles(ee_quat, goal_quat)


def tracking_errors(
    base_quat, lin_vel_world, ang_vel_base, command, ee_pos, ee_quat, goal_pos, goal_quat
) -> dict[str, np.ndarray]:
    """Per-frame E_v, E_yaw, E_eep, E_eeo: the paper's tracking errors before averaging."""
    e_v, e_yaw = velocity_errors(base_quat, lin_vel_world, ang_vel_base, command)
    e_p, e_o = ee_errors(ee_pos, ee_quat, goal_pos, goal_quat)
    return {"E_v": e_v, "E_yaw": e_yaw, "E_eep": e_p, "E_eeo": e_o}


def geodesic_angles(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Rotation angles between unit quaternions (..., 4) (w, x, y, z), in [0, pi]."""
    dot = np.abs(np.sum(np.asarray(q1, dtype=np.float64) * np.asarray(q2, dtype=np.float64), axis=-1))
    return 2.0 * np.arccos(np.clip(dot, 0.0, 1.0))


def pitch_range(pitch: np.ndarray) -> float:
    pitch = np.asarray(pitch)
    return float(pitch.max() - pitch.min())


def base_pitch(quat_wxyz: np.ndarray) -> np.ndarray:
    """Base pitch (rad) of (T, 4) wxyz quaternions."""
    return np.array([rpy_from_mat(mat_from_quat(q))[1] for q in np.asarray(quat_wxyz, dtype=np.float64)])


# what episode_sums reads, per group of metrics (a group whose inputs are missing is not computed)
EPISODE_INPUTS = {
    "velocity": ("base_quat", "lin_vel", "ang_vel", "command"),  # E_v, E_yaw
    "ee": ("ee_pos", "ee_quat", "goal_pos", "goal_quat"),  # E_eep, E_eeo
    "contacts": ("foot_pos", "foot_force"),  # r_c
    "pitch": ("base_quat",),  # pitch range
}


def episode_sums(frames: Mapping[str, np.ndarray], fps: float) -> dict:
    """One episode's share of the pooled metrics (``pool``), from its frames: the state before
    each step, as a logged dataset holds it, keyed as ``EPISODE_INPUTS`` (lin_vel in the world
    frame, ang_vel in the base frame, foot_pos and foot_force (T, 12) or (T, 4, 3)). Sums of the
    per-frame tracking errors, the contact phases (foot velocities from successive frames, so
    from the second frame on) and the pitch range. tawbc-eval and tawbc-report both compute
    their figures here, so the same episodes give the same numbers."""
    f = {k: np.asarray(v, dtype=np.float64) for k, v in frames.items()}
    have = {group: all(k in f for k in keys) for group, keys in EPISODE_INPUTS.items()}
    out: dict = {}
    if have["velocity"]:
        e_v, e_yaw = velocity_errors(f["base_quat"], f["lin_vel"], f["ang_vel"], f["command"])
        out["sum_E_v"], out["sum_E_yaw"] = float(e_v.sum()), float(e_yaw.sum())
    if have["ee"]:
        e_p, e_o = ee_errors(f["ee_pos"], f["ee_quat"], f["goal_pos"], f["goal_quat"])
        out["sum_E_eep"], out["sum_E_eeo"] = float(e_p.sum()), float(e_o.sum())
    if have["contacts"]:
        n = len(f["foot_pos"])
        feet, force = f["foot_pos"].reshape(n, 4, 3), f["foot_force"].reshape(n, 4, 3)
        out["contacts_unexpected"], out["contacts_total"] = contact_phases(force[1:], np.diff(feet, axis=0) * fps)
    if have["pitch"]:
        out["pitch"] = base_pitch(f["base_quat"])
        out["pitch_range"] = pitch_range(out["pitch"])
    return out


def first_walking_frame(command: np.ndarray) -> int:
    """Where the mixed course's reach segment ends: the first frame of (T, 2) base commands
    that is not a standing one (T when none)."""
    moving = np.flatnonzero(np.any(np.asarray(command) != 0.0, axis=1))
    return int(moving[0]) if len(moving) else len(command)


FRAME_METRICS = ("E_v", "E_yaw", "E_eep", "E_eeo")


def pooled_standard_error(sums: np.ndarray, frames: np.ndarray) -> float:
    """Standard error of a frame-pooled mean sum(sums) / sum(frames), with the episode as the
    unit: frames of one episode are not independent draws. The linearised (cluster-robust)
    form sqrt(k / (k - 1) * sum_i (s_i - m n_i)^2) / sum_i n_i over k episodes of sums s_i
    and frame counts n_i; nan with fewer than two episodes."""
    k = len(sums)
    if k < 2 or frames.sum() <= 0:
        return float("nan")
    mean = sums.sum() / frames.sum()
    return float(np.sqrt(k / (k - 1) * np.sum((sums - mean * frames) ** 2)) / frames.sum())


def pool(records: Iterable[Mapping]) -> dict[str, float]:
    """Metrics over a group of episodes, each an ``episode_sums`` record with its ``frames``
    (count) and ``fell``: frame-pooled errors (and, as ``E_v_se`` etc., their standard errors
    over episodes: ``pooled_standard_error``), phase-pooled r_c, the mean pitch range, the
    success rate; a metric no record holds is nan."""
    records = list(records)
    out = {"episodes": len(records), "frames": sum(r["frames"] for r in records)}
    out["success"] = success_rate(r["fell"] for r in records)
    for m in FRAME_METRICS:
        have = [r for r in records if f"sum_{m}" in r]
        sums, frames = np.array([r[f"sum_{m}"] for r in have]), np.array([r["frames"] for r in have], dtype=np.float64)
        out[m] = float(sums.sum() / frames.sum()) if have else float("nan")
        out[f"{m}_se"] = pooled_standard_error(sums, frames)
    have = [r for r in records if "contacts_total" in r]
    total = sum(r["contacts_total"] for r in have)
    out["r_c"] = 100.0 * sum(r["contacts_unexpected"] for r in have) / total if total else float("nan")
    have = [r["pitch_range"] for r in records if "pitch_range" in r]
    out["pitch_range"] = float(np.mean(have)) if have else float("nan")
    return out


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
