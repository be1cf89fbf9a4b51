"""tawbc-eval: a policy's metrics on held-out seeds, laid out as the paper reports them.

Protocol (the paper's "Evaluation Metrics" paragraph): per episode the base and EE
commands follow the training distributions and run simultaneously; an episode lasts
``--targets-per-episode`` EE goals (10 by default, T_i = 3 s each). Metrics per terrain
type and level (E_v, E_yaw, E_eep, E_eeo, success, r_c, base pitch range) pool all
frames and contact phases of that cell's episodes; l_ter per type follows from the
per-level success and E_v. With ``--workspace`` the reach tests run (on quasi-level ground
by default, ``--workspace-terrain``/``--workspace-level`` otherwise): targets drawn from
the FCP sphere, each commanded for 1.5 s and held 1.5 s, standing (V_w^s) and walking
(V_w^w); a target counts as reached when, during the last 0.5 s, E_eep <= 0.03 m and
E_eeo <= 0.2 rad with no arm contact. ``--bottle N`` tries N standing grasps 0.10 m above
the ground in front, gripper down (the paper's bottle). ``--mixed-course N`` runs N
episodes of the mixed course (``mixed_course``: reach on flat ground, then slopes, stairs
and steps in a row).

Writes ``metrics.json`` and ``metrics.md`` into ``--out``; with ``--log`` every episode
also goes into the dataset ``<out>/episodes`` (suite ``simple``/``complex``/``mixed``),
and the reach tests always into ``<out>/reach_tests.parquet``: tawbc-report reads both.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from tawbc_data import metrics as M
from tawbc_data.collect import LOCO_TROT_HELP, episode_meta, observed_state, parse_levels, task_name
from tawbc_data.dataset import features as F
from tawbc_data.dataset import reach_tests
from tawbc_data.dataset.episode import WRITER_COLUMNS, EpisodeBuffer
from tawbc_data.experts import POLICY_NAMES, STUDENT_LATENTS, is_policy_spec, load_policy, policy_exteroception
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.experts.trot import TrotParams
from tawbc_data.sim import robot as R
from tawbc_data.sim.commands import (
    EE_GOAL_INTERVAL,
    GOAL_ORIENTATIONS,
    BaseCommand,
    bottle_goal,
    sample_base_command,
    sampling_frame,
)
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.mjcf import CONTROL_DT
from tawbc_data.sim.rotations import geodesic_angle, mat_from_quat, yaw_from_quat
from tawbc_data.sim.terrain import NUM_LEVELS, TERRAIN_TYPES, TILE_SIZE

REACH_MOVE_S, REACH_HOLD_S, REACH_CHECK_S = 1.5, 1.5, 0.5
REACH_MARGIN_S = 0.1
REACH_BLOCK = 25  # targets between restarts of the robot
# what a live replay or a log of an evaluation episode holds (tawbc-eval runs no labelling experts)
_LIVE = (F.OBS_STATE, F.OBS_EXTERO, F.GATE, F.BASE_COMMAND, F.EE_GOAL_WORLD, F.EE_GOAL_FRAME, F.EE_POSE, F.FCP, F.BASE_POSE)
_LIVE += (
    F.BASE_VEL,
    F.FOOT_POS,
    F.CONTACT,
    F.CONTACT_FORCE,
    F.TERRAIN_TYPE,
    F.TERRAIN_LEVEL,
    F.PHYSICS,
    F.QPOS,
    F.QVEL,
    F.REWARD,
)


def log_features(exteroception: str = "rings") -> dict[str, F.Feature]:
    return {k: v for k, v in F.features(exteroception).items() if k in _LIVE or k in WRITER_COLUMNS}


LOG_DIR = "episodes"  # <out>/episodes: the evaluation episodes as a dataset (--log)


@dataclass
class EpisodeLog:
    """What the metrics read from one episode, one entry per frame: the state before each step,
    the frames a ``--log`` dataset holds, so that tawbc-report finds the same numbers in it."""

    base_quat: list = field(default_factory=list)
    lin_vel: list = field(default_factory=list)
    ang_vel: list = field(default_factory=list)
    command: list = field(default_factory=list)
    ee_pos: list = field(default_factory=list)
    ee_quat: list = field(default_factory=list)
    goal_pos: list = field(default_factory=list)
    goal_quat: list = field(default_factory=list)
    foot_force: list = field(default_factory=list)
    foot_pos: list = field(default_factory=list)
    base_pos: list = field(default_factory=list)
    fell: bool = False
    stopped: bool = False  # ended by run_episode's ``stop`` condition
    end_pos: np.ndarray | None = None  # the base position after the last step
    seed: int | None = None  # the seed env.reset got
    physics: dict = field(default_factory=dict)  # the episode's randomised friction, payload, motor strength

    def record(self, info: dict) -> None:
        self.base_pos.append(info["base_pos"])
        self.base_quat.append(info["base_quat"])
        self.lin_vel.append(info["base_lin_vel"])
        self.ang_vel.append(info["base_ang_vel"])
        self.command.append(info["base_command"])
        self.ee_pos.append(info["ee_pos"])
        self.ee_quat.append(info["ee_quat"])
        self.goal_pos.append(info["ee_goal_pos"])
        self.goal_quat.append(info["ee_goal_quat"])
        self.foot_force.append(info["contact_forces"])
        self.foot_pos.append(info["foot_pos"])

    def sums(self) -> dict:
        """``metrics.episode_sums`` of this episode, with its frame count and fall."""
        inputs = {k: getattr(self, k) for keys in M.EPISODE_INPUTS.values() for k in keys}
        return {**M.episode_sums(inputs, 1.0 / CONTROL_DT), "frames": len(self.command), "fell": self.fell}


def run_episode(
    env: B2Z1Env,
    policy,
    seed: int,
    live=None,
    index: int = 0,
    writer=None,
    extra: dict | None = None,
    *,
    reset_options: dict | None = None,
    operator=None,
    stop=None,
    max_steps: int | None = None,
    task: str | None = None,
) -> EpisodeLog:
    """One evaluation episode; with ``live`` (a viz.live.LiveStream) its scene is streamed, with
    ``writer`` (a DatasetWriter of ``log_features``) it is logged, ``extra`` joining its metadata.

    Scripted protocols (the mixed course): ``reset_options`` go to ``env.reset``;
    ``operator(t, info)`` runs before each step (it may set the base command, seen in the next
    observation as any command change); ``stop(info)`` ends the episode after a step (then the
    metadata says ``finished``: stopped without a fall); ``max_steps`` ends it early."""
    obs, info = env.reset(seed=seed, options=reset_options)
    policy.reset(1)
    log = EpisodeLog(seed=seed, physics=dict(env.physics_params))
    capacity = min(max_steps or env.max_steps, env.max_steps)
    logging = live is not None or writer is not None
    buf = EpisodeBuffer(log_features(env.config.exteroception), capacity) if logging else None
    for t in range(capacity):
        if operator is not None:
            operator(t, info)
        mean, _ = policy.act(batch_obs([obs]), [info])
        log.record(info)
        state = observed_state(obs, info, env) if buf is not None else None
        obs, reward, terminated, truncated, info = env.step(mean[0])
        if buf is not None:
            buf.add({**state, F.REWARD: reward})
        log.stopped = stop is not None and bool(stop(info))
        if terminated or truncated or log.stopped:
            break
    log.fell = bool(info["fall"] or info["numerical_instability"])
    log.end_pos = np.asarray(info["base_pos"]).copy()
    if buf is not None:
        meta = {**episode_meta(env, seed, policy.name, log.fell), **(extra or {})}
        if stop is not None:
            meta["finished"] = log.stopped and not log.fell
        columns = buf.columns()
        if writer is not None:
            writer.append_episode(columns, task or task_name(policy.name, env.config.terrain, env.config.level), meta)
        if live is not None:
            live.send(index, columns, meta)
    return log


def cell_metrics(logs: list[EpisodeLog]) -> dict[str, float]:
    """The metrics of a group of episodes (a terrain cell, a mixed-course segment), pooled as
    tawbc-report pools them."""
    m = M.pool(lg.sums() for lg in logs)
    falls = sum(bool(lg.fell) for lg in logs)
    return {
        **{k: m[k] for k in ("E_v", "E_yaw", "E_eep", "E_eeo", "success", "r_c", "pitch_range")},
        # null in metrics.json where a single episode leaves no spread to measure
        **{f"{k}_se": (m[f"{k}_se"] if np.isfinite(m[f"{k}_se"]) else None) for k in M.FRAME_METRICS},
        "episodes": len(logs),
        "falls": falls,
        "success_ci95": list(M.success_interval(len(logs) - falls, len(logs))),
    }


def fallen_episodes(logs: list[EpisodeLog]) -> list[dict]:
    """Each fallen episode's seed, frames and randomised physics (on the hardest cells most falls
    come with the lowest frictions). tawbc-eval's episode seeds are ``--seed`` + 1000 x level +
    index, so ``--levels L --episodes 1 --seed S-1000L`` replays the episode of seed S."""
    return [{"seed": lg.seed, "frames": len(lg.command), **lg.physics} for lg in logs if lg.fell]


def _arm_geoms(model: mujoco.MjModel) -> np.ndarray:
    bodies = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, link.name) for link in R.ARM_LINKS]
    return np.flatnonzero(np.isin(model.geom_bodyid, bodies))


def sphere_target(env: B2Z1Env, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A target of the training distribution: drawn by the env's FCP-sphere sampler."""
    goal = env.goal_sampler.sample(rng, env.g_pos, env.g_rot, env.base_pos, env.base_rot, env.ee_pos, env.ee_rot)
    return env.g_pos + env.g_rot @ goal.end_pos, env.g_rot @ mat_from_quat(goal.end_quat)


