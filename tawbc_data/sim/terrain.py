"""The terrain course: tiles of six types and ten levels, their MJCF, and an exact height query.

A course is a grid of square tiles (rows = levels, columns = types), centred on the
world origin and ringed by a flat border; a single tile is a 1 x 1 course. Every
tile's rim is at z = 0 so that neighbours join without a step, and the robot spawns
on the flat platform at a tile's centre. Types (levels 0..9, d = level / 10, the
formulas of the common legged-RL curriculum in ``shared/reference/robot.md``):

- ``flat``: quasi-level ground, a heightfield of smooth noise of at most 2 cm
  (amplitude 0.02 (level + 1) / 10);
- ``slope_up`` / ``slope_down``: a pyramid pit / pyramid of slope 0.4 d, so that
  leaving the central platform in any direction climbs / descends;
- ``stairs_up`` / ``stairs_down``: a stepped pit / pyramid with 0.31 m treads and
  risers of 0.05 + 0.18 d;
- ``steps``: discrete rectangular obstacles of height 0.05 + 0.2 d (half of them
  half as high) scattered around the platform.

The collision surface is built from boxes, convex prisms (the slope facets) and one
heightfield per flat tile. ``Course.height(x, y)`` returns the exact top of that
surface, vectorised: the same boxes and planes, and for heightfields the same two
triangles per cell that MuJoCo collides with (tests check it against ``mj_ray``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

TERRAIN_TYPES: tuple[str, ...] = ("flat", "slope_up", "slope_down", "stairs_up", "stairs_down", "steps")
QUASI_LEVEL_TYPES: frozenset[str] = frozenset({"flat"})
NUM_LEVELS = 10

TILE_SIZE = 8.0  # m, square tiles
PLATFORM_HALF = 1.0  # m, flat spawn platform at each tile's centre (half width)
STAIR_TREAD = 0.31  # m
FLAT_NOISE_MAX = 0.02  # m, quasi-level: at most 2 cm of noise
HFIELD_SPACING = 0.05  # m between heightfield samples of a flat tile
NOISE_CELL = 0.25  # m between the random knots that the flat noise interpolates
STEP_BLOCKS = 24  # obstacles per `steps` tile
STEP_BLOCK_SIZE = (0.4, 1.0)  # m, side length range of an obstacle
BORDER = 6.0  # m of flat ground around the course
SAFETY_FLOOR_Z = -3.0  # infinite plane under everything: what lies outside the border
BASE_THICKNESS = 0.2  # m of solid below each tile's lowest surface
TERRAIN_FRICTION = 1.0  # feet have contact priority: their friction is the one used
TERRAIN_GROUP = 0  # MJCF geom group of every terrain geom (rays filter on it)


def _d(level: int) -> float:
    return level / 10.0


def slope_of(level: int) -> float:
    """Rise over run of a slope tile."""
    return 0.4 * _d(level)


def stair_riser(level: int) -> float:
    return 0.05 + 0.18 * _d(level)


def obstacle_height(level: int) -> float:
    return 0.05 + 0.2 * _d(level)


def flat_noise_amplitude(level: int) -> float:
    return FLAT_NOISE_MAX * (level + 1) / NUM_LEVELS


def validate_terrain(kind: str, level: int) -> None:
    if kind not in TERRAIN_TYPES:
        raise ValueError(f"terrain type {kind!r} is unknown; allowed: {', '.join(TERRAIN_TYPES)}")
    if not isinstance(level, (int, np.integer)) or not 0 <= level < NUM_LEVELS:
        raise ValueError(f"terrain level {level!r} is out of range; allowed: integers 0..{NUM_LEVELS - 1}")


def _fmt(values) -> str:
    return " ".join(f"{float(v):.6g}" for v in np.ravel(values))


def _box_xml(name: str, lo: np.ndarray, hi: np.ndarray) -> str:
    """A world box spanning the corners lo..hi (x, y, z)."""
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    return f'<geom name="{name}" type="box" pos="{_fmt(centre)}" size="{_fmt(half)}" class="terrain"/>'


# kernel codes of the tile kinds (see ``_course_height``)
_FLAT, _SLOPE, _STAIRS, _STEPS = 0, 1, 2, 3


@dataclass
class Tile:
    """One square tile of the course: its parameters and its MJCF."""

    kind: str
    level: int
    centre: tuple[float, float]
    name: str
    rng: np.random.Generator = field(repr=False)

    half = TILE_SIZE / 2
    code = -1
    sign = 1.0
    param = 0.0  # slope (slope tiles) or riser (stairs tiles)
    n_steps = 0

    def mjcf(self) -> tuple[list[str], list[str]]:  # pragma: no cover - abstract
        """(asset elements, world geoms) of this tile."""
        raise NotImplementedError

    def _world(self, lo, hi) -> tuple[np.ndarray, np.ndarray]:
        c = np.array([self.centre[0], self.centre[1], 0.0])
        return np.asarray(lo, float) + c, np.asarray(hi, float) + c


class FlatTile(Tile):
    """Quasi-level ground: a heightfield of smoothly interpolated uniform noise."""

    code = _FLAT

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        n_knots = round(TILE_SIZE / NOISE_CELL) + 1
        knots = self.rng.uniform(0.0, flat_noise_amplitude(self.level), (n_knots, n_knots))
        self.n = round(TILE_SIZE / HFIELD_SPACING) + 1
        u = np.linspace(0.0, n_knots - 1, self.n)
        i0 = np.minimum(u.astype(int), n_knots - 2)
        f = u - i0
        rows = knots[i0] * (1 - f)[:, None] + knots[i0 + 1] * f[:, None]
        noise = rows[:, i0] * (1 - f)[None, :] + rows[:, i0 + 1] * f[None, :]
        self.z0 = float(noise.min())
        self.scale = max(float(noise.max()) - self.z0, 1e-6)
        # MuJoCo stores heightfields as float32 in [0, 1]; keep the very same numbers
        self.data = ((noise - self.z0) / self.scale).astype(np.float32)

    def mjcf(self):
        asset = (
            f'<hfield name="{self.name}" nrow="{self.n}" ncol="{self.n}" '
            f'size="{self.half:.6g} {self.half:.6g} {self.scale:.9g} {BASE_THICKNESS:.6g}"/>'
        )
        geom = (
            f'<geom name="{self.name}" type="hfield" hfield="{self.name}" '
            f'pos="{self.centre[0]:.6g} {self.centre[1]:.6g} {self.z0:.9g}" class="terrain"/>'
        )
        return [asset], [geom]


class SlopeTile(Tile):
    """A pyramid (``slope_down``) or pyramid pit (``slope_up``) around the platform."""

    code = _SLOPE

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.sign = 1.0 if self.kind == "slope_down" else -1.0
        self.param = slope_of(self.level)
        self.depth = self.param * (self.half - PLATFORM_HALF)

    def mjcf(self):
        bottom = min(0.0, self.sign * self.depth) - BASE_THICKNESS
        assets, geoms = [], []
        r0, R = PLATFORM_HALF, self.half
        for k in range(4):  # the four facets: convex prisms under a tilted plane
            c, s = np.cos(k * np.pi / 2), np.sin(k * np.pi / 2)
            corners = np.array([[r0, -r0], [R, -R], [R, R], [r0, r0]])
            top = self.sign * self.param * (R - corners[:, 0])
            xy = corners @ np.array([[c, s], [-s, c]]) + np.array(self.centre)
            verts = [(px, py, bottom) for px, py in xy] + [(px, py, z) for (px, py), z in zip(xy, top, strict=False)]
            name = f"{self.name}_facet{k}"
            assets.append(f'<mesh name="{name}" vertex="{_fmt(verts)}"/>')
            geoms.append(f'<geom name="{name}" type="mesh" mesh="{name}" class="terrain"/>')
        lo, hi = self._world([-r0, -r0, bottom], [r0, r0, self.sign * self.depth])
        geoms.append(_box_xml(f"{self.name}_platform", lo, hi))
        return assets, geoms


class StairsTile(Tile):
    """A stepped pyramid (``stairs_down``) or stepped pit (``stairs_up``)."""

    code = _STAIRS

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.sign = 1.0 if self.kind == "stairs_down" else -1.0
        self.param = stair_riser(self.level)
        self.n_steps = int((self.half - PLATFORM_HALF) // STAIR_TREAD)

    def mjcf(self):
        n, r0, t, R = self.n_steps, PLATFORM_HALF, STAIR_TREAD, self.half
        riser = self.param
        geoms = []
        if self.sign > 0:  # pyramid: a base slab and nested boxes, smaller ones higher
            lo, hi = self._world([-R, -R, -BASE_THICKNESS], [R, R, 0.0])
            geoms.append(_box_xml(f"{self.name}_base", lo, hi))
            for k in range(n):
                a = r0 + k * t
                lo, hi = self._world([-a, -a, 0.0], [a, a, (n - k) * riser])
                geoms.append(_box_xml(f"{self.name}_step{k}", lo, hi))
        else:  # pit: the platform at the bottom and square frames rising outward
            bottom = -n * riser - BASE_THICKNESS
            lo, hi = self._world([-r0, -r0, bottom], [r0, r0, -n * riser])
            geoms.append(_box_xml(f"{self.name}_platform", lo, hi))
            for k in range(1, n + 1):
                a = r0 + (k - 1) * t
                b = R if k == n else r0 + k * t
                top = -(n - k) * riser
                parts = (  # two full-width strips along x, two along y between them
                    ([-b, a, bottom], [b, b, top]),
                    ([-b, -b, bottom], [b, -a, top]),
                    ([a, -a, bottom], [b, a, top]),
                    ([-b, -a, bottom], [-a, a, top]),
                )
                for j, (lo, hi) in enumerate(parts):
                    geoms.append(_box_xml(f"{self.name}_ring{k}_{j}", *self._world(lo, hi)))
        return [], geoms


class StepsTile(Tile):
    """Discrete obstacles: random axis-aligned blocks on a flat tile, clear of the platform."""

    code = _STEPS

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        h = obstacle_height(self.level)
        blocks = []
        while len(blocks) < STEP_BLOCKS:
            sx, sy = self.rng.uniform(*STEP_BLOCK_SIZE, 2)
            cx = self.rng.uniform(-self.half + sx / 2, self.half - sx / 2)
            cy = self.rng.uniform(-self.half + sy / 2, self.half - sy / 2)
            if abs(cx) < PLATFORM_HALF + sx / 2 and abs(cy) < PLATFORM_HALF + sy / 2:
                continue  # would touch the spawn platform
            top = h if len(blocks) % 2 == 0 else h / 2
            blocks.append((cx - sx / 2, cy - sy / 2, cx + sx / 2, cy + sy / 2, top))
        self.blocks = np.array(blocks)  # (x0, y0, x1, y1, top) relative to the centre

    def mjcf(self):
        R = self.half
        lo, hi = self._world([-R, -R, -BASE_THICKNESS], [R, R, 0.0])
        geoms = [_box_xml(f"{self.name}_base", lo, hi)]
        for j, (x0, y0, x1, y1, top) in enumerate(self.blocks):
            geoms.append(_box_xml(f"{self.name}_block{j}", *self._world([x0, y0, 0.0], [x1, y1, top])))
        return [], geoms


# Hand-written and compiled with numba: the height query runs on every control step for
# the 200 ring samples plus feet and base, and numpy's per-call overhead made it the
# largest cost of the env step (benchmarks/height_query.py measures both).
@numba.njit(cache=True)
def course_height_kernel(xs, ys, out, geo, tiles, blocks, hdata):
    """Exact heights of points (xs, ys) into ``out``; the arrays are ``Course.kernel_args``."""
    x_min, y_min, n_rows, n_cols, border = geo[0], geo[1], int(geo[2]), int(geo[3]), geo[4]
    half = TILE_SIZE / 2
    for i in range(xs.size):
        x, y = xs[i], ys[i]
        col = int(np.floor((x - x_min) / TILE_SIZE))
        row = int(np.floor((y - y_min) / TILE_SIZE))
        if col < 0 or col >= n_cols or row < 0 or row >= n_rows:
            inside = x_min - border <= x <= -x_min + border and y_min - border <= y <= -y_min + border
            out[i] = 0.0 if inside else SAFETY_FLOOR_Z
            continue
        t = tiles[row * n_cols + col]
        lx, ly = x - t[1], y - t[2]
        code, sign, param = int(t[0]), t[3], t[4]
        if code == _SLOPE:
            cheb = max(abs(lx), abs(ly), PLATFORM_HALF)
            out[i] = sign * param * (half - cheb)
        elif code == _STAIRS:
            n = t[5]
            k = min(max(np.ceil((max(abs(lx), abs(ly)) - PLATFORM_HALF) / STAIR_TREAD), 0.0), n)
            out[i] = sign * (n - k) * param
        elif code == _STEPS:
            h = 0.0
            for b in range(int(t[6]), int(t[6] + t[7])):
                if blocks[b, 0] <= lx <= blocks[b, 2] and blocks[b, 1] <= ly <= blocks[b, 3]:
                    h = max(h, blocks[b, 4])
            out[i] = h
        else:  # heightfield: row r along y, column c along x; each cell is cut along the
            # diagonal from (r, c) to (r + 1, c + 1) into the two triangles MuJoCo collides with
            n = int(t[9])
            u, v = (lx + half) / HFIELD_SPACING, (ly + half) / HFIELD_SPACING
            c = min(max(int(np.floor(u)), 0), n - 2)
            r = min(max(int(np.floor(v)), 0), n - 2)
            fu, fv = u - c, v - r
            base = int(t[8])
            z00, z01 = hdata[base + r * n + c], hdata[base + r * n + c + 1]
            z10, z11 = hdata[base + (r + 1) * n + c], hdata[base + (r + 1) * n + c + 1]
            if fu >= fv:
                z = z00 + fu * (z01 - z00) + fv * (z11 - z01)
            else:
                z = z00 + fv * (z10 - z00) + fu * (z11 - z10)
            out[i] = t[10] + t[11] * z


_TILE_CLASSES: dict[str, type[Tile]] = {
    "flat": FlatTile,
    "slope_up": SlopeTile,
    "slope_down": SlopeTile,
    "stairs_up": StairsTile,
    "stairs_down": StairsTile,
    "steps": StepsTile,
}


@dataclass(frozen=True)
class CourseSpec:
    """A seeded grid of tiles: one column per type, one row per level."""

    types: tuple[str, ...] = TERRAIN_TYPES
    levels: tuple[int, ...] = tuple(range(NUM_LEVELS))
    seed: int = 0

    def __post_init__(self):
        if not self.types or not self.levels:
            raise ValueError("a course needs at least one terrain type and one level")
        for kind in self.types:
            validate_terrain(kind, 0)
        for level in self.levels:
            validate_terrain(self.types[0], level)

    @classmethod
    def tile(cls, kind: str, level: int, seed: int = 0) -> CourseSpec:
        return cls(types=(kind,), levels=(level,), seed=seed)


class Course:
    """The built course: tiles, their MJCF, the exact height query and the tile lookup."""

    def __init__(self, spec: CourseSpec):
        self.spec = spec
        self.n_rows, self.n_cols = len(spec.levels), len(spec.types)
        self.x_min = -self.n_cols * TILE_SIZE / 2
        self.y_min = -self.n_rows * TILE_SIZE / 2
        rng = np.random.default_rng(spec.seed)
        self.tiles: list[Tile] = []
        for i, level in enumerate(spec.levels):
            for j, kind in enumerate(spec.types):
                centre = (self.x_min + (j + 0.5) * TILE_SIZE, self.y_min + (i + 0.5) * TILE_SIZE)
                tile_rng = np.random.default_rng(rng.integers(2**63))
                self.tiles.append(_TILE_CLASSES[kind](kind, level, centre, f"tile_{i}_{j}", tile_rng))
        self._encode()

    def _encode(self) -> None:
        """Flatten the tiles into the arrays the compiled height kernel reads."""
        self._geo = np.array([self.x_min, self.y_min, self.n_rows, self.n_cols, BORDER])
        rows, blocks, hdata = [], [], []
        n_blocks = n_hdata = 0
        for t in self.tiles:
            row = [t.code, t.centre[0], t.centre[1], t.sign, t.param, t.n_steps, 0, 0, 0, 0, 0.0, 0.0]
            if isinstance(t, StepsTile):
                row[6:8] = [n_blocks, len(t.blocks)]
                blocks.append(t.blocks)
                n_blocks += len(t.blocks)
            if isinstance(t, FlatTile):
                row[8:12] = [n_hdata, t.n, t.z0, t.scale]
                hdata.append(t.data.astype(np.float64).ravel())
                n_hdata += t.data.size
            rows.append(row)
        self._tiles = np.array(rows, dtype=np.float64)
        self._blocks = np.concatenate(blocks) if blocks else np.zeros((0, 5))
        self._hdata = np.concatenate(hdata) if hdata else np.zeros(0)
        self.kernel_args = (self._geo, self._tiles, self._blocks, self._hdata)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) of the tiles, without the border."""
        return self.x_min, self.y_min, -self.x_min, -self.y_min

    def mesh(self, spacing: float = 0.05, margin: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """(vertices (N, 3), triangles (M, 3)) of the surface on a regular grid over the tiles
        plus ``margin``: the exact height at each grid point, for viewers (Rerun, Foxglove).
        Risers show as slopes one grid cell wide."""
        if spacing <= 0 or margin < 0:
            raise ValueError(f"spacing {spacing} and margin {margin} are out of range; allowed: spacing > 0, margin >= 0")
        x0, y0, x1, y1 = self.extent
        xs = np.arange(x0 - margin, x1 + margin + 1e-9, spacing)
        ys = np.arange(y0 - margin, y1 + margin + 1e-9, spacing)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        vertices = np.stack([gx, gy, self.height(gx, gy)], axis=-1).reshape(-1, 3)
        i, j = np.meshgrid(np.arange(len(xs) - 1), np.arange(len(ys) - 1), indexing="ij")
        a = (i * len(ys) + j).ravel()
        b, c, d = a + len(ys), a + 1, a + len(ys) + 1
        triangles = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])
        return vertices, triangles

    def tile_index(self, x: float, y: float) -> int:
        """Index into ``tiles`` of the tile under a point; -1 on the border, -2 beyond it."""
        col, row = math.floor((x - self.x_min) / TILE_SIZE), math.floor((y - self.y_min) / TILE_SIZE)
        if 0 <= col < self.n_cols and 0 <= row < self.n_rows:
            return row * self.n_cols + col
        x0, y0, x1, y1 = self.extent
        return -1 if x0 - BORDER <= x <= x1 + BORDER and y0 - BORDER <= y <= y1 + BORDER else -2

    def height(self, x, y) -> np.ndarray | float:
        """Exact terrain height at points (x, y) in the world frame, any array shape."""
        xa, ya = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        if xa.shape != ya.shape:
            raise ValueError(f"x and y must have the same shape, got {xa.shape} and {ya.shape}")
        out = np.empty(xa.shape)
        flat_x, flat_y = np.ascontiguousarray(xa).reshape(-1), np.ascontiguousarray(ya).reshape(-1)
        course_height_kernel(flat_x, flat_y, out.reshape(-1), *self.kernel_args)
        return float(out) if out.ndim == 0 else out

    def terrain_at(self, x: float, y: float) -> tuple[str, int]:
        """(type, level) of the tile under a point; the border counts as flat level 0."""
        k = self.tile_index(x, y)
        if k < 0:
            return "flat", 0
        return self.tiles[k].kind, self.tiles[k].level

    def mjcf(self) -> tuple[str, str]:
        """(asset XML, worldbody XML) of the whole course, border and safety floor included."""
        assets, geoms = [], []
        for tile in self.tiles:
            a, g = tile.mjcf()
            assets += a
            geoms += g
        x0, y0, x1, y1 = self.extent
        b, z = BORDER, np.array([-BASE_THICKNESS, 0.0])
        strips = (
            ([x0 - b, y1, z[0]], [x1 + b, y1 + b, z[1]]),
            ([x0 - b, y0 - b, z[0]], [x1 + b, y0, z[1]]),
            ([x1, y0, z[0]], [x1 + b, y1, z[1]]),
            ([x0 - b, y0, z[0]], [x0, y1, z[1]]),
        )
        for j, (lo, hi) in enumerate(strips):
            geoms.append(_box_xml(f"border_{j}", np.array(lo), np.array(hi)))
        geoms.append(f'<geom name="safety_floor" type="plane" size="0 0 1" pos="0 0 {SAFETY_FLOOR_Z}" class="terrain"/>')
        return "\n".join(assets), "\n".join(geoms)

    def hfield_data(self) -> dict[str, np.ndarray]:
        """Heightfield samples by asset name, to copy into the compiled model."""
        return {t.name: t.data for t in self.tiles if isinstance(t, FlatTile)}
