"""tawbc-viz: replay a logged episode in Rerun, with the foot rings, the FCP and the EE goals.

Reads any dataset the toolkit writes (DAgger rounds included) and writes a recording
(``--out FILE.rrd``, open it with ``rerun FILE.rrd``), or shows it in a spawned viewer
(``--spawn``) or serves it to a web viewer (``--serve``; Rerun binds its servers on all
interfaces, so use it on a trusted network only).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tawbc_data.dataset import DatasetError

APP_ID = "tawbc"


def record_episode(dataset: str | Path, episode: int, out: Path | None = None, rec=None):
    """Build the recording of ``episode`` of ``dataset``; save it to ``out`` if given."""
    import rerun as rr

    from tawbc_data.dataset import load
    from viz.scene import blueprint, episode_scene, log_scene

    frames = load(dataset)
    if not 0 <= episode < len(frames.episode_length):
        raise DatasetError(f"{dataset}: has no episode {episode} (it holds {len(frames.episode_length)})")
    if rec is None:
        rec = rr.RecordingStream(APP_ID, recording_id=f"{Path(dataset).name}-episode-{episode}")
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        rec.save(str(out))
    rec.send_blueprint(blueprint())
    log_scene(episode_scene(frames, episode), rec)
    return rec


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="tawbc-viz", description=__doc__.split("\n\n")[0])
    p.add_argument("dataset", help="a dataset folder (as tawbc-collect or tawbc-distill writes it)")
    p.add_argument("--episode", type=int, default=0, help="episode index (default 0)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--out", help="write the recording to this .rrd file (default <dataset>/episode_<I>.rrd)")
    where.add_argument("--spawn", action="store_true", help="show it in a new Rerun viewer")
    where.add_argument(
        "--serve",
        action="store_true",
        help="serve it over gRPC (port 9876) with a web viewer (port 9090); Rerun binds these on all interfaces",
    )
    args = p.parse_args(argv)
    try:
        import rerun as rr

        if args.spawn or args.serve:
            rec = rr.RecordingStream(APP_ID)
            if args.spawn:
                rec.spawn()
            else:
                url = rec.serve_grpc(server_memory_limit="1GB")
                rr.serve_web_viewer(open_browser=False, connect_to=url)
            record_episode(args.dataset, args.episode, rec=rec)
            if args.serve:
                print(f"tawbc-viz: serving {url} and a web viewer on port 9090; Ctrl-C to stop", file=sys.stderr)
                import time

                while True:
                    time.sleep(1)
        else:
            out = Path(args.out) if args.out else Path(args.dataset) / f"episode_{args.episode:06d}.rrd"
            record_episode(args.dataset, args.episode, out)
            print(f"tawbc-viz: wrote {out} (open it with: rerun {out})")
    except DatasetError as err:
        print(f"tawbc-viz: error: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
