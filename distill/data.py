"""Training tensors from collected datasets: inputs, both experts' labels, the gate, masks.

The gate I(s) of each frame comes from its logged terrain type and base command by the
chosen rule (``sim.env.GATE_RULES``; the paper's one reproduces the gate the env logs), a float
between 0 and 1 on the frames of a walking gate (``sim.env.gate_rule``).

Frames within ``FALL_MARGIN_S`` of the end of an episode that ended in a fall get weight 0:
once a fall is under way no action recovers it, and the experts' labels there would teach
noise. Episodes, not frames, are split into training and validation.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from distill.networks import PRIVILEGED
from tawbc_data.dataset import DatasetError, Frames, load
from tawbc_data.dataset import features as F
from tawbc_data.sim.env import frame_gate

FALL_MARGIN_S = 0.5
COLUMNS = (
    F.OBS_STATE,
    F.OBS_EXTERO,
    F.TERRAIN_TYPE,
    F.BASE_COMMAND,
    F.PHYSICS,
    F.TERMINATED,
    F.LABEL_MEAN["wbc"],
    F.LABEL_STD["wbc"],
    F.LABEL_MEAN["loco"],
    F.LABEL_STD["loco"],
)
VELOCITY_COLUMNS = (F.BASE_POSE, F.BASE_VEL)  # read only for --privileged physics+velocity


@dataclass
class Batch:
    proprio: torch.Tensor  # (B, 70)
    extero: torch.Tensor  # (B, 200)
    history: torch.Tensor  # (B, H, 70)
    privileged: torch.Tensor  # (B, 3), or (B, 6) with the base velocity
    gate: torch.Tensor  # (B,)
    wbc: tuple[torch.Tensor, torch.Tensor]
    loco: tuple[torch.Tensor, torch.Tensor]
    weight: torch.Tensor  # (B,)


class DistillData:
    """All frames of the given datasets as tensors, indexable by frame."""

    def __init__(
        self,
        frames: Frames,
        history: int,
        privileged: str = "physics",
        gate: str = "paper",
        exteroception: str = "rings",
        walking_gate: float = 0.0,
    ):
        self.frames = frames
        c = frames.columns
        t = lambda name: torch.tensor(np.asarray(c[name], dtype=np.float32))  # noqa: E731  (a writable copy)
        self.proprio, self.extero, self.privileged = t(F.OBS_STATE), t(F.OBS_EXTERO), t(F.PHYSICS)
        if privileged not in PRIVILEGED:
            raise ValueError(f"privileged state {privileged!r} is unknown; allowed: {', '.join(PRIVILEGED)}")
        if privileged == "physics+velocity":
            velocity = torch.from_numpy(base_frame_velocity(c[F.BASE_POSE], c[F.BASE_VEL]))
            self.privileged = torch.cat([self.privileged, velocity], 1)
        # h_t is gathered per batch from the frame rows (as Frames.history builds it), not stored H times
        self.history_length = history
        self.first_row = torch.from_numpy(np.repeat(frames.episode_start, frames.episode_length))
        rings = c[F.OBS_EXTERO] if exteroception == "rings" else None
        gates = frame_gate(c[F.TERRAIN_TYPE], c[F.BASE_COMMAND], gate, rings, walking_gate)
        self.gate = torch.from_numpy(gates.astype(np.float32))
        self.wbc = (t(F.LABEL_MEAN["wbc"]), t(F.LABEL_STD["wbc"]))
        self.loco = (t(F.LABEL_MEAN["loco"]), t(F.LABEL_STD["loco"]))
        self.weight = torch.from_numpy(fall_mask(frames).astype(np.float32))

    @classmethod
    def from_paths(
        cls,
        paths: list[str | Path],
        history: int,
        exteroception: str = "rings",
        privileged: str = "physics",
        gate: str = "paper",
        walking_gate: float = 0.0,
    ) -> DistillData:
        """Every frame under ``paths``; each episode's exteroception must be the student's
        (the foot rings and the base grid have the same width, so nothing else would tell)."""
        frames = load(paths, COLUMNS + (VELOCITY_COLUMNS if privileged == "physics+velocity" else ()))
        for e in frames.episode_meta:
            if e.get("exteroception", "rings") != exteroception:
                raise DatasetError(
                    f"{Path(e['dataset']) / 'meta/tawbc.json'}: episodes were collected with exteroception "
                    f"{e.get('exteroception')!r}, this student reads {exteroception!r}; collect with "
                    f"tawbc-collect --exteroception {exteroception}"
                )
        return cls(frames, history, privileged, gate, exteroception, walking_gate)

    def __len__(self) -> int:
        return len(self.proprio)

    def batch(self, idx: torch.Tensor) -> Batch:
        return Batch(
            self.proprio[idx],
            self.extero[idx],
            self.history(idx),
            self.privileged[idx],
            self.gate[idx],
            (self.wbc[0][idx], self.wbc[1][idx]),
            (self.loco[0][idx], self.loco[1][idx]),
            self.weight[idx],
        )

    def history(self, idx: torch.Tensor) -> torch.Tensor:
        """(B, H, 70): o^p of frames t-H .. t-1, clamped to the episode's first frame."""
        rows = idx[:, None] + torch.arange(-self.history_length, 0)[None, :]
        return self.proprio[torch.maximum(rows, self.first_row[idx][:, None])]

    def episode_split(self, val_fraction: float, seed: int) -> tuple[torch.Tensor, torch.Tensor]:
        """(train frame indices, validation frame indices), whole episodes on each side.

        An episode's side is drawn from its name (dataset folder, episode index) and ``seed``
        alone, so it keeps its side when episodes are appended: a DAgger round's validation
        episodes are never trained on in a later round. (Until 2026-12-17 the split was a
        permutation of the episode count, and each round moved most validation episodes.)"""
        n_eps = len(self.frames.episode_length)
        draw = np.array([episode_draw(e, seed) for e in self.frames.episode_meta])
        val_eps = draw < val_fraction
        if n_eps > 1 and val_fraction > 0 and not val_eps.any():  # tiny data: still one episode to validate on
            val_eps[np.argmin(draw)] = True
        if n_eps and val_eps.all():
            val_eps[np.argmax(draw)] = False
        per_frame = val_eps[self.frames.frame_episode()]
        return torch.from_numpy(np.flatnonzero(~per_frame)), torch.from_numpy(np.flatnonzero(per_frame))

    def normalization(self, idx: torch.Tensor) -> dict[str, tuple[torch.Tensor, torch.Tensor]]:
        return {
            "proprio": (self.proprio[idx].mean(0), self.proprio[idx].std(0)),
            "extero": (self.extero[idx].mean(0), self.extero[idx].std(0)),
            "privileged": (self.privileged[idx].mean(0), self.privileged[idx].std(0)),
        }


