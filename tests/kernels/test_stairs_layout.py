"""stairs_layout: per-world stair boxes from a level table and each world's riser-count lane, against NumPy
references (the lane's draw replicated bitwise)."""

import numpy as np
import pytest
import warp as wp
from warp_rng_ref import warp_randi

from newton_stairs.kernels._rng import STREAM_COUNT, STREAM_TERRAIN_LANE
from newton_stairs.kernels.stairs_layout import apply_stair_levels, choose_stair_lanes

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
LEVEL_COUNT = 5
BOX_COUNT = 6
EXTRA_SHAPES = 3  # ground plane and robot shapes that the kernel must never touch
FILL = -7.0


def level_table(rng):
    """Stairs of B boxes per level: box b is the b-th step (0.5 m tread), riser height 0.05 m per level."""
    tread = 0.5
    riser = 0.05 * (1 + np.arange(LEVEL_COUNT))[:, None]
    b = np.arange(BOX_COUNT)[None, :]
    half_z = 0.5 * riser * (b + 1)
    pose = np.zeros((LEVEL_COUNT, BOX_COUNT, 7), np.float32)
    pose[..., 0] = 1.0 + tread * (b + 0.5)
    pose[..., 2] = half_z
    pose[..., 3:] = rng.normal(size=(LEVEL_COUNT, BOX_COUNT, 4))  # any rotation: copied verbatim
    pose[..., 3:] /= np.linalg.norm(pose[..., 3:], axis=-1, keepdims=True)
    scale = np.stack(np.broadcast_arrays(0.5 * tread, 1.0, half_z), axis=-1).astype(np.float32)
    return {
        "level_box_pose": pose,
        "level_box_scale": scale,
        "level_grid_offset": rng.uniform(-5.0, 5.0, (LEVEL_COUNT, 3)).astype(np.float32),
        "level_last_riser_x": (1.0 + tread * (BOX_COUNT - 1) + np.arange(LEVEL_COUNT)).astype(np.float32),
    }


def random_box_shapes(rng, world_count):
    """Each world's boxes are scattered over the model's shape arrays, which also hold other shapes."""
    shape_count = world_count * BOX_COUNT + EXTRA_SHAPES
    return rng.permutation(shape_count)[: world_count * BOX_COUNT].reshape(world_count, BOX_COUNT).astype(np.int32)


def reference(level, table, box_shape, shape_count, mask=None):
    world_count = level.shape[0]
    transform = np.full((shape_count, 7), FILL, np.float32)
    scale = np.full((shape_count, 3), FILL, np.float32)
    grid_offset = np.full((world_count, 3), FILL, np.float32)
    last_riser_x = np.full(world_count, FILL, np.float32)
    lvl = np.clip(level, 0, LEVEL_COUNT - 1)
    active = np.ones(world_count, bool) if mask is None else mask != 0
    for w in np.flatnonzero(active):
        transform[box_shape[w]] = table["level_box_pose"][lvl[w]]
        scale[box_shape[w]] = table["level_box_scale"][lvl[w]]
        grid_offset[w] = table["level_grid_offset"][lvl[w]]
        last_riser_x[w] = table["level_last_riser_x"][lvl[w]]
    return transform, scale, grid_offset, last_riser_x


