"""The env's gait clock: when the feet step by it, and what o^p shows of it."""

from __future__ import annotations

import numpy as np
import pytest

from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.commands import BaseCommand
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.gait import (
    GAIT_PERIOD,
    RESTEP_DISTANCE,
    GaitClock,
    all_feet_in_stance,
    clock_signal,
    phase_from_signal,
)
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.observation import PROPRIO_SLICES

STEPS_PER_CYCLE = round(GAIT_PERIOD / CONTROL_DT)


def _run(clock: GaitClock, standing: bool, offset: float, steps: int) -> list[bool]:
    on = []
    for _ in range(steps):
        clock.advance(CONTROL_DT)
        clock.update(standing, offset)
        on.append(clock.on)
    return on


def test_a_stop_mid_swing_keeps_the_gait_on_until_all_four_feet_are_down_by_the_clock():
    clock = GaitClock(phase=0.1)
    _run(clock, standing=False, offset=0.0, steps=3)  # walking: on
    assert clock.on and not all_feet_in_stance(clock.phase)  # phase 0.2: FR and RL swing
    on = _run(clock, standing=True, offset=0.0, steps=STEPS_PER_CYCLE)
    first_off = on.index(False)
    assert all(on[:first_off]) and not any(on[first_off:])
    assert 0.5 <= (0.2 + (first_off + 1) / STEPS_PER_CYCLE) % 1.0 < 0.58  # the four-foot support after the swing
    np.testing.assert_array_equal(clock.signal(), 0.0)
    assert phase_from_signal(clock.signal()) is None


def test_a_stop_in_the_four_foot_support_turns_the_gait_off_at_once():
    clock = GaitClock(phase=0.5, on=True)
    assert _run(clock, standing=True, offset=0.0, steps=1) == [False]


def test_a_foot_far_from_its_place_makes_the_legs_step_in_place_for_one_whole_cycle():
    clock = GaitClock(phase=0.0)
    assert _run(clock, standing=True, offset=0.0, steps=5) == [False] * 5
    assert _run(clock, standing=True, offset=RESTEP_DISTANCE + 0.01, steps=1) == [True]
    on = _run(clock, standing=True, offset=0.0, steps=2 * STEPS_PER_CYCLE)  # the feet are back at once
    first_off = on.index(False)  # after the cycle, at the next four-foot support
    assert first_off >= STEPS_PER_CYCLE - 1 and not any(on[first_off:])
    assert first_off <= STEPS_PER_CYCLE + round(0.42 * STEPS_PER_CYCLE)


def test_a_walking_command_turns_the_gait_on_at_any_phase():
    for phase in np.linspace(0.0, 1.0, 7, endpoint=False):
        clock = GaitClock(phase=phase)
        assert _run(clock, standing=False, offset=0.0, steps=1) == [True]
        assert phase_from_signal(clock.signal()) == pytest.approx(clock.phase)
        np.testing.assert_allclose(clock.signal(), clock_signal(clock.phase))


def test_the_expert_stands_when_the_clock_in_o_p_goes_dark_and_steps_when_it_comes_back():
    """pi_l walks, is told to stand, and is told to walk again: o^p's g_t goes to zero within
    one swing of the stop; from then on all four feet stay down and the base is still; g_t
    comes back the step after the walking command."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=0, base_command_interval_s=3600.0, domain_randomization=False))
    obs, info = env.reset(seed=3)
    policy = load_policy("loco", env.course)
    policy.reset(1)

    def step():
        nonlocal obs, info
        mean, _ = policy.act(batch_obs([obs]), [info])
        obs, _, terminated, _, info = env.step(mean[0])
        assert not terminated
        return obs["proprio"][PROPRIO_SLICES["gait_clock"]]

    env.set_base_command(BaseCommand(0.5, 0.2))
    for _ in range(100):
        assert np.any(step())
    env.set_base_command(BaseCommand())
    dark_after = next(t for t in range(STEPS_PER_CYCLE) if not np.any(step()))
    assert dark_after <= round(0.42 * STEPS_PER_CYCLE) + 1
    feet_down, speed = [], []
    for t in range(100):
        g = step()
        if t >= 25:  # settled
            assert not np.any(g)
            feet_down.append(info["contact"].all())
            speed.append(np.hypot(*info["base_lin_vel"][:2]))
    assert np.mean(feet_down) > 0.95 and np.mean(speed) < 0.03, (np.mean(feet_down), np.mean(speed))
    env.set_base_command(BaseCommand(0.5, 0.0))
    assert np.any(step())
