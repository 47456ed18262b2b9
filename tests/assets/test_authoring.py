"""The authoring scripts reproduce the committed USD files byte for byte; stair geometry is exact."""

import pytest
from pxr import Usd, UsdGeom

from newton_stairs.authoring.robots import ROBOT_PRESETS, WheeledBipedParams, author_robot
from newton_stairs.authoring.stairs import STAIRS_PRESETS, StairsParams, author_stairs
from newton_stairs.config import USD_ASSETS, ConfigError


@pytest.mark.parametrize("rel", sorted(ROBOT_PRESETS))
def test_robot_authoring_reproduces_committed_file(tmp_path, rel):
    out = tmp_path / "robot.usda"
    author_robot(ROBOT_PRESETS[rel], out)
    assert out.read_bytes() == (USD_ASSETS / rel).read_bytes(), f"re-run tools/author_robot.py --all for {rel}"


@pytest.mark.parametrize("rel", sorted(STAIRS_PRESETS))
def test_stairs_authoring_reproduces_committed_file(tmp_path, rel):
    out = tmp_path / "stairs.usda"
    author_stairs(STAIRS_PRESETS[rel], out)
    assert out.read_bytes() == (USD_ASSETS / rel).read_bytes(), f"re-run tools/author_stairs.py --all for {rel}"


def test_every_committed_usd_file_has_an_authoring_preset():
    committed = {str(p.relative_to(USD_ASSETS)) for p in USD_ASSETS.rglob("*.usda")}
    assert committed == set(ROBOT_PRESETS) | set(STAIRS_PRESETS)


def test_variant_robot_changes_the_file(tmp_path):
    base, variant = tmp_path / "a.usda", tmp_path / "b.usda"
    author_robot(WheeledBipedParams(), base)
    author_robot(WheeledBipedParams(wheel_radius=0.08), variant)
    assert base.read_bytes() != variant.read_bytes()


def _box_bounds(stage, path):
    prim = stage.GetPrimAtPath(path)
    bound = UsdGeom.Imageable(prim).ComputeWorldBound(Usd.TimeCode.Default(), UsdGeom.Tokens.default_)
    box = bound.ComputeAlignedRange()
    return box.GetMin(), box.GetMax()


def test_stair_boxes_match_segments_with_exact_risers():
    p = StairsParams(riser_height=0.15, tread_depth=0.3, num_steps=4, descent=True)
    stage = author_stairs(p)
    segments = p.segments()
    assert len(segments) == 4 + 3  # 3 steps up to the landing, landing, 3 steps down
    for i, (x0, x1, top) in enumerate(segments):
        lo, hi = _box_bounds(stage, f"/Stairs/step_{i:02d}")
        assert lo[0] == pytest.approx(x0, abs=1e-6) and hi[0] == pytest.approx(x1, abs=1e-6)
        assert lo[2] == pytest.approx(0.0, abs=1e-6) and hi[2] == pytest.approx(top, abs=1e-6)
    # consecutive blocks share their riser plane: no gaps, no overlaps, no ramps
    for (_, end, _), (start, _, _) in zip(segments, segments[1:], strict=False):
        assert end == pytest.approx(start)
    heights = [top for *_, top in segments]
    assert heights == pytest.approx([0.15, 0.30, 0.45, 0.60, 0.45, 0.30, 0.15])
    assert p.top_height == pytest.approx(0.6)
    ground_lo, ground_hi = _box_bounds(stage, "/Stairs/ground")
    assert ground_hi[2] == pytest.approx(0.0, abs=1e-6) and ground_lo[0] < 0 < p.length < ground_hi[0]


def test_side_walls_flank_the_stairs_along_the_whole_ground():
    p = StairsParams(riser_height=0.15, num_steps=3, wall_height=0.5, wall_thickness=0.1)
    stage = author_stairs(p)
    ground_lo, ground_hi = _box_bounds(stage, "/Stairs/ground")
    for name, side in (("wall_0", -1), ("wall_1", 1)):
        lo, hi = _box_bounds(stage, f"/Stairs/{name}")
        inner, outer = (hi[1], lo[1]) if side < 0 else (lo[1], hi[1])
        assert inner == pytest.approx(side * p.width / 2, abs=1e-6)  # flush with the stairs' side
        assert outer == pytest.approx(side * (p.width / 2 + 0.1), abs=1e-6)
        assert lo[0] == pytest.approx(ground_lo[0], abs=1e-6) and hi[0] == pytest.approx(ground_hi[0], abs=1e-6)
        assert lo[2] == pytest.approx(0.0, abs=1e-6) and hi[2] == pytest.approx(p.top_height + 0.5, abs=1e-6)
    assert not author_stairs(StairsParams()).GetPrimAtPath("/Stairs/wall_0").IsValid()  # default: open sides


def test_height_at_resolves_a_riser_to_the_block_it_starts():
    p = StairsParams(riser_height=0.1, tread_depth=0.3, num_steps=3, approach_length=2.0)
    assert p.height_at(1.999) == 0.0
    assert p.height_at(2.0) == pytest.approx(0.1)
    assert p.height_at(2.3) == pytest.approx(0.2)
    assert p.height_at(p.last_riser_x) == pytest.approx(0.3)
    assert p.height_at(p.length + 1.0) == 0.0


def test_single_step_variant():
    p = StairsParams(riser_height=0.42, num_steps=1)
    assert p.segments() == [(p.approach_length, p.approach_length + p.top_length, 0.42)]
    assert p.last_riser_x == p.first_riser_x


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"riser_height": 0.01}, "riser_height"),
        ({"riser_height": 0.8}, "riser_height"),
        ({"tread_depth": 0.1}, "tread_depth"),
        ({"num_steps": 0}, "num_steps"),
        ({"width": 0.0}, "width"),
    ],
)
def test_invalid_stairs_params_name_the_field(kwargs, field):
    with pytest.raises(ConfigError) as err:
        StairsParams(**kwargs)
    assert err.value.field == field
