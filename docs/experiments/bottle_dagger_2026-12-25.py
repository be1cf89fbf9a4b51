"""tawbc-distill with DAgger rollouts whose standing EE goals are in part the paper's bottle grasps (docs/RESULTS.md,
forty-second session).

In each DAgger rollout of this process, whenever the env draws a new EE goal while the base command is standing, with
probability SHARE the goal is instead a grasp of ``evaluate.bottle_target`` (0.10 m above the ground, 0.55-0.85 m
ahead, gripper down), reached over the usual interval T_i. The offline datasets, the per-round held-out check and
tawbc-eval are untouched. Why: the student falls reaching for such goals, which are rare in its training data.
Run the DAgger rollouts in this process (--workers 1): spawned workers do not see the patch.

Usage: .venv/bin/python docs/experiments/bottle_dagger_2026-12-25.py SHARE DISTILL_ARGS...
"""

import sys

from distill import cli as distill_cli
from tawbc_data import collect
from tawbc_data.evaluate import bottle_target
from tawbc_data.sim import env as sim_env
from tawbc_data.sim.commands import EE_GOAL_INTERVAL

SHARE = float(sys.argv[1])
_state = {"on": False}
_new_goal, _run_episode = sim_env.B2Z1Env._new_goal, collect.run_episode


def _new_goal_bottle(self):
    if _state["on"] and self.base_command.standing and self.np_random.random() < SHARE:
        self.set_ee_goal(*bottle_target(self, self.np_random), EE_GOAL_INTERVAL, 0.0)
    else:
        _new_goal(self)


def _run_episode_bottle(config, spec):
    _state["on"] = True
    try:
        return _run_episode(config, spec)
    finally:
        _state["on"] = False


sim_env.B2Z1Env._new_goal = _new_goal_bottle
collect.run_episode = _run_episode_bottle
print(f"bottle goals: share {SHARE} of the standing goals of DAgger rollouts", flush=True)
sys.exit(distill_cli.main(sys.argv[2:]))
