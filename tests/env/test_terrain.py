"""StairTerrain (NumPy): level tables and the shared height grid, with and without side walls."""

import numpy as np
import pytest

from newton_stairs.authoring.stairs import StairsParams
from newton_stairs.config import ConfigError, TerrainCfg
from newton_stairs.terrain import StairTerrain


def _cell_centres(terrain: StairTerrain, level: int):
    """World (x, y) of every cell centre of ``level``'s lane, shaped like its slice of the grid."""
    cell = terrain.cfg.cell_size
    x_cells, total = terrain.heights.shape
    y_cells = total // len(terrain.levels)
    xc = terrain.grid_origin[0] + (np.arange(x_cells) + 0.5) * cell
    yc = (np.arange(y_cells) + 0.5) * cell - terrain.lane_width / 2
    lane = terrain.heights[:, level * y_cells : (level + 1) * y_cells]
    return xc, yc, lane


@pytest.mark.parametrize("wall_height", [0.0, 0.5])
def test_grid_centre_line_follows_the_segments_and_walls_rise_above_the_landing(wall_height):
    cfg = TerrainCfg(riser_heights=(0.05, 0.15), wall_height=wall_height)
    terrain = StairTerrain(cfg)
    for level, p in enumerate(terrain.levels):
        xc, yc, lane = _cell_centres(terrain, level)
        centre = np.argmin(np.abs(yc))
        np.testing.assert_allclose(lane[:, centre], [p.height_at(x) for x in xc], atol=1e-6)
        wall = (np.abs(yc) > p.width / 2) & (np.abs(yc) < p.width / 2 + p.wall_thickness)
        outside = np.abs(yc) > p.width / 2 + p.wall_thickness
        if wall_height:
            assert wall.sum() == 2 * round(p.wall_thickness / cfg.cell_size)  # one wall on each side
            along = (xc >= -p.ground_margin) & (xc < p.length + p.ground_margin)
            np.testing.assert_allclose(lane[np.ix_(along, wall)], p.top_height + wall_height, atol=1e-6)
        else:
            assert (lane[:, wall] == 0).all()
        assert (lane[:, outside] == 0).all()  # beyond the walls (or the stairs' sides): flat ground
        # the reference lookup agrees with the grid at every cell centre
        sample = [(i, j) for i in range(0, len(xc), 7) for j in range(0, len(yc), 5)]
        np.testing.assert_allclose(
            [lane[i, j] for i, j in sample], [terrain.height_at(level, xc[i], yc[j]) for i, j in sample], atol=1e-6
        )


def test_a_low_first_rung_spaces_the_levels_from_it():
    # a curriculum that starts under the seeds' 5 cm (a blind robot's foot clearance): levels linear from 2 cm
    terrain = StairTerrain(TerrainCfg(riser_range=(0.02, 0.29), num_levels=4, num_steps=1))
    np.testing.assert_allclose(terrain.riser_heights, [0.02, 0.11, 0.20, 0.29], atol=1e-6)
    p = terrain.levels[0]
    assert terrain.height_at(0, p.first_riser_x + 0.025, 0.0) == pytest.approx(0.02)
    assert terrain.height_at(0, p.first_riser_x - 0.025, 0.0) == pytest.approx(0.0)


def test_tables_hold_steps_then_walls_per_level():
    terrain = StairTerrain(TerrainCfg(riser_heights=(0.05, 0.20), wall_height=0.4))
    steps = len(terrain.template.segments())
    assert terrain.box_names == [f"step_{i:02d}" for i in range(steps)] + ["wall_0", "wall_1"]
    t = terrain.tables
    for level, p in enumerate(terrain.levels):
        for b, (x0, x1, top) in enumerate(p.segments()):
            np.testing.assert_allclose(t.box_pose[level, b, :3], [(x0 + x1) / 2, 0.0, top / 2], atol=1e-6)
            np.testing.assert_allclose(t.box_scale[level, b], [(x1 - x0) / 2, p.width / 2, top / 2], atol=1e-6)
        for b, side in ((steps, -1), (steps + 1, 1)):
            y = side * (p.width + p.wall_thickness) / 2
            assert t.box_pose[level, b, 1] == pytest.approx(y)
            assert t.box_pose[level, b, 2] + t.box_scale[level, b, 2] == pytest.approx(p.top_height + 0.4)
            assert t.box_pose[level, b, 2] - t.box_scale[level, b, 2] == pytest.approx(0.0, abs=1e-6)  # on the ground
        np.testing.assert_allclose(t.box_pose[level, :, 3:], [[0, 0, 0, 1]] * terrain.box_count)
    # the taller level's walls are taller: the walls follow each level's landing
    assert t.box_scale[1, steps, 2] > t.box_scale[0, steps, 2]


