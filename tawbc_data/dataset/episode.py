"""One episode's frames as preallocated column arrays, filled step by step."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from tawbc_data.dataset import features as F

# Filled by the writer when it commits the episode (it knows the dataset-wide indices).
WRITER_COLUMNS = frozenset({F.TIMESTAMP, F.FRAME_INDEX, F.EPISODE_INDEX, F.INDEX, F.TASK_INDEX})


class EpisodeBuffer:
    def __init__(self, features: Mapping[str, F.Feature], capacity: int):
        self._cols = {
            name: np.zeros((capacity, *ft.shape) if ft.shape != (1,) else capacity, dtype=ft.dtype)
            for name, ft in features.items()
            if name not in WRITER_COLUMNS
        }
        self.n = 0

    def add(self, values: Mapping[str, object]) -> None:
        """One frame: a value for every feature the buffer holds."""
        if len(values) != len(self._cols):
            missing = sorted(set(self._cols) - set(values))
            unknown = sorted(set(values) - set(self._cols))
            raise ValueError(f"frame lacks features {missing}" if missing else f"frame has unknown features {unknown}")
        i = self.n
        for name, value in values.items():
            self._cols[name][i] = value
        self.n += 1

    def columns(self) -> dict[str, np.ndarray]:
        return {name: col[: self.n] for name, col in self._cols.items()}
