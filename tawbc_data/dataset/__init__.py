"""Collected rollouts as LeRobot v3.0 datasets: feature names, writer, reader, MCAP logs.

The reader and writer (pyarrow, pandas) load on first use, so that collection workers,
which only fill episode buffers, import ``features`` without them.
"""

from __future__ import annotations

import importlib

_LAZY = {
    "DatasetError": "tawbc_data.dataset.meta",
    "Dataset": "tawbc_data.dataset.reader",
    "Frames": "tawbc_data.dataset.reader",
    "find_datasets": "tawbc_data.dataset.reader",
    "load": "tawbc_data.dataset.reader",
    "DatasetWriter": "tawbc_data.dataset.writer",
}


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = sorted(_LAZY)
