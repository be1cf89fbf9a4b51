"""tawbc-run: the whole pipeline at a small embedded default scale.

1. collect pi_s (``wbc``, quasi-level ground) and pi_l (``loco``, the terrain mix), both
   experts labelling every frame (LeRobot datasets under <out>/rollouts/);
2. distill the TA-WBC student offline, then DAgger rounds (<out>/student/);
3. evaluate the student and both experts on the same held-out seeds (tawbc-eval);
4. write <out>/report.md (the numbers, side by side) and a Rerun recording of one student
   episode (<out>/student_episode.rrd; open it with ``rerun``).

``--scale`` multiplies the episode counts; ``--quick`` is a smoke run of a few seconds per
stage (the tests use it). Figures from a small run are a smoke check of the pipeline, not
the paper's numbers: docs/RESULTS.md has those runs and their commands.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from tawbc_data.dataset import DatasetError


@dataclass(frozen=True)
class Scale:
    wbc_episodes: int = 24
    loco_episodes: int = 48
    episode_s: float = 20.0
    epochs: int = 30
    dagger_rounds: int = 2  # one left the student falling in 38 % of its episodes (docs/RESULTS.md)
    dagger_episodes: int = 12
    round_epochs: int = 10
    eval_episodes: int = 2  # per terrain type and level
    eval_levels: str = "0-4"
    eval_s: float = 10.0

    def scaled(self, k: float) -> Scale:
        r = lambda x: max(1, round(x * k))  # noqa: E731
        return dataclasses.replace(
            self,
            wbc_episodes=r(self.wbc_episodes),
            loco_episodes=r(self.loco_episodes),
            dagger_episodes=r(self.dagger_episodes),
            eval_episodes=r(self.eval_episodes),
        )


QUICK = Scale(2, 2, 2.0, 2, 1, 1, 1, 1, "0-0", 2.0)
EVAL_SEED = 500_000  # held out: collection seeds are small run seeds plus episode indices
POLICIES = ("student", "wbc", "loco")


def _stage(name: str) -> float:
    print(f"tawbc-run: {name}", file=sys.stderr, flush=True)
    return time.perf_counter()


def run_pipeline(out: Path, scale: Scale, workers: int, seed: int) -> dict:
    from distill.cli import main as distill_main
    from tawbc_data.collect import CollectConfig, collect
    from tawbc_data.evaluate import main as eval_main
    from viz.cli import record_episode

    out.mkdir(parents=True, exist_ok=True)
    timings = {}
    rollouts = out / "rollouts"
    t = _stage(f"collect: wbc {scale.wbc_episodes} and loco {scale.loco_episodes} episodes of {scale.episode_s:g} s")
    for driver, n, terrain in (("wbc", scale.wbc_episodes, "flat"), ("loco", scale.loco_episodes, "mix")):
        config = CollectConfig(driver=driver, terrain=terrain, levels=(0, 5), seed=seed, episode_length_s=scale.episode_s)
        collect(config, rollouts / driver, n, workers=workers, resume=(rollouts / driver / "meta" / "info.json").exists())
    timings["collect_s"] = time.perf_counter() - t

    t = _stage("distill")
    student = out / "student"
    args = [
        "--dataset",
        str(rollouts),
        "--out",
        str(student),
        "--epochs",
        str(scale.epochs),
        "--round-epochs",
        str(scale.round_epochs),
    ]
    args += ["--dagger-rounds", str(scale.dagger_rounds), "--episodes-per-round", str(scale.dagger_episodes)]
    args += ["--episode-seconds", str(scale.episode_s), "--workers", str(workers), "--seed", str(seed)]
    args += ["--eval-episodes", "1", "--eval-levels", "0-2", "--eval-seconds", str(scale.eval_s)]
    if (student / "run.json").exists():
        args.append("--resume")
    if distill_main(args) != 0:
        raise RuntimeError("tawbc-distill failed")
    timings["distill_s"] = time.perf_counter() - t

    t = _stage(f"evaluate student, wbc, loco on held-out seeds (levels {scale.eval_levels})")
    results = {}
    for name in POLICIES:
        policy = str(student) if name == "student" else name
        target = out / "eval" / name
        args = ["--policy", policy, "--terrain", "mix", "--levels", scale.eval_levels, "--episodes", str(scale.eval_episodes)]
        args += ["--seed", str(EVAL_SEED), "--targets-per-episode", str(max(1, round(scale.eval_s / 3))), "--out", str(target)]
        if eval_main(args) != 0:
            raise RuntimeError(f"tawbc-eval failed for {name}")
        results[name] = json.loads((target / "metrics.json").read_text())
    timings["evaluate_s"] = time.perf_counter() - t

    t = _stage("report and Rerun recording")
    replay = out / "student_rollout"
    config = CollectConfig(
        driver=str(student), terrain="mix", levels=(0, 3), seed=EVAL_SEED, episode_length_s=scale.eval_s, action_noise=0.0
    )
    collect(config, replay, 1, progress=False, resume=(replay / "meta" / "info.json").exists())
    record_episode(replay, 0, out / "student_episode.rrd")
    timings["report_s"] = time.perf_counter() - t
    (out / "report.md").write_text(report(results, scale, timings, out))
    (out / "summary.json").write_text(json.dumps({"scale": scale.__dict__, "timings": timings, "results": results}, indent=2))
    return {"results": results, "timings": timings}


def _pooled(result: dict) -> dict[str, float]:
    """Frame-weighted means over all cells (episodes are equal in number per cell)."""
    cells = [m for by_level in result["cells"].values() for m in by_level.values()]
    keys = ("success", "E_v", "E_yaw", "E_eep", "E_eeo", "r_c", "pitch_range")
    return {k: sum(c[k] for c in cells) / len(cells) for k in keys}


def report(results: dict, scale: Scale, timings: dict, out: Path) -> str:
    lines = ["# tawbc-run report", ""]
    lines += [f"Scale: {scale.wbc_episodes} wbc + {scale.loco_episodes} loco episodes of {scale.episode_s:g} s, "
              f"{scale.epochs} offline epochs, {scale.dagger_rounds} DAgger round(s) of {scale.dagger_episodes} episodes; "
              f"evaluation on held-out seeds from {EVAL_SEED}, terrain mix, levels {scale.eval_levels}, "
              f"{scale.eval_episodes} episode(s) per type and level.", ""]  # fmt: skip
    lines += ["| policy | success | E_v (m/s) | E_yaw (rad/s) | E_eep (m) | E_eeo (rad) | r_c (%) | pitch range (rad) |"]
    lines += ["| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, res in results.items():
        p = _pooled(res)
        lines.append(f"| {name} | {p['success']:.2f} | {p['E_v']:.3f} | {p['E_yaw']:.3f} | {p['E_eep']:.3f} | {p['E_eeo']:.3f} "
                     f"| {p['r_c']:.1f} | {p['pitch_range']:.3f} |")  # fmt: skip
    lines += [
        "",
        "| policy | " + " | ".join(results["student"]["l_ter"]) + " |",
        "| --- |" + " --- |" * len(results["student"]["l_ter"]),
    ]
    for name, res in results.items():
        lines.append(f"| {name} l_ter | " + " | ".join(str(v) for v in res["l_ter"].values()) + " |")
    lines += ["", "Per cell: `eval/<policy>/metrics.md`. Training curves: `student/curves.png`. "
              "Replay: `rerun student_episode.rrd`.", ""]  # fmt: skip
    lines += ["Stage times (s): " + ", ".join(f"{k[:-2]} {v:.0f}" for k, v in timings.items()), ""]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="tawbc-run", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="runs/demo", help="output folder (default runs/demo); rerunning resumes it")
    parser.add_argument("--scale", type=float, default=1.0, help="multiply the episode counts (default 1)")
    parser.add_argument("--workers", type=int, default=2, help="collection processes (default 2)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="a smoke run of a few seconds per stage")
    args = parser.parse_args(argv)
    if args.scale <= 0 or args.workers < 1:
        print("tawbc-run: error: --scale must be > 0 and --workers >= 1", file=sys.stderr)
        return 2
    scale = QUICK if args.quick else Scale().scaled(args.scale)
    start = time.perf_counter()
    try:
        run_pipeline(Path(args.out), scale, args.workers, args.seed)
    except (DatasetError, RuntimeError) as err:
        print(f"tawbc-run: error: {err}", file=sys.stderr)
        return 1
    print((Path(args.out) / "report.md").read_text())
    print(f"tawbc-run: done in {time.perf_counter() - start:.0f} s; report {Path(args.out) / 'report.md'}, "
          f"recording {Path(args.out) / 'student_episode.rrd'}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
