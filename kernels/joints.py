"""Actions -> joint targets, and joint state -> action-ordered buffers.

Newton's per-world layout (Newton 1.8): ``joint_q`` as (world_count, coords_per_world) with the free base
joint first (7 coordinates: position xyz, quaternion xyzw) and then one coordinate per actuated joint in
Newton's DoF order; ``joint_qd`` / ``joint_f`` as (world_count, dofs_per_world) with the free joint's 6 DoF
first (linear xyz, then angular xyz, world frame). ``control.joint_target_q`` follows the coordinate
layout, ``control.joint_target_qd`` the DoF layout.

The policy's actions come in ACTION order (the robot's ``action_joints``), which differs from Newton's
DoF order (depth-first, one leg after the other). Two index maps of length A translate: ``action_coord[i]``
is the coordinate index within a world of action i's joint, ``action_dof[i]`` its DoF index. The maps are
built once from the model; the launchers check their shape and dtype but not their values (that would
read device data), so an index past a world's row is caught by Warp's debug mode, not here.

- ``apply_actions``: clipped action -> position target ``default_pos + scale * a`` (legs) or velocity
  target ``scale * a`` (wheels, ``velocity_driven[i] != 0``). Only the target that drives a joint is
  written: a velocity-driven joint's position target and a position-driven joint's velocity target keep
  whatever the env initialised them to (the drive's unused gain decides whether they matter).
  NaN policy: a non-finite action (NaN or +-inf) counts as 0, i.e. hold the default position / zero
  speed, and 0 is what ``applied`` (the env's last_actions) receives, so no NaN reaches the actuators or
  the next observation. A policy that emits inf is broken either way; 0 is the one safe target.
- ``gather_joint_state``: action-ordered joint position, velocity and torque, copied verbatim (a NaN in
  the state stays a NaN: ``metrics.detect_nonfinite`` reads the raw state, and the observation kernel maps
  non-finite values to 0).
"""

from __future__ import annotations

import warp as wp

from ._checks import check_array, check_positive


@wp.kernel(enable_backward=False)
def apply_actions_kernel(
    actions: wp.array2d[float],
    action_coord: wp.array[wp.int32],
    action_dof: wp.array[wp.int32],
    default_pos: wp.array[float],
    scale: wp.array[float],
    velocity_driven: wp.array[wp.int32],
    clip: float,
    # outputs
    joint_target_q: wp.array2d[float],
    joint_target_qd: wp.array2d[float],
    applied: wp.array2d[float],
):
    """Clip one action and write it to its joint's target.

    Launch with dim=(world_count, action_count).
    actions: [-], (world_count, action_count), action order. action_coord, action_dof: (action_count,).
    default_pos: [rad] (action_count,). scale: [rad] (position-driven) or [rad/s] (velocity-driven) per
    unit action, (action_count,). velocity_driven: (action_count,), nonzero = velocity target.
    clip: [-], > 0. joint_target_q: [rad] (world_count, coords_per_world). joint_target_qd: [rad/s]
    (world_count, dofs_per_world). applied: [-] (world_count, action_count), the clipped actions.
    """
    world, i = wp.tid()
    a = actions[world, i]
    if not wp.isfinite(a):
        a = 0.0  # NaN policy: hold the default position / zero speed
    a = wp.clamp(a, -clip, clip)
    applied[world, i] = a
    if velocity_driven[i] != 0:
        joint_target_qd[world, action_dof[i]] = scale[i] * a
    else:
        joint_target_q[world, action_coord[i]] = default_pos[i] + scale[i] * a


@wp.kernel(enable_backward=False)
def gather_joint_state_kernel(
    joint_q: wp.array2d[float],
    joint_qd: wp.array2d[float],
    joint_f: wp.array2d[float],
    action_coord: wp.array[wp.int32],
    action_dof: wp.array[wp.int32],
    # outputs
    joint_pos: wp.array2d[float],
    joint_vel: wp.array2d[float],
    joint_torque: wp.array2d[float],
):
    """Action-ordered joint state of one (world, action).

    Launch with dim=(world_count, action_count).
    joint_q: [m, -, rad] (world_count, coords_per_world). joint_qd: [m/s, rad/s] and joint_f: [N, N m]
    (world_count, dofs_per_world). action_coord, action_dof: (action_count,).
    joint_pos [rad], joint_vel [rad/s], joint_torque [N m]: (world_count, action_count).
    """
    world, i = wp.tid()
    dof = action_dof[i]
    joint_pos[world, i] = joint_q[world, action_coord[i]]
    joint_vel[world, i] = joint_qd[world, dof]
    joint_torque[world, i] = joint_f[world, dof]


