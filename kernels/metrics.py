"""Episode metrics and safety checks: non-finite state, falls, stair success, cost of transport (eq. 10).

- ``detect_nonfinite``: per world, 1 if any of base pose, base velocity, joint_q, joint_qd is NaN/inf, 2 if all
  are finite but the world diverged: a joint speed above ``max_joint_speed`` or a base speed above
  ``max_base_speed`` (a solver blow-up whose state stays finite: in a 12-18 CPU training run one took the
  critic's value loss to 1.8e13 in one iteration with no NaN anywhere), else 0. The env resets both kinds of
  world, counts them apart and zeroes their reward of that step; this is the check that makes the other
  kernels' NaN policies safe.
- ``count_solver_overflows``: ``overflow_count[0] +=`` the number of worlds whose solver overflow bitmask
  (SolverMuJoCo's ``OVERFLOW`` observable) has any of ``bits`` set (the scene's: the capacity bits, contacts or
  constraint rows past a buffer and dropped, not the iteration limits); called after every substep it counts
  overflowing world-substeps, a running total the env logs.
- ``compute_fall``: fallen if tilted beyond ``max_tilt`` (from projected gravity z), the base is lower than
  ``min_base_height`` above the terrain under it, or (optionally) a forbidden body touches anything.
  NaN policy: a non-finite pose counts as fallen (terminate rather than continue on garbage).
- ``update_stair_progress``: latched flags per episode. ``climbed`` latches once, while upright, the base x
  passes the last riser x (+ margin) and every contact body (both wheels or feet) is over the top landing:
  the height grid under it is at least its level's ``landing_z`` (half a riser below the landing). The
  second test keeps out a robot that walks around the side of the staircase (ground under it) or stands
  at the top riser and leans its base past it (feet still below); ``fell_after_climb`` latches once the
  robot is not upright (tilt or height, as in ``compute_fall``) at any step after ``climbed``;
  ``success = climbed and not fell_after_climb``, current at every step, so its value at the episode end
  is the seed's success ("climbed the stair and maintained stable locomotion without falling during the
  remaining episode").
  NaN policy: a non-finite pose is not upright and a non-finite contact body is not over the landing (so
  it can never climb, and it falls after climbing).
- Cost of transport, prior-knowledge seed eq. 10: ``COT = int_t0^t1 sum_i tau_i qd_i dt / (m g (x1 - x0))``.
  ``accumulate_joint_energy`` integrates per step the signed joint power (eq. 10 as written: negative,
  regenerative work cancels positive work) and the positive-work variant sum_i max(tau_i qd_i, 0) (no
  credit for braking: a motor does not recover it). Rectangle rule: call it once per control step with
  the control dt, or per substep with the substep dt. ``compute_cost_of_transport`` divides by
  m g (x1 - x0) with x along world +x (the stairs' ascent direction), x0 stored at reset.
  Distance x1 - x0 <= 0 gives NaN (no transport, the ratio is undefined and a sign flip would be
  meaningless); aggregate with a finite filter. NaN inputs propagate into the energies (the evaluation
  discards episodes of worlds that ``detect_nonfinite`` flagged).
"""

from __future__ import annotations

import math

import warp as wp

from ._checks import check_array, check_finite, check_mask, check_optional_array, check_positive
from ._math import pose_is_upright, world_is_active
from .height_scan import HeightGrid, check_grid_inputs, grid_height