def run(level, table, box_shape, device, mask=None):
    world_count = level.shape[0]
    shape_count = world_count * BOX_COUNT + EXTRA_SHAPES
    outs = [
        wp.array(np.full((shape_count, 7), FILL, np.float32), dtype=wp.transform, device=device),
        wp.array(np.full((shape_count, 3), FILL, np.float32), dtype=wp.vec3, device=device),
        wp.array(np.full((world_count, 3), FILL, np.float32), dtype=wp.vec3, device=device),
        wp.array(np.full(world_count, FILL, np.float32), dtype=float, device=device),
    ]
    apply_stair_levels(
        wp.array(level, dtype=wp.int32, device=device),
        wp.array(table["level_box_pose"], dtype=wp.transform, device=device),
        wp.array(table["level_box_scale"], dtype=wp.vec3, device=device),
        wp.array(box_shape, dtype=wp.int32, device=device),
        wp.array(table["level_grid_offset"], dtype=wp.vec3, device=device),
        wp.array(table["level_last_riser_x"], dtype=float, device=device),
        *outs,
        mask=mask,
    )
    return [o.numpy() for o in outs]


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_matches_reference(device, world_count):
    rng = np.random.default_rng(world_count)
    table = level_table(rng)
    level = rng.integers(0, LEVEL_COUNT, world_count).astype(np.int32)
    box_shape = random_box_shapes(rng, world_count)
    got = run(level, table, box_shape, device)
    want = reference(level, table, box_shape, world_count * BOX_COUNT + EXTRA_SHAPES)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)


def test_other_shapes_untouched(device):
    """Shapes that are no world's stair box (ground, robot) keep their transform and scale."""
    rng = np.random.default_rng(1)
    box_shape = random_box_shapes(rng, 7)
    transform, scale, _, _ = run(np.zeros(7, np.int32), level_table(rng), box_shape, device)
    others = np.setdiff1d(np.arange(transform.shape[0]), box_shape)
    assert others.size == EXTRA_SHAPES
    np.testing.assert_array_equal(transform[others], FILL)
    np.testing.assert_array_equal(scale[others], FILL)


def test_level_clamped_to_table(device):
    """Out-of-range levels select the nearest real level: -3 -> 0, 99 -> L-1, L -> L-1."""
    rng = np.random.default_rng(2)
    table = level_table(rng)
    level = np.array([-3, 99, LEVEL_COUNT, 0, LEVEL_COUNT - 1], np.int32)
    box_shape = random_box_shapes(rng, 5)
    _, scale, grid_offset, last_riser_x = run(level, table, box_shape, device)
    want_level = [0, LEVEL_COUNT - 1, LEVEL_COUNT - 1, 0, LEVEL_COUNT - 1]
    np.testing.assert_array_equal(last_riser_x, table["level_last_riser_x"][want_level])
    np.testing.assert_array_equal(grid_offset, table["level_grid_offset"][want_level])
    np.testing.assert_array_equal(scale[box_shape[1]], table["level_box_scale"][LEVEL_COUNT - 1])


def test_masked_world_untouched(device, world_mask):
    rng = np.random.default_rng(3)
    table = level_table(rng)
    level = rng.integers(0, LEVEL_COUNT, 7).astype(np.int32)
    box_shape = random_box_shapes(rng, 7)
    mask_np, mask = world_mask(7, device)
    got = run(level, table, box_shape, device, mask=mask)
    want = reference(level, table, box_shape, 7 * BOX_COUNT + EXTRA_SHAPES, mask=mask_np)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)
    np.testing.assert_array_equal(got[0][box_shape[mask_np == 0]], FILL)
    np.testing.assert_array_equal(got[3][mask_np == 0], FILL)


def test_single_box(device):
    """B = 1: box 0 is also the thread that writes the per-world values."""
    rng = np.random.default_rng(4)
    table = {k: v[:, :1] if v.ndim == 3 else v for k, v in level_table(rng).items()}
    outs = [
        wp.zeros(4, dtype=wp.transform, device=device),
        wp.zeros(4, dtype=wp.vec3, device=device),
        wp.zeros(2, dtype=wp.vec3, device=device),
        wp.zeros(2, dtype=float, device=device),
    ]
    apply_stair_levels(
        wp.array([1, 3], dtype=wp.int32, device=device),
        wp.array(table["level_box_pose"], dtype=wp.transform, device=device),
        wp.array(table["level_box_scale"], dtype=wp.vec3, device=device),
        wp.array([[2], [0]], dtype=wp.int32, device=device),
        wp.array(table["level_grid_offset"], dtype=wp.vec3, device=device),
        wp.array(table["level_last_riser_x"], dtype=float, device=device),
        *outs,
    )
    np.testing.assert_array_equal(outs[0].numpy()[[2, 0]], table["level_box_pose"][[1, 3], 0])
    np.testing.assert_array_equal(outs[3].numpy(), table["level_last_riser_x"][[1, 3]])


