"""The terrain-gated distillation loss and the ROA terms.

L_distill = E_s[ I(s) KL(pi_s || pi) + (1 - I(s)) KL(pi_l || pi) ]  (the paper's eq. for
policy distillation), with the KL of diagonal Gaussians in closed form. ROA (Deep WBC):
the adaptation encoder imitates the privileged latent, ||z_hat - sg(z^p)||^2, and the
privileged latent is pulled toward the estimate, lambda ||z^p - sg(z_hat)||^2.
"""

from __future__ import annotations

import torch

from tawbc_data.sim.env import TEACHERS as LABEL_MODES  # "wbc" / "loco": one expert labels every frame (ablation e)


def gaussian_kl(mu_p: torch.Tensor, std_p: torch.Tensor, mu_q: torch.Tensor, std_q: torch.Tensor) -> torch.Tensor:
    """KL(p || q) of diagonal Gaussians, summed over the last axis."""
    var_p, var_q = std_p**2, std_q**2
    return (torch.log(std_q / std_p) + (var_p + (mu_p - mu_q) ** 2) / (2 * var_q) - 0.5).sum(-1)


def gated_target(
    gate: torch.Tensor, wbc: tuple[torch.Tensor, torch.Tensor], loco: tuple[torch.Tensor, torch.Tensor], mode: str = "gated"
):
    """The teacher of each frame: pi_s where I(s) = 1, pi_l elsewhere (or one expert)."""
    if mode == "wbc":
        return wbc
    if mode == "loco":
        return loco
    if mode != "gated":
        raise ValueError(f"label mode {mode!r} is unknown; allowed: {', '.join(LABEL_MODES)}")
    g = gate.reshape(-1, 1).to(wbc[0].dtype)
    return g * wbc[0] + (1 - g) * loco[0], g * wbc[1] + (1 - g) * loco[1]


def distill_loss(
    mean: torch.Tensor, std: torch.Tensor, gate: torch.Tensor, wbc, loco, mode: str = "gated", weight: torch.Tensor | None = None
) -> torch.Tensor:
    """Mean over frames of I KL(pi_s || pi) + (1 - I) KL(pi_l || pi); ``weight`` masks frames."""
    if mode == "gated":
        g = gate.reshape(-1).to(mean.dtype)
        kl = g * gaussian_kl(*wbc, mean, std) + (1 - g) * gaussian_kl(*loco, mean, std)
    else:
        kl = gaussian_kl(*gated_target(gate, wbc, loco, mode), mean, std)
    if weight is None:
        return kl.mean()
    return (kl * weight).sum() / weight.sum().clamp_min(1.0)


def roa_loss(z_hat: torch.Tensor, z_p: torch.Tensor, reg: float) -> tuple[torch.Tensor, torch.Tensor]:
    """(adaptation loss, regularisation of z^p toward the estimate)."""
    adapt = ((z_hat - z_p.detach()) ** 2).sum(-1).mean()
    regularize = reg * ((z_p - z_hat.detach()) ** 2).sum(-1).mean()
    return adapt, regularize
