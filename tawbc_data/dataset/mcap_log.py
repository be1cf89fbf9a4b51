"""One MCAP log per episode, in Foxglove's well-known schemas, beside the dataset.

Written with foxglove-sdk (protobuf encoding), so that Foxglove shows a 3-D scene and plots
with no set-up. Topics (log time = simulation time from the episode start):

    /scene/terrain   foxglove.SceneUpdate     terrain surface as a triangle list (first frame)
    /scene/robot     foxglove.SceneUpdate     the robot's geoms as primitives (capsules as cylinders)
    /scene/fcp       foxglove.SceneUpdate     foot contact plane (translucent) with its normal
    /scene/commands  foxglove.SceneUpdate     base velocity command (blue) and actual velocity (orange)
    /foot_rings      foxglove.PointCloud      elevation samples, one colour per foot
    /tf              foxglove.FrameTransforms world -> base, ee, ee_goal
    /ee/pose         foxglove.PoseInFrame     EE pose, world
    /ee/goal         foxglove.PoseInFrame     EE command, world
    /joint_states    foxglove.JointStates     leg and arm joint positions and velocities
    /metrics         JSON                     E_v, E_yaw, E_eep, E_eeo, gate, reward, contact forces and states

Each file is written to a temporary name and renamed, so a crash leaves no partial log.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from tawbc_data import metrics
from tawbc_data.dataset import features as F
from tawbc_data.sim import robot as R
from tawbc_data.sim.replay import RobotShapes, course_from_meta
from tawbc_data.sim.rotations import quat_xyzw, yaw_from_quat
from tawbc_data.sim.sensing import extero_points

MCAP_DIR = "mcap"
TERRAIN_SPACING = 0.1  # m between terrain mesh vertices
FOOT_COLORS = ((0.90, 0.10, 0.10, 1.0), (0.10, 0.60, 0.95, 1.0), (0.15, 0.75, 0.25, 1.0), (0.95, 0.70, 0.10, 1.0))  # FL FR RL RR
METRICS_SCHEMA_NAME = "tawbc.Metrics"
METRICS_SCHEMA = {
    "type": "object",
    "properties": {
        **{k: {"type": "number"} for k in ("E_v", "E_yaw", "E_eep", "E_eeo", "gate", "reward", "pitch")},
        **{f"force_{leg}": {"type": "number"} for leg in R.LEGS},
        **{f"contact_{leg}": {"type": "boolean"} for leg in R.LEGS},
        # the vectors tawbc-report needs for r_c (contact phases from forces and foot motion)
        **{f"{kind}_{leg}_{a}": {"type": "number"} for kind in ("force", "foot") for leg in R.LEGS for a in "xyz"},
    },
}


EPISODE_METADATA = "tawbc.episode"  # MCAP metadata record: which policy drove where, and whether it fell
EPISODE_KEYS = ("driver", "terrain", "level", "fell", "seed")


def mcap_path(dataset_root: Path, episode_index: int) -> Path:
    return Path(dataset_root) / MCAP_DIR / f"episode_{episode_index:06d}.mcap"


def write_episode_mcap(
    dataset_root: Path, episode_index: int, columns: dict[str, np.ndarray], episode_meta: dict, foot_centric: bool = True
) -> Path:
    """Write the log of one episode from its dataset columns (``foot_centric``: o^e holds the
    foot rings, not the base grid); returns the file's path."""
    import foxglove

    path = mcap_path(dataset_root, episode_index)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.unlink(missing_ok=True)
    ctx = foxglove.Context()
    writer = foxglove.open_mcap(tmp, context=ctx)
    try:
        summary = {k: episode_meta.get(k) for k in EPISODE_KEYS}
        writer.write_metadata(EPISODE_METADATA, {"json": json.dumps({"episode_index": episode_index, **summary})})
        _log_episode(ctx, columns, episode_meta, foot_centric)
        writer.close()
        os.replace(tmp, path)
    except BaseException:
        writer.close()
        tmp.unlink(missing_ok=True)
        raise
    return path


