"""A bolder reach posture for pi_s (docs/RESULTS.md, "A bolder reach posture"; not adopted).

    .venv/bin/python docs/experiments/reach_posture_2026-12-14.py '{"comfort_reach": 0.45, "walking_share": 0.7}'

The argument overrides fields of `ReachPosture` (JSON, '{}' for the defaults). Prints the
standing workspace of 100 reach-test targets (tuning seed 620000) and, over 40 episodes of
12 s on flat level 5 with base and EE commands (tuning seeds from 975000), the falls, the
base pitch range, E_eep and E_v.
"""

from __future__ import annotations

import json
import sys

import numpy as np

import tawbc_data.evaluate as ev
from tawbc_data.dataset import reach_tests
from tawbc_data.experts.wbc import ReachPosture, WbcExpert
from tawbc_data.sim.env import B2Z1Env, EnvConfig


def main() -> None:
    limits = ReachPosture(**json.loads(sys.argv[1]))
    # reach_test builds its policy by name: give it the variant (this script only)
    ev.load_policy = lambda name, course: WbcExpert(course, limits=limits)
    rows = ev.reach_test("wbc", 100, 620000, "standing")
    cols = {k: np.array([r[k] for r in rows]) for k in reach_tests.SCHEMA.names}
    ws = reach_tests.workspace(cols)
    env = B2Z1Env(EnvConfig(terrain="flat", level=5, episode_length_s=12.0))
    policy = WbcExpert(env.course, limits=limits)
    logs = [ev.run_episode(env, policy, 975000 + i) for i in range(40)]
    m = ev.cell_metrics(logs)
    print(
        sys.argv[1],
        f"V_w^s {ws['volume']:.3f} reached {ws['reached']}/100 fell {int(cols['fell'].sum())} "
        f"contact {int(cols['arm_contact'].sum())} | 40 episodes: falls {sum(lg.fell for lg in logs)} "
        f"pitch range {m['pitch_range']:.3f} E_eep {m['E_eep']:.3f} E_v {m['E_v']:.3f}",
    )


if __name__ == "__main__":
    main()
