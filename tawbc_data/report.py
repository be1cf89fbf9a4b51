"""tawbc-report: the paper's metrics and tables from logged episodes, without re-simulating.

Reads datasets (tawbc-collect's, DAgger rounds', ...) and computes, grouped by the policy
that drove each episode, per terrain type and level: E_v, E_yaw, E_eep, E_eeo (frame-pooled,
per-frame errors from the logged state), r_c (contact phases from the logged foot forces and
foot velocities), base pitch range (per episode, averaged), success (episodes without a
fall) and l_ter per type. Writes ``report.md`` (a Table II-like summary per policy and the
per-cell table), ``cells.csv``, ``table.csv`` and PNG plots (success against terrain level
per type; tracking-error distributions; base pitch over time).

Frame t of a dataset holds the state before step t; the per-frame errors are taken there,
and a foot's velocity over step t from frames t and t + 1 (so an episode's last frame has
none), which is why figures can differ slightly from tawbc-eval's on the same episodes.
A metric whose features a dataset lacks is reported as missing, naming the feature; the
others are still computed.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from tawbc_data import metrics as M
from tawbc_data import paper
from tawbc_data.dataset import DatasetError, find_datasets, reach_tests
from tawbc_data.dataset import features as F
from tawbc_data.sim import robot as R
from tawbc_data.sim.terrain import TERRAIN_TYPES

METRIC_FEATURES = {
    "E_v": (F.BASE_POSE, F.BASE_VEL, F.BASE_COMMAND),
    "E_yaw": (F.BASE_POSE, F.BASE_VEL, F.BASE_COMMAND),
    "E_eep": (F.EE_POSE, F.EE_GOAL_WORLD),
    "E_eeo": (F.EE_POSE, F.EE_GOAL_WORLD),
    "r_c": (F.CONTACT_FORCE, F.FOOT_POS),
    "pitch_range": (F.BASE_POSE,),
}
COLUMNS = ("success", "E_v", "E_yaw", "E_eep", "E_eeo", "r_c", "pitch_range")


def episode_records(paths: list[str | Path]) -> tuple[list[dict], list[str]]:
    """One record per logged episode (sums to pool later), and the problems found."""
    from tawbc_data.dataset import Dataset

    records, problems = [], []
    roots = []
    for p in paths:
        try:
            roots += find_datasets(p)
        except DatasetError:
            if not reach_tests.find([p]):  # an evaluation without --log still has its reach tests
                raise
    datasets = [Dataset(root) for root in roots]
    check_versions(datasets)
    for ds in datasets:
        root = ds.root
        available = set(ds.features)
        computable = [m for m, need in METRIC_FEATURES.items() if all(f in available for f in need)]
        for m, need in METRIC_FEATURES.items():
            if m not in computable:
                missing = [f for f in need if f not in available]
                problems.append(f"{root / 'meta/info.json'}: {m} not computed: feature(s) {', '.join(missing)} missing")
        names = sorted({f for m in computable for f in METRIC_FEATURES[m]})
        cols = ds.read(names) if names else {}
        entries = ds.meta.get("episodes", [])
        for e in range(ds.total_episodes):
            start, n = int(ds.episodes["dataset_from_index"][e]), int(ds.episodes["length"][e])
            meta = entries[e] if e < len(entries) else {}
            c = {k: v[start : start + n].astype(np.float64) for k, v in cols.items()}
            rec = {"dataset": str(root), "episode": e, "frames": n, "driver": meta.get("driver", "unknown")}
            rec.update(terrain=meta.get("terrain", "unknown"), level=meta.get("level", -1), fell=bool(meta.get("fell", False)))
            rec["suite"] = suite_of(meta)
            rec.update(_episode_sums(c))
            if rec["suite"] == "mixed" and F.BASE_COMMAND in c:
                rec["segments"] = _mixed_segments(c, rec, bool(meta.get("finished", False)))
            records.append(rec)
    return records, problems


def _mixed_segments(c: dict[str, np.ndarray], rec: dict, finished: bool) -> dict:
    """A mixed-course episode as its two segments: the standing reach (the frames before the
    first walking command) and the traverse (the rest)."""
    split, total = M.first_walking_frame(c[F.BASE_COMMAND]), len(c[F.BASE_COMMAND])
    out = {}
    for name, part in (("reach", slice(0, split)), ("traverse", slice(split, total))):
        sub = {k: v[part] for k, v in c.items()}
        n = len(sub[F.BASE_COMMAND])
        if n > 1:  # the fall, if any, belongs to the segment the episode ended in
            out[name] = {**_episode_sums(sub), "frames": n, "fell": rec["fell"] and part.stop == total}
    out["finished"] = finished
    return out


def mixed_markdown(records: list[dict], labels: dict[str, str]) -> str:
    """The mixed course per policy: success (the far end reached without a fall), the reach
    segment's EE tracking, the traverse's tracking and contacts."""
    by = defaultdict(list)
    for r in records:
        if "segments" in r:
            by[r["driver"]].append(r["segments"])
    if not by:
        return ""
    lines = ["## The mixed course (reach on flat ground, then slopes, stairs and steps)", ""]
    lines += ["| method | policy | episodes | success | reach E_eep (m) | reach E_eeo (rad) | traverse E_v (m/s) "
              "| traverse E_yaw (rad/s) | traverse E_eep (m) | traverse E_eeo (rad) | traverse r_c (%) |"]  # fmt: skip
    lines += ["|" + " --- |" * 11]
    for driver, segs in sorted(by.items()):
        reach = M.pool([s["reach"] for s in segs if "reach" in s])
        walk = M.pool([s["traverse"] for s in segs if "traverse" in s])
        success = float(np.mean([s["finished"] for s in segs]))
        cells = [
            _fmt(v)
            for v in (reach["E_eep"], reach["E_eeo"], walk["E_v"], walk["E_yaw"], walk["E_eep"], walk["E_eeo"], walk["r_c"])
        ]
        lines.append(f"| {labels.get(driver, driver)} | {driver} | {len(segs)} | {success:.2f} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def suite_of(meta: dict) -> str:
    """The evaluation an episode belongs to: tawbc-eval logs name it; other episodes count as
    ``simple`` on flat ground and ``complex`` elsewhere."""
    return meta.get("suite") or ("simple" if meta.get("terrain") == "flat" else "complex")


def check_versions(datasets) -> None:
    """Datasets of different format versions are not pooled: one error naming two of them."""
    seen: dict[tuple, Path] = {}
    for ds in datasets:
        version = (ds.info.get("codebase_version"), ds.meta.get("version"))
        seen.setdefault(version, ds.root)
        if len(seen) > 1:
            (va, a), (vb, b) = list(seen.items())[:2]
            raise DatasetError(
                f"{b / 'meta/tawbc.json'}: schema version {vb[0]} / tawbc {vb[1]}, but {a / 'meta/tawbc.json'} has "
                f"{va[0]} / tawbc {va[1]}; no metric is computed across format versions: report them separately"
            )


def reach_records(paths: list[str | Path]) -> dict[tuple[str, str, str], dict[str, np.ndarray]]:
    """Every reach-test log under ``paths``, as columns per (policy, suite, mode)."""
    groups: dict[tuple[str, str, str], list[dict]] = defaultdict(list)
    for path in reach_tests.find(paths):
        cols = reach_tests.read(path)
        keys = np.stack([cols["policy"], cols["suite"], cols["mode"]], axis=1)
        for key in {tuple(k) for k in keys.tolist()}:
            mask = np.all(keys == np.array(key, dtype=object), axis=1)
            groups[key].append({k: v[mask] for k, v in cols.items()})
    return {k: {c: np.concatenate([p[c] for p in parts]) for c in reach_tests.SCHEMA.names} for k, parts in groups.items()}


# the dataset features episode_sums reads as each of its inputs: (feature, columns)
_SUM_INPUTS = {
    "base_quat": (F.BASE_POSE, slice(3, 7)),
    "lin_vel": (F.BASE_VEL, slice(0, 3)),
    "ang_vel": (F.BASE_VEL, slice(3, 6)),
    "command": (F.BASE_COMMAND, slice(None)),
    "ee_pos": (F.EE_POSE, slice(0, 3)),
    "ee_quat": (F.EE_POSE, slice(3, 7)),
    "goal_pos": (F.EE_GOAL_WORLD, slice(0, 3)),
    "goal_quat": (F.EE_GOAL_WORLD, slice(3, 7)),
    "foot_pos": (F.FOOT_POS, slice(None)),
    "foot_force": (F.CONTACT_FORCE, slice(None)),
}


def _episode_sums(c: dict[str, np.ndarray]) -> dict:
    """``metrics.episode_sums`` of one episode's columns (those read: the computable metrics')."""
    return M.episode_sums({k: c[feature][:, cols] for k, (feature, cols) in _SUM_INPUTS.items() if feature in c}, F.FPS)


def mcap_records(paths: list[str | Path]) -> tuple[list[dict], list[str]]:
    """The same records from MCAP logs (tawbc-collect --mcap): the /metrics channel holds the
    per-frame errors, pitch, foot positions and forces, the metadata record the episode."""
    from mcap.reader import make_reader

    from tawbc_data.dataset.mcap_log import EPISODE_METADATA

    files = sorted(f for p in paths for f in ([Path(p)] if Path(p).is_file() else Path(p).rglob("*.mcap")))
    if not files:
        raise DatasetError(f"{', '.join(map(str, paths))}: holds no MCAP log (*.mcap)")
    records = []
    for path in files:
        try:
            with open(path, "rb") as f:
                reader = make_reader(f)
                meta = next((json.loads(m.metadata["json"]) for m in reader.iter_metadata() if m.name == EPISODE_METADATA), None)
                rows = [json.loads(msg.data) for _, _, msg in reader.iter_messages(topics=["/metrics"])]
        except Exception as err:  # the mcap reader raises its own error types on a damaged file
            raise DatasetError(f"{path}: not a readable MCAP log ({err})") from None
        if meta is None or not rows:
            raise DatasetError(f"{path}: lacks the {EPISODE_METADATA} metadata or the /metrics channel")
        n = len(rows)
        table = {key: np.array([r[key] for r in rows], dtype=np.float64) for key in rows[0]}
        col = table.__getitem__
        feet = np.stack([np.stack([col(f"foot_{leg}_{a}") for a in "xyz"], -1) for leg in R.LEGS], 1)
        force = np.stack([np.stack([col(f"force_{leg}_{a}") for a in "xyz"], -1) for leg in R.LEGS], 1)
        rec = {"dataset": str(path), "episode": meta["episode_index"], "frames": n, "driver": meta.get("driver", "unknown")}
        rec.update(terrain=meta.get("terrain", "unknown"), level=meta.get("level", -1), fell=bool(meta.get("fell", False)))
        rec["suite"] = suite_of(meta)
        rec.update({f"sum_{m}": float(col(m).sum()) for m in M.FRAME_METRICS})
        rec.update(M.episode_sums({"foot_pos": feet, "foot_force": force}, F.FPS))  # the contact phases
        rec["pitch"] = col("pitch")
        rec["pitch_range"] = M.pitch_range(rec["pitch"])
        records.append(rec)
    return records, []


def tables(records: list[dict]) -> dict:
    """{driver: {"all": pooled, "cells": {terrain: {level: pooled}}, "l_ter": {terrain: l}}}."""
    by = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    for r in records:
        by[r["driver"]][r["terrain"]][r["level"]].append(r)
    out = {}
    for driver, terrains in by.items():
        cells = {t: {lv: M.pool(rs) for lv, rs in sorted(levels.items())} for t, levels in terrains.items()}
        l_ter = {t: M.terrain_level({lv: (m["success"], m["E_v"]) for lv, m in c.items()}) for t, c in cells.items()}
        every = [r for r in records if r["driver"] == driver]
        out[driver] = {"all": M.pool(every), "cells": cells, "l_ter": l_ter}
    return out


SUITES = ("simple", "complex")
WORKSPACE_KEYS = {"standing": "V_w_s", "walking": "V_w_w"}


def method_rows(records: list[dict], reach: dict, suite: str) -> dict[str, dict]:
    """{driver: the paper's columns} over one suite's episodes and reach tests. l_ter is the
    mean over the suite's terrain types other than flat (the paper's single figure per method;
    a type where level 0 already fails counts -1)."""
    rows: dict[str, dict] = {}
    for driver, d in tables([r for r in records if r["suite"] == suite]).items():
        row = {k: d["all"][k] for k in COLUMNS}
        types = [t for t in d["l_ter"] if t != "flat"]
        row["l_ter"] = float(np.mean([d["l_ter"][t] for t in types])) if types else None
        row["l_ter_types"] = {t: d["l_ter"][t] for t in types}
        row["episodes"] = d["all"]["episodes"]
        rows[driver] = row
    for (driver, s, mode), cols in reach.items():
        if s == suite and mode in WORKSPACE_KEYS:
            w = reach_tests.workspace(cols)
            row = rows.setdefault(driver, {})
            row[WORKSPACE_KEYS[mode]] = w["volume"]
            row[f"{WORKSPACE_KEYS[mode]}_reached"] = f"{w['reached']}/{w['targets']}"
    return rows


def _cell(ours, theirs) -> str:
    text = "-" if ours is None else _fmt(float(ours))
    return text if theirs is None else f"{text} ({theirs:g})"


def paper_markdown(records: list[dict], reach: dict, labels: dict[str, str]) -> tuple[str, dict]:
    """Table II (simple and complex) and Table III (ablations, complex) in the paper's layout:
    each cell is ours, the paper's figure in brackets. Also returns the rows, for the CSV."""
    lines = ["## Table II layout: simple and complex terrain", ""]
    lines += ["Each cell: ours (the paper's). Methods by `--label` (defaults in `tawbc_data/paper.py`).", ""]
    cols2 = paper.TABLE2_COLUMNS
    lines += ["| terrain | method | policy | " + " | ".join(paper.COLUMN_TITLES[c] for c in cols2) + " | success |"]
    lines += ["|" + " --- |" * (len(cols2) + 4)]
    out: dict = {}
    for suite in SUITES:
        rows = method_rows(records, reach, suite)
        out[suite] = rows
        reported = paper.TABLE2[suite]
        order = sorted(rows, key=lambda d: (list(reported).index(labels.get(d, d)) if labels.get(d, d) in reported else 99, d))
        for driver in order:
            row, theirs = rows[driver], reported.get(labels.get(driver, driver), {})
            cells = [_cell(row.get(c), theirs.get(c)) for c in cols2]
            lines.append(f"| {suite} | {labels.get(driver, driver)} | {driver} | " + " | ".join(cells)
                         + f" | {_fmt(row.get('success', float('nan')))} |")  # fmt: skip
    lines += ["", "## Table III layout: ablations over complex terrain", ""]
    cols3 = paper.TABLE3_COLUMNS
    lines += ["| method | policy | " + " | ".join(paper.COLUMN_TITLES[c] for c in cols3) + " | success |"]
    lines += ["|" + " --- |" * (len(cols3) + 3)]
    rows = out["complex"]
    for method in paper.TABLE3:
        for driver in sorted(d for d in rows if labels.get(d, d) == method):
            cells = [_cell(rows[driver].get(c), paper.TABLE3[method][c]) for c in cols3]
            lines.append(
                f"| {method} | {driver} | " + " | ".join(cells) + f" | {_fmt(rows[driver].get('success', float('nan')))} |"
            )
    lines += ["", "Ablations: " + "; ".join(f"{k} {v}" for k, v in paper.ABLATIONS.items()) + ".", ""]
    return "\n".join(lines), out


