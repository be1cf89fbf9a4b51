"""numba's kernel cache is named by the package's sources, so that an edit anywhere recompiles."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numba

import tawbc_data
from tawbc_data import numba_cache_dir


def test_the_cache_directory_follows_every_source(tmp_path):
    root = tmp_path / "tawbc_data"
    shutil.copytree(Path(tawbc_data.__file__).parent, root, ignore=shutil.ignore_patterns("__pycache__"))
    before = numba_cache_dir(root)
    assert before == numba_cache_dir(root)  # stable
    # a constant of one module that a kernel of another reads (the trot reads gait.NOMINAL_FEET)
    gait = root / "sim" / "gait.py"
    gait.write_text(gait.read_text().replace("RESTEP_DISTANCE = 0.08", "RESTEP_DISTANCE = 0.09"))
    assert numba_cache_dir(root) != before


def test_the_package_points_numba_at_it():
    """Unless the user set NUMBA_CACHE_DIR, which wins."""
    expected = os.environ.get("NUMBA_CACHE_DIR") or str(numba_cache_dir())
    assert numba.config.CACHE_DIR == expected
