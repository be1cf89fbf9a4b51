"""Expert policies in the student's action space, behind one protocol and a registry.

``make_policy(name, course)``: ``loco`` (pi_l), ``wbc`` (pi_s), ``blind-loco`` (BL+IK),
``blind-wbc`` (Blind WBC). The perceptive ones need the env's terrain course.
"""

from __future__ import annotations

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.protocol import DEFAULT_STD_RAD, Policy
from tawbc_data.experts.wbc import WbcExpert
from tawbc_data.sim.terrain import Course

POLICY_NAMES: tuple[str, ...] = ("loco", "wbc", "blind-loco", "blind-wbc")


def make_policy(name: str, course: Course | None = None, std_rad: float = DEFAULT_STD_RAD) -> Policy:
    """A registered policy by name; perceptive experts read ``course`` as their elevation map."""
    if name not in POLICY_NAMES:
        raise ValueError(f"policy {name!r} is unknown; allowed: {', '.join(POLICY_NAMES)}")
    blind = name.startswith("blind-")
    if not blind and course is None:
        raise ValueError(f"policy {name!r} needs the terrain course (the expert's elevation map)")
    cls = WbcExpert if name.endswith("wbc") else LocoExpert
    return cls(None if blind else course, std_rad=std_rad)


__all__ = ["DEFAULT_STD_RAD", "POLICY_NAMES", "Policy", "make_policy"]
