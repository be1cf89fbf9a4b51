"""TA-WBC toolkit: simulation, expert rollouts and datasets for terrain-aware whole-body control.

Importing the package registers the gymnasium env ``tawbc/B2Z1-v0`` and points numba's
kernel cache at a directory named by the package's sources (below).
"""

import hashlib
import os
from pathlib import Path

import numba
from gymnasium.envs.registration import register

__version__ = "0.1.0"


def numba_cache_dir(root: Path = Path(__file__).parent) -> Path:
    """numba keys a cached kernel on its own file's timestamp, and compiles the globals it
    reads into it: a kernel reading another module's constant (the trot reads
    ``sim.gait.NOMINAL_FEET``) kept loading with the old value after that module changed.
    Naming the cache by a hash of every source of the package makes any edit start a
    fresh one (about 15 s of compiling). ``NUMBA_CACHE_DIR`` set by the user wins."""
    digest = hashlib.sha1()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "tawbc" / "numba" / digest.hexdigest()[:16]


if not numba.config.CACHE_DIR:  # read when each kernel module is imported, after this
    numba.config.CACHE_DIR = str(numba_cache_dir())

register(id="tawbc/B2Z1-v0", entry_point="tawbc_data.sim.env:B2Z1Env")
