"""The world of a logged episode, rebuilt from its metadata, and the robot posed from logged qpos.

Viewers (the MCAP logs for Foxglove, the Rerun replay) draw the robot's MJCF geoms as
primitives: ``RobotShapes`` lists them once and poses them for a whole episode.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from tawbc_data.sim.mjcf import compile_model
from tawbc_data.sim.terrain import TERRAIN_GROUP, Course, CourseSpec


def course_from_meta(episode_meta: dict) -> Course:
    """The terrain an episode ran on, from the ``course`` entry the collector stores."""
    spec = episode_meta["course"]
    return Course(CourseSpec(types=tuple(spec["types"]), levels=tuple(spec["levels"]), seed=int(spec["seed"])))


def course_meta(spec: CourseSpec) -> dict:
    return {"types": list(spec.types), "levels": list(spec.levels), "seed": spec.seed}


@dataclass(frozen=True)
class Shape:
    name: str
    body: str
    kind: str  # "box", "sphere", "capsule" or "cylinder"
    size: np.ndarray  # box: full extents; sphere: (d, d, d); capsule / cylinder: (d, d, length incl. caps)
    rgba: np.ndarray


_KINDS = {
    mujoco.mjtGeom.mjGEOM_BOX: "box",
    mujoco.mjtGeom.mjGEOM_SPHERE: "sphere",
    mujoco.mjtGeom.mjGEOM_CAPSULE: "capsule",
    mujoco.mjtGeom.mjGEOM_CYLINDER: "cylinder",
}


class RobotShapes:
    """Every robot geom (not terrain) of ``model`` as a primitive, and their poses over time."""

    def __init__(self, model: mujoco.MjModel):
        self.model, self.data = model, mujoco.MjData(model)
        self.geom_ids, shapes = [], []
        for g in range(model.ngeom):
            kind = _KINDS.get(int(model.geom_type[g]))
            if kind is None or model.geom_group[g] == TERRAIN_GROUP or model.geom_bodyid[g] == 0:
                continue
            s = model.geom_size[g]
            size = {
                "box": 2 * s,
                "sphere": np.full(3, 2 * s[0]),
                "capsule": np.array([2 * s[0], 2 * s[0], 2 * (s[1] + s[0])]),
                "cylinder": np.array([2 * s[0], 2 * s[0], 2 * s[1]]),
            }[kind]
            body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, model.geom_bodyid[g]) or ""
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or body  # unnamed: its body's name
            taken = {sh.name for sh in shapes}
            k = 1
            while name in taken:
                name, k = f"{body}_{k}", k + 1
            shapes.append(Shape(name, body, kind, size.astype(np.float64), model.geom_rgba[g].copy()))
            self.geom_ids.append(g)
        self.shapes: list[Shape] = shapes
        self.geom_ids = np.array(self.geom_ids)

    @classmethod
    def for_episode(cls, episode_meta: dict) -> RobotShapes:
        return cls(compile_model(course_from_meta(episode_meta)))

    def poses(self, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T, G, 3) positions and (T, G, 4) wxyz orientations of the shapes for (T, nq) qpos."""
        qpos = np.asarray(qpos, dtype=np.float64)
        n, g = len(qpos), len(self.geom_ids)
        pos, mats = np.empty((n, g, 3)), np.empty((n, g, 9))
        m, d = self.model, self.data
        for t, q in enumerate(qpos):
            d.qpos[:] = q
            mujoco.mj_kinematics(m, d)
            pos[t] = d.geom_xpos[self.geom_ids]
            mats[t] = d.geom_xmat[self.geom_ids]
        quat = Rotation.from_matrix(mats.reshape(-1, 3, 3)).as_quat(scalar_first=True).reshape(n, g, 4)
        return pos, quat
