"""Training the student: offline from the logged datasets, then DAgger rounds in the simulator.

Offline (round 0): the terrain-gated KL to the experts' labels plus the ROA terms, on every
frame of the given datasets, episodes split into training and validation. Online (rounds
1..R): the student of the previous round drives (mixed per step with the gated expert with
probability beta, decaying), both experts label every visited frame, the frames are appended
to ``<run>/dagger`` (a LeRobot dataset, the round recorded per episode) and the student
retrains on the aggregate, warm-started at a lower learning rate. Every round is evaluated
on held-out seeds; every round's weights are kept and the run's policy is the best round.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import shutil
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from distill.data import DistillData
from distill.loss import LABEL_MODES, distill_loss, gated_target, gaussian_kl, roa_loss
from distill.networks import Student, StudentConfig
from distill.policy import MODEL_FILE, RUN_FILE, StudentPolicy, save_student
from tawbc_data.dataset.meta import atomic_write_json
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.env import check_gate

# What the actor sees in training. "privileged": z^p, as ROA trains its actor (Deep WBC); the
# history reaches the actor only through the estimate of z^p, so only what the privileged state
# holds. "deployed": z_hat, the estimate it is deployed with, the KL's gradient flowing into the
# adaptation encoder, so the history can also carry what the experts' labels depend on and o^p
# lacks (the base velocity, the gait's recent past). The ROA terms are the same in both.
ACTOR_LATENTS = ("privileged", "deployed")


@dataclass(frozen=True)
class TrainConfig:
    epochs: int = 30  # offline epochs
    round_epochs: int = 10  # epochs per DAgger round
    batch_size: int = 1024
    lr: float = 1e-3
    round_lr_scale: float = 0.3  # DAgger rounds warm-start at this share of lr (full lr swung between rounds)
    roa_reg: float = 0.1  # lambda of the z^p regularisation
    val_fraction: float = 0.1
    labels: str = "gated"  # or "wbc" / "loco": one expert labels everything (ablation e)
    gate: str = "paper"  # the rule of I(s) for the gated labels and the DAgger mixing (sim.env.GATE_RULES)
    walking_gate: float = 0.0  # I(s) of walking on quasi-level ground under the "standing" rule (sim.env.gate_rule)
    actor_latent: str = "privileged"  # the latent the actor is trained on (ACTOR_LATENTS)
    weight_decay: float = 0.0  # AdamW's decoupled decay of the weight matrices (biases and log-std exempt)
    keep_best_epoch: bool = False  # end each fit on the epoch of lowest validation KL (deployed), not the last
    seed: int = 0
    threads: int = 2
    loco_trot: str = ""  # pi_l's trot settings in the DAgger rounds (TrotParams.from_json; "": its own)

    def __post_init__(self):
        object.__setattr__(self, "loco_trot", TrotParams.settings_json(self.loco_trot))
        if self.actor_latent not in ACTOR_LATENTS:
            raise ValueError(f"actor_latent {self.actor_latent!r} is unknown; allowed: {', '.join(ACTOR_LATENTS)}")
        if self.labels not in LABEL_MODES:
            raise ValueError(f"labels {self.labels!r} is unknown; allowed: {', '.join(LABEL_MODES)}")
        check_gate(self.gate, self.walking_gate)
        for name in ("epochs", "batch_size", "threads"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} {getattr(self, name)} is out of range; allowed: >= 1")
        if not 0 < self.lr <= 1:
            raise ValueError(f"lr {self.lr} is out of range; allowed: 0 < lr <= 1")
        if not 0 <= self.val_fraction < 1:
            raise ValueError(f"val_fraction {self.val_fraction} is out of range; allowed: 0 <= f < 1")
        if not 0 <= self.weight_decay < 1:
            raise ValueError(f"weight_decay {self.weight_decay} is out of range; allowed: 0 <= wd < 1")
        if self.keep_best_epoch and self.val_fraction == 0:
            raise ValueError("keep_best_epoch needs validation episodes; allowed: val_fraction > 0")


def init_student(cfg: StudentConfig, seed: int) -> Student:
    """A fresh student whose initial weights depend on ``seed`` alone (torch's global RNG is
    left as it was): with the seeded shuffle of ``fit``, a run's --seed fixes its training."""
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        return Student(cfg)


