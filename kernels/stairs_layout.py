"""Per-world stair geometry at reset: a world's terrain level picks which staircase its boxes form.

Every world owns the same number B of static box shapes (its stairs). Each terrain level l in [0, L)
defines where those B boxes are and how big: ``level_box_pose[l, b]`` (a ``wp.transform``, the pose
Newton's ``shape_transform`` holds for a static shape, i.e. world frame) and ``level_box_scale[l, b]``
(box half extents [m], Newton's ``shape_scale`` of a box). A reset writes the chosen level's poses and
half extents into the model's flat shape arrays at the world's shape indices ``box_shape[w, b]``, and
the level's height-grid offset and last-riser x into the per-world arrays the height scan and stair
progress kernels read. Levels are thus a table built once; nothing is rebuilt at reset. The env then
tells the solver that shape properties changed (``notify_model_changed``), outside this kernel.

The poses are copied verbatim, without adding a per-world origin: the level table is in the frame that
Newton stores for the worlds' static shapes (worlds at a shared origin, which Newton's separate worlds
allow because worlds never collide with each other).

With several riser counts per level (``TerrainCfg.num_steps_choices``) the table has one row per (count,
level), a lane ``k * L + l``; ``choose_stair_lanes`` draws each reset world's count k uniformly and writes
its lane, which ``apply_stair_levels`` then reads as its ``level`` argument. Its draw reads the device seed
(``_rng``), so it can be captured in a graph. With ``per_world`` a world keeps one count for the whole run,
k = world mod K (legged_gym's terrain types, one per column of worlds), so the curriculum moves the worlds of
each count on their own instead of one level for every count a world happens to draw.

``level`` is clamped to [0, L-1] on read, so an out-of-range level (a curriculum bug) still selects a
real staircase instead of reading outside the table. The box indices are not range-checked on the host
(that would read device data); Warp's debug mode bounds-checks them in the tests.
"""

from __future__ import annotations

import warp as wp

from ._checks import check_array, check_mask
from ._math import world_is_active
from ._rng import STREAM_TERRAIN_LANE, world_rng


