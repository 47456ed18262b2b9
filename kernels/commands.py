"""Per-step velocity commands: the yaw-rate command that holds a heading (legged_gym's ``heading_command``).

- ``compute_heading_commands``: once per control step, every world's yaw-rate command becomes
  ``clip(stiffness * wrap(target_heading - yaw), -max_yaw_rate, max_yaw_rate)`` [rad/s], where ``yaw`` is
  the base heading (the direction of its x axis on the ground plane, ``_math.heading_cos_sin``) and
  ``wrap`` maps the error to [-pi, pi], so a base turned past +-pi turns back the short way. The forward
  and lateral commands (columns 0 and 1) are left as the reset drew them.
- Lane keeping (``lane_lookahead`` L > 0 [m]): the target turns toward the line through the world origin
  along ``target_heading`` (the stairs' centreline), ``target_heading - atan2(e, L)`` with ``e`` the base's
  signed distance left of that line: the heading that points at the line's point L ahead (pure pursuit). A
  base on the line gets the plain heading hold; one 1 m to its left with L = 2 m is told to hold
  -atan(0.5) = -0.46 rad. For small angles and a yaw rate that tracks the command, the lateral offset obeys
  ``e'' + k e' + (v k / L) e = 0`` at forward speed v: a damped return to the line.

Why: with one yaw-rate command per episode (0 on the stairs tasks), a gait that drifts off its heading
is not told to turn back, and the tracking reward does not see the drift; legged_gym
(``commands.heading_command``, stiffness 0.5, yaw rate clipped to 1 rad/s) and IsaacLab
(``UniformVelocityCommandCfg.heading_command``) close that loop the same way. A heading hold alone does
not bring back a base that has drifted sideways (its heading is back at the target, its position is not):
over a long landing between side walls, a few degrees of wobble add up to a wall contact; lane keeping is
the operator steering back to the middle of the stairs.

NaN policy: a non-finite base pose gives heading 0 (``heading_cos_sin``'s fallback) and lateral offset 0,
so the command stays finite; ``metrics.detect_nonfinite`` resets that world in the same step.
"""

from __future__ import annotations

import warp as wp

from ._checks import check_array, check_finite, check_non_negative, check_positive
from ._math import heading_cos_sin


@wp.kernel(enable_backward=False)
def compute_heading_commands_kernel(
    base_pose: wp.array[wp.transform],
    target_heading: float,
    stiffness: float,
    max_yaw_rate: float,
    lane_lookahead: float,
    # outputs
    commands: wp.array2d[float],
):
    """Yaw-rate command from the heading error to ``target_heading``, or with lane keeping to the heading
    that points back at its centreline ``lane_lookahead`` ahead.

    Launch with dim=(world_count,). base_pose: (world_count,), world frame. target_heading: [rad] about
    world z, 0 = world +x. stiffness: [1/s]. max_yaw_rate: [rad/s], > 0. lane_lookahead: [m], 0 = off.
    commands: (world_count, 3) (forward [m/s], lateral [m/s], yaw rate [rad/s]); only column 2 is written.
    """
    world = wp.tid()
    pose = base_pose[world]
    heading = heading_cos_sin(wp.transform_get_rotation(pose))
    yaw = wp.atan2(heading[1], heading[0])
    target = target_heading
    if lane_lookahead > 0.0:
        p = wp.transform_get_translation(pose)
        offset = wp.cos(target_heading) * p[1] - wp.sin(target_heading) * p[0]  # left of the centreline [m]
        if wp.isfinite(offset):
            target = target_heading - wp.atan2(offset, lane_lookahead)
    error = target - yaw
    error = wp.atan2(wp.sin(error), wp.cos(error))
    commands[world, 2] = wp.clamp(stiffness * error, -max_yaw_rate, max_yaw_rate)


def compute_heading_commands(
    base_pose: wp.array,
    commands: wp.array2d,
    *,
    stiffness: float,
    max_yaw_rate: float,
    target_heading: float = 0.0,
    lane_lookahead: float = 0.0,
) -> None:
    """Every world's yaw-rate command ``commands[:, 2]`` = clip(stiffness * wrap(target - yaw),
    +-max_yaw_rate), target = target_heading, or with lane_lookahead L > 0 [m] target_heading - atan2(e, L),
    e the base's distance left of the line through the world origin along target_heading.

    base_pose: ``wp.array[wp.transform]`` (world_count,), may be a strided view of ``body_q``. commands:
    ``wp.array2d[float]`` (world_count, 3). stiffness [1/s] >= 0 (0 writes a zero yaw-rate command).
    max_yaw_rate [rad/s] > 0. target_heading [rad], finite. lane_lookahead [m] >= 0 (0: heading hold only).
    """
    (world_count,) = check_array("base_pose", base_pose, wp.transform, (None,))
    device = base_pose.device
    check_array("commands", commands, wp.float32, (world_count, 3), device)
    stiffness = check_non_negative("stiffness", stiffness)
    max_yaw_rate = check_positive("max_yaw_rate", max_yaw_rate)
    target_heading = check_finite("target_heading", target_heading)
    lane_lookahead = check_non_negative("lane_lookahead", lane_lookahead)
    if world_count == 0:
        return
    wp.launch(
        compute_heading_commands_kernel,
        dim=world_count,
        inputs=[base_pose, target_heading, stiffness, max_yaw_rate, lane_lookahead],
        outputs=[commands],
        device=device,
    )