def fit(
    student: Student,
    data: DistillData,
    train_idx: torch.Tensor,
    val_idx: torch.Tensor,
    cfg: TrainConfig,
    epochs: int,
    lr: float,
    on_epoch: Callable[[dict], None] | None = None,
) -> list[dict]:
    """Train ``student`` in place; returns one row of curves per epoch. With
    ``cfg.keep_best_epoch`` the student ends with the weights of the epoch of lowest
    validation KL (that row has ``kept`` 1; the last epoch where none was finite)."""
    torch.set_num_threads(cfg.threads)
    gen = torch.Generator().manual_seed(cfg.seed)
    matrices = [p for p in student.parameters() if p.dim() >= 2]
    others = [p for p in student.parameters() if p.dim() < 2]
    groups = [{"params": matrices, "weight_decay": cfg.weight_decay}, {"params": others, "weight_decay": 0.0}]
    opt = torch.optim.AdamW(groups, lr=lr)  # with weight_decay 0, Adam's update exactly
    steps_per_epoch = max(1, math.ceil(len(train_idx) / cfg.batch_size))
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=epochs * steps_per_epoch, eta_min=lr * 0.05)
    rows: list[dict] = []
    best: tuple[float, int, dict] | None = None  # (val KL, epoch, weights)
    for epoch in range(epochs):
        student.train()
        t0 = time.perf_counter()
        perm = train_idx[torch.randperm(len(train_idx), generator=gen)]
        sums = {"loss": 0.0, "kl": 0.0, "adapt": 0.0}
        for i in range(steps_per_epoch):
            b = data.batch(perm[i * cfg.batch_size : (i + 1) * cfg.batch_size])
            z_hat, z_p = student.latents(b.history, b.privileged)
            mean = student.actor_mean(b.proprio, b.extero, z_hat if cfg.actor_latent == "deployed" else z_p)
            std = student.log_std.exp().expand_as(mean)
            kl = distill_loss(mean, std, b.gate, b.wbc, b.loco, cfg.labels, b.weight)
            adapt, reg = roa_loss(z_hat, z_p, cfg.roa_reg)
            loss = kl + adapt + reg
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            sums["loss"] += loss.item()
            sums["kl"] += kl.item()
            sums["adapt"] += adapt.item()
        row = {"epoch": epoch, **{f"train_{k}": v / steps_per_epoch for k, v in sums.items()}}
        row["samples_per_s"] = len(train_idx) / (time.perf_counter() - t0)
        row.update(validate(student, data, val_idx, cfg.labels))
        rows.append(row)
        kl = row.get("val_kl", math.nan)  # nan where no validation frame counted: never the best
        if cfg.keep_best_epoch and math.isfinite(kl) and (best is None or kl < best[0]):
            best = (kl, epoch, {k: v.detach().clone() for k, v in student.state_dict().items()})
        if on_epoch:
            on_epoch(row)
    if cfg.keep_best_epoch:
        if best is not None:
            student.load_state_dict(best[2])
        kept = best[1] if best is not None else epochs - 1  # no finite validation KL: the last epoch stands
        for row in rows:
            row["kept"] = int(row["epoch"] == kept)
    return rows


@torch.no_grad()
def validate(student: Student, data: DistillData, idx: torch.Tensor, labels: str) -> dict:
    """KL to the gated teacher in deployment mode (z_hat from the history), overall and per
    gate value (I = 0, I = 1; the frames of a walking gate between count only overall), and in
    training mode (z^p) for comparison; frames of falls excluded."""
    if len(idx) == 0:
        return {}
    student.eval()
    out: dict[str, float] = {}
    kl_dep, kl_priv, gates, weights = [], [], [], []
    for chunk in idx.split(8192):
        b = data.batch(chunk)
        z_hat, z_p = student.latents(b.history, b.privileged)
        target = gated_target(b.gate, b.wbc, b.loco, labels)
        std = student.log_std.exp().expand(len(chunk), -1)
        kl_dep.append(gaussian_kl(*target, student.actor_mean(b.proprio, b.extero, z_hat), std))
        kl_priv.append(gaussian_kl(*target, student.actor_mean(b.proprio, b.extero, z_p), std))
        gates.append(b.gate)
        weights.append(b.weight)
    kl_dep, kl_priv, gate, w = (torch.cat(x) for x in (kl_dep, kl_priv, gates, weights))
    keep = w > 0
    out["val_kl"] = float(kl_dep[keep].mean()) if keep.any() else float("nan")
    out["val_kl_privileged"] = float(kl_priv[keep].mean()) if keep.any() else float("nan")
    for g in (0, 1):
        sel = keep & (gate == g)
        out[f"val_kl_gate{g}"] = float(kl_dep[sel].mean()) if sel.any() else float("nan")
    return out