def _log_episode(ctx, c: dict[str, np.ndarray], episode_meta: dict, foot_centric: bool) -> None:
    from foxglove import Channel, Schema
    from foxglove import channels as ch
    from foxglove import messages as m

    n = len(c[F.ACTION])
    t_ns = (np.arange(n) * (1e9 / F.FPS)).astype(np.int64)

    def stamp(t: int):
        return m.Timestamp(sec=int(t // 1_000_000_000), nsec=int(t % 1_000_000_000))

    def pose(p, q_wxyz):
        x, y, z, w = quat_xyzw(np.asarray(q_wxyz, dtype=np.float64))
        return m.Pose(
            position=m.Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])), orientation=m.Quaternion(x=x, y=y, z=z, w=w)
        )

    def color(rgba):
        return m.Color(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))

    course = course_from_meta(episode_meta)
    shapes = RobotShapes.for_episode(episode_meta)
    geom_pos, geom_quat = shapes.poses(c[F.QPOS])
    base, ee, goal = (c[k].astype(np.float64) for k in (F.BASE_POSE, F.EE_POSE, F.EE_GOAL_WORLD))
    yaw = yaw_from_quat(base[:, 3:])
    feet = c[F.FOOT_POS].reshape(n, 4, 3)
    points = extero_points(c[F.OBS_EXTERO], feet, base[:, :3], yaw, foot_centric).astype(np.float32)
    errors = metrics.tracking_errors(
        base[:, 3:], c[F.BASE_VEL][:, :3], c[F.BASE_VEL][:, 3:], c[F.BASE_COMMAND], ee[:, :3], ee[:, 3:], goal[:, :3], goal[:, 3:]
    )
    force_vec = c[F.CONTACT_FORCE].reshape(n, 4, 3)
    forces = np.linalg.norm(force_vec, axis=2)
    pitch = metrics.base_pitch(base[:, 3:])

    scene_terrain = ch.SceneUpdateChannel("/scene/terrain", context=ctx)
    scene_robot = ch.SceneUpdateChannel("/scene/robot", context=ctx)
    scene_fcp = ch.SceneUpdateChannel("/scene/fcp", context=ctx)
    scene_cmd = ch.SceneUpdateChannel("/scene/commands", context=ctx)
    rings = ch.PointCloudChannel("/foot_rings", context=ctx)
    tf = ch.FrameTransformsChannel("/tf", context=ctx)
    ee_pose = ch.PoseInFrameChannel("/ee/pose", context=ctx)
    ee_goal = ch.PoseInFrameChannel("/ee/goal", context=ctx)
    joints = ch.JointStatesChannel("/joint_states", context=ctx)
    plots = Channel(
        "/metrics",
        schema=Schema(name=METRICS_SCHEMA_NAME, encoding="jsonschema", data=json.dumps(METRICS_SCHEMA).encode()),
        message_encoding="json",
        context=ctx,
    )

    vertices, triangles = course.mesh(TERRAIN_SPACING)
    terrain = m.TriangleListPrimitive(
        pose=pose((0, 0, 0), (1, 0, 0, 0)),
        points=[m.Point3(x=float(x), y=float(y), z=float(z)) for x, y, z in vertices],
        color=color((0.55, 0.55, 0.5, 1.0)),
        indices=triangles.ravel().astype(int).tolist(),
    )
    scene_terrain.log(
        m.SceneUpdate(entities=[m.SceneEntity(timestamp=stamp(0), frame_id="world", id="terrain", triangles=[terrain])]),
        log_time=0,
    )

    # packed x, y, z float32 then r, g, b, a uint8: 16 bytes per point
    ring_colors = np.repeat((np.array(FOOT_COLORS) * 255).astype(np.uint8), points.shape[2], axis=0)
    fields = [
        m.PackedElementField(name=name, offset=off, type=kind)
        for name, off, kind in (
            ("x", 0, m.PackedElementFieldNumericType.Float32),
            ("y", 4, m.PackedElementFieldNumericType.Float32),
            ("z", 8, m.PackedElementFieldNumericType.Float32),
            ("red", 12, m.PackedElementFieldNumericType.Uint8),
            ("green", 13, m.PackedElementFieldNumericType.Uint8),
            ("blue", 14, m.PackedElementFieldNumericType.Uint8),
            ("alpha", 15, m.PackedElementFieldNumericType.Uint8),
        )
    ]
    packed = np.zeros(points.shape[1] * points.shape[2], dtype=[("xyz", "<f4", 3), ("rgba", "u1", 4)])
    packed["rgba"] = ring_colors[: len(packed)]
    joint_names = R.OBS_JOINTS
    q_slice, dq_slice = slice(5, 5 + len(joint_names)), slice(5 + len(joint_names), 5 + 2 * len(joint_names))
    identity = (1.0, 0.0, 0.0, 0.0)
    for t in range(n):
        ts, lt = stamp(t_ns[t]), int(t_ns[t])
        cubes, spheres, cylinders = [], [], []
        for k, s in enumerate(shapes.shapes):
            prim = {
                "pose": pose(geom_pos[t, k], geom_quat[t, k]),
                "size": m.Vector3(x=s.size[0], y=s.size[1], z=s.size[2]),
                "color": color(s.rgba),
            }
            if s.kind == "box":
                cubes.append(m.CubePrimitive(**prim))
            elif s.kind == "sphere":
                spheres.append(m.SpherePrimitive(**prim))
            else:
                cylinders.append(m.CylinderPrimitive(**prim, bottom_scale=1.0, top_scale=1.0))
        scene_robot.log(
            m.SceneUpdate(
                entities=[
                    m.SceneEntity(timestamp=ts, frame_id="world", id="robot", cubes=cubes, spheres=spheres, cylinders=cylinders)
                ]
            ),
            log_time=lt,
        )
        normal, offset = c[F.FCP][t, :3].astype(np.float64), float(c[F.FCP][t, 3])
        centre = base[t, :3] - (normal @ base[t, :3] - offset) * normal  # base projected on the plane
        plane_rot = _rotation_to(normal)
        scene_fcp.log(
            m.SceneUpdate(
                entities=[
                    m.SceneEntity(
                        timestamp=ts,
                        frame_id="world",
                        id="fcp",
                        cubes=[
                            m.CubePrimitive(
                                pose=pose(centre, plane_rot),
                                size=m.Vector3(x=1.2, y=0.8, z=0.002),
                                color=color((0.2, 0.5, 1.0, 0.3)),
                            )
                        ],
                        arrows=[_arrow(m, pose(centre, _rotation_to_x(normal)), 0.3, (0.2, 0.5, 1.0, 1.0))],
                    )
                ]
            ),
            log_time=lt,
        )
        v_cmd, yaw_rate = c[F.BASE_COMMAND][t]
        v = c[F.BASE_VEL][t, :3]
        arrows = [
            _arrow(
                m,
                pose(base[t, :3] + [0, 0, 0.3], _yaw_quat(yaw[t] + (np.pi if v_cmd < 0 else 0.0))),
                abs(float(v_cmd)),
                (0.2, 0.4, 1.0, 1.0),
            )
        ]
        speed = float(np.hypot(v[0], v[1]))
        if speed > 1e-3:
            arrows.append(
                _arrow(
                    m, pose(base[t, :3] + [0, 0, 0.35], _yaw_quat(float(np.arctan2(v[1], v[0])))), speed, (1.0, 0.55, 0.1, 1.0)
                )
            )
        scene_cmd.log(
            m.SceneUpdate(
                entities=[
                    m.SceneEntity(
                        timestamp=ts,
                        frame_id="world",
                        id="velocity",
                        arrows=arrows,
                        metadata=[m.KeyValuePair(key="yaw_rate_cmd", value=f"{yaw_rate:.3f}")],
                    )
                ]
            ),
            log_time=lt,
        )
        packed["xyz"] = points[t].reshape(-1, 3)
        rings.log(
            m.PointCloud(
                timestamp=ts,
                frame_id="world",
                pose=pose((0, 0, 0), identity),
                point_stride=16,
                fields=fields,
                data=packed.tobytes(),
            ),
            log_time=lt,
        )
        tf.log(
            m.FrameTransforms(
                transforms=[
                    m.FrameTransform(
                        timestamp=ts,
                        parent_frame_id="world",
                        child_frame_id=child,
                        translation=m.Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                        rotation=_quaternion(m, q_wxyz),
                    )
                    for child, p, q_wxyz in (
                        ("base", base[t, :3], base[t, 3:]),
                        ("ee", ee[t, :3], ee[t, 3:]),
                        ("ee_goal", goal[t, :3], goal[t, 3:]),
                    )
                ]
            ),
            log_time=lt,
        )
        ee_pose.log(m.PoseInFrame(timestamp=ts, frame_id="world", pose=pose(ee[t, :3], ee[t, 3:])), log_time=lt)
        ee_goal.log(m.PoseInFrame(timestamp=ts, frame_id="world", pose=pose(goal[t, :3], goal[t, 3:])), log_time=lt)
        state = c[F.OBS_STATE][t]
        joints.log(
            m.JointStates(
                timestamp=ts,
                joints=[
                    m.JointState(name=j, position=float(state[q_slice][i]), velocity=float(state[dq_slice][i]))
                    for i, j in enumerate(joint_names)
                ],
            ),
            log_time=lt,
        )
        plots.log(
            {
                **{k: float(errors[k][t]) for k in ("E_v", "E_yaw", "E_eep", "E_eeo")},
                "gate": float(c[F.GATE][t]),
                "reward": float(c[F.REWARD][t]),
                **{f"force_{leg}": float(forces[t, i]) for i, leg in enumerate(R.LEGS)},
                **{f"contact_{leg}": bool(c[F.CONTACT][t, i]) for i, leg in enumerate(R.LEGS)},
                "pitch": float(pitch[t]),
                **{f"force_{leg}_{a}": float(force_vec[t, i, j]) for i, leg in enumerate(R.LEGS) for j, a in enumerate("xyz")},
                **{f"foot_{leg}_{a}": float(feet[t, i, j]) for i, leg in enumerate(R.LEGS) for j, a in enumerate("xyz")},
            },
            log_time=lt,
        )


