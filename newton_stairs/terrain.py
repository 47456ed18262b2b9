"""Stair difficulty levels <-> per-world stair boxes <-> the shared height grid of the height scan.

Design (measured choices in README "Terrain"): every world holds one staircase of the same box count,
built at the easiest level's layout with the longest footprint. A world's level only changes at its
reset, when a kernel (``kernels/stairs_layout.py``) rewrites the poses and half extents of that world's
step boxes in Newton's ``shape_transform`` / ``shape_scale`` and the solver is told
(``notify_model_changed(SHAPE_PROPERTIES)``, capturable in a graph). So the terrain curriculum moves
worlds between levels freely, with no extra collision geometry per world.

With several riser counts (``TerrainCfg.num_steps_choices``) each level has one layout per count, a *lane*
(table row ``count_index * L + level``): the curriculum moves a world's level, and each reset draws its
count. Every lane has the boxes of the most risers; a lane with fewer parks the steps it lacks out of
reach (``StairTerrain.parked_box``). With one count, lane and level are the same.

The height scan reads one grid shared by all worlds with one lane per table row, laid side by side along
grid y; a world's ``grid_offset`` points its world frame at its lane. Treads, the approach
and the landing are whole multiples of the grid cell, so every riser lies on a cell edge and the
nearest-cell lookup reproduces the boxes exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from newton_stairs.authoring.stairs import StairsParams
from newton_stairs.config import TREAD_DEPTH_RANGE, TerrainCfg


def _snap(value: float, cell: float) -> float:
    return round(value / cell) * cell


@dataclass(frozen=True)
class LevelTables:
    """Per-level arrays (host, float32) that the reset kernel copies into each world's shapes."""

    box_pose: np.ndarray
    """(levels, boxes, 7) box poses in the world frame: position xyz + quaternion xyzw (identity)."""
    box_scale: np.ndarray
    """(levels, boxes, 3) box half extents [m]."""
    last_riser_x: np.ndarray
    """(levels,) world x of the last riser [m]."""
    landing_z: np.ndarray
    """(levels,) terrain height [m] from which a point is over the top landing: half a riser below it (the
    landing is the highest step of a level, the tread below it a whole riser lower; only the side walls, which
    no wheel or foot stands on, are higher)."""
    grid_offset: np.ndarray
    """(levels, 3) world -> grid frame offset of each level's lane [m]."""


