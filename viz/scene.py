"""A logged episode as a Rerun recording: what the policy saw and did, in 3-D and in plots.

Entity paths (timelines ``sim_time`` and ``step``):

    world/terrain                 Mesh3D, static
    world/robot/<geom>            the robot's geoms as primitives (static shape, per-frame Transform3D)
    world/foot_rings/<FL|FR|RL|RR> Points3D: the 50 elevation samples of each foot, one colour per
                                  foot, the theta = 0 sample of each ring in black (the paper's Fig. 3)
    world/base_grid               Points3D: the base-centric grid, when the episode used it
    world/fcp                     Transform3D on the foot contact plane; /plane (translucent box), /normal
    world/frame_G, world/frame_S  Transform3D with axes; world/frame_S/sphere: the goal sphere (l = 0.8 m)
    world/ee, world/ee_goal       Transform3D with axes; world/ee_error: Arrows3D from the EE to the goal
    world/base_velocity/command   Arrows3D (blue); world/base_velocity/actual (orange)
    world/contact_forces          Arrows3D at the feet (1 mm per N)
    plots/E_v, plots/E_yaw, plots/E_eep, plots/E_eeo, plots/gate, plots/reward
    plots/joints/<joint>, plots/contact/<leg>

``episode_scene`` computes every per-frame column once from the dataset; ``log_scene`` sends
it in bulk (``send_columns``), ``log_scene_per_frame`` frame by frame (the reference of
``benchmarks/viz_replay.py``, and what a live stream does).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from tawbc_data import metrics
from tawbc_data.dataset import Frames
from tawbc_data.dataset import features as F
from tawbc_data.sim import robot as R
from tawbc_data.sim.commands import EE_L_RANGE, sampling_frame
from tawbc_data.sim.replay import RobotShapes, course_from_meta
from tawbc_data.sim.rotations import mat_from_quat, quat_xyzw, yaw_from_quat
from tawbc_data.sim.sensing import RING_COUNTS, extero_points, ground_frame

TERRAIN_SPACING = 0.05  # m between terrain mesh vertices
FOOT_COLORS = {"FL": (230, 40, 40), "FR": (30, 150, 240), "RL": (40, 190, 60), "RR": (240, 180, 30)}
FORCE_SCALE = 0.001  # m of arrow per N


@dataclass
class Track:
    """One entity's per-frame data: an archetype name and its fields, each (T, ...), with
    ``per_row`` instances per frame (1 for transforms and scalars)."""

    archetype: str
    fields: dict[str, np.ndarray]
    per_row: int = 1


@dataclass
class Scene:
    times: np.ndarray  # s
    static: dict[str, object] = field(default_factory=dict)  # entity -> rerun archetype
    tracks: dict[str, Track] = field(default_factory=dict)


def _rgba(rgb, alpha=255) -> np.ndarray:
    return np.array([*rgb, alpha], dtype=np.uint8)


def episode_scene(frames: Frames, episode: int) -> Scene:
    """Everything the recording shows for episode ``episode`` (row of ``frames.episode_meta``)."""
    import rerun as rr

    meta = frames.episode_meta[episode]
    s, n = int(frames.episode_start[episode]), int(frames.episode_length[episode])
    c = {k: v[s : s + n] for k, v in frames.columns.items()}
    foot_centric = meta.get("exteroception", "rings") == "rings"
    scene = Scene(times=np.arange(n) / F.FPS)

    course = course_from_meta(meta)
    vertices, triangles = course.mesh(TERRAIN_SPACING)
    z = vertices[:, 2]
    shade = np.clip((z - z.min()) / max(np.ptp(z), 1e-6), 0, 1)[:, None]
    colors = (np.array([120, 120, 110]) * (0.7 + 0.3 * shade)).astype(np.uint8)
    scene.static["world/terrain"] = rr.Mesh3D(vertex_positions=vertices, triangle_indices=triangles, vertex_colors=colors)

    shapes = RobotShapes.for_episode(meta)
    pos, quat = shapes.poses(c[F.QPOS])
    for k, shape in enumerate(shapes.shapes):
        color = (shape.rgba * 255).astype(np.uint8)
        d = shape.size
        if shape.kind == "box":
            static = rr.Boxes3D(half_sizes=[d / 2], colors=[color], fill_mode="solid")
        elif shape.kind == "sphere":
            static = rr.Ellipsoids3D(half_sizes=[d / 2], colors=[color], fill_mode="solid")
        elif shape.kind == "capsule":  # Rerun's capsule starts at the origin and runs along +z
            radius, length = d[0] / 2, d[2] - d[0]
            static = rr.Capsules3D(lengths=[length], radii=[radius], translations=[[0, 0, -length / 2]], colors=[color])
        else:
            static = rr.Cylinders3D(lengths=[d[2]], radii=[d[0] / 2], colors=[color], fill_mode="solid")
        entity = f"world/robot/{shape.name}"
        scene.static[entity] = static
        scene.tracks[entity] = Track("Transform3D", {"translation": pos[:, k], "quaternion": quat_xyzw(quat[:, k])})

    base = c[F.BASE_POSE].astype(np.float64)
    yaw = yaw_from_quat(base[:, 3:])
    feet = c[F.FOOT_POS].reshape(n, 4, 3)
    points = extero_points(c[F.OBS_EXTERO], feet, base[:, :3], yaw, foot_centric)
    if foot_centric:
        first = np.cumsum([0, *RING_COUNTS[:-1]])  # theta = 0 sample of each ring
        for i, leg in enumerate(R.LEGS):
            col = np.tile(_rgba(FOOT_COLORS[leg]), (points.shape[2], 1))
            col[first] = (0, 0, 0, 255)
            scene.tracks[f"world/foot_rings/{leg}"] = Track(
                "Points3D", {"positions": points[:, i], "colors": np.broadcast_to(col, (n, *col.shape))}, per_row=points.shape[2]
            )
    else:
        scene.tracks["world/base_grid"] = Track("Points3D", {"positions": points[:, 0]}, per_row=points.shape[2])

    g_pos, g_quat, s_pos = np.empty((n, 3)), np.empty((n, 4)), np.empty((n, 3))
    for t in range(n):
        normal, offset = c[F.FCP][t, :3].astype(np.float64), float(c[F.FCP][t, 3])
        p_g, rot_g = ground_frame(normal, offset, base[t, :3], mat_from_quat(base[t, 3:]))
        g_pos[t], s_pos[t] = p_g, sampling_frame(p_g, rot_g)[0]
        g_quat[t] = Rotation.from_matrix(rot_g).as_quat()  # xyzw; G's z axis is n_f: the plane's pose
    scene.tracks["world/fcp"] = Track("Transform3D", {"translation": g_pos, "quaternion": g_quat})
    scene.static["world/fcp/plane"] = rr.Boxes3D(
        half_sizes=[[0.6, 0.4, 0.002]], colors=[_rgba((60, 130, 255), 80)], fill_mode="solid"
    )
    scene.static["world/fcp/normal"] = rr.Arrows3D(vectors=[[0, 0, 0.3]], colors=[_rgba((60, 130, 255))])
    scene.tracks["world/frame_G"] = Track("Transform3D", {"translation": g_pos, "quaternion": g_quat})
    scene.tracks["world/frame_S"] = Track("Transform3D", {"translation": s_pos, "quaternion": g_quat})
    scene.static["world/frame_G/axes"] = rr.TransformAxes3D(0.2)
    scene.static["world/frame_S/axes"] = rr.TransformAxes3D(0.15)
    l_max = EE_L_RANGE[1]
    scene.static["world/frame_S/sphere"] = rr.Ellipsoids3D(
        half_sizes=[[l_max] * 3], colors=[_rgba((200, 200, 200), 60)], fill_mode="majorwireframe"
    )

    ee, goal = c[F.EE_POSE].astype(np.float64), c[F.EE_GOAL_WORLD].astype(np.float64)
    scene.tracks["world/ee"] = Track("Transform3D", {"translation": ee[:, :3], "quaternion": quat_xyzw(ee[:, 3:])})
    scene.tracks["world/ee_goal"] = Track("Transform3D", {"translation": goal[:, :3], "quaternion": quat_xyzw(goal[:, 3:])})
    scene.static["world/ee/axes"] = rr.TransformAxes3D(0.1)
    scene.static["world/ee_goal/axes"] = rr.TransformAxes3D(0.12)
    scene.tracks["world/ee_error"] = Track("Arrows3D", {"origins": ee[:, :3], "vectors": goal[:, :3] - ee[:, :3]})

    v_cmd = c[F.BASE_COMMAND][:, 0].astype(np.float64)
    heading = np.stack([np.cos(yaw), np.sin(yaw), np.zeros(n)], axis=1)
    above = base[:, :3] + np.array([0.0, 0.0, 0.3])
    scene.tracks["world/base_velocity/command"] = Track("Arrows3D", {"origins": above, "vectors": heading * v_cmd[:, None]})
    scene.tracks["world/base_velocity/actual"] = Track(
        "Arrows3D", {"origins": above + np.array([0.0, 0.0, 0.05]), "vectors": c[F.BASE_VEL][:, :3]}
    )
    scene.static["world/base_velocity/command"] = rr.Arrows3D.from_fields(colors=[_rgba((50, 100, 255))])
    scene.static["world/base_velocity/actual"] = rr.Arrows3D.from_fields(colors=[_rgba((255, 140, 30))])
    forces = c[F.CONTACT_FORCE].reshape(n, 4, 3) * FORCE_SCALE
    scene.tracks["world/contact_forces"] = Track("Arrows3D", {"origins": feet, "vectors": forces}, per_row=4)

    errors = metrics.tracking_errors(
        base[:, 3:], c[F.BASE_VEL][:, :3], c[F.BASE_VEL][:, 3:], c[F.BASE_COMMAND], ee[:, :3], ee[:, 3:], goal[:, :3], goal[:, 3:]
    )
    for name, values in errors.items():
        scene.tracks[f"plots/{name}"] = Track("Scalars", {"scalars": values})
    scene.tracks["plots/gate"] = Track("Scalars", {"scalars": c[F.GATE].astype(np.float64)})
    scene.tracks["plots/reward"] = Track("Scalars", {"scalars": c[F.REWARD].astype(np.float64)})
    q = c[F.OBS_STATE][:, 5 : 5 + len(R.OBS_JOINTS)].astype(np.float64)
    for j, joint in enumerate(R.OBS_JOINTS):
        scene.tracks[f"plots/joints/{joint}"] = Track("Scalars", {"scalars": q[:, j]})
    for i, leg in enumerate(R.LEGS):
        scene.tracks[f"plots/contact/{leg}"] = Track("Scalars", {"scalars": c[F.CONTACT][:, i].astype(np.float64)})
    return scene


def blueprint():
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="scene"),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="plots", contents=["plots/E_v", "plots/E_yaw"], name="base tracking"),
                rrb.TimeSeriesView(origin="plots", contents=["plots/E_eep", "plots/E_eeo"], name="EE tracking"),
                rrb.TimeSeriesView(origin="plots", contents=["plots/gate", "plots/contact/**"], name="gate and contacts"),
                rrb.TimeSeriesView(origin="plots/joints", name="joints"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def log_scene(scene: Scene, rec) -> None:
    """Send the scene in bulk: static entities once, each track as columns."""
    import rerun as rr

    for entity, archetype in scene.static.items():
        rec.log(entity, archetype, static=True)
    n = len(scene.times)
    indexes = [rr.TimeColumn("step", sequence=np.arange(n)), rr.TimeColumn("sim_time", duration=scene.times)]
    for entity, track in scene.tracks.items():
        cls = getattr(rr, track.archetype)
        flat = {k: _rows(v, n * track.per_row) for k, v in track.fields.items()}
        columns = cls.columns(**flat)
        if track.per_row != 1:
            columns = columns.partition([track.per_row] * n)
        rec.send_columns(entity, indexes=indexes, columns=columns)


def _rows(values: np.ndarray, rows: int) -> np.ndarray:
    """(T, ...) per-frame values as one row per instance; scalars stay 1-D."""
    v = np.ascontiguousarray(values)
    return v.reshape(rows) if v.ndim == 1 else v.reshape(rows, -1)


def log_scene_per_frame(scene: Scene, rec) -> None:
    """The same content, one log call per entity and frame."""
    import rerun as rr

    for entity, archetype in scene.static.items():
        rec.log(entity, archetype, static=True)
    for t, time_s in enumerate(scene.times):
        rec.set_time("step", sequence=t)
        rec.set_time("sim_time", duration=float(time_s))
        for entity, track in scene.tracks.items():
            cls = getattr(rr, track.archetype)
            if track.archetype == "Scalars":
                rec.log(entity, cls(track.fields["scalars"][t]))
            elif track.archetype == "Transform3D":
                rec.log(entity, cls(translation=track.fields["translation"][t], quaternion=track.fields["quaternion"][t]))
            else:
                fields = {k: v[t] if track.per_row != 1 else v[t : t + 1] for k, v in track.fields.items()}
                rec.log(entity, cls(**fields))