def _quaternion(m, q_wxyz):
    x, y, z, w = (float(v) for v in quat_xyzw(np.asarray(q_wxyz, dtype=np.float64)))
    return m.Quaternion(x=x, y=y, z=z, w=w)


def _arrow(m, pose, length: float, rgba) -> object:
    head = min(0.08, 0.4 * length)
    return m.ArrowPrimitive(
        pose=pose,
        shaft_length=max(length - head, 0.0),
        shaft_diameter=0.02,
        head_length=head,
        head_diameter=0.05,
        color=m.Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3]),
    )


def _yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    return (float(np.cos(yaw / 2)), 0.0, 0.0, float(np.sin(yaw / 2)))


def _quat_between(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float, float]:
    """The wxyz rotation taking unit vector a onto unit vector b."""
    axis = np.cross(a, b)
    w = 1.0 + float(a @ b)
    if w < 1e-9:  # opposite: any perpendicular axis
        return (0.0, 1.0, 0.0, 0.0)
    q = np.array([w, *axis])
    return tuple(float(x) for x in q / np.linalg.norm(q))


def _rotation_to(normal: np.ndarray) -> tuple[float, float, float, float]:
    """Orientation whose z-axis is ``normal``."""
    return _quat_between(np.array([0.0, 0.0, 1.0]), normal / np.linalg.norm(normal))


def _rotation_to_x(direction: np.ndarray) -> tuple[float, float, float, float]:
    """Orientation whose x-axis (an arrow's direction) is ``direction``."""
    return _quat_between(np.array([1.0, 0.0, 0.0]), direction / np.linalg.norm(direction))
