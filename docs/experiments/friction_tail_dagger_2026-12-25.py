"""tawbc-distill with DAgger rollouts that over-sample the friction tail (docs/RESULTS.md, forty-second session).

In each DAgger rollout of this process, with probability SHARE (a coin from the episode's seed), the foot friction the
env draws from its range 0.4-1.2 is mapped linearly into 0.4-TOP instead. The offline datasets, the per-round
held-out check and tawbc-eval are untouched. The labelling experts read the friction the env applied, as always.
Why: slope up's top levels fall at the lowest frictions, where the student pushes as if the friction were average.
More DAgger states there, labelled by pi_l, is the data lever not yet tried. Run the DAgger rollouts in this
process (--workers 1): spawned workers do not see the patch.

Usage: .venv/bin/python docs/experiments/friction_tail_dagger_2026-12-25.py SHARE TOP DISTILL_ARGS...
"""

import sys

import numpy as np

from distill import cli as distill_cli
from tawbc_data import collect
from tawbc_data.sim import env as sim_env

SHARE, TOP = float(sys.argv[1]), float(sys.argv[2])
LOW, HIGH = sim_env.FRICTION_RANGE
_state = {"tail": False}
_apply, _run_episode = sim_env.B2Z1Env._apply_physics_params, collect.run_episode


def _apply_tail(self, friction, payload, strength):
    if _state["tail"]:
        friction = LOW + (friction - LOW) * (TOP - LOW) / (HIGH - LOW)
    _apply(self, friction, payload, strength)


def _run_episode_tail(config, spec):
    _state["tail"] = bool(np.random.default_rng([spec.seed, 4242]).random() < SHARE)
    try:
        return _run_episode(config, spec)
    finally:
        _state["tail"] = False


sim_env.B2Z1Env._apply_physics_params = _apply_tail
collect.run_episode = _run_episode_tail
print(f"friction tail: share {SHARE} of DAgger rollouts at friction {LOW}-{TOP}", flush=True)
sys.exit(distill_cli.main(sys.argv[3:]))