def write_paper_csv(rows: dict, labels: dict[str, str], out: Path) -> None:
    keys = ("V_w_s", "V_w_w", "l_ter", *COLUMNS, "episodes", "V_w_s_reached", "V_w_w_reached")
    with open(out / "paper_tables.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["suite", "method", "policy", *keys])
        for suite, by_driver in rows.items():
            for driver, row in sorted(by_driver.items()):
                w.writerow([suite, labels.get(driver, driver), driver, *(row.get(k, "") for k in keys)])


def hull_plot(reach: dict, labels: dict[str, str], out: Path) -> list[Path]:
    """Reached EE targets (sampling frame S) and their convex hulls, side (x-z) and top (x-y)
    views, standing and walking, one figure per suite."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy.spatial import ConvexHull, QhullError

    paths = []
    for suite in SUITES:
        modes = [m for m in WORKSPACE_KEYS if any(k[1] == suite and k[2] == m for k in reach)]
        if not modes:
            continue
        fig, axes = plt.subplots(len(modes), 2, figsize=(9, 3.6 * len(modes)), squeeze=False)
        for row, mode in enumerate(modes):
            for (driver, s, m), cols in sorted(reach.items()):
                if s != suite or m != mode:
                    continue
                pts = reach_tests.targets_s(cols)[reach_tests.reached(cols)]
                label = f"{labels.get(driver, driver)}: {reach_tests.workspace(cols)['volume']:.3f} m^3"
                for ax, (i, j) in zip(axes[row], ((0, 2), (0, 1)), strict=True):
                    (line,) = ax.plot(pts[:, i], pts[:, j], ".", ms=3, alpha=0.6, label=label)
                    if len(pts) >= 3:
                        try:
                            hull = ConvexHull(pts[:, [i, j]])
                        except QhullError:
                            continue
                        ring = np.append(hull.vertices, hull.vertices[0])
                        ax.plot(pts[ring, i], pts[ring, j], "-", color=line.get_color(), lw=1)
            for ax, (x, y) in zip(axes[row], (("x", "z"), ("x", "y")), strict=True):
                ax.set_xlabel(f"{x} in S (m)")
                ax.set_ylabel(f"{y} in S (m)")
                ax.set_aspect("equal", adjustable="datalim")
                ax.set_title(f"{suite}, {mode}: reached targets, {'side' if y == 'z' else 'top'} view")
            _legend(axes[row][0])
        fig.tight_layout()
        paths.append(out / f"reach_hulls_{suite}.png")
        fig.savefig(paths[-1], dpi=90)
        plt.close(fig)
    return paths


def _fmt(v) -> str:
    return "n/a" if isinstance(v, float) and np.isnan(v) else (f"{v:.3f}" if isinstance(v, float) else str(v))


def by_suite(records: list[dict]) -> dict[str, dict]:
    """``tables`` of each suite's episodes: {suite: {driver: ...}}."""
    suites = sorted({r["suite"] for r in records}, key=lambda x: (SUITES.index(x) if x in SUITES else 9, x))
    return {suite: tables([r for r in records if r["suite"] == suite]) for suite in suites}


def markdown(result: dict[str, dict], problems: list[str], sources: list[str]) -> str:
    """The summary per policy and the per-cell table, per suite (``by_suite``'s result)."""
    lines = ["# tawbc-report", "", "Datasets: " + ", ".join(f"`{s}`" for s in sources), ""]
    if problems:
        lines += ["Problems:", *[f"- {p}" for p in problems], ""]
    drivers = [d for suite in result.values() for d in suite.values()]
    types = [t for t in TERRAIN_TYPES if any(t in d["l_ter"] for d in drivers)]
    lines += ["## Summary per policy and suite (tracking, contacts, posture, traversal)", ""]
    head = "| policy | suite | episodes | success | E_v (m/s) | E_yaw (rad/s) | E_eep (m) | E_eeo (rad) | r_c (%) "
    head += "| pitch range (rad) | "
    lines += [head + " | ".join(f"l_ter {t}" for t in types) + " |"]
    lines += ["|" + " --- |" * (10 + len(types))]
    for suite, tabs in result.items():
        for driver, d in sorted(tabs.items()):
            a = d["all"]
            lines.append(f"| {driver} | {suite} | {a['episodes']} | " + " | ".join(_fmt(a[k]) for k in COLUMNS) + " | "
                         + " | ".join(str(d["l_ter"].get(t, "")) for t in types) + " |")  # fmt: skip
    lines += ["", "## Per terrain type and level", ""]
    lines += ["| policy | suite | terrain | level | episodes | " + " | ".join(COLUMNS) + " |"]
    lines += ["|" + " --- |" * (5 + len(COLUMNS))]
    for suite, tabs in result.items():
        for driver, d in sorted(tabs.items()):
            for t, levels in d["cells"].items():
                for lv, m in levels.items():
                    cells = " | ".join(_fmt(m[k]) for k in COLUMNS)
                    lines.append(f"| {driver} | {suite} | {t} | {lv} | {m['episodes']} | {cells} |")
    return "\n".join(lines) + "\n"


def write_csv(result: dict[str, dict], out: Path) -> None:
    with open(out / "table.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["policy", "suite", "episodes", *COLUMNS, *(f"l_ter_{t}" for t in TERRAIN_TYPES)])
        for suite, tabs in result.items():
            for driver, d in sorted(tabs.items()):
                a, l_ter = d["all"], d["l_ter"]
                w.writerow([driver, suite, a["episodes"], *(a[k] for k in COLUMNS), *(l_ter.get(t, "") for t in TERRAIN_TYPES)])
    with open(out / "cells.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["policy", "suite", "terrain", "level", "episodes", "frames", *COLUMNS])
        for suite, tabs in result.items():
            for driver, d in sorted(tabs.items()):
                for t, levels in d["cells"].items():
                    for lv, m in levels.items():
                        w.writerow([driver, suite, t, lv, m["episodes"], m["frames"], *(m[k] for k in COLUMNS)])


def _legend(ax) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)


def plots(result: dict, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    types = [t for t in TERRAIN_TYPES if any(t in d["cells"] for d in result.values())]
    fig, axes = plt.subplots(1, max(len(types), 1), figsize=(3.2 * max(len(types), 1), 3), squeeze=False)
    for ax, t in zip(axes[0], types, strict=False):
        for driver, d in sorted(result.items()):
            if t in d["cells"]:
                levels = sorted(d["cells"][t])
                ax.plot(levels, [d["cells"][t][lv]["success"] for lv in levels], marker="o", label=driver)
        ax.set_title(t)
        ax.set_xlabel("level")
        ax.set_ylim(-0.05, 1.05)
    axes[0][0].set_ylabel("success")
    _legend(axes[0][0])
    fig.tight_layout()
    paths.append(out / "success_vs_level.png")
    fig.savefig(paths[-1], dpi=90)
    plt.close(fig)

    fig, ax = plt.subplots(1, 4, figsize=(13, 3))
    for i, m in enumerate(M.FRAME_METRICS):
        for driver, d in sorted(result.items()):
            vals = [c[m] for levels in d["cells"].values() for c in levels.values() if not np.isnan(c[m])]
            ax[i].hist(vals, bins=15, alpha=0.5, label=driver)
        ax[i].set_title(f"{m} per cell")
    _legend(ax[0])
    fig.tight_layout()
    paths.append(out / "tracking_errors.png")
    fig.savefig(paths[-1], dpi=90)
    plt.close(fig)
    return paths


def pitch_plot(records: list[dict], out: Path) -> Path:
    """Base pitch over time of the first episode of each policy."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3))
    seen = set()
    for r in records:
        if "pitch" not in r or r["driver"] in seen:
            continue
        seen.add(r["driver"])
        ax.plot(np.arange(len(r["pitch"])) / F.FPS, r["pitch"], label=f"{r['driver']} ({r['terrain']} {r['level']})")
    ax.set_xlabel("s")
    ax.set_ylabel("base pitch (rad)")
    _legend(ax)
    fig.tight_layout()
    path = out / "base_pitch.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _parse_labels(items: list[str]) -> dict[str, str]:
    labels = dict(paper.DEFAULT_LABELS)
    for item in items:
        driver, sep, method = item.partition("=")
        if not sep or not driver or not method:
            raise ValueError(f"--label {item!r} is invalid; allowed: POLICY=METHOD, e.g. my-run=TA-WBC")
        labels[driver] = method
    return labels


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="tawbc-report", description=__doc__.split("\n\n")[0])
    p.add_argument("datasets", nargs="+", help="datasets, tawbc-eval output folders (--log, --workspace), or folders of them")
    p.add_argument("--out", required=True, help="output folder, e.g. reports/NAME")
    p.add_argument(
        "--mcap", action="store_true", help="read MCAP logs (tawbc-collect --mcap) under the paths instead of datasets"
    )
    p.add_argument(
        "--label", action="append", default=[], metavar="POLICY=METHOD", help="name a policy's rows in the paper's tables"
    )
    args = p.parse_args(argv)
    try:
        labels = _parse_labels(args.label)
    except ValueError as err:
        print(f"tawbc-report: error: {err}", file=sys.stderr)
        return 2
    try:
        records, problems = (mcap_records if args.mcap else episode_records)(args.datasets)
        reach = reach_records(args.datasets)
    except DatasetError as err:
        print(f"tawbc-report: error: {err}", file=sys.stderr)
        return 1
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    result = tables(records)
    text, rows = paper_markdown(records, reach, labels)
    (out / "report.md").write_text(
        markdown(by_suite(records), problems, args.datasets) + "\n" + text + "\n" + mixed_markdown(records, labels)
    )
    write_csv(by_suite(records), out)
    write_paper_csv(rows, labels, out)
    plots(result, out)
    pitch_plot(records, out)
    hull_plot(reach, labels, out)
    for problem in problems:
        print(f"tawbc-report: warning: {problem}", file=sys.stderr)
    n_reach = sum(len(c["hit"]) for c in reach.values())
    print(f"tawbc-report: {len(records)} episodes of {len(result)} policies, {n_reach} reach tests; wrote {out / 'report.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