def test_launcher_validation(device):
    table = level_table(np.random.default_rng(5))
    args = {
        "level": wp.zeros(7, dtype=wp.int32, device=device),
        "level_box_pose": wp.array(table["level_box_pose"], dtype=wp.transform, device=device),
        "level_box_scale": wp.array(table["level_box_scale"], dtype=wp.vec3, device=device),
        "box_shape": wp.zeros((7, BOX_COUNT), dtype=wp.int32, device=device),
        "level_grid_offset": wp.array(table["level_grid_offset"], dtype=wp.vec3, device=device),
        "level_last_riser_x": wp.array(table["level_last_riser_x"], dtype=float, device=device),
        "shape_transform": wp.zeros(50, dtype=wp.transform, device=device),
        "shape_scale": wp.zeros(50, dtype=wp.vec3, device=device),
        "grid_offset": wp.zeros(7, dtype=wp.vec3, device=device),
        "last_riser_x": wp.zeros(7, dtype=float, device=device),
    }
    apply_stair_levels(**args)  # the valid call runs
    cases = [
        ("level", wp.zeros(7, dtype=float, device=device), "^level: expected dtype int32, got float32"),
        ("level_box_scale", args["level_box_scale"][:, :5], r"^level_box_scale: expected shape \(5, 6\)"),
        ("box_shape", wp.zeros((6, BOX_COUNT), dtype=wp.int32, device=device), r"^box_shape: expected shape \(7, 6\)"),
        ("level_grid_offset", wp.zeros(4, dtype=wp.vec3, device=device), r"^level_grid_offset: expected shape \(5,\)"),
        ("shape_scale", wp.zeros(49, dtype=wp.vec3, device=device), r"^shape_scale: expected shape \(50,\)"),
        ("shape_transform", wp.zeros(50, dtype=wp.vec3, device=device), "^shape_transform: expected dtype transform"),
        ("last_riser_x", wp.zeros(8, dtype=float, device=device), r"^last_riser_x: expected shape \(7,\)"),
        ("level_box_pose", wp.zeros((0, BOX_COUNT), dtype=wp.transform, device=device), "^level_box_pose: .*one level"),
        ("level_box_pose", wp.zeros((LEVEL_COUNT, 0), dtype=wp.transform, device=device), "^level_box_pose: .*one box"),
    ]
    for name, bad, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            apply_stair_levels(**{**args, name: bad})
    with pytest.raises(ValueError, match=r"^mask: expected shape \(7,\)"):
        apply_stair_levels(**args, mask=wp.zeros(6, dtype=wp.int32, device=device))


def run_lanes(level, seed, device, num_counts, mask=None, fill=-1, per_world=False):
    lane = wp.array(np.full(level.shape[0], fill, np.int32), dtype=wp.int32, device=device)
    choose_stair_lanes(
        wp.array(level, dtype=wp.int32, device=device),
        wp.array([seed], dtype=wp.int32, device=device),
        lane,
        num_levels=LEVEL_COUNT,
        num_counts=num_counts,
        per_world=per_world,
        mask=None if mask is None else wp.array(mask, dtype=wp.int32, device=device),
    )
    return lane.numpy()


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
@pytest.mark.parametrize("num_counts", [1, 3])
def test_lanes_match_reference(device, world_count, num_counts):
    rng = np.random.default_rng(world_count + num_counts)
    level = rng.integers(-2, LEVEL_COUNT + 2, world_count).astype(np.int32)  # out of range: clamped
    seed = 12345
    worlds = np.arange(world_count)
    count = warp_randi(seed, worlds * STREAM_COUNT + STREAM_TERRAIN_LANE, num_counts) if num_counts > 1 else 0
    expected = count * LEVEL_COUNT + np.clip(level, 0, LEVEL_COUNT - 1)
    np.testing.assert_array_equal(run_lanes(level, seed, device, num_counts), expected)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