def _check_action_maps(action_coord, action_dof, action_count: int, device) -> None:
    check_array("action_coord", action_coord, wp.int32, (action_count,), device)
    check_array("action_dof", action_dof, wp.int32, (action_count,), device)


def apply_actions(
    actions: wp.array2d,
    action_coord: wp.array,
    action_dof: wp.array,
    default_pos: wp.array,
    scale: wp.array,
    velocity_driven: wp.array,
    joint_target_q: wp.array2d,
    joint_target_qd: wp.array2d,
    applied: wp.array2d,
    *,
    clip: float,
) -> None:
    """Clip actions to [-clip, clip] and write the joint targets; ``applied`` receives the clipped actions.

    actions: ``wp.array2d[float]`` (world_count, action_count) in action order (a ``wp.from_torch`` view of
    the policy output). Position-driven action i: ``joint_target_q[w, action_coord[i]] = default_pos[i] +
    scale[i] * a``; velocity-driven (``velocity_driven[i] != 0``): ``joint_target_qd[w, action_dof[i]] =
    scale[i] * a``. default_pos [rad], scale: ``wp.array[float]`` (action_count,); velocity_driven:
    ``wp.array[wp.int32]`` (action_count,). joint_target_q (world_count, coords_per_world) and
    joint_target_qd (world_count, dofs_per_world): ``wp.array2d[float]``, views allowed. applied:
    ``wp.array2d[float]`` (world_count, action_count). A non-finite action is applied as 0.
    """
    world_count, action_count = check_array("actions", actions, wp.float32, (None, None))
    device = actions.device
    _check_action_maps(action_coord, action_dof, action_count, device)
    check_array("default_pos", default_pos, wp.float32, (action_count,), device)
    check_array("scale", scale, wp.float32, (action_count,), device)
    check_array("velocity_driven", velocity_driven, wp.int32, (action_count,), device)
    check_array("joint_target_q", joint_target_q, wp.float32, (world_count, None), device)
    check_array("joint_target_qd", joint_target_qd, wp.float32, (world_count, None), device)
    check_array("applied", applied, wp.float32, (world_count, action_count), device)
    clip = check_positive("clip", clip)
    if world_count == 0 or action_count == 0:
        return
    wp.launch(
        apply_actions_kernel,
        dim=(world_count, action_count),
        inputs=[actions, action_coord, action_dof, default_pos, scale, velocity_driven, clip],
        outputs=[joint_target_q, joint_target_qd, applied],
        device=device,
    )


def gather_joint_state(
    joint_q: wp.array2d,
    joint_qd: wp.array2d,
    joint_f: wp.array2d,
    action_coord: wp.array,
    action_dof: wp.array,
    joint_pos: wp.array2d,
    joint_vel: wp.array2d,
    joint_torque: wp.array2d,
) -> None:
    """Copy the actuated joints' state into action order: ``joint_pos[w, i] = joint_q[w, action_coord[i]]``,
    ``joint_vel[w, i] = joint_qd[w, action_dof[i]]``, ``joint_torque[w, i] = joint_f[w, action_dof[i]]``.

    joint_q: ``wp.array2d[float]`` (world_count, coords_per_world); joint_qd, joint_f (world_count,
    dofs_per_world), e.g. the solver's qfrc_actuator observable reshaped per world; views allowed.
    Outputs: ``wp.array2d[float]`` (world_count, action_count).
    """
    world_count, _ = check_array("joint_q", joint_q, wp.float32, (None, None))
    device = joint_q.device
    _, dof_count = check_array("joint_qd", joint_qd, wp.float32, (world_count, None), device)
    check_array("joint_f", joint_f, wp.float32, (world_count, dof_count), device)
    (action_count,) = check_array("action_coord", action_coord, wp.int32, (None,), device)
    _check_action_maps(action_coord, action_dof, action_count, device)
    for name, array in (("joint_pos", joint_pos), ("joint_vel", joint_vel), ("joint_torque", joint_torque)):
        check_array(name, array, wp.float32, (world_count, action_count), device)
    if world_count == 0 or action_count == 0:
        return
    wp.launch(
        gather_joint_state_kernel,
        dim=(world_count, action_count),
        inputs=[joint_q, joint_qd, joint_f, action_coord, action_dof],
        outputs=[joint_pos, joint_vel, joint_torque],
        device=device,
    )
