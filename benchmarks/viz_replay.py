"""Rerun conversion of a 1000-frame episode: bulk columns (send_columns) against frame-by-frame logging.

Collects 20 s episodes (loco on flat ground, no action noise) and takes the longest; builds its scene once (terrain mesh, robot
poses from qpos, ring samples, frames, errors), then writes the same content to an .rrd file
with ``log_scene`` (send_columns) and with ``log_scene_per_frame`` (one log call per entity
and frame). Medians over repeats, then:

    tawbc-viz s per 1000 frames: <scene build + bulk write>
    ratio per-frame/bulk: <value>

Usage: python benchmarks/viz_replay.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from tawbc_data.collect import CollectConfig, collect
from tawbc_data.dataset import load
from viz.scene import episode_scene, log_scene, log_scene_per_frame


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    import rerun as rr

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp) / "ds"
        config = CollectConfig(driver="loco", terrain="flat", levels=(0, 0), seed=0, episode_length_s=20.0, action_noise=0.0)
        collect(config, root, 3, progress=False)
        frames = load(root)
        ep = int(frames.episode_length.argmax())  # the longest of three (1000 frames unless all fell)
        n = int(frames.episode_length[ep])
        times = {"build": [], "bulk": [], "per-frame": []}
        for r in range(args.repeats):
            t0 = time.perf_counter()
            scene = episode_scene(frames, ep)
            times["build"].append(time.perf_counter() - t0)
            for name, fn in (("bulk", log_scene), ("per-frame", log_scene_per_frame)):
                rec = rr.RecordingStream("tawbc-bench", recording_id=f"{name}-{r}")
                rec.save(str(Path(tmp) / f"{name}-{r}.rrd"))
                t0 = time.perf_counter()
                fn(scene, rec)
                rec.flush()
                times[name].append(time.perf_counter() - t0)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"{n} frames, {len(scene.tracks)} per-frame entities, {len(scene.static)} static; medians of {args.repeats} repeats")
    for k, v in med.items():
        print(f"{k:10s} {v:8.3f} s")
    print(f"tawbc-viz s per 1000 frames: {(med['build'] + med['bulk']) * 1000 / n:.2f}")
    print(f"ratio per-frame/bulk: {med['per-frame'] / med['bulk']:.1f}")


if __name__ == "__main__":
    main()
