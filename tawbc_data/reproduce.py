"""tawbc-reproduce: the paper's experiments (Tables II and III) at a configurable scale, one command.

1. collect the experts: pi_s (``wbc``, quasi-level ground, FCP goals) and pi_l (``loco``, the
   terrain mix), both labelling every frame; and the data the ablations need: the same two
   with the base-centric grid (b), and pi_s with base-frame goal sampling (d);
2. distill TA-WBC and the ablation students (a) no exteroception, (b) grid, (c) flat MLP
   encoder, (d) base-frame goals, (e) no gate (pi_s labels every frame), each offline and
   then DAgger rounds, into <out>/students/<name>;
3. evaluate on the same held-out seeds, every episode and reach test logged: simple terrain
   (flat, quasi-level ground) BL+IK, Blind WBC, TA-WBC, and pi_s and pi_l for reference; complex terrain
   (the six types, levels 0-9) BL+IK, PL+IK, TA-WBC and (a)-(e); reach tests standing and
   walking on each; the mixed course (reach on flat ground, then slopes, stairs and steps)
   for TA-WBC against pi_s and pi_l;
4. tawbc-report over the logs: <out>/report/report.md holds Table II and Table III beside the
   paper's numbers.

Every stage resumes: rerunning the command skips what is done. Evaluations run as
``--workers`` processes side by side. ``--scale`` multiplies episode counts and reach
targets; ``--quick`` is a smoke run of every stage (the tests use it).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from tawbc_data.dataset import DatasetError

EVAL_SEED = 700_000  # held out: collection uses small run seeds plus episode indices, DAgger 7919 r + seed
# name -> (tawbc-distill options, datasets under <out>/rollouts); the names are tawbc_data.paper's labels
STUDENTS = {
    "ta-wbc": ([], ("wbc", "loco")),
    "ablation-a": (["--terrain-encoder", "none"], ("wbc", "loco")),
    "ablation-b": (["--terrain-encoder", "grid"], ("wbc-grid", "loco-grid")),
    "ablation-c": (["--terrain-encoder", "flat"], ("wbc", "loco")),
    "ablation-d": (["--goal-sampling", "base"], ("wbc-base-goals", "loco")),  # DAgger rounds too
    "ablation-e": (["--labels", "wbc"], ("wbc", "loco")),
}
# dataset -> (expert, terrain, extra tawbc-collect options)
DATASETS = {
    "wbc": ("wbc", "flat", []),
    "loco": ("loco", "mix", []),
    "wbc-grid": ("wbc", "flat", ["--exteroception", "grid"]),
    "loco-grid": ("loco", "mix", ["--exteroception", "grid"]),
    "wbc-base-goals": ("wbc", "flat", ["--goal-sampling", "base"]),
}
SIMPLE = ("blind-loco", "blind-wbc", "ta-wbc", "wbc", "loco")
COMPLEX = ("blind-loco", "loco", *STUDENTS)
MIXED = ("ta-wbc", "wbc", "loco")  # the student against each single expert


@dataclass(frozen=True)
class Scale:
    wbc_episodes: int = 24
    loco_episodes: int = 48
    episode_s: float = 20.0
    levels: str = "0-9"  # of the collections and the evaluations (flat levels: quasi-level ground, up to 2 cm)
    epochs: int = 30
    dagger_rounds: int = 3  # one round left the student falling on flat ground (docs/RESULTS.md)
    dagger_episodes: int = 12
    round_epochs: int = 10
    round_eval_episodes: int = 1  # tawbc-distill's held-out check of each round, per type and level 0-2
    simple_episodes: int = 1  # per flat level
    complex_episodes: int = 2  # per terrain type and level
    targets_per_episode: int = 4  # EE goals of 3 s per evaluation episode (the paper: 10)
    reach_targets: int = 100  # per suite and mode (the paper: 1000)
    reach_level: int = 4  # terrain level of the complex reach tests
    mixed_episodes: int = 5  # of the mixed course
    mixed_level: int = 4

    def scaled(self, k: float) -> Scale:
        r = lambda x: max(1, round(x * k))  # noqa: E731
        return dataclasses.replace(
            self,
            **{
                f: r(getattr(self, f))
                for f in (
                    "wbc_episodes",
                    "loco_episodes",
                    "dagger_episodes",
                    "simple_episodes",
                    "complex_episodes",
                    "mixed_episodes",
                )
            },
            reach_targets=max(4, round(self.reach_targets * k)),
        )


QUICK = Scale(1, 2, 2.0, "0-1", 1, 0, 1, 1, 0, 1, 1, 1, 4, 1, 1, 0)


def _stage(text: str) -> float:
    print(f"tawbc-reproduce: {text}", file=sys.stderr, flush=True)
    return time.perf_counter()


def _run(cmd: list[str], log: Path | None = None) -> None:
    """A stage's command in a child process (its own imports, threads and memory); its output
    goes to ``log`` or through."""
    if log is None:
        code = subprocess.call(cmd)
    else:
        with open(log, "w") as f:
            code = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    if code != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed with exit code {code}" + (f"; see {log}" if log else ""))


def _tool(module: str) -> list[str]:
    return [sys.executable, "-m", module]


def collect_stage(out: Path, scale: Scale, workers: int, seed: int) -> None:
    for i, (name, (expert, terrain, extra)) in enumerate(DATASETS.items()):
        n = scale.wbc_episodes if expert == "wbc" else scale.loco_episodes
        root = out / "rollouts" / name
        cmd = [*_tool("tawbc_data.collect"), "--expert", expert, "--terrain", terrain, "--episodes", str(n)]
        cmd += ["--levels", scale.levels, "--episode-seconds", str(scale.episode_s)]
        cmd += ["--seed", str(seed + i), "--workers", str(workers), "--out", str(root), *extra]
        if (root / "meta" / "info.json").exists():
            cmd.append("--resume")
        _run(cmd)


def distill_stage(out: Path, scale: Scale, workers: int, seed: int) -> None:
    from distill.policy import ONNX_FILE

    for name, (options, sources) in STUDENTS.items():
        run = out / "students" / name
        if (run / ONNX_FILE).exists():  # exported last: the run is complete
            continue
        _stage(f"distill {name}")
        cmd = [*_tool("distill.cli"), *options, "--out", str(run), "--seed", str(seed)]
        for source in sources:
            cmd += ["--dataset", str(out / "rollouts" / source)]
        cmd += ["--epochs", str(scale.epochs), "--round-epochs", str(scale.round_epochs)]
        cmd += ["--dagger-rounds", str(scale.dagger_rounds), "--episodes-per-round", str(scale.dagger_episodes)]
        cmd += ["--episode-seconds", str(scale.episode_s), "--workers", str(workers)]
        cmd += ["--eval-episodes", str(scale.round_eval_episodes), "--eval-levels", "0-2", "--eval-seconds", "9"]
        if (run / "run.json").exists():
            cmd.append("--resume")
        _run(cmd)


def evaluations(out: Path, scale: Scale) -> list[tuple[Path, list[str]]]:
    """(output folder, tawbc-eval options) of every evaluation, on the same held-out seeds."""
    jobs = []
    common = ["--seed", str(EVAL_SEED), "--targets-per-episode", str(scale.targets_per_episode), "--log", "--workspace"]
    common += ["--targets", str(scale.reach_targets)]
    for suite, names in (("simple", SIMPLE), ("complex", COMPLEX)):
        for name in names:
            policy = str(out / "students" / name) if name in STUDENTS else name
            if suite == "simple":
                where = ["--terrain", "flat", "--levels", scale.levels, "--episodes", str(scale.simple_episodes)]
                where += ["--workspace-terrain", "flat", "--workspace-level", "0"]
            else:
                where = ["--terrain", "mix", "--levels", scale.levels, "--episodes", str(scale.complex_episodes)]
                where += ["--workspace-terrain", "mix", "--workspace-level", str(scale.reach_level)]
            jobs.append((out / "eval" / suite / name, ["--policy", policy, *where, "--suite", suite, *common]))
    for name in MIXED:
        policy = str(out / "students" / name) if name in STUDENTS else name
        args = ["--policy", policy, "--episodes", "0", "--mixed-course", str(scale.mixed_episodes)]
        args += ["--mixed-level", str(scale.mixed_level), "--seed", str(EVAL_SEED), "--log"]
        jobs.append((out / "eval" / "mixed" / name, args))
    return jobs


def evaluate_stage(out: Path, scale: Scale, workers: int) -> None:
    todo = [(d, a) for d, a in evaluations(out, scale) if not (d / "metrics.json").exists()]

    def one(job):
        folder, args = job
        if folder.exists():  # an evaluation a kill interrupted: its partial log goes
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        t = time.perf_counter()
        _run([*_tool("tawbc_data.evaluate"), *args, "--out", str(folder)], folder / "eval.log")
        print(f"tawbc-reproduce: evaluated {folder.parent.name}/{folder.name} ({time.perf_counter() - t:.0f} s)", flush=True)

    with ThreadPoolExecutor(max_workers=workers) as pool:
        list(pool.map(one, todo))


def reproduce(out: Path, scale: Scale, workers: int, seed: int) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    timings = {}
    for name, stage in (
        ("collect", lambda: collect_stage(out, scale, workers, seed)),
        ("distill", lambda: distill_stage(out, scale, workers, seed)),
        ("evaluate", lambda: evaluate_stage(out, scale, workers)),
        ("report", lambda: _run([*_tool("tawbc_data.report"), str(out / "eval"), "--out", str(out / "report")])),
    ):
        t = _stage(name)
        stage()
        timings[f"{name}_s"] = round(time.perf_counter() - t, 1)
    (out / "reproduce.json").write_text(
        json.dumps({"scale": dataclasses.asdict(scale), "seed": seed, "timings": timings}, indent=2)
    )
    return timings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="tawbc-reproduce", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="runs/paper", help="output folder (default runs/paper); rerunning resumes it")
    parser.add_argument("--scale", type=float, default=1.0, help="multiply episode counts and reach targets (default 1)")
    parser.add_argument("--workers", type=int, default=2, help="processes for collection and evaluation (default 2)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="a smoke run of every stage")
    args = parser.parse_args(argv)
    if args.scale <= 0 or args.workers < 1:
        print("tawbc-reproduce: error: --scale must be > 0 and --workers >= 1", file=sys.stderr)
        return 2
    scale = QUICK if args.quick else Scale().scaled(args.scale)
    start = time.perf_counter()
    try:
        timings = reproduce(Path(args.out), scale, args.workers, args.seed)
    except (DatasetError, RuntimeError) as err:
        print(f"tawbc-reproduce: error: {err}", file=sys.stderr)
        return 1
    report = Path(args.out) / "report" / "report.md"
    print(f"tawbc-reproduce: done in {time.perf_counter() - start:.0f} s ({timings}); tables in {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
