"""Falls of the driving expert against the collection noise (docs/RESULTS.md, 2026-12-14).

Usage: .venv/bin/python docs/experiments/collection_noise_2026-12-14.py {loco mix | wbc flat}
12 episodes of 20 s (tawbc-collect's episode plan, run seed 11, levels 0-9) per noise level.
"""

import sys

from tawbc_data.collect import CollectConfig, plan_episode, run_episode

driver, terrain = sys.argv[1], sys.argv[2]
for noise in (0.0, 0.02, 0.05):
    c = CollectConfig(driver=driver, terrain=terrain, levels=(0, 9), seed=11, episode_length_s=20.0, action_noise=noise)
    res = [run_episode(c, plan_episode(c, i)) for i in range(12)]
    fell = [(r.spec.terrain, r.spec.level) for r in res if r.meta["fell"]]
    print(f"{driver} on {terrain}, noise {noise} rad: {len(fell)} of 12 fell {fell}", flush=True)
