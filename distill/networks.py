"""The student's networks (the paper's "Policy Learning" section).

- Hierarchical exteroceptive encoder: each ring of a foot's 50 elevation samples goes
  through a circularly padded 1-D convolution (n_c = 4 output channels); the foot's 50 x 4
  features, flattened, are mapped by an MLP to z^e_k in R^20; the same weights serve all
  four feet, z^e = [z^e_1 .. z^e_4] in R^80.
- ROA (Deep WBC): a privileged encoder maps (friction, payload, motor strength) to z^p in
  R^20; an adaptation encoder maps the proprioceptive history h_t (H = 10) to an estimate
  z_hat; the actor sees z^p in training and z_hat when deployed. ``StudentConfig.privileged``
  ``physics+velocity`` adds the base velocity (base frame) to the privileged state, so that
  z_hat must also carry an estimate of it (o^p has no base linear velocity; the experts use it).
- Actor: an MLP from [o^p_t, z^e, latent] to the mean of a Gaussian over the 12 leg targets,
  with a state-independent log std.

Ablation switches (``StudentConfig.terrain``): ``rings`` (ours), ``none`` (a: no
exteroception), ``grid`` (b: the base-centric 20 x 10 grid through a flat MLP; the dataset
must hold grid samples), ``flat`` (c: the foot rings through a flat MLP).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import torch
from torch import nn

from tawbc_data.sim.observation import PROPRIO_DIM
from tawbc_data.sim.sensing import POINTS_PER_FOOT, RING_COUNTS

TERRAIN_ENCODERS = ("rings", "none", "grid", "flat")
PRIVILEGED = {"physics": 3, "physics+velocity": 6}  # friction, payload, motor strength (+ base v_x, v_y, v_z)
EXTERO_DIM = 200
ACTION_DIM = 12


@dataclass(frozen=True)
class StudentConfig:
    terrain: str = "rings"
    history: int = 10  # H
    latent_dim: int = 20  # z^p, z_hat
    foot_latent_dim: int = 20  # z^e_k
    conv_channels: int = 4  # n_c
    conv_kernel: int = 3
    foot_hidden: tuple[int, ...] = (64,)
    flat_hidden: tuple[int, ...] = (256, 128)  # ablations b and c: 200 samples -> 80
    adapt_hidden: tuple[int, ...] = (256, 128)
    priv_hidden: tuple[int, ...] = (64, 32)
    actor_hidden: tuple[int, ...] = (512, 256, 128)
    init_std: float = 0.2  # action units
    privileged: str = "physics"  # the privileged state ROA encodes (PRIVILEGED)

    def __post_init__(self):
        if self.terrain not in TERRAIN_ENCODERS:
            raise ValueError(f"terrain encoder {self.terrain!r} is unknown; allowed: {', '.join(TERRAIN_ENCODERS)}")
        if self.privileged not in PRIVILEGED:
            raise ValueError(f"privileged state {self.privileged!r} is unknown; allowed: {', '.join(PRIVILEGED)}")
        for name in ("history", "latent_dim", "foot_latent_dim", "conv_channels"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} {getattr(self, name)} is out of range; allowed: >= 1")
        if self.conv_kernel < 1 or self.conv_kernel % 2 == 0:
            raise ValueError(f"conv_kernel {self.conv_kernel} is invalid; allowed: an odd integer >= 1")
        for name in ("foot_hidden", "flat_hidden", "adapt_hidden", "priv_hidden", "actor_hidden"):
            if any(w < 1 for w in getattr(self, name)):
                raise ValueError(f"{name} {getattr(self, name)} is invalid; allowed: layer widths >= 1")

    @property
    def exteroception(self) -> str:
        """The env's exteroception this student reads: the base grid for ablation b, else the foot rings."""
        return "grid" if self.terrain == "grid" else "rings"

    @property
    def terrain_dim(self) -> int:
        return 0 if self.terrain == "none" else 4 * self.foot_latent_dim

    def as_json(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_json(cls, d: dict) -> StudentConfig:
        fields = {f.name for f in dataclasses.fields(cls)}
        unknown = set(d) - fields
        if unknown:
            raise ValueError(f"student config has unknown keys {sorted(unknown)}")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in d.items()})


def mlp(sizes: list[int], out_act: bool = False) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2 or out_act:
            layers.append(nn.ELU())
    return nn.Sequential(*layers)