@wp.kernel(enable_backward=False)
def choose_stair_lanes_kernel(
    level: wp.array[wp.int32],
    seed: wp.array[wp.int32],
    num_levels: int,
    num_counts: int,
    per_world: int,
    mask: wp.array[wp.int32],
    # outputs
    lane: wp.array[wp.int32],
):
    """Pick a (masked) world's riser count and write its table row ``k * num_levels + level``.

    Launch with dim=(world_count,).
    level: (world_count,), clamped to [0, num_levels-1]. seed: (1,), the device seed. num_levels: L >= 1.
    num_counts: K >= 1 riser counts (K = 1: lane = level, no draw). per_world: 0 draws k uniformly, nonzero
    takes k = world mod K (no draw). mask: (world_count,) or empty (all worlds); zero leaves the world's lane
    untouched. lane: (world_count,) in [0, K*L-1].
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    count = 0
    if num_counts > 1:
        if per_world != 0:
            count = world % num_counts
        else:
            count = wp.randi(world_rng(seed, world, STREAM_TERRAIN_LANE), 0, num_counts)
    lane[world] = count * num_levels + wp.clamp(level[world], 0, num_levels - 1)


def choose_stair_lanes(
    level: wp.array,
    seed: wp.array,
    lane: wp.array,
    *,
    num_levels: int,
    num_counts: int,
    per_world: bool = False,
    mask: wp.array | None = None,
) -> None:
    """Each (masked) world's lane: its terrain level with a riser count drawn uniformly from ``num_counts``
    (``per_world``: the world's own count, world index mod ``num_counts``).

    level: ``wp.array[wp.int32]`` (world_count,). seed: ``wp.array[wp.int32]`` (1,), read on device. lane:
    ``wp.array[wp.int32]`` (world_count,), written. num_levels: L >= 1. num_counts: K >= 1. per_world: bool.
    mask: optional int32 (world_count,); 0 = untouched.
    """
    (world_count,) = check_array("level", level, wp.int32, (None,))
    device = level.device
    check_array("seed", seed, wp.int32, (1,), device)
    check_array("lane", lane, wp.int32, (world_count,), device)
    for name, value in (("num_levels", num_levels), ("num_counts", num_counts)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"{name}: must be an int >= 1, got {value!r}")
    if not isinstance(per_world, bool):
        raise ValueError(f"per_world: must be a bool, got {per_world!r}")
    check_mask(mask, world_count, device)
    if world_count == 0:
        return
    wp.launch(
        choose_stair_lanes_kernel,
        dim=world_count,
        inputs=[level, seed, num_levels, num_counts, int(per_world), mask],
        outputs=[lane],
        device=device,
    )


@wp.kernel(enable_backward=False)
def apply_stair_levels_kernel(
    level: wp.array[wp.int32],
    level_box_pose: wp.array2d[wp.transform],
    level_box_scale: wp.array2d[wp.vec3],
    box_shape: wp.array2d[wp.int32],
    level_grid_offset: wp.array[wp.vec3],
    level_last_riser_x: wp.array[float],
    mask: wp.array[wp.int32],
    # outputs
    shape_transform: wp.array[wp.transform],
    shape_scale: wp.array[wp.vec3],
    grid_offset: wp.array[wp.vec3],
    last_riser_x: wp.array[float],
):
    """Write one stair box of one world from its level's table row; box 0 also writes the world's values.

    Launch with dim=(world_count, box_count).
    level: (world_count,), clamped to [0, level_count-1]. level_box_pose: world frame (level_count,
    box_count). level_box_scale: half extents [m] (level_count, box_count). box_shape: global shape
    index (world_count, box_count). level_grid_offset: [m] (level_count,). level_last_riser_x: [m]
    (level_count,). mask: (world_count,) or empty (all worlds); zero leaves the world untouched.
    shape_transform, shape_scale: (shape_count,), the model's flat shape arrays. grid_offset: [m]
    (world_count,). last_riser_x: [m] (world_count,).
    """
    world, box = wp.tid()
    if not world_is_active(mask, world):
        return
    lvl = wp.clamp(level[world], 0, level_box_pose.shape[0] - 1)
    shape = box_shape[world, box]
    shape_transform[shape] = level_box_pose[lvl, box]
    shape_scale[shape] = level_box_scale[lvl, box]
    if box == 0:
        grid_offset[world] = level_grid_offset[lvl]
        last_riser_x[world] = level_last_riser_x[lvl]


def apply_stair_levels(
    level: wp.array,
    level_box_pose: wp.array2d,
    level_box_scale: wp.array2d,
    box_shape: wp.array2d,
    level_grid_offset: wp.array,
    level_last_riser_x: wp.array,
    shape_transform: wp.array,
    shape_scale: wp.array,
    grid_offset: wp.array,
    last_riser_x: wp.array,
    *,
    mask: wp.array | None = None,
) -> None:
    """Lay out each (masked) world's stair boxes for its terrain level.

    level: ``wp.array[wp.int32]`` (world_count,). level_box_pose: ``wp.array2d[wp.transform]``
    (level_count, box_count), world frame. level_box_scale: ``wp.array2d[wp.vec3]`` (level_count,
    box_count), half extents [m]. box_shape: ``wp.array2d[wp.int32]`` (world_count, box_count), indices
    into the model's shape arrays. level_grid_offset: ``wp.array[wp.vec3]`` (level_count,) [m] (the
    height grid's ``grid_offset`` of that level). level_last_riser_x: ``wp.array[float]`` (level_count,)
    [m]. shape_transform: ``wp.array[wp.transform]`` and shape_scale ``wp.array[wp.vec3]`` (shape_count,)
    (``model.shape_transform``, ``model.shape_scale``). grid_offset: ``wp.array[wp.vec3]`` and
    last_riser_x ``wp.array[float]`` (world_count,). mask: optional int32 (world_count,); 0 = untouched.
    """
    level_count, box_count = check_array("level_box_pose", level_box_pose, wp.transform, (None, None))
    device = level_box_pose.device
    if level_count == 0:
        raise ValueError(f"level_box_pose: expected at least one level, got shape (0, {box_count})")
    if box_count == 0:
        raise ValueError(f"level_box_pose: expected at least one box, got shape ({level_count}, 0)")
    (world_count,) = check_array("level", level, wp.int32, (None,), device)
    check_array("level_box_scale", level_box_scale, wp.vec3, (level_count, box_count), device)
    check_array("box_shape", box_shape, wp.int32, (world_count, box_count), device)
    check_array("level_grid_offset", level_grid_offset, wp.vec3, (level_count,), device)
    check_array("level_last_riser_x", level_last_riser_x, wp.float32, (level_count,), device)
    (shape_count,) = check_array("shape_transform", shape_transform, wp.transform, (None,), device)
    check_array("shape_scale", shape_scale, wp.vec3, (shape_count,), device)
    check_array("grid_offset", grid_offset, wp.vec3, (world_count,), device)
    check_array("last_riser_x", last_riser_x, wp.float32, (world_count,), device)
    check_mask(mask, world_count, device)
    if world_count == 0:
        return
    wp.launch(
        apply_stair_levels_kernel,
        dim=(world_count, box_count),
        inputs=[level, level_box_pose, level_box_scale, box_shape, level_grid_offset, level_last_riser_x, mask],
        outputs=[shape_transform, shape_scale, grid_offset, last_riser_x],
        device=device,
    )