@wp.kernel(enable_backward=False)
def detect_nonfinite_kernel(
    base_pose: wp.array[wp.transform],
    base_vel: wp.array[wp.spatial_vector],
    joint_q: wp.array2d[float],
    joint_qd: wp.array2d[float],
    max_joint_speed: float,
    max_base_speed: float,
    mask: wp.array[wp.int32],
    # outputs
    nonfinite: wp.array[wp.int32],
):
    """1 where any state value of the world is NaN or inf; else 2 where a joint speed |qd_j| > max_joint_speed or
    the base's linear speed > max_base_speed (diverged); else 0.

    Launch with dim=(world_count,).
    base_pose, base_vel: (world_count,). joint_q: (world_count, coord_count).
    joint_qd: [rad/s or m/s] (world_count, dof_count). max_joint_speed: [rad/s]. max_base_speed: [m/s].
    nonfinite: (world_count,) int32.
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    pose = base_pose[world]
    bad = not (
        wp.isfinite(wp.transform_get_translation(pose))
        and wp.isfinite(wp.transform_get_rotation(pose))
        and wp.isfinite(base_vel[world])
    )
    for j in range(joint_q.shape[1]):
        if not wp.isfinite(joint_q[world, j]):
            bad = True
    diverged = wp.length(wp.spatial_top(base_vel[world])) > max_base_speed
    for j in range(joint_qd.shape[1]):
        if not wp.isfinite(joint_qd[world, j]):
            bad = True
        elif wp.abs(joint_qd[world, j]) > max_joint_speed:
            diverged = True
    nonfinite[world] = wp.where(bad, 1, wp.where(diverged, 2, 0))


@wp.kernel(enable_backward=False)
def count_solver_overflows_kernel(
    overflow: wp.array[wp.int32],
    bits: wp.int32,
    # outputs (accumulated in place)
    overflow_count: wp.array[wp.int32],
):
    """Adds 1 to ``overflow_count[0]`` where the world's overflow bitmask has any of ``bits`` set.

    Launch with dim=(world_count,).
    overflow: (world_count,) int32 bitmask (SolverMuJoCo.OverflowBits). bits: the bits that count.
    overflow_count: (1,) int32 running total.
    """
    world = wp.tid()
    if (overflow[world] & bits) != 0:
        wp.atomic_add(overflow_count, 0, 1)


@wp.kernel(enable_backward=False)
def compute_fall_kernel(
    base_pose: wp.array[wp.transform],
    terrain_z: wp.array[float],
    forbidden_forces: wp.array2d[wp.vec3],
    cos_max_tilt: float,
    min_base_height: float,
    contact_threshold: float,
    mask: wp.array[wp.int32],
    # outputs
    fallen: wp.array[wp.int32],
):
    """Fall flag per world.

    Launch with dim=(world_count,).
    base_pose: world frame, (world_count,). terrain_z: [m], world frame, (world_count,).
    forbidden_forces: [N], (world_count, body_count) or empty. cos_max_tilt: cos of the tilt limit.
    min_base_height: [m] above the terrain. contact_threshold: [N], on the force norm.
    fallen: (world_count,) int32, 1 = fallen.
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    down = not pose_is_upright(base_pose[world], terrain_z[world], cos_max_tilt, min_base_height)
    for body in range(forbidden_forces.shape[1]):
        if wp.length(forbidden_forces[world, body]) > contact_threshold:
            down = True
    fallen[world] = wp.where(down, 1, 0)


@wp.func
def bodies_over_landing(
    body_q: wp.array2d[wp.transform],
    world: int,
    contact_bodies: wp.array[wp.int32],
    offset: wp.vec3,
    heights: wp.array2d[float],
    grid_origin: wp.vec2,
    cell_size: float,
    landing_z: float,
) -> bool:
    """True if the terrain under every contact body of ``world`` is at least ``landing_z`` (world frame)."""
    for k in range(contact_bodies.shape[0]):
        p = wp.transform_get_translation(body_q[world, contact_bodies[k]]) + offset
        # ">=" comparison: a NaN position (NaN height) is never over the landing
        if not (grid_height(heights, grid_origin, cell_size, p[0], p[1]) - offset[2] >= landing_z):
            return False
    return True


