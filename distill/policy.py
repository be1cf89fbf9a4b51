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

from distill.data import base_frame_velocity
from distill.networks import Student, StudentConfig
from tawbc_data.experts import STUDENT_LATENTS
from tawbc_data.experts.protocol import check_batch

RUN_FILE = "run.json"
MODEL_FILE = "model.safetensors"
ONNX_FILE = "student.onnx"  # the best round, exported at the end of each tawbc-distill call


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
    the training data pads it). It ignores the privileged state, unless ``latent`` is
    "privileged" (``STUDENT_LATENTS``): then the actor gets z^p of the env's true privileged
    state instead of the history's estimate.

    With ``onnx_path`` (a run's exported ``student.onnx``) it runs the exported graph in
    onnxruntime instead of eager PyTorch: the same outputs within 1e-5 (tested), about 6 x
    less time per step at batch 1 (benchmarks/inference.py)."""

    def __init__(self, student: Student, name: str = "student", onnx_path: str | Path | None = None, latent: str = "deployed"):
        if latent not in STUDENT_LATENTS:
            raise ValueError(f"latent {latent!r} is unknown; allowed: {', '.join(STUDENT_LATENTS)}")
        if latent == "privileged" and onnx_path is not None:
            raise ValueError("the ONNX export is the deployed student; the privileged latent runs in PyTorch (onnx_path None)")
        self.student, self.name, self.latent = student, name, latent
        # Batch-1 inference gains nothing from intra-op threads, and two collection workers
        # with two spinning OpenMP threads each on two cores ran 10x slower (measured).
        # Training (distill.train.fit) sets its own thread count again.
        torch.set_num_threads(1)
        self._session = None
        if onnx_path is not None:
            import onnxruntime as ort

            opts = ort.SessionOptions()
            opts.intra_op_num_threads, opts.inter_op_num_threads = 1, 1
            self._session = ort.InferenceSession(str(onnx_path), opts, providers=["CPUExecutionProvider"])
        self.reset()

    @classmethod
    def from_run_dir(cls, run_dir: str | Path, latent: str = "deployed") -> StudentPolicy:
        """The run's policy; its ONNX export when that is at least as new as the weights (and
        the latent is the deployed one)."""
        run_dir = Path(run_dir)
        student = load_student(run_dir)
        onnx = run_dir / ONNX_FILE
        fresh = onnx.is_file() and onnx.stat().st_mtime_ns >= (run_dir / MODEL_FILE).stat().st_mtime_ns
        return cls(student, name=run_dir.name, onnx_path=onnx if fresh and latent == "deployed" else None, latent=latent)

    def reset(self, batch: int = 1) -> None:
        self.batch, self._history = batch, None

    def act(self, obs: Mapping[str, np.ndarray], priv: Sequence[Mapping]) -> tuple[np.ndarray, np.ndarray]:
        check_batch(obs, priv, self.batch)
        proprio = np.asarray(obs["proprio"], dtype=np.float32).reshape(self.batch, -1)
        extero = np.asarray(obs["extero"], dtype=np.float32).reshape(self.batch, -1)
        if self._history is None:
            self._history = np.repeat(proprio[:, None, :], self.student.cfg.history, axis=1)
        if self.latent == "privileged":
            mean, std = self._act_privileged(proprio, extero, priv)
        elif self._session is not None:
            mean, std = self._session.run(["mean", "std"], {"proprio": proprio, "extero": extero, "history": self._history})
        else:
            with torch.inference_mode():
                mean, std = (t.numpy() for t in self.student(*map(torch.from_numpy, (proprio, extero, self._history))))
        self._history = np.concatenate([self._history[:, 1:], proprio[:, None, :]], axis=1)
        return mean.astype(np.float64), std.astype(np.float64)

    def _act_privileged(self, proprio: np.ndarray, extero: np.ndarray, priv: Sequence[Mapping]) -> tuple[np.ndarray, np.ndarray]:
        """(mean, std) with the actor on z^p of the env's privileged state, in the columns the
        student was trained on (``distill.data``: PHYSICS, then the base-frame velocity)."""
        state = np.array([[p["friction"], p["payload"], p["motor_strength"]] for p in priv], dtype=np.float32)
        if self.student.cfg.privileged == "physics+velocity":
            pose = np.array([np.concatenate([p["base_pos"], p["base_quat"]]) for p in priv])
            state = np.concatenate([state, base_frame_velocity(pose, np.array([p["base_lin_vel"] for p in priv]))], axis=1)
        with torch.inference_mode():
            _, z_p = self.student.latents(torch.from_numpy(self._history), torch.from_numpy(state))
            mean = self.student.actor_mean(torch.from_numpy(proprio), torch.from_numpy(extero), z_p)
            return mean.numpy(), self.student.log_std.exp().expand_as(mean).numpy()