@pytest.mark.parametrize("num_counts", [1, 3])
def test_per_world_lanes_keep_each_worlds_count_at_every_seed(device, world_count, num_counts):
    rng = np.random.default_rng(world_count + num_counts)
    level = rng.integers(-2, LEVEL_COUNT + 2, world_count).astype(np.int32)  # out of range: clamped
    expected = (np.arange(world_count) % num_counts) * LEVEL_COUNT + np.clip(level, 0, LEVEL_COUNT - 1)
    for seed in (12345, 7):  # no draw: the seed changes nothing
        np.testing.assert_array_equal(run_lanes(level, seed, device, num_counts, per_world=True), expected)
    mask = (np.arange(world_count) % 2).astype(np.int32)
    lane = run_lanes(level, 3, device, num_counts, mask=mask, fill=-1, per_world=True)
    np.testing.assert_array_equal(lane, np.where(mask == 1, expected, -1))  # unmasked worlds untouched


def test_one_count_gives_the_level_and_three_counts_are_drawn_evenly(device):
    level = np.arange(3000, dtype=np.int32) % LEVEL_COUNT
    np.testing.assert_array_equal(run_lanes(level, 7, device, 1), level)
    lane = run_lanes(level, 7, device, 3)
    np.testing.assert_array_equal(lane % LEVEL_COUNT, level)  # the level is kept, only the count is drawn
    share = np.bincount(lane // LEVEL_COUNT, minlength=3) / lane.size
    np.testing.assert_allclose(share, 1 / 3, atol=0.03)  # 3000 draws: 3 sigma of a share is 0.026
    assert (run_lanes(level, 8, device, 3) != lane).any()  # another seed, other draws


def test_masked_world_lane_untouched(device, world_mask):
    mask, _ = world_mask(7, device)
    level = np.arange(7, dtype=np.int32) % LEVEL_COUNT
    lane = run_lanes(level, 3, device, 2, mask=mask)
    assert (lane[mask == 0] == -1).all()
    assert (lane[mask == 1] % LEVEL_COUNT == level[mask == 1]).all()


def test_lane_launcher_validation(device):
    args = {
        "level": wp.zeros(7, dtype=wp.int32, device=device),
        "seed": wp.zeros(1, dtype=wp.int32, device=device),
        "lane": wp.zeros(7, dtype=wp.int32, device=device),
    }
    choose_stair_lanes(**args, num_levels=LEVEL_COUNT, num_counts=2)  # the valid call runs
    cases = [
        ({"level": wp.zeros(7, dtype=float, device=device)}, {}, "^level: expected dtype int32, got float32"),
        ({"seed": wp.zeros(2, dtype=wp.int32, device=device)}, {}, r"^seed: expected shape \(1,\)"),
        ({"lane": wp.zeros(6, dtype=wp.int32, device=device)}, {}, r"^lane: expected shape \(7,\)"),
        ({}, {"num_levels": 0}, "^num_levels: must be an int >= 1, got 0"),
        ({}, {"num_counts": 1.5}, "^num_counts: must be an int >= 1, got 1.5"),
        ({}, {"num_counts": True}, "^num_counts: must be an int >= 1, got True"),
        ({}, {"per_world": 1}, "^per_world: must be a bool, got 1"),
    ]
    for arrays, sizes, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            choose_stair_lanes(**{**args, **arrays}, **({"num_levels": LEVEL_COUNT, "num_counts": 2} | sizes))
    with pytest.raises(ValueError, match=r"^mask: expected shape \(7,\)"):
        choose_stair_lanes(
            **args, num_levels=LEVEL_COUNT, num_counts=2, mask=wp.zeros(6, dtype=wp.int32, device=device)
        )
