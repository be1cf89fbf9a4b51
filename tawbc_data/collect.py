"""tawbc-collect: expert rollouts as a LeRobot v3.0 dataset, every frame labelled by both experts.

One policy drives (an expert or a baseline); pi_s (``wbc``) and pi_l (``loco``) label every
frame it visits, whichever drives. The executed action is the driver's mean plus slowly
varying exploration noise (an Ornstein-Uhlenbeck process, logged per frame), the clean
expert means kept as labels: in a prototype, 0.05 rad of it is what made behaviour cloning
work; our experts fall far more often at 0.05 rad (5 of 12 twenty-second episodes on flat
ground for pi_s and on the terrain mix for pi_l, against 1 and 2 of 12 at 0.02 rad and
without noise; docs/RESULTS.md), so the default is 0.02 rad. Episode i is fully determined by (--seed, i): its terrain, level,
env seed and noise, so the dataset is the same for any number of workers, and --resume
after a kill continues exactly where the last committed episode left off.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.metadata
import os
import platform
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from multiprocessing import get_all_start_methods, get_context
from pathlib import Path

import mujoco
import numpy as np

from tawbc_data.dataset import features as F
from tawbc_data.dataset.episode import EpisodeBuffer
from tawbc_data.dataset.meta import PER_EPISODE_ENV_KEYS, DatasetError
from tawbc_data.experts import POLICY_NAMES, is_policy_spec, load_policy, make_policy, policy_exteroception
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim.commands import GOAL_MODES, STANDING_SHARE
from tawbc_data.sim.env import (
    GATE_RULES,
    GATE_RULES_HELP,
    RING_RULES,
    TEACHERS,
    WALKING_GATE_HELP,
    B2Z1Env,
    EnvConfig,
    check_gate,
)
from tawbc_data.sim.mjcf import CONTROL_DT, mjcf_hash
from tawbc_data.sim.observation import EXTERO_MODES
from tawbc_data.sim.replay import course_meta
from tawbc_data.sim.terrain import NUM_LEVELS, TERRAIN_TYPES

LABELLERS = ("wbc", "loco")  # pi_s and pi_l label every frame
# The EE goals each expert was trained with (the paper: FCP sphere for pi_s, FK of random
# arm configurations for pi_l), and the terrain it collects on by default.
GOAL_SAMPLING = {"wbc": "fcp", "blind-wbc": "fcp", "loco": "arm_config", "blind-loco": "arm_config"}
STUDENT_GOAL_SAMPLING = "fcp"  # the student is trained and evaluated with FCP goals
DEFAULT_TERRAIN = {"wbc": "flat", "blind-wbc": "flat", "loco": "mix", "blind-loco": "mix"}
DEFAULT_NOISE_RAD, DEFAULT_NOISE_TAU = 0.02, 0.5
ROBOT_TYPE = "unitree_b2_z1"

LOCO_TROT_HELP = (
    "pi_l's trot settings as a JSON object of experts.trot.TrotParams fields, e.g. '{\"slip_speed\": 0.1}' (the push "
    "from observed slips); pi_l labels, drives and acts on the mixed steps with them (default: its own)"
)


def parse_terrain(terrain: str) -> tuple[str, ...]:
    """The terrain types of ``terrain``: "mix" (all six), one type, or distinct types joined by commas."""
    if terrain == "mix":
        return TERRAIN_TYPES
    types = tuple(terrain.split(","))
    if any(t not in TERRAIN_TYPES for t in types) or len(set(types)) != len(types):
        raise ValueError(
            f"terrain {terrain!r} is unknown or repeats a type; allowed: mix, a type, or distinct types joined by "
            f"commas, of {', '.join(TERRAIN_TYPES)}"
        )
    return types


@dataclass(frozen=True)
class CollectConfig:
    """What determines the episodes of a collection run (stored in meta/tawbc.json)."""

    driver: str  # a registered policy name, or a tawbc-distill run directory
    terrain: str = "mix"  # "mix" (all six types), one type, or types joined by commas (drawn uniformly)
    levels: tuple[int, int] = (0, NUM_LEVELS - 1)
    seed: int = 0
    episode_length_s: float = 20.0
    action_noise: float = DEFAULT_NOISE_RAD  # rad, stationary std of the noise on the joint targets
    noise_tau: float = DEFAULT_NOISE_TAU  # s, its correlation time
    exteroception: str | None = None  # None: what the driver reads (the foot rings; a grid student the grid)
    goal_sampling: str | None = None  # None: the driver's (GOAL_SAMPLING); "base" for ablation d
    standing_share: float = STANDING_SHARE  # of the base commands: standing (more standing reach data when higher)
    bottle_share: float = 0.0  # of the EE goals drawn while standing: the paper's bottle grasps (EnvConfig.bottle_share)
    beta: float = 0.0  # DAgger: per step, the beta expert's mean replaces the driver's with this probability
    gate: str = "paper"  # the rule that picks the gated expert (sim.env.GATE_RULES)
    walking_gate: float = 0.0  # I(s) of walking on quasi-level ground under the "standing" rule (sim.env.gate_rule)
    beta_expert: str = "gated"  # who acts on the mixed steps: the gated expert, or one expert (sim.env.TEACHERS)
    loco_trot: str = ""  # pi_l's trot settings as labeller, driver and beta expert (TrotParams.from_json; "": defaults)

    def __post_init__(self):
        if not is_policy_spec(self.driver):
            raise ValueError(
                f"driver {self.driver!r} is unknown; allowed: {', '.join(POLICY_NAMES)}, or a tawbc-distill run directory"
            )
        if not 0.0 <= self.beta <= 1.0:
            raise ValueError(f"beta {self.beta} is out of range; allowed: 0 to 1")
        check_gate(self.gate, self.walking_gate)
        if self.beta_expert not in TEACHERS:
            raise ValueError(f"beta expert {self.beta_expert!r} is unknown; allowed: {', '.join(TEACHERS)}")
        parse_terrain(self.terrain)
        object.__setattr__(self, "loco_trot", TrotParams.settings_json(self.loco_trot))
        lo, hi = self.levels
        if not 0 <= lo <= hi < NUM_LEVELS:
            raise ValueError(f"levels {lo}-{hi} are out of range; allowed: A-B with 0 <= A <= B <= {NUM_LEVELS - 1}")
        if self.seed < 0:
            raise ValueError(f"seed {self.seed} is out of range; allowed: >= 0")
        if not 0.0 <= self.action_noise <= 0.5:
            raise ValueError(f"action noise {self.action_noise} rad is out of range; allowed: 0 to 0.5")
        if not CONTROL_DT <= self.noise_tau <= 60.0:
            raise ValueError(f"noise correlation time {self.noise_tau} s is out of range; allowed: {CONTROL_DT} to 60")
        needed = policy_exteroception(self.driver)
        if self.exteroception is None:
            object.__setattr__(self, "exteroception", needed)
        elif self.driver not in POLICY_NAMES and self.exteroception != needed:
            raise ValueError(
                f"exteroception {self.exteroception!r} does not match the student of {self.driver}, which reads {needed!r}"
            )
        if self.goal_sampling is None:
            object.__setattr__(self, "goal_sampling", GOAL_SAMPLING.get(self.driver, STUDENT_GOAL_SAMPLING))
        self.env_config(TERRAIN_TYPES[0], 0)  # validates episode_length_s, exteroception and goal_sampling
        if self.gate in RING_RULES and self.exteroception != "rings":
            raise ValueError(f"gate rule {self.gate!r} needs the foot rings (exteroception 'rings')")

    def env_config(self, terrain: str, level: int) -> EnvConfig:
        return EnvConfig(
            terrain=terrain,
            level=level,
            goal_sampling=self.goal_sampling,
            episode_length_s=self.episode_length_s,
            exteroception=self.exteroception,
            standing_share=self.standing_share,
            bottle_share=self.bottle_share,
        )

    @property
    def terrain_types(self) -> tuple[str, ...]:
        """The types episodes are drawn from (uniformly)."""
        return parse_terrain(self.terrain)

    def expert_trot(self, name: str) -> TrotParams | None:
        """The trot settings of expert ``name`` in this run: ``loco_trot`` for pi_l, None (its own) for the others."""
        return TrotParams.from_json(self.loco_trot) if name == "loco" and self.loco_trot else None

    @property
    def driver_name(self) -> str:
        return self.driver if self.driver in POLICY_NAMES else Path(self.driver).name

    def as_json(self) -> dict:
        return {**dataclasses.asdict(self), "levels": list(self.levels)}


def with_defaults(stored: dict | None) -> dict | None:
    """A dataset's stored collect settings, with those added since it was written at their
    defaults (what it was collected with), so that --resume compares like with like."""
    if not isinstance(stored, dict):
        return stored
    defaults = {f.name: f.default for f in dataclasses.fields(CollectConfig) if f.default is not dataclasses.MISSING}
    return {**defaults, **stored}


@dataclass(frozen=True)
class EpisodeSpec:
    index: int
    seed: int  # env reset seed
    terrain: str
    level: int


def plan_episode(config: CollectConfig, index: int) -> EpisodeSpec:
    """Episode ``index`` of the run: a function of (seed, index) alone."""
    rng = np.random.default_rng([config.seed, index])
    types = config.terrain_types
    terrain = types[0] if len(types) == 1 else types[int(rng.integers(len(types)))]  # one type: no draw, as before
    level = int(rng.integers(config.levels[0], config.levels[1] + 1))
    return EpisodeSpec(index, int(rng.integers(2**31)), terrain, level)


class ActionNoise:
    """Ornstein-Uhlenbeck noise in action units: std ``sigma``, correlation time ``tau``."""

    def __init__(self, sigma: float, tau: float, rng: np.random.Generator, dim: int = 12):
        self.a = float(np.exp(-CONTROL_DT / tau))
        self.sigma, self.rng = sigma, rng
        self.x = rng.normal(0.0, sigma, dim) if sigma > 0 else np.zeros(dim)

    def step(self) -> np.ndarray:
        out = self.x.copy()
        if self.sigma > 0:
            self.x = self.a * self.x + np.sqrt(1.0 - self.a**2) * self.rng.normal(0.0, self.sigma, self.x.shape)
        return out


@dataclass
class EpisodeResult:
    spec: EpisodeSpec
    columns: dict[str, np.ndarray]
    task: str
    meta: dict


def task_name(driver: str, terrain: str, level: int) -> str:
    return f"{driver} drives on {terrain} level {level}"


def observed_state(obs: dict, info: dict, env: B2Z1Env) -> dict:
    """The features of a frame that describe the state before the step (no action, labels
    or step results): what tawbc-collect stores and what a live replay shows."""
    d = env.data
    return {
        F.OBS_STATE: obs["proprio"],
        F.OBS_EXTERO: obs["extero"].reshape(-1),
        F.GATE: info["gate"],
        F.BASE_COMMAND: info["base_command"],
        F.EE_GOAL_WORLD: np.concatenate([info["ee_goal_pos"], info["ee_goal_quat"]]),
        F.EE_GOAL_FRAME: np.concatenate([env.goal.end_pos, env.goal.end_quat]),
        F.EE_POSE: np.concatenate([info["ee_pos"], info["ee_quat"]]),
        F.FCP: np.append(info["fcp_normal"], info["fcp_offset"]),
        F.BASE_POSE: np.concatenate([info["base_pos"], info["base_quat"]]),
        F.BASE_VEL: np.concatenate([info["base_lin_vel"], info["base_ang_vel"]]),
        F.FOOT_POS: info["foot_pos"].reshape(-1),
        F.CONTACT: info["contact"],
        F.CONTACT_FORCE: info["contact_forces"].reshape(-1),
        F.TERRAIN_TYPE: TERRAIN_TYPES.index(info["terrain_type"]),
        F.TERRAIN_LEVEL: info["terrain_level"],
        F.PHYSICS: (info["friction"], info["payload"], info["motor_strength"]),
        F.QPOS: d.qpos.copy(),  # the step moves d in place
        F.QVEL: d.qvel.copy(),
    }


def episode_meta(env: B2Z1Env, seed: int, driver: str, fell: bool) -> dict:
    return {
        "seed": seed,
        "driver": driver,
        "terrain": env.config.terrain,
        "level": env.config.level,
        "standing_share": env.config.standing_share,
        "bottle_share": env.config.bottle_share,
        "fell": fell,
        "mjcf_sha256": mjcf_hash(env.course),
        "course": course_meta(env.config.course_spec()),
        "exteroception": env.config.exteroception,
        "physics": env.physics_params,
    }


def run_episode(config: CollectConfig, spec: EpisodeSpec) -> EpisodeResult:
    """Simulate one episode; the driver acts, both experts label every frame."""
    env = B2Z1Env(config.env_config(spec.terrain, spec.level))
    experts = {name: make_policy(name, env.course, trot=config.expert_trot(name)) for name in LABELLERS}
    driver = experts.get(config.driver) or load_policy(config.driver, env.course)
    mix_rng = np.random.default_rng([spec.seed, 11])
    noise = ActionNoise(config.action_noise / env.config.action_scale, config.noise_tau, np.random.default_rng([spec.seed, 7]))
    feats = F.features(config.exteroception)
    buf = EpisodeBuffer(feats, env.max_steps)
    obs, info = env.reset(seed=spec.seed)
    for policy in {id(p): p for p in (*experts.values(), driver)}.values():
        policy.reset(1)
    while True:
        batch = batch_obs([obs])
        labels = {name: p.act(batch, [info]) for name, p in experts.items()}
        mean = labels[config.driver][0][0] if config.driver in labels else driver.act(batch, [info])[0][0]
        if config.beta > 0 and mix_rng.random() < config.beta:  # DAgger mixing: the gated expert (or one) acts
            teacher = config.beta_expert
            if teacher == "gated":
                gate = env.gate_by(config.gate, config.walking_gate)
                if 0 < gate < 1:  # a walking gate: pi_s acts with probability I(s)
                    gate = float(mix_rng.random() < gate)
                teacher = "wbc" if gate else "loco"
            mean = labels[teacher][0][0]
        eps = noise.step()
        frame = {**observed_state(obs, info, env), F.ACTION: mean + eps, F.ACTION_MEAN: mean, F.ACTION_NOISE: eps}
        for name, (m, s) in labels.items():
            frame[F.LABEL_MEAN[name]], frame[F.LABEL_STD[name]] = m[0], s[0]
        obs, reward, terminated, truncated, info = env.step(mean + eps)
        frame[F.REWARD] = reward
        frame[F.REWARD_TERMS] = env.reward_terms
        frame[F.DONE] = terminated or truncated
        frame[F.TERMINATED] = terminated
        frame[F.TRUNCATED] = truncated
        buf.add(frame)
        if terminated or truncated:
            break
    meta = episode_meta(env, spec.seed, config.driver_name, bool(terminated))
    return EpisodeResult(spec, buf.columns(), task_name(config.driver_name, spec.terrain, spec.level), meta)


def dataset_meta(config: CollectConfig) -> dict:
    """The dataset-level part of meta/tawbc.json."""
    env_config = dataclasses.asdict(config.env_config(TERRAIN_TYPES[0], 0))
    for per_episode in PER_EPISODE_ENV_KEYS:
        env_config.pop(per_episode)
    versions = {"python": platform.python_version(), "mujoco": mujoco.__version__, "numpy": np.__version__}
    for package in ("tawbc", "pyarrow", "torch"):
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            versions[package] = None
    return {"fps": F.FPS, "robot_type": ROBOT_TYPE, "env_config": env_config, "collect": config.as_json(), "versions": versions}


# ---------------------------------------------------------------------- runners
class LocalRunner:
    """Episodes in index order, simulated here (1 worker) or by a pool of processes.

    The pool forks where the platform can (start-up in milliseconds instead of the seconds a
    fresh interpreter needs to import MuJoCo, numba and the experts), and its processes
    start before the dataset writer exists: they hold neither its lock nor pyarrow threads.
    """

    def __init__(self, config: CollectConfig, workers: int):
        self.config, self.workers, self.pool = config, workers, None
        if workers > 1:
            # a student driver runs torch, whose thread pools do not survive a fork: spawn then
            forkable = config.driver in POLICY_NAMES and "fork" in get_all_start_methods()
            method = "fork" if forkable else "spawn"
            self.pool = ProcessPoolExecutor(max_workers=workers, mp_context=get_context(method))
            for f in [self.pool.submit(os.getpid) for _ in range(workers)]:
                f.result()

    def results(self, indices: list[int]) -> Iterator[EpisodeResult]:
        if self.pool is None:
            for i in indices:
                yield run_episode(self.config, plan_episode(self.config, i))
            return

        def submit(i):
            return self.pool.submit(run_episode, self.config, plan_episode(self.config, i))

        def wait_some(pending):
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            return [(f, f.result()) for f in done]

        yield from _in_order(submit, indices, 2 * self.workers, wait_some)

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(cancel_futures=True)


class RayRunner:
    """The same episodes as tasks on a Ray cluster: ``address``, or a local one on loopback.

    A task whose worker dies is retried by Ray; the collector commits each index once, in order."""

    def __init__(self, config: CollectConfig, workers: int, address: str | None):
        import ray

        self.config, self.workers, self.ray = config, workers, ray
        self.started = not ray.is_initialized()
        if self.started:
            if address:
                ray.init(address=address, include_dashboard=False, log_to_driver=False)
            else:
                os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
                ray.init(num_cpus=workers, include_dashboard=False, _node_ip_address="127.0.0.1", log_to_driver=False)
        self.task = ray.remote(max_retries=5, retry_exceptions=False)(run_episode)

    def results(self, indices: list[int]) -> Iterator[EpisodeResult]:
        ray = self.ray

        def wait_some(pending):
            done, _ = ray.wait(pending, num_returns=1)
            return [(ref, ray.get(ref)) for ref in done]

        yield from _in_order(
            lambda i: self.task.remote(self.config, plan_episode(self.config, i)), indices, 2 * self.workers, wait_some
        )

    def close(self) -> None:
        if self.started:
            self.ray.shutdown()


def _in_order(submit: Callable, indices: list[int], window: int, wait_some: Callable) -> Iterator[EpisodeResult]:
    """Keep ``window`` episodes in flight; yield results strictly in index order."""
    todo = list(indices)
    pending: dict = {}
    ready: dict[int, EpisodeResult] = {}
    for expected in indices:
        while todo and len(pending) + len(ready) < window:
            i = todo.pop(0)
            pending[submit(i)] = i
        while expected not in ready:
            for handle, result in wait_some(list(pending)):
                ready[pending.pop(handle)] = result
        yield ready.pop(expected)


# ---------------------------------------------------------------------- CLI
def parse_levels(text: str, flag: str = "--levels") -> tuple[int, int]:
    try:
        lo, _, hi = text.partition("-")
        levels = int(lo), int(hi or lo)
    except ValueError:
        raise ValueError(f"{flag} {text!r} is invalid; allowed: A or A-B with 0 <= A <= B <= {NUM_LEVELS - 1}") from None
    if not 0 <= levels[0] <= levels[1] < NUM_LEVELS:
        raise ValueError(f"{flag} {text!r} is out of range; allowed: A or A-B with 0 <= A <= B <= {NUM_LEVELS - 1}")
    return levels


def _parse_noise(text: str) -> tuple[float, float]:
    try:
        scale, _, tau = text.partition(":")
        return float(scale), float(tau) if tau else DEFAULT_NOISE_TAU
    except ValueError:
        raise ValueError(f"--action-noise {text!r} is invalid; allowed: SCALE or SCALE:TAU (rad, s)") from None


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="tawbc-collect", description=__doc__.split("\n\n")[0])
    who = p.add_mutually_exclusive_group(required=True)
    who.add_argument("--expert", metavar="NAME", help=f"the driving policy: one of {', '.join(POLICY_NAMES)}")
    who.add_argument("--policy", metavar="RUN_DIR", help="a tawbc-distill run directory: its student drives")
    p.add_argument("--episodes", type=int, required=True, help="episodes the dataset holds when done (with --resume: in total)")
    p.add_argument("--out", help="dataset folder (default rollouts/<expert or run name>)")
    p.add_argument(
        "--terrain",
        help="a terrain type, types joined by commas (drawn uniformly per episode), or 'mix' (all six; "
        "default: flat for the wbc experts, mix otherwise)",
    )
    p.add_argument("--levels", default=f"0-{NUM_LEVELS - 1}", help="terrain levels A or A-B, drawn uniformly per episode")
    p.add_argument("--seed", type=int, default=0, help="run seed: episode i depends on (seed, i) only")
    p.add_argument("--episode-seconds", type=float, default=20.0, help="episode length in s (default 20)")
    p.add_argument(
        "--action-noise",
        default=f"{DEFAULT_NOISE_RAD}:{DEFAULT_NOISE_TAU}",
        metavar="SCALE[:TAU]",
        help="exploration noise on the driver's joint targets: std in rad, correlation time in s "
        "(default %(default)s; 0 for none)",
    )
    p.add_argument(
        "--exteroception", choices=EXTERO_MODES, help="foot rings or the base-centric grid (ablation b); default: the driver's"
    )
    p.add_argument(
        "--goal-sampling", choices=GOAL_MODES, help="EE goal sampler: fcp, base (ablation d) or arm_config; default: the driver's"
    )
    p.add_argument(
        "--standing-share",
        type=float,
        default=STANDING_SHARE,
        help="share of the base commands that stand still (default %(default)s, the evaluation's); "
        "higher collects more standing reach data",
    )
    p.add_argument(
        "--bottle-share",
        type=float,
        default=0.0,
        help="share of the EE goals drawn while standing that are the paper's bottle grasps, 0.10 m above the ground in "
        "front, most beyond the FCP sphere (fcp goals only; default 0, the paper's sampler alone)",
    )
    p.add_argument(
        "--beta",
        type=float,
        default=0.0,
        help="share of the steps on which the gated expert (pi_s where I(s) = 1, pi_l elsewhere) acts instead of the "
        "driver, as in a DAgger round (default 0; 1: the gated expert drives)",
    )
    p.add_argument(
        "--gate",
        default="paper",
        choices=GATE_RULES,
        help=f"rule of I(s) for the gated expert (default paper). {GATE_RULES_HELP}",
    )
    p.add_argument("--walking-gate", type=float, default=0.0, metavar="W", help=WALKING_GATE_HELP)
    p.add_argument(
        "--beta-expert",
        default="gated",
        choices=TEACHERS,
        help="who acts on the --beta steps: the gated expert (default), or wbc / loco on every state (as in a DAgger "
        "round of the no-distillation ablation e)",
    )
    p.add_argument("--loco-trot", default="", metavar="JSON", help=LOCO_TROT_HELP)
    p.add_argument("--workers", type=int, default=1, help="local processes simulating episodes (default 1)")
    p.add_argument(
        "--ray", nargs="?", const="", default=None, metavar="ADDRESS", help="run on Ray: a local cluster on loopback, or ADDRESS"
    )
    p.add_argument("--mcap", action="store_true", help="also write one MCAP log per episode (Foxglove schemas) under <out>/mcap/")
    p.add_argument("--resume", action="store_true", help="continue an existing dataset of this run up to --episodes")
    p.add_argument(
        "--rerun",
        nargs="?",
        const="",
        default=None,
        metavar="TARGET",
        help="stream each finished episode to Rerun: a spawned viewer, a rerun+http:// URL, or a folder of .rrd files",
    )
    return p


def config_from_args(args: argparse.Namespace) -> CollectConfig:
    if args.expert is not None and args.expert not in POLICY_NAMES:
        raise ValueError(f"--expert {args.expert!r} is unknown; allowed: {', '.join(POLICY_NAMES)}")
    if args.policy is not None and not is_policy_spec(args.policy):
        raise ValueError(f"--policy {args.policy!r} is not a tawbc-distill run directory (run.json and model.safetensors)")
    if args.episodes < 1:
        raise ValueError(f"--episodes {args.episodes} is out of range; allowed: >= 1")
    if args.workers < 1:
        raise ValueError(f"--workers {args.workers} is out of range; allowed: >= 1")
    noise, tau = _parse_noise(args.action_noise)
    return CollectConfig(
        driver=args.expert or args.policy,
        terrain=args.terrain or DEFAULT_TERRAIN.get(args.expert, "mix"),
        levels=parse_levels(args.levels),
        seed=args.seed,
        episode_length_s=args.episode_seconds,
        action_noise=noise,
        noise_tau=tau,
        exteroception=args.exteroception,
        goal_sampling=args.goal_sampling,
        standing_share=args.standing_share,
        bottle_share=args.bottle_share,
        beta=args.beta,
        gate=args.gate,
        walking_gate=args.walking_gate,
        beta_expert=args.beta_expert,
        loco_trot=args.loco_trot,
    )


def collect(
    config: CollectConfig,
    out: Path,
    episodes: int,
    workers: int = 1,
    ray_address: str | None = None,
    resume: bool = False,
    mcap: bool = False,
    progress: bool = True,
    append: bool = False,
    episode_extra: dict | None = None,
    rerun: str | None = None,
) -> dict:
    """Fill the dataset at ``out`` up to ``episodes`` episodes (``resume``: continue a run with
    the same settings), or with ``append`` add ``episodes`` more to any dataset of the same
    schema and env config (DAgger rounds). ``episode_extra`` joins each episode's metadata;
    ``rerun`` streams each committed episode's scene (see viz.live). Returns a summary."""
    from tawbc_data.dataset.writer import DatasetWriter

    meta = dataset_meta(config)
    if (out / "meta" / "info.json").exists() and not (resume or append):
        raise DatasetError(f"{out}: a dataset is already there; pass --resume to continue it, or choose another --out")
    runner = RayRunner(config, workers, ray_address or None) if ray_address is not None else LocalRunner(config, workers)
    try:
        with DatasetWriter(out, F.features(config.exteroception), meta) as writer:
            if resume and with_defaults(writer.meta.get("collect")) != meta["collect"]:
                raise DatasetError(
                    f"{out / 'meta/tawbc.json'}: collected with {writer.meta.get('collect')}, not this run's settings; "
                    "--resume needs the same options"
                )
            start = writer.total_episodes
            target = start + episodes if append else episodes
            live = None
            if rerun is not None:
                from viz.live import LiveStream

                live = LiveStream(rerun, out.name)
            return _fill(writer, runner, list(range(start, target)), target, meta, mcap, progress, episode_extra or {}, live)
    finally:
        runner.close()


