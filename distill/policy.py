"""A run directory as a policy: loading the student, and the Policy protocol around it.

A run directory holds ``run.json`` (student config, training settings, rounds, the best
round) and ``model.safetensors`` (the best round's weights, the input normalisation
included). Weights load as tensors only (safetensors): nothing is unpickled.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import torch
from safetensors.torch import load_file, save_file

from distill.networks import Student, StudentConfig
from tawbc_data.experts.protocol import check_batch

RUN_FILE = "run.json"
MODEL_FILE = "model.safetensors"


class RunDirError(Exception):
    """A folder that is not a usable run directory; the message names the file."""


def is_run_dir(path: str | Path) -> bool:
    p = Path(path)
    return (p / RUN_FILE).is_file() and (p / MODEL_FILE).is_file()


def save_student(student: Student, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    save_file({k: v.contiguous() for k, v in student.state_dict().items()}, str(tmp))
    tmp.replace(path)


def load_config(run_dir: str | Path) -> StudentConfig:
    """The student config of a run (``run.json``)."""
    run_dir = Path(run_dir)
    try:
        run = json.loads((run_dir / RUN_FILE).read_text())
        return StudentConfig.from_json(run["student"])
    except FileNotFoundError:
        raise RunDirError(f"{run_dir / RUN_FILE}: missing; not a tawbc-distill run directory") from None
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as err:
        raise RunDirError(f"{run_dir / RUN_FILE}: invalid ({err})") from None


def load_student(run_dir: str | Path, weights: str | Path | None = None) -> Student:
    """The student of a run (its best round, or ``weights``), in eval mode."""
    run_dir = Path(run_dir)
    student = Student(load_config(run_dir))
    path = Path(weights) if weights else run_dir / MODEL_FILE
    try:
        state = load_file(str(path))
    except FileNotFoundError:
        raise RunDirError(f"{path}: missing") from None
    except Exception as err:  # safetensors raises its own error types on a corrupt file
        raise RunDirError(f"{path}: not a readable safetensors file ({err})") from None
    missing, unexpected = student.load_state_dict(state, strict=False)
    if missing or unexpected:
        raise RunDirError(f"{path}: weights do not match the student config (missing {missing[:3]}, unexpected {unexpected[:3]})")
    return student.eval()


class StudentPolicy:
    """The student behind the Policy protocol. Its only memory is the history of observed
    o^p (h_t = the 10 previous frames; at an episode's start, the first frame repeated, as
    the training data pads it). It ignores the privileged state."""

    def __init__(self, student: Student, name: str = "student"):
        self.student, self.name = student, name
        # Batch-1 inference gains nothing from intra-op threads, and two collection workers
        # with two spinning OpenMP threads each on two cores ran 10x slower (measured).
        # Training (distill.train.fit) sets its own thread count again.
        torch.set_num_threads(1)
        self.reset()

    @classmethod
    def from_run_dir(cls, run_dir: str | Path) -> StudentPolicy:
        return cls(load_student(run_dir), name=Path(run_dir).name)

    def reset(self, batch: int = 1) -> None:
        self.batch, self._history = batch, None

    def act(self, obs: Mapping[str, np.ndarray], priv: Sequence[Mapping]) -> tuple[np.ndarray, np.ndarray]:
        check_batch(obs, priv, self.batch)
        proprio = torch.as_tensor(np.asarray(obs["proprio"], dtype=np.float32))
        extero = torch.as_tensor(np.asarray(obs["extero"], dtype=np.float32).reshape(self.batch, -1))
        if self._history is None:
            self._history = proprio[:, None, :].repeat(1, self.student.cfg.history, 1)
        with torch.inference_mode():
            mean, std = self.student(proprio, extero, self._history)
        self._history = torch.cat([self._history[:, 1:], proprio[:, None, :]], dim=1)
        return mean.numpy().astype(np.float64), std.numpy().astype(np.float64)