# ---------------------------------------------------------------------- run directory
class Run:
    """A run directory: run.json, rounds/round_NNN/ (each a run directory itself), the best
    round's weights as model.safetensors, curves.csv / curves.png, dagger/, eval/."""

    def __init__(self, root: Path, student_cfg: StudentConfig, train_cfg: TrainConfig, datasets: list[str]):
        self.root = Path(root)
        self.student_cfg, self.train_cfg, self.datasets = student_cfg, train_cfg, datasets
        self.rounds: list[dict] = []
        path = self.root / RUN_FILE
        if path.exists():
            run = json.loads(path.read_text())
            same = json.loads(json.dumps({"student": student_cfg.as_json(), "training": dataclasses.asdict(train_cfg)}))
            stored = {k: run.get(k) for k in same}
            if isinstance(stored["student"], dict):  # fields added since fill in their defaults
                stored["student"] = json.loads(json.dumps(StudentConfig.from_json(stored["student"]).as_json()))
            if isinstance(stored["training"], dict):
                stored["training"] = {**json.loads(json.dumps(dataclasses.asdict(TrainConfig()))), **stored["training"]}
            if stored != same:
                raise ValueError(
                    f"{path}: the run was started with other settings; resume it with the same options or choose another --out"
                )
            self.rounds = run.get("rounds", [])

    def round_dir(self, r: int) -> Path:
        return self.root / "rounds" / f"round_{r:03d}"

    def save_round(self, r: int, student: Student) -> None:
        """Keep round r's weights as a run directory of its own (the evaluation loads it)."""
        rdir = self.round_dir(r)
        save_student(student, rdir / MODEL_FILE)
        atomic_write_json(rdir / RUN_FILE, self._run_json([], single_round=r))

    def finish_round(self, r: int, curves: list[dict], evaluation: dict) -> None:
        """Record round r and make the best round so far the run's policy."""
        self.rounds = [x for x in self.rounds if x["round"] != r]
        self.rounds.append({"round": r, "curves": curves, "eval": evaluation, "score": score(evaluation)})
        best = self.best_round()
        tmp = self.root / f".{MODEL_FILE}.tmp"
        shutil.copyfile(self.round_dir(best) / MODEL_FILE, tmp)
        tmp.replace(self.root / MODEL_FILE)
        atomic_write_json(self.root / RUN_FILE, self._run_json(self.rounds))
        self._write_curves()

    def best_round(self) -> int:
        """The round with the best evaluation score; the latest one among equals."""
        return max(self.rounds, key=lambda x: (x["score"], x["round"]))["round"]

    def _run_json(self, rounds: list[dict], single_round: int | None = None) -> dict:
        best = max(rounds, key=lambda x: (x["score"], x["round"]))["round"] if rounds else None
        return {
            "student": self.student_cfg.as_json(),
            "training": dataclasses.asdict(self.train_cfg),
            "datasets": self.datasets,
            "rounds": rounds,
            "best_round": single_round if single_round is not None else best,
        }

    def _write_curves(self) -> None:
        rows = [{"round": x["round"], **row} for x in sorted(self.rounds, key=lambda x: x["round"]) for row in x["curves"]]
        keys = list(dict.fromkeys(k for row in rows for k in row))
        with open(self.root / "curves.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)
        plot_curves(rows, [x for x in sorted(self.rounds, key=lambda x: x["round"])], self.root / "curves.png")


def score(evaluation: dict) -> float:
    """One number to rank rounds by: success, less the mean velocity and EE position errors."""
    if not evaluation:
        return -math.inf
    return evaluation["success"] - evaluation["E_v"] - evaluation["E_eep"]


def plot_curves(rows: list[dict], rounds: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    x = np.arange(len(rows))
    for key, label in (
        ("train_kl", "train KL"),
        ("val_kl", "val KL (deployed)"),
        ("val_kl_gate0", "val KL, I=0"),
        ("val_kl_gate1", "val KL, I=1"),
    ):
        axes[0].plot(x, [r.get(key, np.nan) for r in rows], label=label)
    axes[0].set_yscale("log")
    axes[0].set_xlabel("epoch (all rounds)")
    axes[0].set_title("distillation loss")
    axes[0].legend()
    r_ids = [r["round"] for r in rounds]
    for key in ("success", "E_v", "E_eep"):
        axes[1].plot(r_ids, [r["eval"].get(key, np.nan) for r in rounds], marker="o", label=key)
    axes[1].set_xlabel("round")
    axes[1].set_title("held-out evaluation")
    axes[1].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------- evaluation
def evaluate_student(run_dir: Path, terrains: list[str], levels: list[int], episodes: int, seed: int, seconds: float) -> dict:
    """Held-out evaluation of a round: tawbc-eval's episodes and metrics, pooled over cells."""
    from tawbc_data.evaluate import cell_metrics, run_episode
    from tawbc_data.sim.env import B2Z1Env, EnvConfig

    policy = StudentPolicy.from_run_dir(run_dir)
    logs = []
    for t in terrains:
        for level in levels:
            env = B2Z1Env(
                EnvConfig(terrain=t, level=level, episode_length_s=seconds, exteroception=policy.student.cfg.exteroception)
            )
            logs += [run_episode(env, policy, seed + 1000 * level + i) for i in range(episodes)]
    return {k: _plain(v) for k, v in cell_metrics(logs).items()}


def _plain(value):
    """A metric as JSON holds it: floats, a list of floats, or None (a standard error of one episode)."""
    if isinstance(value, list):
        return [float(x) for x in value]
    return None if value is None else float(value)


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)