def _fill(
    writer, runner, indices: list[int], target: int, meta: dict, mcap: bool, progress: bool, extra: dict, live=None
) -> dict:
    from tqdm import tqdm

    out = writer.root
    results = runner.results(indices)
    frames = falls = 0
    t0 = time.perf_counter()
    bar = tqdm(total=target, initial=target - len(indices), unit="ep", disable=not progress, file=sys.stderr, dynamic_ncols=True)
    for result in results:
        episode_meta = {**result.meta, **extra}
        if mcap:  # before the commit: a committed episode always has its log
            from tawbc_data.dataset.mcap_log import write_episode_mcap

            write_episode_mcap(
                out, writer.total_episodes, result.columns, episode_meta, meta["env_config"]["exteroception"] == "rings"
            )
        index = writer.append_episode(result.columns, result.task, episode_meta)
        if live is not None:
            live.send(index, result.columns, episode_meta)
        frames += len(result.columns[F.ACTION])
        falls += result.meta["fell"]
        rate = frames / max(time.perf_counter() - t0, 1e-9)
        bar.set_postfix_str(f"{rate:.0f} frames/s, {falls} falls")
        bar.update(1)
    bar.close()
    return {
        "dataset": str(out),
        "episodes": writer.total_episodes,
        "new_episodes": len(indices),
        "new_frames": frames,
        "falls": falls,
        "frames_per_s": frames / max(time.perf_counter() - t0, 1e-9),
    }


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        config = config_from_args(args)
    except ValueError as err:
        print(f"tawbc-collect: error: {err}", file=sys.stderr)
        return 2
    out = Path(args.out or Path("rollouts") / config.driver_name)
    try:
        s = collect(config, out, args.episodes, args.workers, args.ray, args.resume, args.mcap, rerun=args.rerun)
    except DatasetError as err:
        print(f"tawbc-collect: error: {err}", file=sys.stderr)
        return 1
    print(
        f"tawbc-collect: {s['dataset']}: {s['episodes']} episodes ({s['new_episodes']} new, {s['new_frames']} frames, "
        f"{s['falls']} falls, {s['frames_per_s']:.0f} frames/s)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
