"""Every feature of a collected frame, named once.

LeRobot's names where it has one (``observation.state`` for o^p, ``action``,
``next.reward``, ``next.done``, and the five index columns every LeRobot v3.0 frame has);
the rest is grouped by a dotted prefix: ``observation.*`` what the student sees,
``label.*`` both experts' Gaussians, ``command.*`` the commands, ``state.*`` the simulator
and privileged state, ``next.*`` what the step returned. Joint names label the joint and
action columns. Nothing else in the toolkit spells these names: take them from here.

A frame t holds the observation and privileged state before step t, the action executed
in step t and what that step returned (reward, terms, done flags).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.observation import PROPRIO_DIM, PROPRIO_PARTS
from tawbc_data.sim.rewards import REWARD_NAMES
from tawbc_data.sim.sensing import GRID_SHAPE, RING_COUNTS

FPS = 50  # the control rate: one frame per control step

# LeRobot's index columns, present in every frame.
TIMESTAMP, FRAME_INDEX, EPISODE_INDEX, INDEX, TASK_INDEX = "timestamp", "frame_index", "episode_index", "index", "task_index"
INDEX_COLUMNS: tuple[str, ...] = (TIMESTAMP, FRAME_INDEX, EPISODE_INDEX, INDEX, TASK_INDEX)

OBS_STATE = "observation.state"
OBS_EXTERO = "observation.extero"
ACTION = "action"
ACTION_MEAN = "action.mean"
ACTION_NOISE = "action.noise"
LABEL_MEAN = {"wbc": "label.wbc.mean", "loco": "label.loco.mean"}
LABEL_STD = {"wbc": "label.wbc.std", "loco": "label.loco.std"}
GATE = "observation.gate"
BASE_COMMAND = "command.base"
EE_GOAL_WORLD = "command.ee_goal.world"
EE_GOAL_FRAME = "command.ee_goal.frame"
EE_POSE = "state.ee_pose"
FCP = "state.fcp"
BASE_POSE = "state.base_pose"
BASE_VEL = "state.base_vel"
FOOT_POS = "state.foot_pos"
CONTACT = "state.contact"
CONTACT_FORCE = "state.contact_force"
TERRAIN_TYPE = "state.terrain_type"
TERRAIN_LEVEL = "state.terrain_level"
PHYSICS = "state.physics"
QPOS = "state.qpos"
QVEL = "state.qvel"
REWARD = "next.reward"
REWARD_TERMS = "next.reward_terms"
DONE = "next.done"
TERMINATED = "next.terminated"
TRUNCATED = "next.truncated"


@dataclass(frozen=True)
class Feature:
    dtype: str  # numpy dtype name, as LeRobot's info.json spells it
    shape: tuple[int, ...]
    names: tuple[str, ...] | None
    doc: str

    def as_info(self) -> dict:
        return {"dtype": self.dtype, "shape": list(self.shape), "names": None if self.names is None else list(self.names)}


def _xyz(prefix: str) -> tuple[str, ...]:
    return tuple(f"{prefix}{a}" for a in "xyz")


def _proprio_names() -> tuple[str, ...]:
    per_part = {
        "base_rp": ("roll", "pitch"),
        "base_ang_vel": _xyz("ang_vel_"),
        "q": tuple(f"q.{j}" for j in R.OBS_JOINTS),
        "dq": tuple(f"dq.{j}" for j in R.OBS_JOINTS),
        "last_action": tuple(f"last_action.{j}" for j in R.LEG_JOINTS),
        "base_cmd": ("cmd_v_x", "cmd_yaw_rate"),
        "ee_cmd": (*_xyz("ee_cmd_"), "ee_cmd_roll", "ee_cmd_pitch", "ee_cmd_yaw"),
        "foot_contact": tuple(f"contact.{leg}" for leg in R.LEGS),
        "gait_clock": (*(f"clock_sin.{leg}" for leg in R.LEGS), "clock_cos"),
    }
    names = tuple(n for part, _ in PROPRIO_PARTS for n in per_part[part])
    assert len(names) == PROPRIO_DIM
    return names


def _extero_names(mode: str) -> tuple[str, ...]:
    if mode == "grid":
        return tuple(f"grid.{i}.{j}" for i in range(GRID_SHAPE[0]) for j in range(GRID_SHAPE[1]))
    return tuple(f"{leg}.ring{r}.{k}" for leg in R.LEGS for r, n in enumerate(RING_COUNTS) for k in range(n))


QPOS_NAMES = ("base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz", *R.ACTUATED_JOINTS)
QVEL_NAMES = (*_xyz("base_v"), *_xyz("base_w"), *R.ACTUATED_JOINTS)
POSE_NAMES = (*_xyz(""), "qw", "qx", "qy", "qz")


def features(extero_mode: str = "rings") -> dict[str, Feature]:
    """The features of a dataset whose envs used ``extero_mode`` (``rings`` or ``grid``)."""
    legs = R.LEG_JOINTS
    f32, i64, b = "float32", "int64", "bool"
    return {
        TIMESTAMP: Feature(f32, (1,), None, "s since the episode start"),
        FRAME_INDEX: Feature(i64, (1,), None, "frame in the episode"),
        EPISODE_INDEX: Feature(i64, (1,), None, "episode in the dataset"),
        INDEX: Feature(i64, (1,), None, "frame in the dataset"),
        TASK_INDEX: Feature(i64, (1,), None, "row of meta/tasks.parquet"),
        OBS_STATE: Feature(f32, (PROPRIO_DIM,), _proprio_names(), "o^p: proprioception without the latent (eq. 1)"),
        OBS_EXTERO: Feature(f32, (len(_extero_names(extero_mode)),), _extero_names(extero_mode), "o^e: elevation samples, m"),
        GATE: Feature(f32, (1,), None, "I(s): 1 on quasi-level ground or under a standing command"),
        ACTION: Feature(f32, (12,), legs, "executed leg action: driver's mean + noise, action units"),
        ACTION_MEAN: Feature(f32, (12,), legs, "the driving policy's mean"),
        ACTION_NOISE: Feature(f32, (12,), legs, "exploration noise added to the mean"),
        LABEL_MEAN["wbc"]: Feature(f32, (12,), legs, "pi_s mean at this state"),
        LABEL_STD["wbc"]: Feature(f32, (12,), legs, "pi_s std"),
        LABEL_MEAN["loco"]: Feature(f32, (12,), legs, "pi_l mean at this state"),
        LABEL_STD["loco"]: Feature(f32, (12,), legs, "pi_l std"),
        BASE_COMMAND: Feature(f32, (2,), ("v_x", "yaw_rate"), "base velocity command"),
        EE_GOAL_WORLD: Feature(f32, (7,), POSE_NAMES, "EE command now, world frame"),
        EE_GOAL_FRAME: Feature(f32, (7,), POSE_NAMES, "final EE goal in its sampling frame (G for fcp goals, B for arm_config)"),
        EE_POSE: Feature(f32, (7,), POSE_NAMES, "EE pose, world frame"),
        FCP: Feature(f32, (4,), ("n_x", "n_y", "n_z", "d"), "foot contact plane n_f . x = d_f"),
        BASE_POSE: Feature(f32, (7,), POSE_NAMES, "base pose, world frame"),
        BASE_VEL: Feature(f32, (6,), (*_xyz("v"), *_xyz("w")), "linear (world) and angular (base) velocity"),
        FOOT_POS: Feature(f32, (12,), tuple(f"{leg}.{a}" for leg in R.LEGS for a in "xyz"), "foot centres, world"),
        CONTACT: Feature(b, (4,), R.LEGS, "foot contact (force > 5 N)"),
        CONTACT_FORCE: Feature(f32, (12,), tuple(f"{leg}.f{a}" for leg in R.LEGS for a in "xyz"), "ground force on each foot, N"),
        TERRAIN_TYPE: Feature(i64, (1,), None, "index into sim.terrain.TERRAIN_TYPES"),
        TERRAIN_LEVEL: Feature(i64, (1,), None, "terrain level 0..9"),
        PHYSICS: Feature(f32, (3,), ("friction", "payload", "motor_strength"), "domain-randomised parameters"),
        QPOS: Feature(f32, (len(QPOS_NAMES),), QPOS_NAMES, "MuJoCo qpos: restores the frame (float32, as lerobot would cast it)"),
        QVEL: Feature(f32, (len(QVEL_NAMES),), QVEL_NAMES, "MuJoCo qvel"),
        REWARD: Feature(f32, (1,), None, "weighted sum of the Table I terms"),
        REWARD_TERMS: Feature(f32, (len(REWARD_NAMES),), REWARD_NAMES, "Table I terms, unweighted"),
        DONE: Feature(b, (1,), None, "the episode ended with this step"),
        TERMINATED: Feature(b, (1,), None, "fall or numerical instability"),
        TRUNCATED: Feature(b, (1,), None, "time limit or off the course"),
    }


def numpy_dtype(feature: Feature) -> np.dtype:
    return np.dtype(feature.dtype)
