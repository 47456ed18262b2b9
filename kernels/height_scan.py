"""Terrain height scan ahead of the base (prior-knowledge seed, x_ext) and terrain height below it.

Terrain: one height grid shared by all worlds (``HeightGrid``), a ``wp.array2d[float]`` of terrain heights
[m] with row index i along grid x and column index j along grid y, ``origin`` = (x, y) of cell [0, 0]'s
lower corner and a square ``cell_size`` [m]. Each world has an offset ``grid_offset[w]`` (vec3, m) that
maps its world-frame positions into the grid frame: ``p_grid = p_world + grid_offset[w]``; the grid's
heights are grid-frame z, so terrain z in the world frame is ``heights[i, j] - grid_offset[w].z``. Worlds
can thus sit on different lanes/levels of one map, or on the same lane (Newton worlds never collide with
each other). One shared map keeps memory flat in world count (NEWTON_NOTES: a map per world was 655 MB
and 3x slower at 4096 worlds).

Lookup is nearest-cell (piecewise constant), so a riser stays vertical: no bilinear ramp is invented
(NEWTON_NOTES: bilinear smears a riser over a cell). Edges are half-open: cell i covers
``[x0 + i*h, x0 + (i+1)*h)``, so a point exactly on an edge takes the height of the cell that begins there
(same along y). The index is ``floor((x - x0) / h + EDGE_TOLERANCE)``: a point that is on an edge in
decimal but lands up to 1e-3 cells (50 um at 5 cm cells) short of it after float32 rounding still
resolves to the cell it begins, so a stair authored with its risers on cell boundaries is represented
exactly. Outside the grid, indices are clamped to the border cell, i.e. the border row/column extends to
infinity; author a flat margin of at least P_x (+ robot length) around the stairs. Clamping (rather
than a fill value) never invents a cliff at the map's edge and never puts a sentinel into observations.

The scan pattern is yaw-aligned with the base (roll and pitch ignored, as a height map is): point k at
``(px, py)`` in the base yaw frame samples the terrain at ``base_xy + R(yaw) (px, py)``; the output is
``base_z - terrain_z`` [m] (positive when the terrain is below the base), seed's x_ext.

NaN policy: a point whose grid xy is non-finite (non-finite base pose, offset or pattern) gives NaN, and
so does a NaN height in the grid; indices are never formed from a non-finite coordinate, so a NaN never
becomes an out-of-bounds read. The env's ``detect_nonfinite`` resets such worlds and the observation
kernel maps non-finite values to 0 before the learner sees them.

Parallelism: one thread per (world, point) on GPU; on CPU (where Warp runs a launch's threads in one
loop) one thread per world that walks its points, which amortises the base pose and yaw over the
points: 2-3x faster for 4096 worlds x 286 points on this CPU (tools/bench_kernels.py: 18-25 ms vs 44-57 ms).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import warp as wp

from ._checks import check_array, check_mask, check_non_negative, check_positive
from ._math import world_is_active

EDGE_TOLERANCE = wp.constant(1.0e-3)
"""Fraction of a cell by which an edge moves towards lower coordinates, so float32 rounding of a point
that is exactly on an edge still resolves to the cell that begins there."""


@dataclass(frozen=True)
class HeightGrid:
    """A terrain height grid shared by all worlds.

    heights: ``wp.array2d[float]`` (x_cells, y_cells) [m], grid-frame terrain z of each cell.
    origin: (x, y) [m] of cell [0, 0]'s lower corner in the grid frame.
    cell_size: edge length of a square cell [m].
    """

    heights: wp.array
    origin: tuple[float, float]
    cell_size: float

    def __post_init__(self):
        x_cells, y_cells = check_array("heights", self.heights, wp.float32, (None, None))
        if x_cells == 0 or y_cells == 0:
            raise ValueError(f"heights: expected at least one cell, got shape ({x_cells}, {y_cells})")
        if len(self.origin) != 2 or not all(math.isfinite(float(v)) for v in self.origin):
            raise ValueError(f"origin: expected two finite numbers (x, y), got {self.origin!r}")
        check_positive("cell_size", self.cell_size)


def make_scan_pattern(p_x: float, p_y: float = 0.5, spacing: float = 0.05) -> np.ndarray:
    """Scan points in the base yaw frame, float32 (ray_count, 2) [m]: column 0 forward x, column 1 lateral y.

    x takes {0, spacing, ..., p_x} (inclusive) and y takes {-p_y/2, ..., +p_y/2} (inclusive), x-major:
    point ``ix * y_count + iy``; P_x = 1.25, P_y = 0.5, spacing 0.05 gives 26 x 11 = 286 points.
    ``p_x = 0`` means no terrain knowledge (the seed's case without prior knowledge): zero points.
    ``p_x`` and ``p_y / 2`` must be whole multiples of ``spacing``.
    """
    p_x = check_non_negative("p_x", p_x)
    p_y = check_non_negative("p_y", p_y)
    spacing = check_positive("spacing", spacing)
    x_steps = _whole_steps("p_x", p_x, spacing)
    y_steps = _whole_steps("p_y", p_y / 2.0, spacing)
    if x_steps == 0:
        return np.zeros((0, 2), dtype=np.float32)
    xs = np.arange(x_steps + 1, dtype=np.float64) * spacing
    ys = np.arange(-y_steps, y_steps + 1, dtype=np.float64) * spacing
    grid_x, grid_y = np.meshgrid(xs, ys, indexing="ij")
    return np.stack([grid_x.ravel(), grid_y.ravel()], axis=1).astype(np.float32)


def _whole_steps(name: str, length: float, spacing: float) -> int:
    steps = round(length / spacing)
    if abs(steps * spacing - length) > 1e-6 * max(1.0, length):
        raise ValueError(f"{name}: must be a whole multiple of spacing ({spacing}), got {length}")
    return steps


@wp.func
def grid_cell(coord: float, origin: float, cell_size: float, cell_count: int) -> int:
    """Half-open nearest-cell index along one axis, clamped to the grid (see the module docstring)."""
    u = (coord - origin) / cell_size + EDGE_TOLERANCE
    # Clamp in float before converting, so a far-away (or huge) coordinate takes the border cell and the
    # conversion to int can never overflow.
    u = wp.clamp(u, 0.0, float(cell_count - 1))
    return int(wp.floor(u))


@wp.func
def grid_height(heights: wp.array2d[float], grid_origin: wp.vec2, cell_size: float, x: float, y: float) -> float:
    """Grid-frame terrain height at grid-frame (x, y); NaN where x or y is not finite."""
    if not (wp.isfinite(x) and wp.isfinite(y)):
        return wp.nan
    i = grid_cell(x, grid_origin[0], cell_size, heights.shape[0])
    j = grid_cell(y, grid_origin[1], cell_size, heights.shape[1])
    return heights[i, j]


@wp.func
def yaw_heading(rotation: wp.quat) -> wp.vec2:
    """(cos yaw, sin yaw) of the base x axis projected on the ground plane; roll and pitch ignored.

    Uses the homogeneous rotation-matrix entries, so an unnormalised quaternion gives the same heading.
    With the base x axis vertical the yaw is undefined and world +x is used.
    """
    x = rotation[0]
    y = rotation[1]
    z = rotation[2]
    w = rotation[3]
    c = w * w + x * x - y * y - z * z  # R[0, 0] * |q|^2
    s = 2.0 * (w * z + x * y)  # R[1, 0] * |q|^2
    norm = wp.sqrt(c * c + s * s)
    if norm <= 1.0e-9 * (w * w + x * x + y * y + z * z):
        return wp.vec2(1.0, 0.0)
    return wp.vec2(c / norm, s / norm)


@wp.func
def scan_point(
    base_g: wp.vec3,
    heading: wp.vec2,
    point_b: wp.vec2,
    heights: wp.array2d[float],
    grid_origin: wp.vec2,
    cell_size: float,
) -> float:
    """base_z - terrain_z [m] at one pattern point (x_ext). base_g: base position in the grid frame [m];
    heading: (cos, sin) of the base yaw (``yaw_heading``)."""
    x = base_g[0] + heading[0] * point_b[0] - heading[1] * point_b[1]
    y = base_g[1] + heading[1] * point_b[0] + heading[0] * point_b[1]
    return base_g[2] - grid_height(heights, grid_origin, cell_size, x, y)


@wp.kernel(enable_backward=False)
def sample_height_scan_kernel(
    base_pose: wp.array[wp.transform],
    grid_offset: wp.array[wp.vec3],
    pattern: wp.array[wp.vec2],
    heights: wp.array2d[float],
    grid_origin: wp.vec2,
    cell_size: float,
    mask: wp.array[wp.int32],
    # outputs
    scan: wp.array2d[float],
):
    """Height scan, one thread per (world, point) (GPU layout).

    Launch with dim=(world_count, ray_count).
    base_pose: world frame, shape (world_count,). grid_offset: [m], shape (world_count,).
    pattern: [m], base yaw frame, shape (ray_count,). heights: [m], grid frame, shape (x_cells, y_cells).
    grid_origin: [m], lower corner of cell [0, 0]. cell_size: [m].
    mask: shape (world_count,) or empty (all worlds).
    scan: base_z - terrain_z [m], shape (world_count, ray_count).
    """
    world, ray = wp.tid()
    if not world_is_active(mask, world):
        return
    base_g = wp.transform_get_translation(base_pose[world]) + grid_offset[world]
    heading = yaw_heading(wp.transform_get_rotation(base_pose[world]))
    scan[world, ray] = scan_point(base_g, heading, pattern[ray], heights, grid_origin, cell_size)


@wp.kernel(enable_backward=False)
def sample_height_scan_per_world_kernel(
    base_pose: wp.array[wp.transform],
    grid_offset: wp.array[wp.vec3],
    pattern: wp.array[wp.vec2],
    heights: wp.array2d[float],
    grid_origin: wp.vec2,
    cell_size: float,
    mask: wp.array[wp.int32],
    # outputs
    scan: wp.array2d[float],
):
    """Height scan, one thread per world walking its points (CPU layout); same result as above.

    Launch with dim=(world_count,). Arguments as ``sample_height_scan_kernel``.
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    base_g = wp.transform_get_translation(base_pose[world]) + grid_offset[world]  # once per world
    heading = yaw_heading(wp.transform_get_rotation(base_pose[world]))
    for ray in range(pattern.shape[0]):
        scan[world, ray] = scan_point(base_g, heading, pattern[ray], heights, grid_origin, cell_size)


@wp.kernel(enable_backward=False)
def sample_terrain_height_kernel(
    base_pose: wp.array[wp.transform],
    grid_offset: wp.array[wp.vec3],
    heights: wp.array2d[float],
    grid_origin: wp.vec2,
    cell_size: float,
    mask: wp.array[wp.int32],
    # outputs
    terrain_z: wp.array[float],
):
    """Terrain height directly below the base, world frame.

    Launch with dim=(world_count,). Arguments as ``sample_height_scan_kernel``.
    terrain_z: [m], world frame, shape (world_count,); NaN where the base xy is not finite.
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    offset = grid_offset[world]
    base_g = wp.transform_get_translation(base_pose[world]) + offset
    terrain_z[world] = grid_height(heights, grid_origin, cell_size, base_g[0], base_g[1]) - offset[2]


def check_grid_inputs(base_pose, grid_offset, grid: HeightGrid, mask):
    """Validates the inputs every height-grid launcher shares; returns (world_count, device)."""
    if not isinstance(grid, HeightGrid):
        raise ValueError(f"grid: expected a HeightGrid, got {type(grid).__name__}")
    (world_count,) = check_array("base_pose", base_pose, wp.transform, (None,))
    device = base_pose.device
    check_array("grid_offset", grid_offset, wp.vec3, (world_count,), device)
    check_array("heights", grid.heights, wp.float32, grid.heights.shape, device)
    check_mask(mask, world_count, device)
    return world_count, device


def compute_height_scan(
    base_pose: wp.array,
    grid_offset: wp.array,
    pattern: wp.array,
    grid: HeightGrid,
    scan: wp.array2d,
    *,
    mask: wp.array | None = None,
    per_point: bool | None = None,
) -> None:
    """Fill ``scan`` (world_count, ray_count) with base_z - terrain_z [m] at each pattern point (x_ext).

    base_pose: ``wp.array[wp.transform]`` (world_count,), world frame (a strided view of ``body_q`` is fine).
    grid_offset: ``wp.array[wp.vec3]`` (world_count,) [m], world -> grid frame offset.
    pattern: ``wp.array[wp.vec2]`` (ray_count,) [m] from ``make_scan_pattern``; ray_count 0 is a no-op.
    grid: the shared ``HeightGrid``. mask: optional int32 (world_count,); 0 = not written.
    per_point: thread layout; ``None`` picks one thread per (world, point) on CUDA and one per world on
    CPU (fewer, longer threads are faster there). Both give identical results.
    """
    world_count, device = check_grid_inputs(base_pose, grid_offset, grid, mask)
    (ray_count,) = check_array("pattern", pattern, wp.vec2, (None,), device)
    check_array("scan", scan, wp.float32, (world_count, ray_count), device)
    if world_count == 0 or ray_count == 0:
        return  # P_x = 0: no terrain knowledge, nothing to sample
    if per_point is None:
        per_point = device.is_cuda
    inputs = [
        base_pose,
        grid_offset,
        pattern,
        grid.heights,
        wp.vec2(*grid.origin),
        float(grid.cell_size),
        mask,
    ]
    if per_point:
        wp.launch(
            sample_height_scan_kernel,
            dim=(world_count, ray_count),
            inputs=inputs,
            outputs=[scan],
            device=device,
        )
    else:
        wp.launch(sample_height_scan_per_world_kernel, dim=world_count, inputs=inputs, outputs=[scan], device=device)


def compute_terrain_height(
    base_pose: wp.array,
    grid_offset: wp.array,
    grid: HeightGrid,
    terrain_z: wp.array,
    *,
    mask: wp.array | None = None,
) -> None:
    """Fill ``terrain_z`` (world_count,) [m, world frame] with the terrain height directly below the base.

    Independent of the scan pattern (so it exists with P_x = 0); feeds ``base_height_l2`` and fall
    detection. Arguments as ``compute_height_scan``.
    """
    world_count, device = check_grid_inputs(base_pose, grid_offset, grid, mask)
    check_array("terrain_z", terrain_z, wp.float32, (world_count,), device)
    if world_count == 0:
        return
    wp.launch(
        sample_terrain_height_kernel,
        dim=world_count,
        inputs=[base_pose, grid_offset, grid.heights, wp.vec2(*grid.origin), float(grid.cell_size), mask],
        outputs=[terrain_z],
        device=device,
    )