def bottle_target(env: B2Z1Env, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A grasp 0.10 m above the ground in front of the robot, the gripper pointing down."""
    return bottle_goal(rng, env.base_pos, env.yaw, env.course.height)


def reach_test(
    policy_name: str,
    n_targets: int,
    seed: int,
    mode: str,
    terrain: str = "flat",
    level: int = 0,
    suite: str = "simple",
    goal_orientation: str = "outward",
    student_latent: str = "deployed",
    loco_trot: TrotParams | None = None,
) -> list[dict]:
    """Reach tests, standing or walking (``mode``), or the bottle grasps: one row per target
    (``dataset.reach_tests``' schema). ``terrain`` is a type or ``mix`` (the types in turn,
    25 targets each); the robot restarts every 25 targets and after a fall."""
    walking = mode == "walking"
    target_fn = bottle_target if mode == "bottle" else sphere_target
    extero = policy_exteroception(policy_name)
    types = list(TERRAIN_TYPES) if terrain == "mix" else [terrain]
    rng = np.random.default_rng(seed)
    steps_move, steps_hold = round(REACH_MOVE_S / CONTROL_DT), round(REACH_HOLD_S / CONTROL_DT)
    check_from = steps_move + steps_hold - round(REACH_CHECK_S / CONTROL_DT)
    rows: list[dict] = []
    env = policy = arm_geoms = info = None
    for i in range(n_targets):
        if i % REACH_BLOCK == 0:  # a fresh robot (and, for a mix, the next terrain type)
            block_terrain = types[(i // REACH_BLOCK) % len(types)]
            config = EnvConfig(
                terrain=block_terrain,
                level=level,
                base_command_interval_s=3600.0,
                episode_length_s=3600.0,
                exteroception=extero,
                goal_orientation=goal_orientation,
            )
            if env is None or env.config != config:
                env = B2Z1Env(config)
                policy = load_policy(policy_name, env.course, student_latent, loco_trot)
                arm_geoms = _arm_geoms(env.model)
        if i % REACH_BLOCK == 0 or info.get("fall"):
            obs, info = env.reset(seed=seed + 1 + i)
            policy.reset(1)
        command = BaseCommand()
        while walking and command.standing:
            command = sample_base_command(rng)
        env.set_base_command(command)
        s_pos, s_rot = sampling_frame(env.g_pos, env.g_rot)
        goal_pos_w, goal_rot_w = target_fn(env, rng)
        # held past the test's last frame: the env draws its next goal when the hold ends, and that
        # goal starts at the EE pose of that moment (an error of zero, which must not count as a hit)
        env.set_ee_goal(goal_pos_w, goal_rot_w, REACH_MOVE_S, REACH_HOLD_S + REACH_MARGIN_S)
        target_s = s_rot.T @ (goal_pos_w - s_pos)
        hit = touched = False
        e_p = e_o = float("nan")
        for t in range(steps_move + steps_hold):
            mean, _ = policy.act(batch_obs([obs]), [info])
            obs, _, terminated, _, info = env.step(mean[0])
            d = env.data
            touched |= bool(np.isin(d.contact.geom[: d.ncon], arm_geoms).any())
            e_p = float(np.linalg.norm(info["ee_pos"] - info["ee_goal_pos"]))
            e_o = float(geodesic_angle(mat_from_quat(info["ee_quat"]), mat_from_quat(info["ee_goal_quat"])))
            if t >= check_from:
                hit |= e_p <= M.REACH_POS_TOL and e_o <= M.REACH_ROT_TOL
            if terminated:
                break
        row = {"policy": policy.name, "suite": suite, "mode": mode, "terrain": block_terrain, "level": level, "seed": seed + i}
        row.update({f"target_s_{a}": float(v) for a, v in zip("xyz", target_s, strict=True)})
        row.update({f"target_w_{a}": float(v) for a, v in zip("xyz", goal_pos_w, strict=True)})
        row.update(pos_error=e_p, rot_error=e_o, hit=bool(hit), arm_contact=touched, fell=bool(info.get("fall")))
        rows.append(row)
    return rows


MIXED_SPEED = 0.5  # m/s along the course row
MIXED_REACH_GOALS = 3  # EE goals of the standing reach segment on the flat tile
# where the reach segment's goals come from: the env's FCP sampler (the protocol so far), or
# the grasps 0.10 m above the ground of --bottle (the paper's long-horizon task starts so)
MIXED_REACH_MODES = ("sphere", "bottle")
STEER_YAW_GAIN, STEER_Y_GAIN, STEER_MAX = 1.5, 0.5, 0.5  # the scripted operator's heading control


def _sub_log(log: EpisodeLog, start: int, stop: int) -> EpisodeLog:
    """Frames [start, stop) of an episode; the fall, if any, belongs to the part it ended in."""
    out = EpisodeLog(fell=log.fell and stop >= len(log.command), stopped=log.stopped, seed=log.seed, physics=log.physics)
    for f in dataclasses.fields(EpisodeLog):
        if f.type == "list":
            setattr(out, f.name, getattr(log, f.name)[start:stop])
    return out


def mixed_course(
    policy_name: str,
    episodes: int,
    seed: int,
    level: int,
    writer=None,
    goal_orientation: str = "outward",
    student_latent: str = "deployed",
    loco_trot: TrotParams | None = None,
    reach_goals: str = "sphere",
) -> dict:
    """The mixed course: standing on the flat tile of the course row ``level``, the robot
    tracks ``MIXED_REACH_GOALS`` EE goals (3 s each) of the FCP sampler (``reach_goals``
    "sphere") or of ``bottle_target``, each reached over ``REACH_MOVE_S`` ("bottle"); then a scripted
    operator walks it along the row (+x) at ``MIXED_SPEED`` across slope up, slope down,
    stairs up, stairs down and steps, steering it back to the row's centre line, while the EE
    goals go on. Success: no fall and the far edge of the last tile reached in time.
    Returns the metrics of the reach segment, of the traverse, and the success."""
    if reach_goals not in MIXED_REACH_MODES:
        raise ValueError(f"mixed-course reach goals {reach_goals!r} are unknown; allowed: {', '.join(MIXED_REACH_MODES)}")
    config = EnvConfig(
        terrain="course",
        level=level,
        episode_length_s=3600.0,
        base_command_interval_s=3600.0,
        exteroception=policy_exteroception(policy_name),
        goal_orientation=goal_orientation,
    )
    env = B2Z1Env(config)
    policy = load_policy(policy_name, env.course, student_latent, loco_trot)
    row = sorted((t for t in env.course.tiles if t.level == level), key=lambda t: t.centre[0])
    if row[0].kind != "flat":
        raise ValueError(f"the course row of level {level} does not start with a flat tile")
    start_x, y_row = row[0].centre
    end_x = row[-1].centre[0] + TILE_SIZE / 2
    reach_steps = round(MIXED_REACH_GOALS * EE_GOAL_INTERVAL / CONTROL_DT)
    max_steps = reach_steps + round(1.5 * (end_x - start_x) / MIXED_SPEED / CONTROL_DT)
    goal_steps = round(EE_GOAL_INTERVAL / CONTROL_DT)
    goal_rng = {}

    def operator(t: int, info: dict) -> None:
        if reach_goals == "bottle" and t < reach_steps and t % goal_steps == 0:
            # held a little past the next goal's step, so that the env's own draw never comes between
            hold = EE_GOAL_INTERVAL - REACH_MOVE_S + REACH_MARGIN_S
            env.set_ee_goal(*bottle_target(env, goal_rng["rng"]), REACH_MOVE_S, hold)
        if t >= reach_steps:  # forward, heading back to the row's centre line
            yaw_ref = -np.clip(STEER_Y_GAIN * (info["base_pos"][1] - y_row), -0.3, 0.3)
            err = np.angle(np.exp(1j * (yaw_from_quat(info["base_quat"]) - yaw_ref)))
            env.set_base_command(BaseCommand(MIXED_SPEED, float(np.clip(-STEER_YAW_GAIN * err, -STEER_MAX, STEER_MAX))))

    reach_logs, walk_logs, done, progress = [], [], [], []
    for i in range(episodes):
        goal_rng["rng"] = np.random.default_rng([seed + i, 17])
        log = run_episode(
            env,
            policy,
            seed + i,
            writer=writer,
            extra={"suite": "mixed"},
            reset_options={"spawn": (start_x, y_row, 0.0), "base_command": (0.0, 0.0)},
            operator=operator,
            stop=lambda info: info["base_pos"][0] >= end_x,
            max_steps=max_steps,
            task=task_name(policy.name, "the mixed course", level),
        )
        n, split = len(log.command), M.first_walking_frame(np.asarray(log.command))  # as tawbc-report splits
        if split > 1:
            reach_logs.append(_sub_log(log, 0, split))
        if n - split > 1:
            walk_logs.append(_sub_log(log, split, n))
        done.append(log.stopped and not log.fell)
        progress.append(float(np.clip((log.end_pos[0] - start_x) / (end_x - start_x), 0.0, 1.0)))
        print(f"mixed course {i + 1}/{episodes}: {'done' if done[-1] else 'fell' if log.fell else 'too slow'}, "
              f"{progress[-1]:.0%} of the way", flush=True)  # fmt: skip
    return {
        "level": level,
        "episodes": episodes,
        "reach_goals": reach_goals,
        "success": float(np.mean(done)),
        "progress": float(np.mean(progress)),
        "reach": cell_metrics(reach_logs),
        "traverse": cell_metrics(walk_logs) if walk_logs else None,
    }


def _parse_levels(text: str) -> list[int]:
    lo, hi = parse_levels(text)
    return list(range(lo, hi + 1))


def _stopped_by(by_level: dict) -> str:
    """What ends a type's l_ter count: the first failing level and why."""
    per_level = {int(lv): (m["success"], m["E_v"]) for lv, m in by_level.items()}
    stop = M.terrain_level_stop(per_level)
    if stop is None:
        return "-"
    m = by_level[str(stop)]
    why = []
    if not m["success"] > M.TRAVERSE_SUCCESS:
        frictions = ", ".join(f"{f['friction']:.2f}" for f in m.get("fallen", []))
        why.append(f"{m['falls']} of {m['episodes']} fell" + (f" (friction {frictions})" if frictions else ""))
    if not m["E_v"] <= M.TRAVERSE_E_V:
        why.append(f"E_v {m['E_v']:.3f}")
    return f"level {stop}: " + ", ".join(why)


def _with_se(m: dict, key: str) -> str:
    """A frame-pooled error to three decimals, with its standard error over episodes where known."""
    se = m.get(f"{key}_se")
    return f"{m[key]:.3f}" + (f" ± {se:.3f}" if se is not None else "")


def _markdown(results: dict) -> str:
    lines = [f"# {results['policy']}: tawbc-eval", "", f"seed {results['seed']}, {results['episodes']} episodes per cell", ""]
    if results.get("student_latent", "deployed") != "deployed":
        lines += [f"the actor on the {results['student_latent']} latent (a diagnostic, not the deployed student)", ""]
    if results.get("loco_trot"):
        lines += [f"pi_l with the trot settings {results['loco_trot']} (not its defaults)", ""]
    lines += ["E_v and E_eep carry their standard error over the cell's episodes (±).", ""]
    lines += ["| terrain | level | E_v (m/s) | E_yaw (rad/s) | E_eep (m) | E_eeo (rad) | success | falls "
              "| success, 95 % interval | r_c (%) | pitch range (rad) |"]  # fmt: skip
    lines += ["| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for terrain, by_level in results["cells"].items():
        for level, m in by_level.items():
            lo, hi = m["success_ci95"]
            lines.append(
                f"| {terrain} | {level} | {_with_se(m, 'E_v')} | {m['E_yaw']:.3f} | {_with_se(m, 'E_eep')} | {m['E_eeo']:.3f} "
                f"| {m['success']:.2f} | {m['falls']} of {m['episodes']} | {lo:.2f}-{hi:.2f} | {m['r_c']:.2f} "
                f"| {m['pitch_range']:.3f} |"
            )
    lines += ["", "| terrain | l_ter | stopped by |", "| --- | --- | --- |"]
    for t, v in results["l_ter"].items():
        lines.append(f"| {t} | {v} | {_stopped_by(results['cells'][t])} |")
    if "V_w_s" in results:
        lines += [
            "",
            f"V_w^s = {results['V_w_s']['volume']:.3f} m^3 ({results['V_w_s']['reached']}/{results['V_w_s']['targets']})",
        ]
        lines += [f"V_w^w = {results['V_w_w']['volume']:.3f} m^3 ({results['V_w_w']['reached']}/{results['V_w_w']['targets']})"]
    if "mixed_course" in results:
        mc = results["mixed_course"]
        goals = "bottle grasps" if mc.get("reach_goals") == "bottle" else "FCP-sphere"
        lines += ["", f"Mixed course (level {mc['level']}, {mc['episodes']} episodes, {goals} reach goals): "
                  f"success {mc['success']:.2f}, {mc['progress']:.0%} of the way on average", ""]  # fmt: skip
        lines += ["| segment | E_v (m/s) | E_yaw (rad/s) | E_eep (m) | E_eeo (rad) | r_c (%) | pitch range (rad) |"]
        lines += ["| --- | --- | --- | --- | --- | --- | --- |"]
        for name in ("reach", "traverse"):
            if mc[name]:
                m = mc[name]
                lines.append(f"| {name} | {_with_se(m, 'E_v')} | {m['E_yaw']:.3f} | {_with_se(m, 'E_eep')} | {m['E_eeo']:.3f} "
                             f"| {m['r_c']:.2f} | {m['pitch_range']:.3f} |")  # fmt: skip
    if "bottle" in results:
        lines += ["", f"grasps 0.10 m above the ground reached: {results['bottle']['reached']}/{results['bottle']['targets']}"]
    return "\n".join(lines) + "\n"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="tawbc-eval", description=__doc__.splitlines()[0])
    parser.add_argument("--policy", required=True, help=f"one of {', '.join(POLICY_NAMES)}, or a tawbc-distill run directory")
    parser.add_argument("--terrain", default="mix", help="a terrain type, or 'mix' for all six (default mix)")
    parser.add_argument("--levels", default="0-9", help="A or A-B (default 0-9)")
    parser.add_argument("--episodes", type=int, default=20, help="episodes per terrain type and level (default 20)")
    parser.add_argument("--seed", type=int, default=10_000, help="first episode seed; keep eval seeds apart from tuning ones")
    parser.add_argument("--targets-per-episode", type=int, default=10, help="EE goals per episode (default 10, 3 s each)")
    parser.add_argument("--workspace", action="store_true", help="also run the reach tests for V_w^s and V_w^w")
    parser.add_argument("--targets", type=int, default=1000, help="reach-test targets (default 1000)")
    parser.add_argument("--workspace-terrain", default="flat", help="terrain of the reach tests: a type or 'mix' (default flat)")
    parser.add_argument("--workspace-level", type=int, default=0, help="terrain level of the reach tests (default 0)")
    parser.add_argument("--bottle", type=int, default=0, help="also try N standing grasps 0.10 m above the ground")
    parser.add_argument(
        "--mixed-course", type=int, default=0, metavar="N", help="also run N episodes of the mixed course (reach, then terrain)"
    )
    parser.add_argument("--mixed-level", type=int, default=4, help="terrain level of the mixed course (default 4)")
    parser.add_argument(
        "--mixed-reach",
        choices=MIXED_REACH_MODES,
        default="sphere",
        help="the mixed course's reach goals: sphere (default, the FCP sampler's) or bottle (grasps 0.10 m above the ground)",
    )
    parser.add_argument(
        "--goal-orientation",
        choices=GOAL_ORIENTATIONS,
        default="outward",
        help="EE goal orientations: outward (default, VBC's) or paper (rpy each U(-pi/2, pi/2) in S)",
    )
    parser.add_argument(
        "--student-latent",
        choices=STUDENT_LATENTS,
        default="deployed",
        help="the latent a student's actor gets: deployed (the history's estimate, default) or privileged (ROA's z^p of "
        "the env's true friction, payload and motor strength: a diagnostic of what the estimate costs, not deployable)",
    )
    parser.add_argument("--loco-trot", default="", metavar="JSON", help=f"{LOCO_TROT_HELP}; with --policy loco only")
    parser.add_argument("--out", required=True, help="output folder for metrics.json and metrics.md")
    parser.add_argument(
        "--log", action="store_true", help="also log every episode as a dataset in <out>/episodes (for tawbc-report)"
    )
    parser.add_argument("--suite", help="name of this evaluation in the logs (default: simple on flat ground, complex otherwise)")
    parser.add_argument(
        "--rerun",
        nargs="?",
        const="",
        default=None,
        metavar="TARGET",
        help="stream each episode to Rerun: a spawned viewer, a rerun+http:// URL, or a folder of .rrd files",
    )
    return parser


def _check_args(args) -> None:
    if not is_policy_spec(args.policy):
        allowed = f"{', '.join(POLICY_NAMES)}, or a tawbc-distill run directory"
        raise ValueError(f"--policy {args.policy!r} is unknown; allowed: {allowed}")
    for flag, value in (("--terrain", args.terrain), ("--workspace-terrain", args.workspace_terrain)):
        if value != "mix" and value not in TERRAIN_TYPES:
            raise ValueError(f"{flag} {value!r} is unknown; allowed: mix, {', '.join(TERRAIN_TYPES)}")
    _parse_levels(args.levels)
    if not 0 <= args.workspace_level < NUM_LEVELS:
        raise ValueError(f"--workspace-level {args.workspace_level} is out of range; allowed: 0 to {NUM_LEVELS - 1}")
    if args.bottle < 0 or args.mixed_course < 0:
        flag, value = ("--bottle", args.bottle) if args.bottle < 0 else ("--mixed-course", args.mixed_course)
        raise ValueError(f"{flag} {value} is out of range; allowed: >= 0")
    if not 0 <= args.mixed_level < NUM_LEVELS:
        raise ValueError(f"--mixed-level {args.mixed_level} is out of range; allowed: 0 to {NUM_LEVELS - 1}")
    if args.episodes < 0:
        raise ValueError(
            f"--episodes {args.episodes} is out of range; allowed: >= 0 (0: only the reach tests or the mixed course)"
        )
    for name in ("targets_per_episode", "targets"):
        if getattr(args, name) < 1:
            raise ValueError(f"--{name.replace('_', '-')} {getattr(args, name)} is out of range; allowed: >= 1")
    if args.student_latent != "deployed" and args.policy in POLICY_NAMES:
        latent = args.student_latent
        raise ValueError(f"--student-latent {latent} is for a tawbc-distill run directory, not the expert {args.policy!r}")
    args.loco_trot = TrotParams.settings_json(args.loco_trot)
    if args.loco_trot and args.policy != "loco":
        raise ValueError(f"--loco-trot sets pi_l's trot: it is for --policy loco, not {args.policy!r}")
    log = Path(args.out) / LOG_DIR
    if args.log and log.exists():
        raise ValueError(f"{log}: an evaluation log is already there; choose another --out or remove it")


def _log_writer(out: Path, args, extero: str):
    from tawbc_data.collect import ROBOT_TYPE
    from tawbc_data.dataset.writer import DatasetWriter

    seconds = args.targets_per_episode * EE_GOAL_INTERVAL
    config = EnvConfig(exteroception=extero, episode_length_s=seconds, goal_orientation=args.goal_orientation)
    env_config = dataclasses.asdict(config)
    for per_episode in ("terrain", "level", "seed"):
        env_config.pop(per_episode)
    keys = ("policy", "student_latent", "loco_trot", "terrain", "levels", "episodes", "seed", "targets_per_episode", "suite")
    evaluate = {k: getattr(args, k) for k in keys}
    meta = {"fps": F.FPS, "robot_type": ROBOT_TYPE, "env_config": env_config, "evaluate": evaluate}
    return DatasetWriter(out / LOG_DIR, log_features(extero), meta)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        _check_args(args)
    except ValueError as err:
        print(f"tawbc-eval: error: {err}", file=sys.stderr)
        return 2
    terrains = list(TERRAIN_TYPES) if args.terrain == "mix" else [args.terrain]
    levels = _parse_levels(args.levels)
    args.suite = args.suite or ("simple" if terrains == ["flat"] else "complex")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seconds = args.targets_per_episode * EE_GOAL_INTERVAL
    results: dict = {"policy": args.policy, "seed": args.seed, "episodes": args.episodes, "suite": args.suite}
    if args.student_latent != "deployed":
        results["student_latent"] = args.student_latent
    if args.loco_trot:
        results["loco_trot"] = args.loco_trot
    loco_trot = TrotParams.from_json(args.loco_trot) if args.loco_trot else None
    results.update(cells={}, l_ter={})
    start = time.perf_counter()
    n_cells, done, episodes_done = len(terrains) * len(levels), 0, 0
    live = None
    if args.rerun is not None:
        from viz.live import LiveStream

        live = LiveStream(args.rerun, f"eval-{Path(args.policy).name}")
    extero = policy_exteroception(args.policy)
    writer = _log_writer(out, args, extero) if args.log else None
    try:
        for terrain in terrains if args.episodes else []:
            results["cells"][terrain] = {}
            for level in levels:
                config = EnvConfig(terrain=terrain, level=level, episode_length_s=seconds, exteroception=extero,
                                   goal_orientation=args.goal_orientation)  # fmt: skip
                env = B2Z1Env(config)
                policy = load_policy(args.policy, env.course, args.student_latent, loco_trot)
                logs = []
                for i in range(args.episodes):
                    seed = args.seed + 1000 * level + i
                    logs.append(run_episode(env, policy, seed, live, episodes_done + i, writer, {"suite": args.suite}))
                episodes_done += len(logs)
                m = {**cell_metrics(logs), "fallen": fallen_episodes(logs)}
                results["cells"][terrain][str(level)] = m
                done += 1
                print(
                    f"[{done}/{n_cells}] {terrain} level {level}: success {m['success']:.2f} E_v {m['E_v']:.3f} "
                    f"r_c {m['r_c']:.1f}% ({time.perf_counter() - start:.0f} s)",
                    flush=True,
                )
            per_level = {int(k): (v["success"], v["E_v"]) for k, v in results["cells"][terrain].items()}
            results["l_ter"][terrain] = M.terrain_level(per_level)
        if args.mixed_course:
            results["mixed_course"] = mixed_course(
                args.policy, args.mixed_course, args.seed + 3, args.mixed_level, writer, args.goal_orientation,
                student_latent=args.student_latent, loco_trot=loco_trot, reach_goals=args.mixed_reach,
            )  # fmt: skip
    finally:
        if writer is not None:
            writer.close()
    rows = []
    where = {"terrain": args.workspace_terrain, "level": args.workspace_level, "suite": args.suite,
             "goal_orientation": args.goal_orientation, "student_latent": args.student_latent,
             "loco_trot": loco_trot}  # fmt: skip
    if args.workspace:
        for key, mode, seed in (("V_w_s", "standing", args.seed), ("V_w_w", "walking", args.seed + 1)):
            rows += (new := reach_test(args.policy, args.targets, seed, mode, **where))
            results[key] = reach_tests.workspace(_columns(new))
    if args.bottle:
        rows += (new := reach_test(args.policy, args.bottle, args.seed + 2, "bottle", **where))
        results["bottle"] = reach_tests.workspace(_columns(new))
    if rows:
        reach_tests.write(out / reach_tests.FILE_NAME, rows)
    (out / "metrics.json").write_text(json.dumps(results, indent=2))
    (out / "metrics.md").write_text(_markdown(results))
    print(f"tawbc-eval: wrote {out / 'metrics.json'} and {out / 'metrics.md'}" + (f", log {out / LOG_DIR}" if writer else ""))
    return 0


def _columns(rows: list[dict]) -> dict[str, np.ndarray]:
    return {k: np.array([r[k] for r in rows]) for k in reach_tests.SCHEMA.names}


if __name__ == "__main__":
    sys.exit(main())
