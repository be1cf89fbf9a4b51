"""SIGKILL of tawbc-collect at random moments leaves every committed episode and nothing else."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from lerobot_compat import lerobot_dataset_class

from tawbc_data.dataset import load

TRIALS = 12
ARGS = ["--expert", "wbc", "--terrain", "mix", "--levels", "0-3", "--seed", "11", "--episode-seconds", "1", "--episodes", "8"]


def _collect(out, *extra) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "tawbc_data.collect", *ARGS, "--out", str(out), *extra]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _committed(root) -> int:
    try:
        return json.loads((root / "meta" / "info.json").read_text())["total_episodes"]
    except (OSError, ValueError):
        return 0


@pytest.mark.slow
def test_kills_at_random_moments_leave_a_loadable_prefix_that_resumes_exactly(tmp_path):
    reference = tmp_path / "reference"
    assert _collect(reference).wait(timeout=300) == 0
    ref = load(reference)
    LeRobotDataset = lerobot_dataset_class()
    rng = np.random.default_rng(0)
    committed_counts = []
    for trial in range(TRIALS):
        out = tmp_path / f"trial{trial}"
        proc = _collect(out)
        # spread the kills over the run: after the k-th commit (k = 0: during start-up), plus
        # a random share of the last interval between commits, so that the kill lands inside the
        # next episode's simulation, writing or commit on a fast host as on a slow one (a fixed
        # 0-0.3 s ran past the last commit on a fast host)
        target = trial % 8
        seen, last_commit, interval = 0, time.monotonic(), 0.3
        while target and seen < target and proc.poll() is None:
            now_seen = _committed(out)
            if now_seen > seen:
                now = time.monotonic()
                interval, last_commit, seen = min(now - last_commit, 0.3), now, now_seen
            time.sleep(0.002)
        time.sleep(rng.uniform(0.0, interval) if target else rng.uniform(0.5, 2.5))
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        if (out / "meta" / "info.json").exists():
            got = load(out)
            n_eps = len(got.episode_length)
            n = len(got)
            assert got.episode_length.tolist() == ref.episode_length[:n_eps].tolist()
            for name in ref.columns:
                np.testing.assert_array_equal(got[name], ref[name][:n], err_msg=f"trial {trial}: {name}")
            lr = LeRobotDataset(f"local/trial{trial}", root=str(out.resolve()))
            assert len(lr) == n and lr.num_episodes == n_eps
            np.testing.assert_array_equal(lr[n - 1]["action"].numpy(), ref["action"][n - 1])
        else:
            n_eps = 0
        committed_counts.append(n_eps)
        assert _collect(out, "--resume").wait(timeout=300) == 0
        resumed = load(out)
        for name in ref.columns:
            np.testing.assert_array_equal(resumed[name], ref[name], err_msg=f"trial {trial} resumed: {name}")
    # the kills landed at different stages of the run
    assert len(set(committed_counts)) >= 4, committed_counts
