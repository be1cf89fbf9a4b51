"""MJCF of the B2 + Z1 on a terrain course, generated from the figures in ``robot.py``.

Collision geometry is primitives only (boxes, capsules, cylinders, spheres) and is
filtered by contype / conaffinity bits so that contacts stay few:

- terrain collides with every robot geom;
- legs, trunk and the proximal arm links never collide with each other;
- the distal arm links (forearm onwards) collide with the trunk (and the lidar on it).

Position servos drive all 18 joints and the gripper; MuJoCo evaluates the PD law
every physics step (500 Hz), and the env holds the targets for a 50 Hz control step.

Contacts use elliptic friction cones with a high ratio of frictional to normal impedance
(``FRICTION_CONE``, ``IMPRATIO``), as MuJoCo Menagerie's quadrupeds do. MuJoCo's default
(pyramidal cones, impratio 1) makes friction soft: a loaded foot creeps well below its
friction limit (a 0.1 m g push on the standing robot at friction 0.4 slid the feet 5-10 mm
in a second, against about 1 mm here), and the experts' slips and falls on slopes and stairs
came largely from that creep (docs/RESULTS.md, fourteenth session). The friction limit itself
is unchanged: a foot pushed past it still slides.
"""

from __future__ import annotations

import hashlib

import mujoco
import numpy as np

from tawbc_data.sim import robot as R
from tawbc_data.sim.terrain import TERRAIN_FRICTION, TERRAIN_GROUP, Course

PHYSICS_DT = 0.002  # s: PD and physics at 500 Hz
CONTROL_DT = 0.02  # s: policy and IK at 50 Hz
SUBSTEPS = round(CONTROL_DT / PHYSICS_DT)

# contype / conaffinity bits
_TERRAIN, _BODY, _DISTAL = 1, 2, 4
FOOT_FRICTION = 0.8  # nominal; domain randomisation overrides it per episode
FRICTION_CONE = "elliptic"
IMPRATIO = 100  # frictional / normal constraint impedance: friction as stiff as the contact itself


def _f(values) -> str:
    return " ".join(f"{float(v):.6g}" for v in np.ravel(values))


def _leg_xml(leg: str) -> str:
    sx, sy = R.LEG_SIGNS[leg]
    hip = (sx * R.HIP_OFFSET[0], sy * R.HIP_OFFSET[1], R.HIP_OFFSET[2])
    thigh_com = (R.THIGH_COM[0], sy * R.THIGH_COM[1], R.THIGH_COM[2])
    j = {part: f"{leg}_{part}_joint" for part in R.LEG_PARTS}
    rng = {part: _f(R.JOINT_RANGE[part]) for part in R.LEG_PARTS}
    return f"""
      <body name="{leg}_hip" pos="{_f(hip)}">
        <inertial pos="0 0 0" mass="{R.HIP_MASS}" diaginertia="{_f(R.HIP_INERTIA)}"/>
        <joint name="{j["hip"]}" axis="1 0 0" range="{rng["hip"]}" class="leg"/>
        <geom type="cylinder" size="0.045 0.03" zaxis="0 1 0" pos="0 {sy * 0.06:.6g} 0" class="visual"/>
        <body name="{leg}_thigh" pos="0 {sy * R.THIGH_OFFSET_Y:.6g} 0">
          <inertial pos="{_f(thigh_com)}" mass="{R.THIGH_MASS}" diaginertia="{_f(R.THIGH_INERTIA)}"/>
          <joint name="{j["thigh"]}" axis="0 1 0" range="{rng["thigh"]}" class="leg"/>
          <geom name="{leg}_thigh" type="capsule" fromto="0 0 -0.04 0 0 -0.30" size="0.035" class="body"/>
          <body name="{leg}_calf" pos="0 0 {-R.THIGH_LENGTH}">
            <inertial pos="{_f(R.CALF_COM)}" mass="{R.CALF_MASS}" diaginertia="{_f(R.CALF_INERTIA)}"/>
            <joint name="{j["calf"]}" axis="0 1 0" range="{rng["calf"]}" class="leg"/>
            <geom name="{leg}_calf" type="capsule" fromto="0 0 -0.04 0 0 -0.30" size="0.02" class="body"/>
            <geom name="{leg}_foot" type="sphere" size="{R.FOOT_RADIUS}" pos="0 0 {-R.CALF_LENGTH}" class="foot"/>
            <site name="{leg}_foot" pos="0 0 {-R.CALF_LENGTH}" size="0.01"/>
          </body>
        </body>
      </body>"""


