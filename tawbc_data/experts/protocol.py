"""The one protocol every policy follows: experts, baselines, later the student.

A policy maps a batch of observations (the env's Dict observation, each entry with a
leading batch axis) and the privileged state of each env (its ``info`` dict) to a
diagonal Gaussian over the 12 leg joint targets in action units (offsets from the
default stance divided by the env's action scale): ``mean`` and ``std``, both (B, 12).

``reset(batch)`` starts fresh episodes for ``batch`` envs; a policy with memory keeps one
slot per env and updates it from what ``act`` observes, never from its own outputs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Protocol, runtime_checkable

import numpy as np

ACTION_DIM = 12
DEFAULT_STD_RAD = 0.05  # rad of joint target; experts report it in action units


@runtime_checkable
class Policy(Protocol):
    name: str

    def reset(self, batch: int = 1) -> None: ...

    def act(self, obs: Mapping[str, np.ndarray], priv: Sequence[Mapping]) -> tuple[np.ndarray, np.ndarray]: ...


def batch_obs(observations: Sequence[Mapping[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """Stack single-env observations into a batch."""
    return {k: np.stack([o[k] for o in observations]) for k in observations[0]}


def check_batch(obs: Mapping[str, np.ndarray], priv: Sequence[Mapping], batch: int) -> None:
    n = len(obs["proprio"])
    if n != batch or len(priv) != batch:
        raise ValueError(f"policy was reset for {batch} envs, got {n} observations and {len(priv)} privileged states")
