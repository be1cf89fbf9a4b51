"""Live Rerun streams: each episode's scene sent as soon as a run finishes it.

``LiveStream(target)``: ``""`` spawns a viewer, a ``rerun+http://`` URL connects to one
(``rerun --serve-grpc`` or a viewer already running), anything else is a folder that gets
one ``episode_NNNNNN.rrd`` per episode (for headless machines). Each episode is its own
recording, with the same entities and blueprint as ``tawbc-viz``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tawbc_data.dataset.reader import Frames

APP_ID = "tawbc"


class LiveStream:
    def __init__(self, target: str, name: str):
        self.target, self.name = target, name
        if target and not target.startswith("rerun+http"):
            Path(target).mkdir(parents=True, exist_ok=True)

    def send(self, episode_index: int, columns: dict[str, np.ndarray], episode_meta: dict) -> None:
        import rerun as rr

        from viz.scene import blueprint, episode_scene, log_scene

        n = len(next(iter(columns.values())))
        frames = Frames(dict(columns), np.array([0]), np.array([n]), [episode_meta])
        rec = rr.RecordingStream(APP_ID, recording_id=f"{self.name}-episode-{episode_index}")
        if not self.target:
            rec.spawn()
        elif self.target.startswith("rerun+http"):
            rec.connect_grpc(self.target)
        else:
            rec.save(str(Path(self.target) / f"episode_{episode_index:06d}.rrd"))
        rec.send_blueprint(blueprint())
        log_scene(episode_scene(frames, 0), rec)
        rec.flush()