@wp.kernel(enable_backward=False)
def update_stair_progress_kernel(
    base_pose: wp.array[wp.transform],
    terrain_z: wp.array[float],
    last_riser_x: wp.array[float],
    body_q: wp.array2d[wp.transform],
    contact_bodies: wp.array[wp.int32],
    grid_offset: wp.array[wp.vec3],
    heights: wp.array2d[float],
    grid_origin: wp.vec2,
    cell_size: float,
    level: wp.array[wp.int32],
    level_landing_z: wp.array[float],
    climb_margin: float,
    cos_max_tilt: float,
    min_base_height: float,
    mask: wp.array[wp.int32],
    # outputs (climbed, fell_after_climb latched; updated in place)
    climbed: wp.array[wp.int32],
    fell_after_climb: wp.array[wp.int32],
    success: wp.array[wp.int32],
):
    """Stair success bookkeeping, once per control step.

    Launch with dim=(world_count,).
    base_pose: world frame, (world_count,). terrain_z: [m], world frame, (world_count,).
    last_riser_x: [m], world-frame x of the world's last riser, (world_count,). climb_margin: [m] past it.
    body_q: world-frame body poses, (world_count, bodies per world). contact_bodies: per-world body indices
    of the wheels / feet, (contact_count,). grid_offset, heights, grid_origin, cell_size: the height grid
    (``height_scan.sample_terrain_height_kernel``'s). level: terrain level per world, (world_count,),
    clamped to the table. level_landing_z: [m], world frame, (level_count,): the lowest terrain height that
    is the level's top landing.
    cos_max_tilt, min_base_height: upright test as ``compute_fall_kernel``.
    climbed, fell_after_climb, success: (world_count,) int32 flags.
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    pose = base_pose[world]
    upright = pose_is_upright(pose, terrain_z[world], cos_max_tilt, min_base_height)
    was_climbed = climbed[world] != 0
    if was_climbed and not upright:
        fell_after_climb[world] = 1
    # ">=" comparison: a NaN position never counts as past the riser.
    if not was_climbed and upright and wp.transform_get_translation(pose)[0] >= last_riser_x[world] + climb_margin:
        landing_z = level_landing_z[wp.clamp(level[world], 0, level_landing_z.shape[0] - 1)]
        if bodies_over_landing(
            body_q, world, contact_bodies, grid_offset[world], heights, grid_origin, cell_size, landing_z
        ):
            climbed[world] = 1
    success[world] = wp.where(climbed[world] != 0 and fell_after_climb[world] == 0, 1, 0)


@wp.kernel(enable_backward=False)
def accumulate_joint_energy_kernel(
    joint_torque: wp.array2d[float],
    joint_qd: wp.array2d[float],
    dt: float,
    mask: wp.array[wp.int32],
    # outputs (accumulated in place)
    energy_signed: wp.array[float],
    energy_positive: wp.array[float],
):
    """Joint work of one step, eq. 10's numerator.

    Launch with dim=(world_count,).
    joint_torque: [N m], joint_qd: [rad/s], (world_count, joint_count). dt: [s].
    energy_signed += sum_i tau_i qd_i dt [J]; energy_positive += sum_i max(tau_i qd_i, 0) dt [J].
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    # wp.float32(0.0) declares a mutable (dynamic) Warp variable; a bare 0.0 literal (what ruff's
    # UP018 turns float(0.0) into) is a constant that Warp refuses to update inside a loop.
    signed = wp.float32(0.0)
    positive = wp.float32(0.0)
    for joint in range(joint_torque.shape[1]):
        power = joint_torque[world, joint] * joint_qd[world, joint]
        signed += power
        # NaN-propagating max(power, 0): wp.max could drop a NaN.
        if not (power <= 0.0):
            positive += power
    energy_signed[world] = energy_signed[world] + signed * dt
    energy_positive[world] = energy_positive[world] + positive * dt