class StairTerrain:
    """The stair levels of one task, their box tables and the shared height grid."""

    def __init__(self, cfg: TerrainCfg):
        self.cfg = cfg
        n = cfg.level_count
        cell = cfg.cell_size
        if cfg.riser_heights:
            risers = list(cfg.riser_heights)
        else:
            lo, hi = cfg.riser_range
            risers = [lo + (hi - lo) * (i / (n - 1) if n > 1 else 0.0) for i in range(n)]
        t_lo, t_hi = cfg.tread_range
        # harder levels: taller risers and shorter treads, snapped to whole cells (risers on cell edges)
        treads = [_snap(t_hi - (t_hi - t_lo) * (i / (n - 1) if n > 1 else 0.0), cell) for i in range(n)]
        counts = cfg.step_counts
        self.num_levels = n
        """Curriculum levels (riser height and tread); ``levels`` holds one layout per level and riser count."""
        self.step_counts = counts
        """Riser counts of the staircases; a world at level l with the k-th count uses lane ``k * L + l``."""
        self.levels: list[StairsParams] = [
            StairsParams(
                riser_height=round(h, 6),
                tread_depth=round(min(max(t, TREAD_DEPTH_RANGE[0]), TREAD_DEPTH_RANGE[1]), 6),
                num_steps=count,
                approach_length=cfg.approach_length,
                top_length=_snap(cfg.top_length, cell),
                width=cfg.width,
                descent=cfg.descent,
                wall_height=cfg.wall_height,
            )
            for count in counts
            for h, t in zip(risers, treads, strict=True)
        ]
        """Layout of each lane (table row): ``len(step_counts)`` blocks of the L levels."""
        # Built geometry: the most boxes, then the longest footprint, so its ground box covers every lane.
        self.template = max(self.levels, key=lambda p: (len(p.boxes()), p.length))
        self.box_names = [name for name, _, _ in self.template.boxes()]
        """Prim name of each box index of the tables (every lane has the same boxes, in this order; a lane
        with fewer risers parks its missing steps, ``parked_box``)."""
        self.box_count = len(self.box_names)
        self.tables = self._tables()
        self.heights, self.grid_origin = self._height_grid()

    @property
    def riser_heights(self) -> np.ndarray:
        """(L,) riser height of each curriculum level [m]."""
        return np.array([p.riser_height for p in self.levels[: self.num_levels]], dtype=np.float32)

    @property
    def lane_num_steps(self) -> np.ndarray:
        """(lanes,) risers of each lane's staircase."""
        return np.array([p.num_steps for p in self.levels], dtype=np.int32)

    def lane(self, level: int, count_index: int = 0) -> int:
        """Table row of curriculum ``level`` with the ``count_index``-th riser count."""
        return count_index * self.num_levels + level

    @property
    def parked_box(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(centre, half extents) [m] of a step box a lane with fewer risers does not use: a 2 cm cube 1 m
        below the ground, behind its start, outside the height grid and out of every robot's reach."""
        return (-self.template.ground_margin - 1.0, 0.0, -1.0), (0.01, 0.01, 0.01)

    def lane_boxes(self, lane: int) -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]:
        """(centre, half extents) of each box of ``lane``, in ``box_names`` order."""
        own = {name: (centre, half) for name, centre, half in self.levels[lane].boxes()}
        return [own.get(name, self.parked_box) for name in self.box_names]

    @property
    def lane_width(self) -> float:
        """Grid-y extent of one level's lane [m]: the template's ground width."""
        t = self.template
        return t.width + 2 * t.ground_margin

    def _tables(self) -> LevelTables:
        levels, boxes = len(self.levels), self.box_count
        pose = np.zeros((levels, boxes, 7), dtype=np.float32)
        pose[..., 6] = 1.0
        scale = np.zeros((levels, boxes, 3), dtype=np.float32)
        for i in range(levels):
            for b, (centre, half) in enumerate(self.lane_boxes(i)):
                pose[i, b, :3] = centre
                scale[i, b] = half
        last_riser = np.array([p.last_riser_x for p in self.levels], dtype=np.float32)
        landing = np.array([p.top_height - p.riser_height / 2 for p in self.levels], dtype=np.float32)
        offset = np.zeros((levels, 3), dtype=np.float32)
        offset[:, 1] = (np.arange(levels) + 0.5) * self.lane_width  # world y = 0 -> centre of the lane
        return LevelTables(pose, scale, last_riser, landing, offset)

    def _height_grid(self) -> tuple[np.ndarray, tuple[float, float]]:
        """(x_cells, levels * y_cells) float32 heights and the grid origin (x, y) of cell [0, 0]."""
        t, cell = self.template, self.cfg.cell_size
        x0 = -t.ground_margin
        x_cells = math.ceil((t.length + 2 * t.ground_margin) / cell)
        y_cells = round(self.lane_width / cell)
        xc = x0 + (np.arange(x_cells) + 0.5) * cell  # cell centres: a riser on an edge is never ambiguous
        yc = (np.arange(y_cells) + 0.5) * cell - self.lane_width / 2
        heights = np.zeros((x_cells, len(self.levels) * y_cells), dtype=np.float32)
        for i in range(len(self.levels)):
            lane = heights[:, i * y_cells : (i + 1) * y_cells]
            for (cx, cy, cz), (hx, hy, hz) in self.lane_boxes(i):
                inside = ((xc >= cx - hx) & (xc < cx + hx))[:, None] & (np.abs(yc - cy) < hy)[None, :]
                lane[inside] = np.maximum(lane[inside], cz + hz)
        return heights, (x0, 0.0)

    def height_at(self, level: int, x: float, y: float = 0.0) -> float:
        """Terrain height [m] of lane ``level`` at world (x, y), from the boxes' description (for tests)."""
        tops = [cz + hz for _, (cx, cy, cz), (hx, hy, hz) in self.levels[level].boxes()
                if cx - hx <= x < cx + hx and abs(y - cy) < hy]  # fmt: skip
        return max(tops, default=0.0)
