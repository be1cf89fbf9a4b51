"""tawbc-distill: the TA-WBC student from logged expert datasets, then DAgger rounds.

Round 0 trains offline on every dataset under the --dataset folders; each DAgger round lets
the previous round's student drive (the gated expert takes a step with probability beta,
which decays), both experts label the visited frames, which join <out>/dagger, and the
student retrains on everything. Every round is evaluated on held-out seeds; the run's policy
(<out>/model.safetensors) is the best round. A killed run resumes with --resume and loses no
finished round. At the end the policy is exported to ONNX (<out>/student.onnx).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from distill.networks import PRIVILEGED, TERRAIN_ENCODERS, Student, StudentConfig
from distill.train import ACTOR_LATENTS, Run, TrainConfig, evaluate_student, fit, init_student, log
from tawbc_data.collect import LOCO_TROT_HELP, parse_levels, parse_terrain
from tawbc_data.dataset import DatasetError
from tawbc_data.dataset.meta import atomic_write_json
from tawbc_data.sim.commands import GOAL_MODES, STANDING_SHARE
from tawbc_data.sim.env import GATE_RULES, GATE_RULES_HELP, RING_RULES, WALKING_GATE_HELP

DAGGER_DIR = "dagger"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tawbc-distill", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--dataset", action="append", required=True, metavar="DIR", help="a dataset or a folder of datasets (repeatable)"
    )
    p.add_argument("--out", required=True, help="run directory, e.g. runs/tawbc")
    p.add_argument(
        "--terrain-encoder", default="rings", choices=TERRAIN_ENCODERS, help="rings (ours), none (a), grid (b), flat (c)"
    )
    p.add_argument(
        "--privileged",
        default="physics",
        choices=tuple(PRIVILEGED),
        help="what ROA's privileged encoder sees: physics (friction, payload, motor strength) or physics+velocity",
    )
    p.add_argument(
        "--labels", default="gated", choices=("gated", "wbc", "loco"), help="gated KL (ours) or one expert for all (ablation e)"
    )
    p.add_argument(
        "--gate",
        default="paper",
        choices=GATE_RULES,
        help=f"rule of I(s) for the gated labels and the DAgger mixing (default paper). {GATE_RULES_HELP}",
    )
    p.add_argument("--walking-gate", type=float, default=0.0, metavar="W", help=WALKING_GATE_HELP)
    p.add_argument(
        "--actor-latent",
        default="privileged",
        choices=ACTOR_LATENTS,
        help="latent the actor is trained on: privileged (z^p, ROA as in Deep WBC) or deployed (z_hat from the history)",
    )
    p.add_argument(
        "--actor-hidden",
        default=",".join(map(str, StudentConfig.actor_hidden)),
        metavar="W1,W2,...",
        help="widths of the actor MLP's hidden layers (default %(default)s)",
    )
    p.add_argument("--epochs", type=int, default=TrainConfig.epochs, help="offline epochs")
    p.add_argument("--round-epochs", type=int, default=TrainConfig.round_epochs, help="epochs per DAgger round")
    p.add_argument("--batch-size", type=int, default=TrainConfig.batch_size)
    p.add_argument("--lr", type=float, default=TrainConfig.lr)
    p.add_argument(
        "--weight-decay", type=float, default=TrainConfig.weight_decay, help="AdamW weight decay of the weight matrices"
    )
    p.add_argument(
        "--keep-best-epoch",
        action="store_true",
        help="end the offline fit and each round's on the epoch of lowest validation KL (early stopping), not the last",
    )
    p.add_argument(
        "--threads",
        type=int,
        default=TrainConfig.threads,
        help="torch threads for training (default %(default)s; 1 for each of two runs sharing 2 cores)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--dagger-rounds", type=int, default=0, help="online rounds after the offline one (default 0)")
    p.add_argument("--episodes-per-round", type=int, default=20)
    p.add_argument("--episode-seconds", type=float, default=20.0, help="length of DAgger episodes")
    p.add_argument(
        "--dagger-terrain",
        default="mix",
        help="terrain of the DAgger rounds: 'mix' (all six types, the default), a type, or types joined by commas "
        "(drawn uniformly per episode), e.g. where the student falls",
    )
    p.add_argument("--dagger-levels", default="0-9", help="terrain levels of the DAgger rounds, A or A-B (default 0-9)")
    p.add_argument(
        "--dagger-standing-share",
        type=float,
        default=STANDING_SHARE,
        help="share of the DAgger rounds' base commands that stand still (default %(default)s, the training distribution's)",
    )
    p.add_argument(
        "--dagger-bottle-share",
        type=float,
        default=0.0,
        help="share of the DAgger rounds' standing EE goals that are the paper's bottle grasps, most beyond the FCP sphere "
        "(default 0, the paper's sampler alone; tawbc-collect --bottle-share)",
    )
    p.add_argument("--beta", type=float, default=0.5, help="expert share of the first DAgger round (default 0.5)")
    p.add_argument("--beta-decay", type=float, default=0.5, help="beta of round r = beta * decay^(r-1)")
    p.add_argument(
        "--goal-sampling",
        default="fcp",
        choices=GOAL_MODES,
        help="EE goal sampler of the DAgger rounds: fcp (ours) or base (ablation d, as its data)",
    )
    p.add_argument(
        "--loco-trot",
        default="",
        metavar="JSON",
        help=f"{LOCO_TROT_HELP}, in the DAgger rounds (the offline datasets keep the settings they were collected with, "
        "in meta/tawbc.json)",
    )
    p.add_argument("--workers", type=int, default=1, help="local processes for DAgger rollouts")
    p.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS", help="DAgger rollouts on Ray")
    p.add_argument("--eval-episodes", type=int, default=2, help="held-out episodes per terrain type and level, each round")
    p.add_argument(
        "--eval-terrain",
        default="mix",
        help="terrain of each round's held-out evaluation, which picks the best round: 'mix' (all six types, the "
        "default), a type, or types joined by commas, e.g. the hard terrain the rounds should be judged on",
    )
    p.add_argument("--eval-levels", default="0-4", help="levels of the held-out evaluation (A-B)")
    p.add_argument("--eval-seconds", type=float, default=10.0)
    p.add_argument("--eval-seed", type=int, default=900_000, help="first held-out seed (keep apart from collection seeds)")
    p.add_argument("--resume", action="store_true", help="continue a killed run with the same options")
    return p


def parse_widths(text: str) -> tuple[int, ...]:
    """'1024,512' -> (1024, 512): the hidden layer widths of an MLP (StudentConfig checks their range)."""
    try:
        return tuple(int(w) for w in text.split(","))
    except ValueError:
        allowed = "layer widths joined by commas, e.g. 512,256,128"
        raise ValueError(f"--actor-hidden {text!r} is invalid; allowed: {allowed}") from None


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        student_cfg = StudentConfig(
            terrain=args.terrain_encoder, privileged=args.privileged, actor_hidden=parse_widths(args.actor_hidden)
        )
        train_cfg = TrainConfig(
            epochs=args.epochs,
            round_epochs=args.round_epochs,
            batch_size=args.batch_size,
            lr=args.lr,
            labels=args.labels,
            gate=args.gate,
            walking_gate=args.walking_gate,
            actor_latent=args.actor_latent,
            weight_decay=args.weight_decay,
            keep_best_epoch=args.keep_best_epoch,
            seed=args.seed,
            threads=args.threads,
            loco_trot=args.loco_trot,
        )
        lo, hi = parse_levels(args.eval_levels, "--eval-levels")
        eval_levels = list(range(lo, hi + 1))
        for name in ("dagger_rounds", "episodes_per_round", "eval_episodes"):
            if getattr(args, name) < 0:
                raise ValueError(f"--{name.replace('_', '-')} {getattr(args, name)} is out of range; allowed: >= 0")
        if not 0 <= args.beta <= 1 or not 0 <= args.beta_decay <= 1:
            raise ValueError("--beta and --beta-decay must lie in [0, 1]")
        if not 0 <= args.dagger_standing_share <= 1:
            raise ValueError(f"--dagger-standing-share {args.dagger_standing_share} is out of range; allowed: [0, 1]")
        if not 0 <= args.dagger_bottle_share <= 1:
            raise ValueError(f"--dagger-bottle-share {args.dagger_bottle_share} is out of range; allowed: [0, 1]")
        for flag in ("--dagger-terrain", "--eval-terrain"):
            try:
                parse_terrain(getattr(args, flag[2:].replace("-", "_")))
            except ValueError as err:
                raise ValueError(f"{flag}: {err}") from None
        args.dagger_levels = parse_levels(args.dagger_levels, "--dagger-levels")
        if train_cfg.gate in RING_RULES and student_cfg.exteroception != "rings":
            raise ValueError(f"--gate {train_cfg.gate} needs the foot rings; the grid student (--terrain-encoder grid) has none")
    except ValueError as err:
        print(f"tawbc-distill: error: {err}", file=sys.stderr)
        return 2
    try:
        run_distill(args, student_cfg, train_cfg, eval_levels)
    except (DatasetError, ValueError) as err:
        print(f"tawbc-distill: error: {err}", file=sys.stderr)
        return 1
    return 0


def run_distill(args, student_cfg: StudentConfig, train_cfg: TrainConfig, eval_levels: list[int]) -> Run:
    from distill.data import DistillData
    from distill.policy import ONNX_FILE, load_student

    out = Path(args.out)
    datasets = [str(Path(d)) for d in args.dataset]
    if (out / "run.json").exists() and not args.resume:
        raise ValueError(f"{out}: a run is already there; pass --resume to continue it, or choose another --out")
    run = Run(out, student_cfg, train_cfg, datasets)
    done = {r["round"] for r in run.rounds}

    def evaluate(r: int) -> dict:
        if args.eval_episodes == 0:
            return {}
        terrains = list(parse_terrain(args.eval_terrain))
        ev = evaluate_student(run.round_dir(r), terrains, eval_levels, args.eval_episodes, args.eval_seed, args.eval_seconds)
        lo, hi = ev["success_ci95"]
        log(
            f"round {r} held-out: success {ev['success']:.2f} (95 % interval {lo:.2f}-{hi:.2f}, {ev['episodes']:.0f} episodes)  "
            f"E_v {ev['E_v']:.3f}  E_eep {ev['E_eep']:.3f}  r_c {ev['r_c']:.1f}%"
        )
        return ev

    def progress(r: int, epochs: int):
        from tqdm import tqdm

        bar = tqdm(total=epochs, desc=f"round {r}", unit="epoch", file=sys.stderr, dynamic_ncols=True)

        def on_epoch(row):
            bar.set_postfix_str(
                f"train KL {row['train_kl']:.3f}  val KL {row.get('val_kl', float('nan')):.3f}  "
                f"{row['samples_per_s']:.0f} samples/s"
            )
            bar.update(1)

        return bar, on_epoch

    sources = list(datasets)

    def load_data(paths: list) -> DistillData:
        cfg = student_cfg
        return DistillData.from_paths(
            paths, cfg.history, cfg.exteroception, cfg.privileged, train_cfg.gate, train_cfg.walking_gate
        )

    data = load_data(sources)
    train_idx, val_idx = data.episode_split(train_cfg.val_fraction, train_cfg.seed)
    log(
        f"offline data: {len(data)} frames ({len(train_idx)} train, {len(val_idx)} validation) "
        f"from {len(data.frames.datasets)} datasets"
    )
    if 0 not in done:
        student = init_student(student_cfg, train_cfg.seed)
        student.set_normalization(data.normalization(train_idx))
        bar, on_epoch = progress(0, train_cfg.epochs)
        curves = fit(student, data, train_idx, val_idx, train_cfg, train_cfg.epochs, train_cfg.lr, on_epoch)
        bar.close()
        run.save_round(0, student)
        run.finish_round(0, curves, evaluate(0))
    dagger = out / DAGGER_DIR
    for r in range(1, args.dagger_rounds + 1):
        if r in done:
            continue
        beta = args.beta * args.beta_decay ** (r - 1)
        _collect_round(args, run, r, beta, dagger)
        data = load_data([*sources, dagger])
        train_idx, val_idx = data.episode_split(train_cfg.val_fraction, train_cfg.seed)
        student = load_student(run.round_dir(r - 1)).train()  # warm start, normalisation kept from round 0
        bar, on_epoch = progress(r, train_cfg.round_epochs)
        curves = fit(
            student,
            data,
            train_idx,
            val_idx,
            train_cfg,
            train_cfg.round_epochs,
            train_cfg.lr * train_cfg.round_lr_scale,
            on_epoch,
        )
        bar.close()
        run.save_round(r, student)
        run.finish_round(r, curves, evaluate(r))
    export_onnx(load_student(out), out / ONNX_FILE)
    log(f"tawbc-distill: {out}: best round {run.best_round()} of {len(run.rounds)}; exported {out / ONNX_FILE}")
    return run


def _collect_round(args, run: Run, r: int, beta: float, dagger: Path) -> None:
    """The previous round's student drives; resumes a round a kill interrupted."""
    from tawbc_data.collect import CollectConfig, collect
    from tawbc_data.dataset import Dataset

    have = 0
    if (dagger / "meta" / "info.json").exists():
        ds = Dataset(dagger)
        have = sum(1 for e in ds.meta.get("episodes", [])[: ds.total_episodes] if e.get("round") == r)
    todo = args.episodes_per_round - have
    if todo <= 0:
        return
    config = CollectConfig(
        driver=str(run.round_dir(r - 1)),
        terrain=args.dagger_terrain,
        levels=args.dagger_levels,
        seed=args.seed + 7919 * r,
        episode_length_s=args.episode_seconds,
        goal_sampling=args.goal_sampling,
        beta=beta,
        standing_share=args.dagger_standing_share,
        bottle_share=args.dagger_bottle_share,
        gate=run.train_cfg.gate,
        walking_gate=run.train_cfg.walking_gate,
        beta_expert=run.train_cfg.labels,  # ablation e: the one teacher also acts on the mixed steps
        loco_trot=run.train_cfg.loco_trot,
    )
    log(f"round {r}: {todo} DAgger episodes, beta {beta:.3f}")
    collect(
        config, dagger, todo, workers=args.workers, ray_address=args.ray, append=True, episode_extra={"round": r, "beta": beta}
    )


def export_onnx(student: Student, path: Path) -> None:
    """ONNX of the deployed student: (o^p (B, 70), o^e (B, 200), h_t (B, H, 70)) -> (mean, std)."""
    import torch

    student = student.eval()
    h = student.cfg.history
    example = (torch.zeros(1, 70), torch.zeros(1, 200), torch.zeros(1, h, 70))
    tmp = path.with_name(f".{path.name}.tmp")
    torch.onnx.export(
        student,
        example,
        str(tmp),
        input_names=["proprio", "extero", "history"],
        output_names=["mean", "std"],
        dynamic_axes={
            "proprio": {0: "batch"},
            "extero": {0: "batch"},
            "history": {0: "batch"},
            "mean": {0: "batch"},
            "std": {0: "batch"},
        },
        dynamo=False,
    )
    tmp.replace(path)
    atomic_write_json(path.with_suffix(".json"), {"inputs": ["proprio", "extero", "history"], "history": h})


if __name__ == "__main__":
    sys.exit(main())
