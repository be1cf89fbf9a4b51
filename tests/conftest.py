"""Shared fixtures: compiled models are cached per test session."""

from __future__ import annotations

import functools

import mujoco
import pytest

from tawbc_data.sim.mjcf import compile_model
from tawbc_data.sim.terrain import Course, CourseSpec


@functools.cache
def course_and_model(kind: str | None = None, level: int = 0, seed: int = 0) -> tuple[Course, mujoco.MjModel]:
    """The full course (kind None) or one tile, with its compiled model."""
    spec = CourseSpec(seed=seed) if kind is None else CourseSpec.tile(kind, level, seed=seed)
    course = Course(spec)
    return course, compile_model(course)


@pytest.fixture(scope="session")
def full_course():
    return course_and_model()


SMALL_RUN = {"terrain": "mix", "levels": (0, 4), "seed": 3, "episode_length_s": 2.0}


@pytest.fixture(scope="session")
def small_dataset(tmp_path_factory):
    """Three short wbc-driven episodes on the course mix (FCP goals), collected once per session."""
    from tawbc_data.collect import CollectConfig, collect

    root = tmp_path_factory.mktemp("rollouts") / "wbc"
    collect(CollectConfig(driver="wbc", **SMALL_RUN), root, episodes=3, progress=False)
    return root