def test_mixed_riser_counts_get_one_lane_per_count_and_level():
    """num_steps_choices (1, 3), two levels: lanes k * 2 + level; every lane has the three-riser boxes, and a
    one-riser lane parks the two steps it lacks below the ground, outside the height grid."""
    cfg = TerrainCfg(riser_heights=(0.05, 0.15), num_steps_choices=(1, 3), wall_height=0.5)
    terrain = StairTerrain(cfg)
    assert (terrain.num_levels, len(terrain.levels), terrain.step_counts) == (2, 4, (1, 3))
    assert terrain.lane_num_steps.tolist() == [1, 1, 3, 3] and terrain.lane(1, 1) == 3
    np.testing.assert_allclose(terrain.riser_heights, [0.05, 0.15])
    assert terrain.box_names == ["step_00", "step_01", "step_02", "wall_0", "wall_1"]
    assert terrain.template.num_steps == 3
    (px, _, pz), half = terrain.parked_box
    assert pz + half[2] < -0.9  # below the ground
    assert px + half[0] < terrain.grid_origin[0]  # behind the grid's first cell
    t = terrain.tables
    for lane, p in enumerate(terrain.levels):
        assert p.riser_height == cfg.riser_heights[lane % 2] and p.num_steps == cfg.num_steps_choices[lane // 2]
        own = {name: c for name, c, _ in p.boxes()}
        for b, name in enumerate(terrain.box_names):
            centre = own.get(name, terrain.parked_box[0])
            np.testing.assert_allclose(t.box_pose[lane, b, :3], centre, atol=1e-6)
        assert t.last_riser_x[lane] == pytest.approx(p.last_riser_x)
        assert t.landing_z[lane] == pytest.approx(p.top_height - p.riser_height / 2)
        xc, yc, grid = _cell_centres(terrain, lane)
        np.testing.assert_allclose(grid[:, np.argmin(np.abs(yc))], [p.height_at(x) for x in xc], atol=1e-6)
        assert grid.max() == pytest.approx(p.top_height + 0.5)  # its own walls, nothing of a longer layout
    # one count is the single-lane terrain of before
    one = StairTerrain(TerrainCfg(riser_heights=(0.05, 0.15), num_steps_choices=(3,), wall_height=0.5))
    np.testing.assert_array_equal(one.tables.box_pose, t.box_pose[2:])
    np.testing.assert_array_equal(one.heights, StairTerrain(TerrainCfg(riser_heights=(0.05, 0.15), num_steps=3,
                                                                       wall_height=0.5)).heights)  # fmt: skip


def test_no_walls_leaves_only_the_steps():
    terrain = StairTerrain(TerrainCfg(wall_height=0.0))
    assert terrain.box_names == [f"step_{i:02d}" for i in range(len(terrain.template.segments()))]
    assert TerrainCfg().wall_height > 0, "walls are the default terrain"


def test_walls_do_not_overlap_the_steps():
    p = StairsParams(riser_height=0.1, num_steps=3, wall_height=0.5, descent=True)
    boxes = {name: (np.array(c), np.array(h)) for name, c, h in p.boxes()}
    for name in ("wall_0", "wall_1"):
        c, h = boxes[name]
        assert abs(c[1]) - h[1] == pytest.approx(p.width / 2)  # the wall's inner face is the stairs' side
        assert c[0] - h[0] == pytest.approx(-p.ground_margin)
        assert c[0] + h[0] == pytest.approx(p.length + p.ground_margin)


@pytest.mark.parametrize(
    ("make", "field"),
    [
        (lambda: TerrainCfg(wall_height=-0.1), "terrain.wall_height"),
        (lambda: StairsParams(wall_height=-0.1), "wall_height"),
        (lambda: StairsParams(wall_thickness=0.0), "wall_thickness"),
    ],
)
def test_bad_wall_sizes_name_the_field(make, field):
    with pytest.raises(ConfigError, match=field):
        make()
