"""height_scan: scan pattern, base-minus-terrain scan and terrain height against NumPy references."""

import math

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.height_scan import (
    HeightGrid,
    compute_height_scan,
    compute_terrain_height,
    make_scan_pattern,
)

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
EDGE_TOLERANCE = 1e-3  # cells, as documented in the module


def lookup(heights, origin, cell, x, y):
    """Half-open nearest-cell lookup with border clamping (the module's documented convention), float64."""
    i = np.clip(np.floor((x - origin[0]) / cell + EDGE_TOLERANCE), 0, heights.shape[0] - 1).astype(int)
    j = np.clip(np.floor((y - origin[1]) / cell + EDGE_TOLERANCE), 0, heights.shape[1] - 1).astype(int)
    return heights[i, j].astype(np.float64)


def reference_scan(pos, yaw, offset, pattern, heights, origin, cell, shift=(0.0, 0.0)):
    """x_ext = base_z - terrain_z, heading from the known yaw (not the kernel's quaternion math)."""
    base = pos.astype(np.float64) + offset
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    x = base[:, 0:1] + c * pattern[:, 0] - s * pattern[:, 1] + shift[0]
    y = base[:, 1:2] + s * pattern[:, 0] + c * pattern[:, 1] + shift[1]
    return base[:, 2:3] - lookup(heights, origin, cell, x, y)


def assert_matches_up_to_edges(got, reference):
    """``got`` equals ``reference(shift)`` everywhere, up to float32 rounding of points on a cell edge.

    The kernel computes positions in float32 and the reference in float64, so a point within ~1e-6 m of
    an edge may fall on either side. Such a point must match the reference shifted by +-10 um (a real
    misindexing would differ by a whole cell and fail), and they must be rare.
    """
    ok = np.isclose(got, reference((0.0, 0.0)), atol=1e-5, rtol=0)
    ambiguous = ~ok
    for dx in (-1e-5, 0.0, 1e-5):
        for dy in (-1e-5, 0.0, 1e-5):
            ok |= np.isclose(got, reference((dx, dy)), atol=1e-5, rtol=0)
    assert ok.all(), f"{(~ok).sum()} points differ from the reference"
    assert ambiguous.mean() < 1e-3


def assert_scan_matches(got, pos, yaw, offset, pattern, heights, origin, cell):
    assert_matches_up_to_edges(
        got, lambda shift: reference_scan(pos, yaw, offset, pattern, heights, origin, cell, shift)
    )


def random_grid(rng):
    """12 m x 3 m at 5 cm, every cell a different height, so any misindexing shows."""
    heights = rng.uniform(0.0, 0.5, (240, 60)).astype(np.float32)
    return heights, (-1.0, -1.5), 0.05


def random_worlds(rng, npref, world_count, max_tilt=1.2):
    """Poses with known yaw and roll/pitch up to ``max_tilt`` (ignored by the scan); some off the grid."""
    yaw = rng.uniform(-np.pi, np.pi, world_count)
    quat = npref.quat_from_rpy(
        rng.uniform(-max_tilt, max_tilt, world_count), rng.uniform(-max_tilt, max_tilt, world_count), yaw
    )
    pos = rng.uniform((-2.5, -2.5, 0.3), (12.0, 2.5, 1.0), (world_count, 3))
    pose = np.concatenate([pos, quat], axis=1).astype(np.float32)
    offset = rng.uniform((-0.5, -0.5, -0.1), (0.5, 0.5, 0.1), (world_count, 3)).astype(np.float32)
    return pose, yaw, offset


def scan_on(device, pose, offset, pattern, grid_np, per_point=None, mask=None, fill=-7.0):
    heights, origin, cell = grid_np
    grid = HeightGrid(wp.array(heights, dtype=float, device=device), origin, cell)
    scan = wp.array(np.full((pose.shape[0], pattern.shape[0]), fill, np.float32), device=device)
    compute_height_scan(
        wp.array(pose, dtype=wp.transform, device=device),
        wp.array(offset, dtype=wp.vec3, device=device),
        wp.array(pattern, dtype=wp.vec2, device=device),
        grid,
        scan,
        mask=mask,
        per_point=per_point,
    )
    return scan.numpy()


