"""The reach-test log: one row per EE target that ``tawbc-eval --workspace`` (or ``--bottle``) tried.

``reach_tests.parquet`` beside an evaluation's ``metrics.json``. A target counts as reached
when, during the last 0.5 s of its hold, E_eep <= 0.03 m and E_eeo <= 0.2 rad at some frame
(``hit``), and the arm touched nothing and the robot did not fall. V_w is the volume of the
convex hull of the reached targets, in the sampling frame S of the moment each was set
(``target_s_*``); tawbc-report recomputes it from these rows alone. Written atomically.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from tawbc_data import metrics as M
from tawbc_data.dataset.meta import DatasetError, atomic_write_bytes

FILE_NAME = "reach_tests.parquet"
VERSION = 1
MODES = ("standing", "walking", "bottle")
SCHEMA = pa.schema(
    [
        ("policy", pa.string()),
        ("suite", pa.string()),
        ("mode", pa.string()),
        ("terrain", pa.string()),
        ("level", pa.int16()),
        ("seed", pa.int64()),
        *((f"target_s_{a}", pa.float64()) for a in "xyz"),
        *((f"target_w_{a}", pa.float64()) for a in "xyz"),
        ("pos_error", pa.float64()),  # at the target's last frame
        ("rot_error", pa.float64()),
        ("hit", pa.bool_()),
        ("arm_contact", pa.bool_()),
        ("fell", pa.bool_()),
    ],
    metadata={"tawbc.reach_tests": json.dumps({"version": VERSION})},
)


def write(path: str | Path, rows: list[dict]) -> None:
    """All rows of an evaluation, as one atomic file."""
    table = pa.Table.from_pylist(rows, schema=SCHEMA)
    buf = io.BytesIO()
    pq.write_table(table, buf)
    atomic_write_bytes(Path(path), buf.getvalue())


def read(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of one log, checked against the schema; a bad file is one DatasetError."""
    path = Path(path)
    try:
        table = pq.read_table(path)
    except Exception as err:  # pyarrow raises several error types on a damaged file
        raise DatasetError(f"{path}: not a readable reach-test log ({err})") from None
    meta = json.loads((table.schema.metadata or {}).get(b"tawbc.reach_tests", b"{}"))
    if meta.get("version") != VERSION:
        raise DatasetError(f"{path}: reach-test log version {meta.get('version')!r}, this toolkit reads {VERSION}")
    missing = [f.name for f in SCHEMA if f.name not in table.column_names]
    if missing:
        raise DatasetError(f"{path}: reach-test log lacks column(s) {', '.join(missing)}")
    return {name: table.column(name).to_numpy(zero_copy_only=False) for name in SCHEMA.names}


def find(paths) -> list[Path]:
    """Every reach-test log at or under ``paths``."""
    out = []
    for p in map(Path, paths):
        out += [p] if p.is_file() and p.name == FILE_NAME else sorted(p.rglob(FILE_NAME)) if p.is_dir() else []
    return out


def reached(cols: dict[str, np.ndarray]) -> np.ndarray:
    return cols["hit"] & ~cols["arm_contact"] & ~cols["fell"]


def targets_s(cols: dict[str, np.ndarray]) -> np.ndarray:
    return np.stack([cols[f"target_s_{a}"] for a in "xyz"], axis=1)


def workspace(cols: dict[str, np.ndarray], mask: np.ndarray | None = None) -> dict[str, float]:
    """V_w of the rows selected by ``mask``: hull volume of the reached targets, and the counts."""
    mask = np.ones(len(cols["hit"]), dtype=bool) if mask is None else mask
    ok = reached(cols) & mask
    return {"volume": M.convex_hull_volume(targets_s(cols)[ok]), "reached": int(ok.sum()), "targets": int(mask.sum())}