# collision shape of each Z1 link in its own frame: (type, geometry attributes, class)
_ARM_GEOMS = {
    "arm_link00": ('type="cylinder" size="0.0325 0.03" pos="0 0 0.0285"', "body"),
    "arm_link01": ('type="cylinder" size="0.0325 0.0225" pos="0 0 0.0225"', "body"),
    "arm_link02": ('type="capsule" fromto="0 0 0 -0.35 0 0" size="0.0325"', "body"),
    "arm_link03": ('type="capsule" fromto="0.04 0 0.01 0.218 0 0.057" size="0.025"', "distal"),
    "arm_link04": ('type="capsule" fromto="0 0 0 0.07 0 0" size="0.03"', "distal"),
    "arm_link05": ('type="capsule" fromto="0 0 0 0.0492 0 0" size="0.028"', "distal"),
    "arm_link06": ('type="cylinder" size="0.03 0.025" pos="0.025 0 0" zaxis="1 0 0"', "distal"),
    "gripper_stator": ('type="box" size="0.045 0.035 0.02" pos="0.045 0 0.01"', "distal"),
    "gripper_mover": ('type="box" size="0.04 0.03 0.008" pos="0.04 0 -0.02"', "distal"),
}


def _arm_xml() -> str:
    mount = R.ARM_MOUNT
    half = (mount[2] - R.TRUNK_HALF[2]) / 2  # the plate fills the gap down to the trunk top
    plate = (
        f'<geom name="mount_plate" type="cylinder" size="0.06 {half:.6g}" pos="0 0 {-half:.6g}" '
        f'mass="{R.MOUNT_PLATE_MASS}" class="visual"/>'
    )
    xml, closes = [], 0
    for i, link in enumerate(R.ARM_LINKS):
        pos = mount if i == 0 else link.offset
        geom, cls = _ARM_GEOMS[link.name]
        xml.append(f'<body name="{link.name}" pos="{_f(pos)}">')
        if link.joint is not None:
            cls_j = "gripper" if link.joint == R.GRIPPER_JOINT else "arm"
            xml.append(
                f'<joint name="{link.joint}" axis="{_f(link.axis)}" range="{_f(R.JOINT_RANGE[link.joint])}" class="{cls_j}"/>'
            )
        xml.append(f'<geom name="{link.name}" {geom} mass="{link.mass}" class="{cls}"/>')
        if i == 0:
            xml.append(plate)
        if link.name == "arm_link06":
            xml.append(f'<site name="ee" pos="{R.EE_OFFSET_FROM_JOINT6} 0 0" size="0.01"/>')
        closes += 1
    xml.append("</body>" * closes)
    return "\n".join(xml)


def _actuators_xml() -> str:
    lines = []
    for joint in R.ACTUATED_JOINTS:
        kind = R.joint_kind(joint)
        lines.append(
            f'<position name="{joint}" joint="{joint}" kp="{R.KP[kind]}" kv="{R.KD[kind]}" '
            f'forcerange="{-R.TORQUE_LIMIT[kind]} {R.TORQUE_LIMIT[kind]}" inheritrange="1"/>'
        )
    return "\n".join(lines)


def _sensors_xml() -> str:
    lines = [
        '<framequat name="base_quat" objtype="site" objname="imu"/>',
        '<gyro name="base_gyro" site="imu"/>',
        '<velocimeter name="base_linvel" site="imu"/>',
    ]
    # any contact between the trunk (with head, tail, lidar) and the terrain: a fall
    lines.append('<contact name="trunk_contact" body1="trunk" body2="world" data="found" reduce="mindist" num="1"/>')
    for leg in R.LEGS:
        # net contact force of the foot (world frame) and its force-weighted position
        lines.append(f'<contact name="{leg}_foot" geom1="{leg}_foot" data="found force pos" reduce="netforce" num="1"/>')
    return "\n".join(lines)


