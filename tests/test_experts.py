"""The policy protocol, the registry, and the experts' labelling contract."""

from __future__ import annotations

import numpy as np
import pytest

from tawbc_data.experts import POLICY_NAMES, Policy, load_policy, make_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import B2Z1Env, EnvConfig


def test_registry_builds_every_policy_behind_the_protocol():
    env = B2Z1Env(terrain="flat", level=2)
    obs, info = env.reset(seed=0)
    for name in POLICY_NAMES:
        policy = make_policy(name, env.course, std_rad=0.1)
        assert isinstance(policy, Policy) and policy.name == name
        policy.reset(2)
        mean, std = policy.act(batch_obs([obs, obs]), [info, info])
        assert mean.shape == std.shape == (2, 12)
        np.testing.assert_allclose(std, 0.1 / env.config.action_scale)
        np.testing.assert_allclose(mean[0], mean[1])
    with pytest.raises(ValueError, match="policy 'ppo' is unknown; allowed: loco, wbc, blind-loco, blind-wbc"):
        make_policy("ppo", env.course)
    with pytest.raises(ValueError, match="needs the terrain course"):
        make_policy("loco")
    with pytest.raises(ValueError, match="reset for 2 envs"):
        policy.act(batch_obs([obs]), [info])
    # pi_l alone takes other trot settings by name; the others refuse them
    high = TrotParams(swing_clearance=0.3)
    assert load_policy("loco", env.course, loco_trot=high).params == high
    assert load_policy("loco", env.course).params == TrotParams()
    with pytest.raises(ValueError, match="trot settings for pi_l are for the policy 'loco', not 'wbc'"):
        load_policy("wbc", env.course, loco_trot=high)


def test_an_expert_labels_states_another_policy_drives():
    """Labels depend on the visited states, not on the expert's own outputs: a shadow
    started late, on states a noisy driver visits, soon labels as one that saw it all."""
    env = B2Z1Env(EnvConfig(terrain="flat", level=1, episode_length_s=6.0))
    obs, info = env.reset(seed=3)
    driver, early, late = (make_policy("loco", env.course) for _ in range(3))
    rng = np.random.default_rng(0)
    gaps = []
    for t in range(300):
        batch = batch_obs([obs])
        drive, _ = driver.act(batch, [info])
        label_early, _ = early.act(batch, [info])
        if t == 100:
            late.reset(1)  # fresh memory mid-episode
        if t >= 100:
            label_late, _ = late.act(batch, [info])
            gaps.append(np.abs(label_late - label_early).max())
        obs, _, terminated, _truncated, info = env.step(drive[0] + rng.normal(0, 0.1, 12))
        assert not terminated
    # a fresh memory labels differently at first; within 1.5 s the labels agree to 0.1 action
    # units (0.025 rad), what is left being the pose references' slack
    assert max(gaps[:5]) > 0.3 and max(gaps[75:]) < 0.1, (max(gaps[:5]), max(gaps[75:]))
