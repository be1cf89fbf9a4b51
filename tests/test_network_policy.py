"""A trained network plugs into the same protocol as the experts: shown on a small MLP."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tawbc_data.experts import Policy
from tawbc_data.experts.network import NetworkPolicy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env


class Actor(torch.nn.Module):
    """A PPO-style actor: MLP mean and a state-independent log std."""

    def __init__(self):
        super().__init__()
        torch.manual_seed(0)
        self.net = torch.nn.Sequential(torch.nn.Linear(270, 32), torch.nn.ELU(), torch.nn.Linear(32, 12))
        self.log_std = torch.nn.Parameter(torch.full((12,), np.log(0.3)))

    def forward(self, x):
        return 0.1 * torch.tanh(self.net(x))


def test_a_small_network_drives_the_env_through_the_protocol():
    env = B2Z1Env(terrain="flat", level=0)
    obs, info = env.reset(seed=0)
    actor = Actor()
    policy = NetworkPolicy(actor, name="ppo-actor")
    assert isinstance(policy, Policy)
    policy.reset(2)
    mean, std = policy.act(batch_obs([obs, obs]), [info, info])
    x = torch.from_numpy(np.concatenate([obs["proprio"], obs["extero"].ravel()]).astype(np.float32))
    np.testing.assert_allclose(mean[0], actor(x[None])[0].detach().numpy(), atol=1e-7)
    np.testing.assert_allclose(std, 0.3, rtol=1e-6)
    policy.reset(1)
    for _ in range(20):
        mean, _ = policy.act(batch_obs([obs]), [info])
        obs, _, terminated, _, info = env.step(mean[0])
        assert not terminated


def test_a_network_with_the_wrong_output_is_one_clear_error():
    env = B2Z1Env(terrain="flat", level=0)
    obs, info = env.reset(seed=0)
    policy = NetworkPolicy(torch.nn.Linear(270, 7), std=0.1)
    with pytest.raises(ValueError, match=r"network returned shape \(1, 7\); expected \(1, 12\)"):
        policy.act(batch_obs([obs]), [info])