@wp.kernel(enable_backward=False)
def compute_cost_of_transport_kernel(
    energy: wp.array[float],
    x_start: wp.array[float],
    base_pose: wp.array[wp.transform],
    weight: float,
    mask: wp.array[wp.int32],
    # outputs
    cost_of_transport: wp.array[float],
):
    """COT = energy / (m g (x1 - x0)), eq. 10; NaN where x1 - x0 <= 0.

    Launch with dim=(world_count,).
    energy: [J], (world_count,). x_start: [m], world-frame base x at reset, (world_count,).
    base_pose: world frame, (world_count,) (x1 = its x). weight: m g [N].
    cost_of_transport: [-], (world_count,).
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    distance = wp.transform_get_translation(base_pose[world])[0] - x_start[world]
    cot = wp.nan
    if distance > 0.0:
        cot = energy[world] / (weight * distance)
    cost_of_transport[world] = cot


@wp.kernel(enable_backward=False)
def reset_episode_metrics_kernel(
    base_pose: wp.array[wp.transform],
    mask: wp.array[wp.int32],
    # outputs
    x_start: wp.array[float],
    energy_signed: wp.array[float],
    energy_positive: wp.array[float],
    climbed: wp.array[wp.int32],
    fell_after_climb: wp.array[wp.int32],
    success: wp.array[wp.int32],
):
    """Start a new episode for reset worlds: x_start = base x, energies and flags 0.

    Launch with dim=(world_count,). base_pose: the post-reset pose. mask: (world_count,), nonzero = reset.
    """
    world = wp.tid()
    if mask[world] == 0:
        return
    x_start[world] = wp.transform_get_translation(base_pose[world])[0]
    energy_signed[world] = 0.0
    energy_positive[world] = 0.0
    climbed[world] = 0
    fell_after_climb[world] = 0
    success[world] = 0


def _world_count(base_pose) -> tuple[int, wp.Device]:
    (world_count,) = check_array("base_pose", base_pose, wp.transform, (None,))
    return world_count, base_pose.device


def _cos_tilt(max_tilt: float) -> float:
    max_tilt = check_positive("max_tilt", max_tilt)
    if max_tilt > math.pi:
        raise ValueError(f"max_tilt: must be <= pi rad, got {max_tilt}")
    return math.cos(max_tilt)


def detect_nonfinite(
    base_pose: wp.array,
    base_vel: wp.array,
    joint_q: wp.array2d,
    joint_qd: wp.array2d,
    nonfinite: wp.array,
    *,
    max_joint_speed: float = math.inf,
    max_base_speed: float = math.inf,
    mask: wp.array | None = None,
) -> None:
    """``nonfinite[w] = 1`` if world w's base pose/velocity, joint_q or joint_qd has a NaN/inf, else 2 if a
    joint speed exceeds ``max_joint_speed`` [rad/s] or the base's linear speed ``max_base_speed`` [m/s] (a
    diverged world; inf: no bound), else 0.

    base_pose ``wp.array[wp.transform]``, base_vel ``wp.array[wp.spatial_vector]`` (world_count,);
    joint_q (world_count, coord_count) and joint_qd (world_count, dof_count) ``wp.array2d[float]``, views
    allowed. nonfinite: ``wp.array[wp.int32]`` (world_count,). mask: optional; 0 = not written.
    """
    for name, bound in (("max_joint_speed", max_joint_speed), ("max_base_speed", max_base_speed)):
        if not float(bound) > 0.0:
            raise ValueError(f"{name}: must be > 0 (inf: no bound), got {bound}")
    world_count, device = _world_count(base_pose)
    check_array("base_vel", base_vel, wp.spatial_vector, (world_count,), device)
    check_array("joint_q", joint_q, wp.float32, (world_count, None), device)
    check_array("joint_qd", joint_qd, wp.float32, (world_count, None), device)
    check_array("nonfinite", nonfinite, wp.int32, (world_count,), device)
    check_mask(mask, world_count, device)
    if world_count == 0:
        return
    wp.launch(
        detect_nonfinite_kernel,
        dim=world_count,
        inputs=[base_pose, base_vel, joint_q, joint_qd, float(max_joint_speed), float(max_base_speed), mask],
        outputs=[nonfinite],
        device=device,
    )


def count_solver_overflows(overflow: wp.array, overflow_count: wp.array, *, bits: int = -1) -> None:
    """``overflow_count[0] +=`` the number of worlds whose ``overflow`` bitmask has any of ``bits`` set.

    overflow: ``wp.array[wp.int32]`` (world_count,) (SolverMuJoCo's ``Observables.overflow``, reset by every
    solver step). overflow_count: ``wp.array[wp.int32]`` (1,), on the same device, accumulated in place.
    bits: an int32 bit pattern (a Python int in [-2**31, 2**31)); -1, the default: every bit.
    """
    (world_count,) = check_array("overflow", overflow, wp.int32, (None,))
    check_array("overflow_count", overflow_count, wp.int32, (1,), overflow.device)
    if isinstance(bits, bool) or not isinstance(bits, int) or not -(2**31) <= bits < 2**31:
        raise ValueError(f"bits: must be an int32 bit pattern (an int in [-2**31, 2**31)), got {bits!r}")
    if world_count == 0:
        return
    wp.launch(
        count_solver_overflows_kernel,
        dim=world_count,
        inputs=[overflow, bits],
        outputs=[overflow_count],
        device=overflow.device,
    )


def compute_fall(
    base_pose: wp.array,
    terrain_z: wp.array,
    fallen: wp.array,
    *,
    max_tilt: float,
    min_base_height: float,
    forbidden_forces: wp.array2d | None = None,
    contact_threshold: float = 1.0,
    mask: wp.array | None = None,
) -> None:
    """``fallen[w] = 1`` if tilt > max_tilt [rad], base - terrain height < min_base_height [m], or a
    forbidden body's contact force norm > contact_threshold [N]; else 0.

    terrain_z: ``wp.array[float]`` (world_count,) [m], world frame (``compute_terrain_height``).
    forbidden_forces: optional ``wp.array2d[wp.vec3]`` (world_count, body_count) [N] (a SensorContact's
    total_force on e.g. base and thighs). fallen: ``wp.array[wp.int32]`` (world_count,).
    """
    world_count, device = _world_count(base_pose)
    check_array("terrain_z", terrain_z, wp.float32, (world_count,), device)
    check_optional_array("forbidden_forces", forbidden_forces, wp.vec3, (world_count, None), device)
    check_array("fallen", fallen, wp.int32, (world_count,), device)
    check_mask(mask, world_count, device)
    cos_max_tilt = _cos_tilt(max_tilt)
    min_base_height = check_finite("min_base_height", min_base_height)
    contact_threshold = check_finite("contact_threshold", contact_threshold)
    if world_count == 0:
        return
    wp.launch(
        compute_fall_kernel,
        dim=world_count,
        inputs=[
            base_pose,
            terrain_z,
            forbidden_forces,
            cos_max_tilt,
            min_base_height,
            contact_threshold,
            mask,
        ],
        outputs=[fallen],
        device=device,
    )


def update_stair_progress(
    base_pose: wp.array,
    terrain_z: wp.array,
    last_riser_x: wp.array,
    body_q: wp.array2d,
    contact_bodies: wp.array,
    grid_offset: wp.array,
    grid: HeightGrid,
    level: wp.array,
    level_landing_z: wp.array,
    climbed: wp.array,
    fell_after_climb: wp.array,
    success: wp.array,
    *,
    max_tilt: float,
    min_base_height: float,
    climb_margin: float = 0.0,
    mask: wp.array | None = None,
) -> None:
    """Advance the latched ``climbed`` / ``fell_after_climb`` flags and write ``success``, once per step.

    last_riser_x: ``wp.array[float]`` (world_count,) [m], world frame. body_q: ``wp.array2d[wp.transform]``
    (world_count, bodies per world), world frame (a reshape of the state's ``body_q``). contact_bodies:
    ``wp.array[wp.int32]`` (contact_count >= 1,), indices into a world's bodies (wheels or feet), each in
    [0, bodies per world) (not checked: reading them back would sync the device every step).
    grid_offset: ``wp.array[wp.vec3]`` (world_count,) [m] and ``grid``: the terrain height grid, as
    ``height_scan.compute_terrain_height``. level: ``wp.array[wp.int32]`` (world_count,), each world's terrain
    level. level_landing_z: ``wp.array[float]`` (level_count >= 1,) [m], world frame: every contact body must
    be over terrain at least this high (``LevelTables.landing_z``). climb_margin: [m] past the riser that the
    base x must reach. max_tilt [rad], min_base_height [m]: the upright test. Flags: ``wp.array[wp.int32]``
    (world_count,), cleared by ``reset_episode_metrics``.
    """
    world_count, device = check_grid_inputs(base_pose, grid_offset, grid, mask)
    check_array("terrain_z", terrain_z, wp.float32, (world_count,), device)
    check_array("last_riser_x", last_riser_x, wp.float32, (world_count,), device)
    check_array("body_q", body_q, wp.transform, (world_count, None), device)
    # the index values are not read back here (a device sync every step); the env derives them from labels
    (contact_count,) = check_array("contact_bodies", contact_bodies, wp.int32, (None,), device)
    if contact_count == 0:
        raise ValueError("contact_bodies: expected at least one body index (the wheels or feet), got none")
    check_array("level", level, wp.int32, (world_count,), device)
    (level_count,) = check_array("level_landing_z", level_landing_z, wp.float32, (None,), device)
    if level_count == 0:
        raise ValueError("level_landing_z: expected at least one level, got none")
    for name, array in (("climbed", climbed), ("fell_after_climb", fell_after_climb), ("success", success)):
        check_array(name, array, wp.int32, (world_count,), device)
    cos_max_tilt = _cos_tilt(max_tilt)
    min_base_height = check_finite("min_base_height", min_base_height)
    climb_margin = check_finite("climb_margin", climb_margin)
    if world_count == 0:
        return
    wp.launch(
        update_stair_progress_kernel,
        dim=world_count,
        inputs=[
            base_pose,
            terrain_z,
            last_riser_x,
            body_q,
            contact_bodies,
            grid_offset,
            grid.heights,
            wp.vec2(*grid.origin),
            float(grid.cell_size),
            level,
            level_landing_z,
            climb_margin,
            cos_max_tilt,
            min_base_height,
            mask,
        ],
        outputs=[climbed, fell_after_climb, success],
        device=device,
    )


def accumulate_joint_energy(
    joint_torque: wp.array2d,
    joint_qd: wp.array2d,
    energy_signed: wp.array,
    energy_positive: wp.array,
    *,
    dt: float,
    mask: wp.array | None = None,
) -> None:
    """Add one step of joint work [J]: signed sum_i tau_i qd_i dt (eq. 10) and sum_i max(tau_i qd_i, 0) dt.

    joint_torque [N m], joint_qd [rad/s]: ``wp.array2d[float]`` (world_count, joint_count), views allowed.
    energy_*: ``wp.array[float]`` (world_count,), accumulated in place. dt: [s].
    """
    world_count, joint_count = check_array("joint_torque", joint_torque, wp.float32, (None, None))
    device = joint_torque.device
    check_array("joint_qd", joint_qd, wp.float32, (world_count, joint_count), device)
    check_array("energy_signed", energy_signed, wp.float32, (world_count,), device)
    check_array("energy_positive", energy_positive, wp.float32, (world_count,), device)
    check_mask(mask, world_count, device)
    dt = check_positive("dt", dt)
    if world_count == 0:
        return
    wp.launch(
        accumulate_joint_energy_kernel,
        dim=world_count,
        inputs=[joint_torque, joint_qd, dt, mask],
        outputs=[energy_signed, energy_positive],
        device=device,
    )


def compute_cost_of_transport(
    energy: wp.array,
    x_start: wp.array,
    base_pose: wp.array,
    cost_of_transport: wp.array,
    *,
    mass: float,
    gravity: float = 9.81,
    mask: wp.array | None = None,
) -> None:
    """COT = energy / (mass * gravity * (x1 - x0)) per world (eq. 10); NaN where x1 - x0 <= 0.

    energy: ``wp.array[float]`` (world_count,) [J], either accumulator of ``accumulate_joint_energy``.
    x_start: (world_count,) [m], base x at reset. base_pose: current pose (x1). mass [kg], gravity [m/s^2].
    cost_of_transport: ``wp.array[float]`` (world_count,) [-].
    """
    world_count, device = _world_count(base_pose)
    check_array("energy", energy, wp.float32, (world_count,), device)
    check_array("x_start", x_start, wp.float32, (world_count,), device)
    check_array("cost_of_transport", cost_of_transport, wp.float32, (world_count,), device)
    check_mask(mask, world_count, device)
    weight = check_positive("mass", mass) * check_positive("gravity", gravity)
    if world_count == 0:
        return
    wp.launch(
        compute_cost_of_transport_kernel,
        dim=world_count,
        inputs=[energy, x_start, base_pose, weight, mask],
        outputs=[cost_of_transport],
        device=device,
    )


def reset_episode_metrics(
    base_pose: wp.array,
    mask: wp.array,
    x_start: wp.array,
    energy_signed: wp.array,
    energy_positive: wp.array,
    climbed: wp.array,
    fell_after_climb: wp.array,
    success: wp.array,
) -> None:
    """For worlds with ``mask`` != 0: x_start = base x of the (post-reset) pose, energies and flags = 0.

    Read the finished episode's COT and success before calling this.
    """
    world_count, device = _world_count(base_pose)
    check_array("mask", mask, wp.int32, (world_count,), device)
    for name, array in (
        ("x_start", x_start),
        ("energy_signed", energy_signed),
        ("energy_positive", energy_positive),
    ):
        check_array(name, array, wp.float32, (world_count,), device)
    for name, array in (("climbed", climbed), ("fell_after_climb", fell_after_climb), ("success", success)):
        check_array(name, array, wp.int32, (world_count,), device)
    if world_count == 0:
        return
    wp.launch(
        reset_episode_metrics_kernel,
        dim=world_count,
        inputs=[base_pose, mask],
        outputs=[x_start, energy_signed, energy_positive, climbed, fell_after_climb, success],
        device=device,
    )