def build_mjcf(course: Course) -> str:
    """The MJCF text of the robot standing at the world origin on ``course``."""
    assets, terrain = course.mjcf()
    trunk_box = _f(R.TRUNK_HALF)
    return f"""<mujoco model="b2z1">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{PHYSICS_DT}" integrator="implicitfast" cone="{FRICTION_CONE}" impratio="{IMPRATIO}">
    <!-- MuJoCo's autoreset stays on: a NaN state reaching collision detection with elliptic cones
         crashed MuJoCo 4.0.1; the env counts the resets (sim.env), ends the episode and restores
         its last good state -->
  </option>
  <default>
    <default class="terrain">
      <geom group="{TERRAIN_GROUP}" contype="{_TERRAIN}" conaffinity="{_BODY | _DISTAL}"
            friction="{TERRAIN_FRICTION} 0.005 0.0001"/>
    </default>
    <default class="body"><geom group="1" contype="{_BODY}" conaffinity="{_TERRAIN}"/></default>
    <default class="trunk"><geom group="1" contype="{_BODY}" conaffinity="{_TERRAIN | _DISTAL}"/></default>
    <default class="distal"><geom group="1" contype="{_DISTAL}" conaffinity="{_TERRAIN}"/></default>
    <default class="foot">
      <geom group="1" contype="{_BODY}" conaffinity="{_TERRAIN}" priority="1" friction="{FOOT_FRICTION} 0.02 0.01"/>
    </default>
    <default class="visual"><geom group="2" contype="0" conaffinity="0"/></default>
    <default class="leg"><joint damping="{R.LEG_JOINT_DAMPING}" armature="{R.LEG_JOINT_ARMATURE}"/></default>
    <default class="arm"><joint damping="{R.ARM_JOINT_DAMPING}" armature="{R.ARM_JOINT_ARMATURE}"/></default>
    <default class="gripper"><joint damping="{R.ARM_JOINT_DAMPING}" armature="{R.ARM_JOINT_ARMATURE}"/></default>
  </default>
  <asset>
{assets}
  </asset>
  <worldbody>
{terrain}
    <body name="trunk" pos="0 0 {R.SPAWN_HEIGHT}">
      <freejoint name="root"/>
      <inertial pos="{_f(R.TRUNK_COM)}" mass="{R.TRUNK_MASS}" fullinertia="{_f(R.TRUNK_INERTIA)}"/>
      <geom name="trunk" type="box" size="{trunk_box}" class="trunk"/>
      <geom name="head" type="box" size="{_f(R.HEAD_HALF)}" pos="{_f(R.HEAD_POS)}" class="trunk"/>
      <geom name="tail" type="box" size="{_f(R.TAIL_HALF)}" pos="{_f(R.TAIL_POS)}" class="trunk"/>
      <geom name="lidar" type="cylinder" size="{R.LIDAR_RADIUS} {R.LIDAR_HALF_LENGTH}" pos="{_f(R.LIDAR_POS)}" class="trunk"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <site name="arm_mount" pos="{_f(R.ARM_MOUNT)}" size="0.01"/>
      {"".join(_leg_xml(leg) for leg in R.LEGS)}
      {_arm_xml()}
    </body>
  </worldbody>
  <actuator>
{_actuators_xml()}
  </actuator>
  <sensor>
{_sensors_xml()}
  </sensor>
</mujoco>
"""


def compile_model(course: Course) -> mujoco.MjModel:
    """Compile the MJCF and fill in the heightfield samples of the flat tiles."""
    model = mujoco.MjModel.from_xml_string(build_mjcf(course))
    for name, data in course.hfield_data().items():
        hid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_HFIELD, name)
        adr, n = model.hfield_adr[hid], model.hfield_nrow[hid] * model.hfield_ncol[hid]
        model.hfield_data[adr : adr + n] = data.ravel()
    return model


def mjcf_hash(course: Course) -> str:
    """SHA-256 of the MJCF text and heightfield samples: identifies the simulated world."""
    h = hashlib.sha256(build_mjcf(course).encode())
    for name, data in sorted(course.hfield_data().items()):
        h.update(name.encode())
        h.update(data.tobytes())
    return h.hexdigest()
