"""Expert policies in the student's action space, behind one protocol and a registry.

``make_policy(name, course)``: ``loco`` (pi_l), ``wbc`` (pi_s), ``blind-loco`` (BL+IK),
``blind-wbc`` (Blind WBC). The perceptive ones need the env's terrain course.
``load_policy(spec, course)`` also takes a tawbc-distill run directory (the student).
"""

from __future__ import annotations

from tawbc_data.experts.loco import LocoExpert
from tawbc_data.experts.protocol import DEFAULT_STD_RAD, Policy
from tawbc_data.experts.trot import TrotParams
from tawbc_data.experts.wbc import WbcExpert
from tawbc_data.sim.terrain import Course

POLICY_NAMES: tuple[str, ...] = ("loco", "wbc", "blind-loco", "blind-wbc")
# The latent a student's actor gets when it acts (distill.policy.StudentPolicy). "deployed": z_hat,
# the adaptation encoder's estimate from the history, as the student is deployed. "privileged":
# ROA's z^p of the env's true privileged state (friction, payload, motor strength, and the base
# velocity where the student was trained with it): not deployable, a diagnostic of what the
# estimate costs.
STUDENT_LATENTS: tuple[str, ...] = ("deployed", "privileged")


def make_policy(
    name: str, course: Course | None = None, std_rad: float = DEFAULT_STD_RAD, trot: TrotParams | None = None
) -> Policy:
    """A registered policy by name; perceptive experts read ``course`` as their elevation map;
    ``trot`` replaces the expert's own trot settings (None: its default, ``TrotParams()``)."""
    if name not in POLICY_NAMES:
        raise ValueError(f"policy {name!r} is unknown; allowed: {', '.join(POLICY_NAMES)}")
    blind = name.startswith("blind-")
    if not blind and course is None:
        raise ValueError(f"policy {name!r} needs the terrain course (the expert's elevation map)")
    cls = WbcExpert if name.endswith("wbc") else LocoExpert
    settings = {} if trot is None else {"params": trot}  # the expert's own default unless given
    return cls(None if blind else course, std_rad=std_rad, **settings)


def is_policy_spec(spec: str) -> bool:
    """A registered name, or a folder that is a tawbc-distill run directory."""
    if spec in POLICY_NAMES:
        return True
    from distill.policy import is_run_dir

    return is_run_dir(spec)


def policy_exteroception(spec: str) -> str:
    """The exteroception mode (``EnvConfig.exteroception``) a policy must be given: the experts
    read the terrain from the privileged state and take any; a student reads what it was
    trained on (the base grid for ablation b)."""
    if spec in POLICY_NAMES:
        return "rings"
    from distill.policy import load_config

    return load_config(spec).exteroception


def load_policy(
    spec: str, course: Course | None = None, student_latent: str = "deployed", loco_trot: TrotParams | None = None
) -> Policy:
    """A registered policy by name, or the student of a run directory; ``student_latent``
    (``STUDENT_LATENTS``) is the latent its actor gets; ``loco_trot`` replaces pi_l's own trot
    settings (``loco`` only)."""
    if loco_trot is not None and spec != "loco":
        raise ValueError(f"trot settings for pi_l are for the policy 'loco', not {spec!r}")
    if spec in POLICY_NAMES:
        if student_latent != "deployed":
            raise ValueError(f"student latent {student_latent!r} is for a tawbc-distill run directory, not the expert {spec!r}")
        return make_policy(spec, course, trot=loco_trot)
    from distill.policy import StudentPolicy, is_run_dir

    if not is_run_dir(spec):
        raise ValueError(f"policy {spec!r} is neither one of {', '.join(POLICY_NAMES)} nor a tawbc-distill run directory")
    return StudentPolicy.from_run_dir(spec, latent=student_latent)


__all__ = [
    "DEFAULT_STD_RAD",
    "POLICY_NAMES",
    "STUDENT_LATENTS",
    "Policy",
    "is_policy_spec",
    "load_policy",
    "make_policy",
    "policy_exteroception",
]