def base_frame_velocity(base_pose: np.ndarray, base_vel: np.ndarray) -> np.ndarray:
    """(N, 3) float32 base linear velocity in the base frame, from the logged world-frame
    velocity (``state.base_vel[:3]``) and the base quaternion (``state.base_pose[3:7]``, wxyz)."""
    q = np.asarray(base_pose, np.float64)[:, 3:7]
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, u = q[:, :1], -q[:, 1:]  # the inverse rotation: R^T v
    v = np.asarray(base_vel, np.float64)[:, :3]
    t = 2.0 * np.cross(u, v)
    return (v + w * t + np.cross(u, t)).astype(np.float32)


def episode_draw(meta: dict, seed: int) -> float:
    """A uniform number in [0, 1) fixed by the episode's dataset folder name, its index and ``seed``."""
    key = f"{seed}/{Path(meta['dataset']).name}/{meta['episode_index']}".encode()
    return int.from_bytes(hashlib.blake2b(key, digest_size=8).digest(), "little") / 2**64


def fall_mask(frames: Frames) -> np.ndarray:
    """1 for frames to learn from, 0 for the last FALL_MARGIN_S of episodes that ended in a fall."""
    keep = np.ones(len(frames), bool)
    margin = round(FALL_MARGIN_S * F.FPS)
    terminated = frames[F.TERMINATED]
    for start, length in zip(frames.episode_start, frames.episode_length, strict=True):
        if terminated[start + length - 1]:
            keep[max(start + length - margin, start) : start + length] = False
    return keep
