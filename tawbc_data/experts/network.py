"""A trained network (a PPO expert from elsewhere, later the student) behind the policy protocol.

The wrapped ``torch.nn.Module`` takes one float32 tensor per env, the flattened
observation ``[o^p, o^e]`` (70 + 200 values), and returns the mean of the 12 leg targets in
action units. Its standard deviation comes from a ``log_std`` parameter of the module
when it has one (the usual PPO actor), else from ``std``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import torch

from tawbc_data.experts.protocol import ACTION_DIM, check_batch


class NetworkPolicy:
    def __init__(self, module: torch.nn.Module, name: str = "network", std: float = 0.2):
        self.module = module.eval()
        self.name = name
        self._fixed_std = float(std)
        self.reset()

    def reset(self, batch: int = 1) -> None:
        self._batch = batch

    @staticmethod
    def flatten(obs: Mapping[str, np.ndarray]) -> torch.Tensor:
        """(B, 270) float32: o^p then o^e, as the module sees it."""
        proprio = np.asarray(obs["proprio"], dtype=np.float32)
        extero = np.asarray(obs["extero"], dtype=np.float32).reshape(len(proprio), -1)
        return torch.from_numpy(np.concatenate([proprio, extero], axis=1))

    def act(self, obs: Mapping[str, np.ndarray], priv: Sequence[Mapping]) -> tuple[np.ndarray, np.ndarray]:
        check_batch(obs, priv, self._batch)
        with torch.no_grad():
            mean = self.module(self.flatten(obs)).double().numpy()
            log_std = getattr(self.module, "log_std", None)
            std = (
                np.broadcast_to(log_std.detach().exp().double().numpy(), mean.shape).copy()
                if log_std is not None
                else np.full(mean.shape, self._fixed_std)
            )
        if mean.shape != (self._batch, ACTION_DIM):
            raise ValueError(f"network returned shape {mean.shape}; expected ({self._batch}, {ACTION_DIM})")
        return mean, std
