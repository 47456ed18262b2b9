"""Per-episode bookkeeping of the env: progress along the stairs, wheel/foot contact features, and the
snapshot of each finished episode that the logs read (no host synchronisation in the step).

- ``compute_progress``: distance travelled along world x in the commanded direction since the reset,
  ``(x - x_start) * sign(v_cmd_x)`` [m], and the commanded distance ``|v_cmd_x| * episode_length * dt`` [m]
  (the terrain curriculum compares them). With the plain ``x - x_start`` every world commanded backwards
  (the biped's command range reaches -1 m/s) fell short of half its commanded distance and moved down a
  level whatever its skill: 40 % of the biped's episodes at the range [-1.0, 1.5] m/s.
- ``compute_contact_features``: per contact body (wheel or foot) the force norm [N] (rewards' foot
  contact) and a privileged feature row for the critic: the force vectors divided by the robot's weight
  (so about 0.5 per supporting wheel) and the world's friction coefficient.
- ``snapshot_episodes``: for the worlds being reset, copies the finished episode's per-term reward sums,
  success and climbed flags into ``last_*`` buffers and marks the world ``completed``, before the reset
  kernels zero them; the env logs means over completed worlds of their most recent episode.

NaN policy: non-finite inputs propagate into ``distance`` (the curriculum then leaves the level alone) and
into the force norms; the contact features map non-finite values to 0 (they are observations).
"""

from __future__ import annotations

import warp as wp

from ._checks import check_array, check_mask, check_positive
from ._math import finite_or_zero, world_is_active


@wp.kernel(enable_backward=False)
def compute_progress_kernel(
    base_pose: wp.array[wp.transform],
    x_start: wp.array[float],
    commands: wp.array2d[float],
    episode_length: wp.array[wp.int32],
    dt: float,
    mask: wp.array[wp.int32],
    # outputs
    distance: wp.array[float],
    command_distance: wp.array[float],
):
    """Launch with dim=(world_count,). base_pose: world frame, (world_count,). x_start: [m] (world_count,).
    commands: (world_count, >= 1), column 0 = v_cmd_x [m/s]. episode_length: control steps (world_count,).
    dt: control step [s]. distance, command_distance: [m] (world_count,).

    distance is the base's x travel in the direction of the x command: (x - x_start) * sign(v_cmd_x), so a
    world commanded backwards that walked backwards made progress, and a zero command gives 0."""
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    v = commands[world, 0]
    direction = wp.where(v > 0.0, 1.0, wp.where(v < 0.0, -1.0, 0.0))
    distance[world] = (wp.transform_get_translation(base_pose[world])[0] - x_start[world]) * direction
    command_distance[world] = wp.abs(v) * float(episode_length[world]) * dt


@wp.kernel(enable_backward=False)
def compute_contact_features_kernel(
    contact_forces: wp.array2d[wp.vec3],
    friction: wp.array[float],
    inv_weight: float,
    mask: wp.array[wp.int32],
    # outputs
    force_norm: wp.array2d[float],
    features: wp.array2d[float],
):
    """Launch with dim=(world_count,). contact_forces: [N] world frame (world_count, body_count).
    friction: [-] (world_count,). inv_weight: 1 / (m g) [1/N]. force_norm: [N] (world_count, body_count).
    features: (world_count, 3 * body_count + 1): per body fx, fy, fz in robot weights, then friction."""
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    for body in range(contact_forces.shape[1]):
        f = contact_forces[world, body]
        force_norm[world, body] = wp.length(f)
        for k in range(3):
            features[world, 3 * body + k] = finite_or_zero(f[k] * inv_weight)
    features[world, 3 * contact_forces.shape[1]] = finite_or_zero(friction[world])


