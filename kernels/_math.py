"""``@wp.func`` helpers shared by several kernel modules (private).

Warp inlines a ``@wp.func`` into every module that calls it, so each kernel module still compiles on
its own (and its module options, e.g. debug mode, apply to these helpers too).
"""

import warp as wp


@wp.func
def world_is_active(mask: wp.array[wp.int32], world: int) -> bool:
    """True where the launcher's ``mask`` selects ``world``; ``mask=None`` (empty array) selects all."""
    if mask.shape[0] == 0:
        return True
    return mask[world] != 0


@wp.func
def finite_or_zero(value: float) -> float:
    """Non-finite values become 0 where they would otherwise reach the learner."""
    if wp.isfinite(value):
        return value
    return 0.0


@wp.func
def projected_gravity(rotation: wp.quat) -> wp.vec3:
    """Unit gravity direction (0, 0, -1) expressed in the base frame (IsaacLab ``projected_gravity_b``)."""
    return wp.quat_rotate_inv(rotation, wp.vec3(0.0, 0.0, -1.0))


@wp.func
def pose_is_upright(
    base_pose: wp.transform,
    terrain_z: float,
    cos_max_tilt: float,
    min_base_height: float,
) -> bool:
    """Tilt below the limit and base at least ``min_base_height`` above the terrain; False on NaN.

    Tilt is the angle between the base z axis and world up, from projected gravity: cos(tilt) = -g_b.z.
    Written as ``a >= b`` comparisons so that any NaN input makes the result False.
    """
    cos_tilt = -projected_gravity(wp.transform_get_rotation(base_pose))[2]
    height = wp.transform_get_translation(base_pose)[2] - terrain_z
    return cos_tilt >= cos_max_tilt and height >= min_base_height


@wp.func
def heading_cos_sin(rotation: wp.quat) -> wp.vec2:
    """(cos, sin) of the base's heading (yaw): the direction of its x axis projected on the ground plane.

    Computed from the rotated x axis rather than Euler angles, so it is defined for any tilt short of the
    x axis pointing straight up or down, where it falls back to heading 0 (1, 0).
    """
    forward = wp.quat_rotate(rotation, wp.vec3(1.0, 0.0, 0.0))
    norm = wp.sqrt(forward[0] * forward[0] + forward[1] * forward[1])
    if norm > 1.0e-6:
        return wp.vec2(forward[0] / norm, forward[1] / norm)
    return wp.vec2(1.0, 0.0)
