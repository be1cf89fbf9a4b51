"""Unitree B2 quadruped with a Z1 arm: every figure of our primitive-geometry model.

The numbers come from the published description files summarised in
``shared/reference/robot.md``; nothing of Unitree's files goes into the project.
Frames: base = trunk centre, x forward, y left, z up. Legs FL, FR, RL, RR.
This module is the one place for robot constants; the MJCF builder, the env, the
experts and the tests all read them from here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LEGS: tuple[str, ...] = ("FL", "FR", "RL", "RR")
LEG_PARTS: tuple[str, ...] = ("hip", "thigh", "calf")
# sign of x and y of each leg's hip in the base frame
LEG_SIGNS: dict[str, tuple[float, float]] = {
    "FL": (1.0, 1.0),
    "FR": (1.0, -1.0),
    "RL": (-1.0, 1.0),
    "RR": (-1.0, -1.0),
}

LEG_JOINTS: tuple[str, ...] = tuple(f"{leg}_{part}_joint" for leg in LEGS for part in LEG_PARTS)
ARM_JOINTS: tuple[str, ...] = tuple(f"arm_joint{i}" for i in range(1, 7))
GRIPPER_JOINT = "gripper_joint"
# the 18 joints of o^p (q, dq): legs then arm
OBS_JOINTS: tuple[str, ...] = LEG_JOINTS + ARM_JOINTS
ACTUATED_JOINTS: tuple[str, ...] = (*OBS_JOINTS, GRIPPER_JOINT)

# ---------------------------------------------------------------- B2 geometry
TRUNK_HALF = (0.25, 0.14, 0.075)  # collision box 0.50 x 0.28 x 0.15, top face z = +0.075
HEAD_HALF, HEAD_POS = (0.02, 0.06, 0.07), (0.41, 0.0, 0.005)
TAIL_HALF, TAIL_POS = (0.0125, 0.06, 0.07), (-0.405, 0.0, 0.005)
LIDAR_RADIUS, LIDAR_HALF_LENGTH, LIDAR_POS = 0.076, 0.08, (0.342, 0.0, 0.1585)
HIP_OFFSET = (0.3285, 0.072, 0.0)  # signed by LEG_SIGNS
THIGH_OFFSET_Y = 0.11973  # hip -> thigh, + for left legs
THIGH_LENGTH = 0.35
CALF_LENGTH = 0.35
FOOT_RADIUS = 0.032

JOINT_RANGE: dict[str, tuple[float, float]] = {
    "hip": (-0.87, 0.87),
    "thigh": (-0.94, 4.69),
    "calf": (-2.82, -0.43),
    "arm_joint1": (-2.618, 2.618),
    "arm_joint2": (0.0, 2.967),
    "arm_joint3": (-2.880, 0.0),
    "arm_joint4": (-1.518, 1.518),
    "arm_joint5": (-1.344, 1.344),
    "arm_joint6": (-2.793, 2.793),
    GRIPPER_JOINT: (-1.571, 0.0),
}
# robot.md: calf 320 N m (the MuJoCo models clip it at 300; we keep the URDF figure)
TORQUE_LIMIT: dict[str, float] = {
    "hip": 200.0,
    "thigh": 200.0,
    "calf": 320.0,
    "arm_joint1": 30.0,
    "arm_joint2": 60.0,
    "arm_joint3": 30.0,
    "arm_joint4": 30.0,
    "arm_joint5": 30.0,
    "arm_joint6": 30.0,
    GRIPPER_JOINT: 30.0,
}
VELOCITY_LIMIT: dict[str, float] = {"hip": 23.0, "thigh": 23.0, "calf": 14.0}
ARM_VELOCITY_LIMIT = 3.14
LEG_JOINT_DAMPING, LEG_JOINT_ARMATURE = 1.0, 0.1
# Z1 joints: reflected rotor inertia as on the legs; with much less, the stiff wrist
# servo chattered against its 30 N m limit instead of tracking
ARM_JOINT_DAMPING, ARM_JOINT_ARMATURE = 1.0, 0.1

# position-servo gains (PD runs at the physics rate, 500 Hz). Legs: stiffer than the
# 160-200 of public RL setups (Unitree's stand example uses 1000) so that default targets hold the stance within 2 cm of
# its kinematic height under the 80 kg load; arm: the Menagerie Z1 servo gains.
KP: dict[str, float] = {
    "hip": 800.0,
    "thigh": 800.0,
    "calf": 1000.0,
    "arm_joint1": 1000.0,
    "arm_joint2": 1500.0,
    "arm_joint3": 1000.0,
    "arm_joint4": 1000.0,
    "arm_joint5": 1000.0,
    "arm_joint6": 1000.0,
    GRIPPER_JOINT: 1000.0,
}
KD: dict[str, float] = {
    "hip": 20.0,
    "thigh": 20.0,
    "calf": 25.0,
    "arm_joint1": 100.0,
    "arm_joint2": 150.0,
    "arm_joint3": 100.0,
    "arm_joint4": 100.0,
    "arm_joint5": 100.0,
    "arm_joint6": 100.0,
    GRIPPER_JOINT: 100.0,
}

# ------------------------------------------------------------------ B2 masses
TRUNK_MASS = 41.44
TRUNK_COM = (0.0235, 0.0045, 0.0114)
TRUNK_INERTIA = (0.358, 1.704, 1.763, 0.0, -0.133, 0.0)  # ixx iyy izz ixy ixz iyz
HIP_MASS, HIP_INERTIA = 2.946, (0.0035, 0.0050, 0.0040)
THIGH_MASS, THIGH_COM, THIGH_INERTIA = 4.809, (-0.0059, 0.0335, -0.0545), (0.0635, 0.0624, 0.0086)
CALF_MASS, CALF_COM, CALF_INERTIA = 0.530, (0.0079, 0.0, -0.181), (0.0168, 0.0169, 0.0004)


# ---------------------------------------------------------------------- Z1 arm
@dataclass(frozen=True)
class ArmLink:
    """One Z1 link: its body offset from the parent, joint axis and mass."""

    name: str
    offset: tuple[float, float, float]
    joint: str | None
    axis: tuple[float, float, float] | None
    mass: float


ARM_LINKS: tuple[ArmLink, ...] = (
    ArmLink("arm_link00", (0.0, 0.0, 0.0), None, None, 0.4725),
    ArmLink("arm_link01", (0.0, 0.0, 0.0585), "arm_joint1", (0.0, 0.0, 1.0), 0.6733),
    ArmLink("arm_link02", (0.0, 0.0, 0.045), "arm_joint2", (0.0, 1.0, 0.0), 1.1913),
    ArmLink("arm_link03", (-0.35, 0.0, 0.0), "arm_joint3", (0.0, 1.0, 0.0), 0.8394),
    ArmLink("arm_link04", (0.218, 0.0, 0.057), "arm_joint4", (0.0, 1.0, 0.0), 0.5640),
    ArmLink("arm_link05", (0.07, 0.0, 0.0), "arm_joint5", (0.0, 0.0, 1.0), 0.3894),
    ArmLink("arm_link06", (0.0492, 0.0, 0.0), "arm_joint6", (1.0, 0.0, 0.0), 0.2888),
    ArmLink("gripper_stator", (0.051, 0.0, 0.0), None, None, 0.5260),
    ArmLink("gripper_mover", (0.049, 0.0, 0.0), GRIPPER_JOINT, (0.0, 1.0, 0.0), 0.2762),
)
EE_OFFSET_FROM_JOINT6 = 0.186  # end-effector point along link06 x
# Z1 base on the trunk top: inside the published (0.08-0.15, 0, 0.08-0.10) range,
# 0.19 m behind the lidar's front face so that the folded arm stays clear of it
ARM_MOUNT = (0.10, 0.0, 0.085)
MOUNT_PLATE_MASS = 0.66  # one public B2+Z1 setup adds this plate
SHOULDER_HEIGHT = ARM_LINKS[1].offset[2] + ARM_LINKS[2].offset[2]  # arm base -> joint2

# arm configurations sampled for pi_l's EE goals (the paper: FK of random arm
# configurations): the joint ranges less the backward-facing and folded extremes,
# joint1 within the +-1.2 rad yaw range of the goal sphere
ARM_SAMPLE_RANGE: dict[str, tuple[float, float]] = {
    "arm_joint1": (-1.2, 1.2),
    "arm_joint2": (0.2, 2.6),
    "arm_joint3": (-2.6, -0.2),
    "arm_joint4": (-1.3, 1.3),
    "arm_joint5": (-1.2, 1.2),
    "arm_joint6": (-1.5, 1.5),
}

ARM_HOME = (0.0, 0.785, -0.261, -0.523, 0.0, 0.0)  # EE (0.275, 0, 0.291) from the arm base
ARM_FORWARD = (0.0, 1.5, -1.0, -0.54, 0.0, 0.0)  # EE (0.50, 0, 0.41)

# ---------------------------------------------------------------- stance
DEFAULT_LEG_ANGLES = {"hip": 0.0, "thigh": 0.8, "calf": -1.5}
DEFAULT_LEG_Q = np.array([DEFAULT_LEG_ANGLES[p] for _ in LEGS for p in LEG_PARTS])
DEFAULT_ARM_Q = np.array(ARM_HOME)
# the whole robot's centre of mass in the base frame at the default leg and arm pose, no
# payload (m): the MJCF's, to 1 mm (tests/test_robot.py); the feet's nominal places are
# centred under it (sim.gait.NOMINAL_FEET)
DEFAULT_COM = (0.0052, 0.0023, 0.0094)
SPAWN_HEIGHT = 0.58


def joint_kind(joint: str) -> str:
    """'hip' / 'thigh' / 'calf' for leg joints, else the joint name itself."""
    for part in LEG_PARTS:
        if joint.endswith(f"_{part}_joint"):
            return part
    return joint


def default_standing_height() -> float:
    """Base height above flat ground at the default stance (hip 0), by forward kinematics."""
    thigh, calf = DEFAULT_LEG_ANGLES["thigh"], DEFAULT_LEG_ANGLES["calf"]
    return float(THIGH_LENGTH * np.cos(thigh) + CALF_LENGTH * np.cos(thigh + calf) + FOOT_RADIUS)


def total_mass() -> float:
    """Mass of the whole model from the figures above (the MJCF must agree)."""
    leg = HIP_MASS + THIGH_MASS + CALF_MASS
    return TRUNK_MASS + 4 * leg + sum(link.mass for link in ARM_LINKS) + MOUNT_PLATE_MASS