class RingEncoder(nn.Module):
    """One foot's 50 samples, ring by ring: circular 1-D convolutions, then an MLP -> z^e_k."""

    def __init__(self, cfg: StudentConfig):
        super().__init__()
        self.counts = RING_COUNTS
        self.convs = nn.ModuleList(
            nn.Conv1d(1, cfg.conv_channels, cfg.conv_kernel, padding=cfg.conv_kernel // 2, padding_mode="circular")
            for _ in RING_COUNTS
        )
        self.head = mlp([POINTS_PER_FOOT * cfg.conv_channels, *cfg.foot_hidden, cfg.foot_latent_dim], out_act=True)

    def forward(self, rings: torch.Tensor) -> torch.Tensor:  # (..., 50) -> (..., 20)
        lead = rings.shape[:-1]
        x = rings.reshape(-1, 1, POINTS_PER_FOOT)
        feats, start = [], 0
        for conv, n in zip(self.convs, self.counts, strict=True):
            feats.append(torch.nn.functional.elu(conv(x[:, :, start : start + n])).flatten(1))
            start += n
        return self.head(torch.cat(feats, dim=1)).reshape(*lead, -1)


class TerrainEncoder(nn.Module):
    """o^e (200) -> z^e (80), by the configured encoder; nothing for ablation (a)."""

    def __init__(self, cfg: StudentConfig):
        super().__init__()
        self.kind = cfg.terrain
        if self.kind == "rings":
            self.foot = RingEncoder(cfg)  # shared by the four feet
        elif self.kind in ("grid", "flat"):
            self.net = mlp([EXTERO_DIM, *cfg.flat_hidden, cfg.terrain_dim], out_act=True)

    def forward(self, extero: torch.Tensor) -> torch.Tensor:
        if self.kind == "rings":
            return self.foot(extero.reshape(*extero.shape[:-1], 4, POINTS_PER_FOOT)).flatten(-2)
        if self.kind == "none":
            return extero.new_zeros(*extero.shape[:-1], 0)
        return self.net(extero)


class Student(nn.Module):
    """The TA-WBC student. Inputs are normalised by ``normalizer`` buffers held inside, so a
    checkpoint or an export takes raw observations."""

    def __init__(self, cfg: StudentConfig):
        super().__init__()
        self.cfg = cfg
        self.terrain = TerrainEncoder(cfg)
        self.adapt = mlp([cfg.history * PROPRIO_DIM, *cfg.adapt_hidden, cfg.latent_dim])
        priv_dim = PRIVILEGED[cfg.privileged]
        self.priv = mlp([priv_dim, *cfg.priv_hidden, cfg.latent_dim])
        self.actor = mlp([PROPRIO_DIM + cfg.terrain_dim + cfg.latent_dim, *cfg.actor_hidden, ACTION_DIM])
        self.log_std = nn.Parameter(torch.full((ACTION_DIM,), float(torch.log(torch.tensor(cfg.init_std)))))
        for name, dim in (("proprio", PROPRIO_DIM), ("extero", EXTERO_DIM), ("privileged", priv_dim)):
            self.register_buffer(f"{name}_mean", torch.zeros(dim))
            self.register_buffer(f"{name}_std", torch.ones(dim))

    def set_normalization(self, stats: dict[str, tuple[torch.Tensor, torch.Tensor]]) -> None:
        for name, (mean, std) in stats.items():
            getattr(self, f"{name}_mean").copy_(mean)
            getattr(self, f"{name}_std").copy_(std.clamp_min(1e-3))

    def _norm(self, name: str, x: torch.Tensor) -> torch.Tensor:
        return (x - getattr(self, f"{name}_mean")) / getattr(self, f"{name}_std")

    def latents(self, history: torch.Tensor, privileged: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor | None]:
        """(z_hat from the (B, H, 70) history, z^p from the (B, 3 or 6) privileged state or None)."""
        z_hat = self.adapt(self._norm("proprio", history).flatten(1))
        z_p = None if privileged is None else self.priv(self._norm("privileged", privileged))
        return z_hat, z_p

    def actor_mean(self, proprio: torch.Tensor, extero: torch.Tensor, latent: torch.Tensor) -> torch.Tensor:
        z_e = self.terrain(self._norm("extero", extero))
        return self.actor(torch.cat([self._norm("proprio", proprio), z_e, latent], dim=-1))

    def forward(self, proprio: torch.Tensor, extero: torch.Tensor, history: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Deployment: (mean, std) from o^p_t, o^e_t and h_t only."""
        z_hat, _ = self.latents(history, None)
        mean = self.actor_mean(proprio, extero, z_hat)
        return mean, self.log_std.exp().expand_as(mean)