@wp.kernel(enable_backward=False)
def snapshot_episodes_kernel(
    reset_mask: wp.array[wp.int32],
    episode_sums: wp.array2d[float],
    success: wp.array[wp.int32],
    climbed: wp.array[wp.int32],
    # outputs
    last_sums: wp.array2d[float],
    last_success: wp.array[float],
    last_climbed: wp.array[float],
    completed: wp.array[float],
):
    """Launch with dim=(world_count,). reset_mask: nonzero = the world's episode ends now.
    episode_sums, last_sums: (world_count, term_count). success, climbed: int32 flags (world_count,).
    last_success, last_climbed, completed: float 0/1 (world_count,), so means over worlds are rates."""
    world = wp.tid()
    if reset_mask[world] == 0:
        return
    for k in range(episode_sums.shape[1]):
        last_sums[world, k] = episode_sums[world, k]
    last_success[world] = wp.where(success[world] != 0, 1.0, 0.0)
    last_climbed[world] = wp.where(climbed[world] != 0, 1.0, 0.0)
    completed[world] = 1.0


def compute_progress(
    base_pose: wp.array,
    x_start: wp.array,
    commands: wp.array2d,
    episode_length: wp.array,
    distance: wp.array,
    command_distance: wp.array,
    *,
    dt: float,
    mask: wp.array | None = None,
) -> None:
    """Fill ``distance`` and ``command_distance`` (world_count,) [m]; see the kernel for shapes."""
    (world_count,) = check_array("base_pose", base_pose, wp.transform, (None,))
    device = base_pose.device
    check_array("x_start", x_start, wp.float32, (world_count,), device)
    check_array("commands", commands, wp.float32, (world_count, None), device)
    if commands.shape[1] < 1:
        raise ValueError("commands: expected at least one column (v_cmd_x)")
    check_array("episode_length", episode_length, wp.int32, (world_count,), device)
    check_array("distance", distance, wp.float32, (world_count,), device)
    check_array("command_distance", command_distance, wp.float32, (world_count,), device)
    check_mask(mask, world_count, device)
    dt = check_positive("dt", dt)
    if world_count == 0:
        return
    wp.launch(
        compute_progress_kernel,
        dim=world_count,
        inputs=[base_pose, x_start, commands, episode_length, dt, mask],
        outputs=[distance, command_distance],
        device=device,
    )


def compute_contact_features(
    contact_forces: wp.array2d,
    friction: wp.array,
    force_norm: wp.array2d,
    features: wp.array2d,
    *,
    robot_weight: float,
    mask: wp.array | None = None,
) -> None:
    """Fill ``force_norm`` (world_count, bodies) [N] and ``features`` (world_count, 3 * bodies + 1).

    robot_weight: m g [N] of the robot, > 0.
    """
    world_count, bodies = check_array("contact_forces", contact_forces, wp.vec3, (None, None))
    device = contact_forces.device
    check_array("friction", friction, wp.float32, (world_count,), device)
    check_array("force_norm", force_norm, wp.float32, (world_count, bodies), device)
    check_array("features", features, wp.float32, (world_count, 3 * bodies + 1), device)
    check_mask(mask, world_count, device)
    robot_weight = check_positive("robot_weight", robot_weight)
    if world_count == 0:
        return
    wp.launch(
        compute_contact_features_kernel,
        dim=world_count,
        inputs=[contact_forces, friction, 1.0 / robot_weight, mask],
        outputs=[force_norm, features],
        device=device,
    )


def snapshot_episodes(
    reset_mask: wp.array,
    episode_sums: wp.array2d,
    success: wp.array,
    climbed: wp.array,
    last_sums: wp.array2d,
    last_success: wp.array,
    last_climbed: wp.array,
    completed: wp.array,
) -> None:
    """Copy the finished episodes of the worlds in ``reset_mask`` into the ``last_*`` buffers."""
    (world_count,) = check_array("reset_mask", reset_mask, wp.int32, (None,))
    device = reset_mask.device
    _, terms = check_array("episode_sums", episode_sums, wp.float32, (world_count, None), device)
    check_array("last_sums", last_sums, wp.float32, (world_count, terms), device)
    for name, array in (("success", success), ("climbed", climbed)):
        check_array(name, array, wp.int32, (world_count,), device)
    for name, array in (("last_success", last_success), ("last_climbed", last_climbed), ("completed", completed)):
        check_array(name, array, wp.float32, (world_count,), device)
    if world_count == 0:
        return
    wp.launch(
        snapshot_episodes_kernel,
        dim=world_count,
        inputs=[reset_mask, episode_sums, success, climbed],
        outputs=[last_sums, last_success, last_climbed, completed],
        device=device,
    )