def test_scan_pattern_seed_layout():
    """P_x = 1.25, P_y = 0.5 at 5 cm: 26 forward x 11 lateral = 286 points, x-major, both ends inclusive."""
    pattern = make_scan_pattern(1.25, 0.5, 0.05)
    assert pattern.shape == (286, 2) and pattern.dtype == np.float32
    np.testing.assert_allclose(np.unique(pattern[:, 0]), np.arange(26) * 0.05, atol=1e-6)
    np.testing.assert_allclose(np.unique(pattern[:, 1]), np.arange(-5, 6) * 0.05, atol=1e-6)
    np.testing.assert_allclose(pattern[:11, 0], 0.0)  # first row: x = 0 across the width
    np.testing.assert_allclose(pattern[:11, 1], np.arange(-5, 6) * 0.05, atol=1e-6)
    np.testing.assert_allclose(pattern[-1], [1.25, 0.25], atol=1e-6)
    assert make_scan_pattern(0.75).shape == (16 * 11, 2)
    assert make_scan_pattern(0.05, 0.0).shape == (2, 2)


def test_scan_pattern_px_zero_has_no_points():
    """P_x = 0 is the seed's case without prior knowledge: no points at all."""
    assert make_scan_pattern(0.0).shape == (0, 2)


@pytest.mark.parametrize(
    ("args", "name"),
    [
        ((1.23,), "p_x"),
        ((-0.5,), "p_x"),
        ((1.0, 0.45), "p_y"),
        ((1.0, 0.5, 0.0), "spacing"),
        ((math.nan,), "p_x"),
    ],
)
def test_scan_pattern_rejects(args, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        make_scan_pattern(*args)


@pytest.mark.parametrize("per_point", [True, False])
@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_matches_reference(device, npref, world_count, per_point):
    rng = np.random.default_rng(world_count)
    grid_np = random_grid(rng)
    pose, yaw, offset = random_worlds(rng, npref, world_count)
    pattern = make_scan_pattern(1.25, 0.5, 0.05)
    got = scan_on(device, pose, offset, pattern, grid_np, per_point)
    assert_scan_matches(got, pose[:, :3], yaw, offset, pattern, *grid_np)


def test_thread_layouts_agree_bitwise(device, npref):
    rng = np.random.default_rng(11)
    grid_np = random_grid(rng)
    pose, _, offset = random_worlds(rng, npref, 64)
    pattern = make_scan_pattern(0.75)
    a = scan_on(device, pose, offset, pattern, grid_np, per_point=True)
    b = scan_on(device, pose, offset, pattern, grid_np, per_point=False)
    np.testing.assert_array_equal(a, b)


def stair_grid(rise=0.15, steps=4):
    """Risers on cell boundaries: 5 cm cells from x = 0, treads 0.25 m (5 cells), first riser at x = 1.0."""
    i = np.arange(100)
    step = np.clip((i - 20) // 5 + 1, 0, steps)
    heights = np.repeat((rise * step)[:, None], 40, axis=1).astype(np.float32)
    return heights, (0.0, -1.0), 0.05


def stair_profile(x, rise=0.15, steps=4):
    return rise * np.clip(np.floor((x - 1.0) / 0.25) + 1, 0, steps)


@pytest.mark.parametrize("per_point", [True, False])
def test_stair_on_cell_boundaries_is_exact(device, npref, per_point):
    """Scan of a stair whose risers lie on cell edges equals the analytic step profile (no ramp).

    Points within 0.1 mm of a riser are left out here (covered by test_point_exactly_on_edge).
    """
    rng = np.random.default_rng(2)
    world_count = 256
    yaw = rng.uniform(-np.pi, np.pi, world_count)
    pose = np.concatenate(
        [
            rng.uniform((0.0, -0.3, 0.5), (3.0, 0.3, 0.9), (world_count, 3)),
            npref.quat_from_rpy(0.0, 0.0, yaw),
        ],
        1,
    ).astype(np.float32)
    offset = np.zeros((world_count, 3), np.float32)
    pattern = make_scan_pattern(1.25)
    got = scan_on(device, pose, offset, pattern, stair_grid(), per_point)
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    x = pose[:, 0:1].astype(np.float64) + c * pattern[:, 0] - s * pattern[:, 1]
    near_riser = np.min(np.abs(x[..., None] - np.array([1.0, 1.25, 1.5, 1.75])), axis=-1) < 1e-4
    want = pose[:, 2:3] - stair_profile(x)
    np.testing.assert_allclose(got[~near_riser], want[~near_riser], atol=1e-6, rtol=0)
    assert near_riser.mean() < 0.01


@pytest.mark.parametrize("per_point", [True, False])
def test_point_exactly_on_edge(device, npref, per_point):
    """A point exactly on an edge takes the height of the cell that begins there (half-open cells).

    World 0: base x = 0.95, point x = +0.05 -> x = 1.0, the first riser: height 0.15 (upper tread), while
    the point at x_b = 0 (x = 0.95) reads 0. World 1: base x = 0.9, points at 0.1 (edge) and 0.099 (1 mm
    short: lower tread). World 2: lateral edge; heights change at y = 0, base y = -0.05 yawed +90 deg so
    the point x_b = 0.05 lands on y = 0. World 3: dyadic, exactly representable edge (x = 1.25 = 1 + 5 cells).
    """
    heights, origin, cell = stair_grid()
    heights = heights.copy()
    heights[:, 20:] += 1.0  # lateral step at y = 0 (cell j = 20 begins at y = -1 + 20 * 0.05)
    pose = np.zeros((4, 7), np.float32)
    pose[:, 3:] = [0, 0, 0, 1]
    pose[0, :3] = [0.95, -0.5, 0.6]
    pose[1, :3] = [0.9, -0.5, 0.6]
    pose[2, :3] = [0.5, -0.05, 0.6]
    pose[2, 3:] = npref.quat_from_rpy(0.0, 0.0, np.pi / 2)[0]
    pose[3, :3] = [1.0, -0.5, 0.6]
    pattern = np.array([[0.0, 0.0], [0.05, 0.0], [0.1, 0.0], [0.099, 0.0], [0.25, 0.0]], np.float32)
    got = scan_on(device, pose, np.zeros((4, 3), np.float32), pattern, (heights, origin, cell), per_point)
    terrain = pose[:, 2:3] - got
    np.testing.assert_allclose(terrain[0, :2], [0.0, 0.15], atol=1e-6)
    np.testing.assert_allclose(terrain[1, 2:4], [0.15, 0.0], atol=1e-6)
    np.testing.assert_allclose(terrain[2, :2], [0.0, 1.0], atol=1e-6)  # y = -0.05 -> 0, y = 0 -> +1
    np.testing.assert_allclose(terrain[3, [0, 4]], [0.15, 0.3], atol=1e-6)


@pytest.mark.parametrize("per_point", [True, False])
def test_outside_grid_clamps_to_border(device, per_point):
    """Off-grid points read the nearest border cell, even 1e30 m away (no int overflow)."""
    heights = (10.0 * np.arange(4)[:, None] + np.arange(3)[None, :]).astype(np.float32)  # h[i, j] = 10 i + j
    pose = np.zeros((5, 7), np.float32)
    pose[:, 3:] = [0, 0, 0, 1]
    pose[:, :3] = [[-5.0, 0.1, 0.0], [9.0, 0.1, 0.0], [0.1, -9.0, 0.0], [0.1, 9.0, 0.0], [1e30, -1e30, 0.0]]
    got = scan_on(device, pose, np.zeros((5, 3), np.float32), np.zeros((1, 2), np.float32), (heights, (0, 0), 1.0))
    np.testing.assert_array_equal(-got[:, 0], [0.0, 30.0, 0.0, 2.0, 30.0])


def test_px_zero_is_noop(device, npref):
    """ray_count 0 (P_x = 0): a valid call that launches nothing; the terrain height still works."""
    rng = np.random.default_rng(4)
    pose, _, offset = random_worlds(rng, npref, 7)
    pattern = make_scan_pattern(0.0)
    got = scan_on(device, pose, offset, pattern, random_grid(rng))
    assert got.shape == (7, 0)


@pytest.mark.parametrize("per_point", [True, False])
def test_nonfinite_input_gives_nan(device, per_point):
    """NaN/inf pose, offset or height give NaN at the affected points only; other worlds are exact.

    World 0: NaN position; 1: NaN quaternion; 2: inf position; 3: NaN offset; 4: finite, on a NaN cell
    for its first point only; 5: finite reference world.
    """
    heights = np.arange(16, dtype=np.float32).reshape(4, 4)
    heights[0, 0] = np.nan
    pose = np.tile(np.array([2.5, 2.5, 5.0, 0, 0, 0, 1], np.float32), (6, 1))
    pose[0, 0] = np.nan
    pose[1, 3:] = np.nan
    pose[2, 1] = np.inf
    pose[4, :2] = [0.5, 0.5]
    offset = np.zeros((6, 3), np.float32)
    offset[3, 2] = np.nan
    pattern = np.array([[0.0, 0.0], [1.0, 0.0]], np.float32)
    got = scan_on(device, pose, offset, pattern, (heights, (0, 0), 1.0), per_point)
    assert np.isnan(got[:4]).all()
    assert np.isnan(got[4, 0]) and got[4, 1] == 5.0 - heights[1, 0]
    np.testing.assert_array_equal(got[5], [5.0 - heights[2, 2], 5.0 - heights[3, 2]])


@pytest.mark.parametrize("per_point", [True, False])
def test_masked_world_not_written(device, npref, world_mask, per_point):
    rng = np.random.default_rng(6)
    grid_np = random_grid(rng)
    pose, yaw, offset = random_worlds(rng, npref, 7)
    pattern = make_scan_pattern(0.5)
    mask_np, mask = world_mask(7, device)
    got = scan_on(device, pose, offset, pattern, grid_np, per_point, mask=mask)
    active = mask_np != 0
    np.testing.assert_array_equal(got[~active], -7.0)
    assert_scan_matches(got[active], pose[active, :3], yaw[active], offset[active], pattern, *grid_np)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_terrain_height_matches_reference(device, npref, world_count, world_mask):
    """Terrain z below the base in the world frame: grid height minus the world's offset z."""
    rng = np.random.default_rng(100 + world_count)
    heights, origin, cell = random_grid(rng)
    pose, _, offset = random_worlds(rng, npref, world_count)
    mask_np, mask = world_mask(world_count, device)
    terrain_z = wp.array(np.full(world_count, -7.0, np.float32), device=device)
    compute_terrain_height(
        wp.array(pose, dtype=wp.transform, device=device),
        wp.array(offset, dtype=wp.vec3, device=device),
        HeightGrid(wp.array(heights, device=device), origin, cell),
        terrain_z,
        mask=mask,
    )
    active = mask_np != 0
    base = pose[active, :3].astype(np.float64) + offset[active]
    got = terrain_z.numpy()
    np.testing.assert_array_equal(got[~active], -7.0)

    def reference(shift):
        return lookup(heights, origin, cell, base[:, 0] + shift[0], base[:, 1] + shift[1]) - offset[active, 2]

    assert_matches_up_to_edges(got[active], reference)


def test_strided_base_pose_view(device, npref):
    """base_pose as every third transform of a body_q-like array (a strided view) reads the right bodies."""
    rng = np.random.default_rng(8)
    grid_np = random_grid(rng)
    pose, yaw, offset = random_worlds(rng, npref, 9)
    body_q = np.repeat(pose, 3, axis=0)
    body_q[1::3, :3] += 100.0  # other bodies elsewhere: reading them would be visible
    body_q[2::3, :3] -= 100.0
    pattern = make_scan_pattern(0.25)
    heights, origin, cell = grid_np
    scan = wp.zeros((9, pattern.shape[0]), dtype=float, device=device)
    compute_height_scan(
        wp.array(body_q, dtype=wp.transform, device=device)[::3],
        wp.array(offset, dtype=wp.vec3, device=device),
        wp.array(pattern, dtype=wp.vec2, device=device),
        HeightGrid(wp.array(heights, device=device), origin, cell),
        scan,
    )
    assert_scan_matches(scan.numpy(), pose[:, :3], yaw, offset, pattern, *grid_np)


def test_launcher_validation(device):
    pose = wp.zeros(7, dtype=wp.transform, device=device)
    offset = wp.zeros(7, dtype=wp.vec3, device=device)
    pattern = wp.zeros(3, dtype=wp.vec2, device=device)
    grid = HeightGrid(wp.zeros((4, 4), dtype=float, device=device), (0.0, 0.0), 0.05)
    scan = wp.zeros((7, 3), dtype=float, device=device)
    with pytest.raises(ValueError, match=r"^scan: expected shape \(7, 3\), got \(7, 2\)"):
        compute_height_scan(pose, offset, pattern, grid, wp.zeros((7, 2), dtype=float, device=device))
    with pytest.raises(ValueError, match=r"^grid_offset: expected shape \(7,\), got \(6,\)"):
        compute_height_scan(pose, wp.zeros(6, dtype=wp.vec3, device=device), pattern, grid, scan)
    with pytest.raises(ValueError, match="^pattern: expected dtype vec2f, got vec3f"):
        compute_height_scan(pose, offset, wp.zeros(3, dtype=wp.vec3, device=device), grid, scan)
    with pytest.raises(ValueError, match="^base_pose: expected dtype transformf"):
        compute_height_scan(wp.zeros(7, dtype=wp.vec3, device=device), offset, pattern, grid, scan)
    with pytest.raises(ValueError, match="^grid: expected a HeightGrid"):
        compute_height_scan(pose, offset, pattern, grid.heights, scan)
    with pytest.raises(ValueError, match="^terrain_z: expected shape"):
        compute_terrain_height(pose, offset, grid, wp.zeros(8, dtype=float, device=device))
    with pytest.raises(ValueError, match="^mask: expected dtype int32"):
        compute_height_scan(pose, offset, pattern, grid, scan, mask=wp.zeros(7, dtype=float, device=device))
    with pytest.raises(ValueError, match="^cell_size: must be > 0"):
        HeightGrid(grid.heights, (0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="^heights: expected at least one cell"):
        HeightGrid(wp.zeros((0, 4), dtype=float, device=device), (0.0, 0.0), 0.05)
    with pytest.raises(ValueError, match="^origin: expected two finite numbers"):
        HeightGrid(grid.heights, (0.0, math.inf), 0.05)
