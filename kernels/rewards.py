"""Reward terms: the prior-knowledge seed's eqs. 1-8 and the contact-guided seed's minimal reward.

One fused kernel per preset writes every term's raw value into ``terms`` (world_count, term_count), in the
order of the preset's term-name tuple, and ``total = sum_k weights[k] * terms[:, k]``. Penalties are
returned as positive magnitudes (e.g. ``joint_torque_l2 = sum_i tau_i^2``); the sign lives in the weight,
which the config owns (IsaacLab convention). Nothing here multiplies by dt: the weights are per control
step, and a config that states per-second weights (IsaacLab/legged_gym style) folds the control dt
(0.02 s at 50 Hz) into the weights array. Terms never mutate state: ``update_reward_state`` is the one
per-step bookkeeping kernel (feet air time, last actions, last joint velocities, episode sums).

Term definitions (prior-knowledge seed, ``PRIOR_KNOWLEDGE_TERMS``):

- ``track_lin_vel_xy_exp`` = exp(-||cmd_xy - v_xy||^2 / sigma), eq. 2, v in the base frame (the state's
  v^b; Newton's COM velocity rotated into the base frame), sigma = 0.25 (m/s)^2. With
  ``command_frame="world"`` cmd_xy is a world-frame velocity and v_xy the world-frame COM velocity: a
  base-frame command is met by driving in a circle at the commanded speed, a world-frame one only by
  moving in the commanded direction (the policy sees it rotated into its heading frame, the observation
  term ``commands_b``).
- ``track_ang_vel_z_exp`` = exp(-(cmd_yaw - omega_z)^2 / sigma), eq. 2, omega in the base frame.
- ``joint_torque_l2`` = sum_i tau_i^2 [N^2 m^2] (default torque term) or ``joint_torque_sum_sq`` =
  (sum_i tau_i)^2, eq. 3 exactly as printed (``-||sum_i tau_i||^2``). The default is the usual sum of
  squares because the printed form lets opposing torques cancel: two joints at +-50 N m score 0, so
  large balanced (labour-intensive) torques go unpenalised, which contradicts the term's stated purpose.
- ``joint_acc_l2`` = sum_i ((qd_i(t) - qd_i(t-1)) / dt)^2 [rad^2/s^4], eq. 4. The paper differences
  consecutive simulation steps without dividing; here qd is sampled once per control step (the
  substeps run inside a captured graph), so t-1 is the previous control step and the difference is
  divided by the control dt to make the term an acceleration as its name says (a paper-style raw
  difference is this term times dt^2, i.e. a weight rescale).
- ``joint_pos_limits`` = sum_i max(q_i - q_max_i, 0) + max(q_min_i - q_i, 0) [rad], eq. 5, with the soft
  limits passed in (the env derives them from the hard limits once). +-inf limits never trigger.
- ``feet_air_time`` = sum_j first_contact_j * (t_air_j - target)^2 [s^2], eq. 6 with target 0.5 s,
  evaluated at touchdown as legged_gym does: evaluated every step, eq. 6 would also charge 0.25 s^2 per
  foot throughout stance and reward nothing about swing. first_contact_j = foot j in contact now and
  airborne at the previous step (its stored air time > 0); t_air_j = stored air time + dt (the stored
  time counts whole airborne steps up to t-1; the touchdown happened within this step, legged_gym's
  convention).
- ``no_fly`` = 1 if at least one foot is in contact else 0, eq. 7 as its text defines "single contact"
  (``no_fly="exactly_one"`` gives legged_gym's biped variant, 1 only for exactly one foot in contact).
- ``action_rate_l2`` = sum_i (a_i(t) - a_i(t-1))^2, eq. 8.

Minimal reward of the contact-guided seed (``CONTACT_GUIDED_TERMS``): velocity tracking (the two terms
above) and posture stability: ``flat_orientation_l2`` = g_b.x^2 + g_b.y^2 (projected gravity tilt),
``base_height_l2`` = (base_z - terrain_z - target)^2 [m^2] with terrain_z the terrain height under the
base (``height_scan.compute_terrain_height``) so that the target means the same on every tread, and
``ang_vel_xy_l2`` = omega_x^2 + omega_y^2 [rad^2/s^2] (base frame).

Foot contact input: ``foot_force`` (world_count, foot_count) normal force [N]; a foot is in contact when
its force exceeds ``contact_threshold`` (a 0/1 flag array also works with a threshold of 0.5).

Termination shaping (``finish_rewards``, after the done flags): with a pure penalty-plus-tracking reward a
falling robot's per-step reward is negative, so ending an episode early raises its return and PPO learns to
fall (measured here: returns rose while episodes shortened). ``finish_rewards`` optionally clips the total
at 0 (legged_gym's ``only_positive_rewards``) and then adds a one-shot ``termination_penalty`` (reward
units, not per second) to every world that terminated this step (a fall or a non-finite state, never a
time-out), as legged_gym and IsaacLab's ``is_terminated`` term do.

NaN policy: a non-finite term value is written as 0 (and so contributes 0 to ``total``; a non-finite
weighted total is written as 0 too), so the learner never receives NaN; the env's ``detect_nonfinite``
(metrics) resets the world and counts it. A diverged world's terms are finite and huge: ``finish_rewards``
zeroes its total with the same flags, and ``update_reward_state`` leaves that step out of its episode sums.
"""

from __future__ import annotations

from typing import Literal

import warp as wp

from ._checks import (
    check_array,
    check_choice,
    check_finite,
    check_mask,
    check_non_negative,
    check_optional_array,
    check_positive,
)
from ._math import finite_or_zero, projected_gravity, world_is_active

PRIOR_KNOWLEDGE_TERMS = (
    "track_lin_vel_xy_exp",
    "track_ang_vel_z_exp",
    "joint_torque_l2",
    "joint_acc_l2",
    "joint_pos_limits",
    "feet_air_time",
    "no_fly",
    "action_rate_l2",
)
"""Column order of ``terms`` for ``compute_prior_knowledge_rewards`` with the default torque term."""

TORQUE_TERMS = ("joint_torque_l2", "joint_torque_sum_sq")
"""Choices for the eq. 3 slot: the usual sum of squares (default) or the paper's printed square of the sum."""

NO_FLY_MODES = ("at_least_one", "exactly_one")

COMMAND_FRAMES = ("base", "world")
"""Frames of the linear velocity command for ``track_lin_vel_xy_exp``."""

CONTACT_GUIDED_TERMS = (
    "track_lin_vel_xy_exp",
    "track_ang_vel_z_exp",
    "flat_orientation_l2",
    "base_height_l2",
    "ang_vel_xy_l2",
)
"""Column order of ``terms`` for ``compute_contact_guided_rewards``."""


def prior_knowledge_term_names(torque_term: str = "joint_torque_l2") -> tuple[str, ...]:
    """Term names (column order) of the prior-knowledge preset for the chosen eq. 3 form."""
    check_choice("torque_term", torque_term, TORQUE_TERMS)
    return tuple(torque_term if name == "joint_torque_l2" else name for name in PRIOR_KNOWLEDGE_TERMS)


@wp.func
def track_velocity_terms(
    base_pose: wp.transform, base_vel: wp.spatial_vector, command: wp.vec3, sigma: float, world_frame: int
):
    """(track_lin_vel_xy_exp, track_ang_vel_z_exp), eq. 2; the linear command in the base frame, or with
    ``world_frame`` in the world frame (compared with the world xy velocity); the yaw rate in the base frame."""
    rotation = wp.transform_get_rotation(base_pose)
    lin = wp.spatial_top(base_vel)
    if world_frame == 0:
        lin = wp.quat_rotate_inv(rotation, lin)
    ang_b = wp.quat_rotate_inv(rotation, wp.spatial_bottom(base_vel))
    ex = command[0] - lin[0]
    ey = command[1] - lin[1]
    ez = command[2] - ang_b[2]
    return wp.exp(-(ex * ex + ey * ey) / sigma), wp.exp(-(ez * ez) / sigma)


@wp.func
def write_terms_and_total(
    world: int,
    column: int,
    value: float,
    weights: wp.array[float],
    terms: wp.array2d[float],
    total: float,
) -> float:
    """Store one sanitised term and return the running weighted total."""
    value = finite_or_zero(value)
    terms[world, column] = value
    return total + weights[column] * value


@wp.kernel(enable_backward=False)
def compute_prior_knowledge_rewards_kernel(
    base_pose: wp.array[wp.transform],
    base_vel: wp.array[wp.spatial_vector],
    commands: wp.array2d[float],
    joint_torque: wp.array2d[float],
    joint_q: wp.array2d[float],
    joint_qd: wp.array2d[float],
    last_joint_qd: wp.array2d[float],
    soft_lower: wp.array2d[float],
    soft_upper: wp.array2d[float],
    foot_force: wp.array2d[float],
    feet_air_time: wp.array2d[float],
    actions: wp.array2d[float],
    last_actions: wp.array2d[float],
    weights: wp.array[float],
    sigma: float,
    dt: float,
    contact_threshold: float,
    air_time_target: float,
    torque_sum_sq: int,
    no_fly_exactly_one: int,
    world_frame: int,
    mask: wp.array[wp.int32],
    # outputs
    terms: wp.array2d[float],
    total: wp.array[float],
):
    """Prior-knowledge seed reward terms (eqs. 2-8) and their weighted sum (eq. 1).

    Launch with dim=(world_count,).
    base_pose: world frame, (world_count,). base_vel: [m/s, rad/s], world frame, linear first, (world_count,).
    commands: (world_count, 3) [vx m/s, vy m/s, yaw rate rad/s]; vx, vy in the base frame, or with
    world_frame = 1 in the world frame; the yaw rate about the base z axis.
    joint_torque [N m], joint_q [rad], joint_qd, last_joint_qd [rad/s], soft_lower, soft_upper [rad]:
    (world_count, joint_count). foot_force [N] and feet_air_time [s]: (world_count, foot_count).
    actions, last_actions: (world_count, action_count). weights: (8,).
    sigma [(m/s)^2], dt [s] (control step), contact_threshold [N], air_time_target [s].
    torque_sum_sq: 1 = eq. 3 as printed, 0 = sum of squares. no_fly_exactly_one: 1 = exactly one foot.
    world_frame: 1 = the linear command is a world-frame velocity.
    terms: (world_count, 8) raw term values in ``PRIOR_KNOWLEDGE_TERMS`` order. total: (world_count,).
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return

    command = wp.vec3(commands[world, 0], commands[world, 1], commands[world, 2])
    lin_track, ang_track = track_velocity_terms(base_pose[world], base_vel[world], command, sigma, world_frame)

    # wp.float32(0.0) declares a mutable (dynamic) Warp variable; a bare 0.0 literal (what ruff's
    # UP018 turns float(0.0) into) is a constant that Warp refuses to update inside a loop.
    torque_sq = wp.float32(0.0)
    torque_sum = wp.float32(0.0)
    acc_sq = wp.float32(0.0)
    limit = wp.float32(0.0)
    for joint in range(joint_torque.shape[1]):
        tau = joint_torque[world, joint]
        torque_sq += tau * tau
        torque_sum += tau
        acc = (joint_qd[world, joint] - last_joint_qd[world, joint]) / dt
        acc_sq += acc * acc
        q = joint_q[world, joint]
        limit += wp.max(q - soft_upper[world, joint], 0.0) + wp.max(soft_lower[world, joint] - q, 0.0)
    torque = torque_sq
    if torque_sum_sq != 0:
        torque = torque_sum * torque_sum

    air = wp.float32(0.0)
    feet_in_contact = wp.int32(0)
    for foot in range(foot_force.shape[1]):
        if foot_force[world, foot] > contact_threshold:
            feet_in_contact += 1
            stored = feet_air_time[world, foot]
            if stored > 0.0:  # first contact after a swing: evaluate eq. 6 at touchdown
                error = stored + dt - air_time_target
                air += error * error
    no_fly = wp.float32(0.0)
    if (no_fly_exactly_one == 0 and feet_in_contact >= 1) or (no_fly_exactly_one != 0 and feet_in_contact == 1):
        no_fly = 1.0

    rate = wp.float32(0.0)
    for a in range(actions.shape[1]):
        delta = actions[world, a] - last_actions[world, a]
        rate += delta * delta

    reward = wp.float32(0.0)
    reward = write_terms_and_total(world, 0, lin_track, weights, terms, reward)  # eq. 2
    reward = write_terms_and_total(world, 1, ang_track, weights, terms, reward)  # eq. 2
    reward = write_terms_and_total(world, 2, torque, weights, terms, reward)  # eq. 3
    reward = write_terms_and_total(world, 3, acc_sq, weights, terms, reward)  # eq. 4
    reward = write_terms_and_total(world, 4, limit, weights, terms, reward)  # eq. 5
    reward = write_terms_and_total(world, 5, air, weights, terms, reward)  # eq. 6
    reward = write_terms_and_total(world, 6, no_fly, weights, terms, reward)  # eq. 7
    reward = write_terms_and_total(world, 7, rate, weights, terms, reward)  # eq. 8
    total[world] = finite_or_zero(reward)  # eq. 1 (weighted)


@wp.kernel(enable_backward=False)
def compute_contact_guided_rewards_kernel(
    base_pose: wp.array[wp.transform],
    base_vel: wp.array[wp.spatial_vector],
    commands: wp.array2d[float],
    terrain_z: wp.array[float],
    weights: wp.array[float],
    sigma: float,
    base_height_target: float,
    world_frame: int,
    mask: wp.array[wp.int32],
    # outputs
    terms: wp.array2d[float],
    total: wp.array[float],
):
    """Minimal reward of the contact-guided seed: velocity tracking + posture stability.

    Launch with dim=(world_count,).
    base_pose, base_vel, commands: as ``compute_prior_knowledge_rewards_kernel``.
    terrain_z: [m], world frame, terrain height under the base, (world_count,). weights: (5,).
    sigma [(m/s)^2]; base_height_target [m] above the terrain. world_frame: as there.
    terms: (world_count, 5) in ``CONTACT_GUIDED_TERMS`` order. total: (world_count,).
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    pose = base_pose[world]
    command = wp.vec3(commands[world, 0], commands[world, 1], commands[world, 2])
    lin_track, ang_track = track_velocity_terms(pose, base_vel[world], command, sigma, world_frame)
    rotation = wp.transform_get_rotation(pose)
    gravity_b = projected_gravity(rotation)
    ang_b = wp.quat_rotate_inv(rotation, wp.spatial_bottom(base_vel[world]))
    height_error = wp.transform_get_translation(pose)[2] - terrain_z[world] - base_height_target

    # wp.float32(0.0) declares a mutable (dynamic) Warp variable; a bare 0.0 literal (what ruff's
    # UP018 turns float(0.0) into) is a constant that Warp refuses to update inside a loop.
    reward = wp.float32(0.0)
    reward = write_terms_and_total(world, 0, lin_track, weights, terms, reward)
    reward = write_terms_and_total(world, 1, ang_track, weights, terms, reward)
    reward = write_terms_and_total(
        world, 2, gravity_b[0] * gravity_b[0] + gravity_b[1] * gravity_b[1], weights, terms, reward
    )
    reward = write_terms_and_total(world, 3, height_error * height_error, weights, terms, reward)
    reward = write_terms_and_total(world, 4, ang_b[0] * ang_b[0] + ang_b[1] * ang_b[1], weights, terms, reward)
    total[world] = finite_or_zero(reward)


@wp.kernel(enable_backward=False)
def update_reward_state_kernel(
    foot_force: wp.array2d[float],
    actions: wp.array2d[float],
    joint_qd: wp.array2d[float],
    terms: wp.array2d[float],
    weights: wp.array[float],
    dt: float,
    contact_threshold: float,
    unsound: wp.array[wp.int32],
    mask: wp.array[wp.int32],
    # outputs (updated in place)
    feet_air_time: wp.array2d[float],
    last_actions: wp.array2d[float],
    last_joint_qd: wp.array2d[float],
    episode_sums: wp.array2d[float],
):
    """Per-step bookkeeping, run once after the reward kernel of the step.

    Launch with dim=(world_count,). Any (input, state) pair may be empty (passed as None) to skip it.
    foot_force [N] -> feet_air_time [s]: 0 for a foot in contact, else += dt; (world_count, foot_count).
    actions -> last_actions: copied; (world_count, action_count).
    joint_qd -> last_joint_qd [rad/s]: copied; (world_count, joint_count).
    terms (world_count, term_count), weights (term_count,) -> episode_sums += weights * terms, except where
    unsound (world_count,) int32 is nonzero (empty: everywhere).
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    for foot in range(feet_air_time.shape[1]):
        if foot_force[world, foot] > contact_threshold:
            feet_air_time[world, foot] = 0.0
        else:
            feet_air_time[world, foot] = feet_air_time[world, foot] + dt
    for a in range(last_actions.shape[1]):
        last_actions[world, a] = actions[world, a]
    for joint in range(last_joint_qd.shape[1]):
        last_joint_qd[world, joint] = joint_qd[world, joint]
    if unsound.shape[0] != 0:
        if unsound[world] != 0:
            return
    for k in range(episode_sums.shape[1]):
        episode_sums[world, k] = episode_sums[world, k] + weights[k] * terms[world, k]


@wp.kernel(enable_backward=False)
def finish_rewards_kernel(
    terminated: wp.array[float],
    unsound: wp.array[wp.int32],
    termination_penalty: float,
    only_positive: int,
    # outputs (updated in place)
    total: wp.array[float],
):
    """Zero the total where ``unsound``, clip it at 0 when ``only_positive`` and add ``termination_penalty``
    where a world terminated.

    Launch with dim=(world_count,). terminated: (world_count,) 0/1 (``resets.compute_dones``).
    unsound: (world_count,) int32, nonzero = the state was non-finite or diverged (``metrics.detect_nonfinite``),
    or empty. total: (world_count,) reward of this step.
    """
    world = wp.tid()
    value = total[world]
    if unsound.shape[0] != 0:
        if unsound[world] != 0:
            value = 0.0
    if only_positive != 0:
        value = wp.max(value, 0.0)
    if terminated[world] != 0.0:
        value = value + termination_penalty
    total[world] = value


@wp.kernel(enable_backward=False)
def reset_reward_state_kernel(
    mask: wp.array[wp.int32],
    # outputs (zeroed where mask != 0)
    feet_air_time: wp.array2d[float],
    last_actions: wp.array2d[float],
    last_joint_qd: wp.array2d[float],
    episode_sums: wp.array2d[float],
):
    """Zero the reward bookkeeping of reset worlds.

    Launch with dim=(world_count,). mask: (world_count,), nonzero = reset. Arrays as
    ``update_reward_state_kernel``; any may be empty.
    """
    world = wp.tid()
    if mask[world] == 0:
        return
    for foot in range(feet_air_time.shape[1]):
        feet_air_time[world, foot] = 0.0
    for a in range(last_actions.shape[1]):
        last_actions[world, a] = 0.0
    for joint in range(last_joint_qd.shape[1]):
        last_joint_qd[world, joint] = 0.0
    for k in range(episode_sums.shape[1]):
        episode_sums[world, k] = 0.0


def _check_base(base_pose, base_vel, commands, mask):
    (world_count,) = check_array("base_pose", base_pose, wp.transform, (None,))
    device = base_pose.device
    check_array("base_vel", base_vel, wp.spatial_vector, (world_count,), device)
    check_array("commands", commands, wp.float32, (world_count, 3), device)
    check_mask(mask, world_count, device)
    return world_count, device


def _check_outputs(weights, terms, total, world_count, term_count, device):
    check_array("weights", weights, wp.float32, (term_count,), device)
    check_array("terms", terms, wp.float32, (world_count, term_count), device)
    check_array("total", total, wp.float32, (world_count,), device)


def compute_prior_knowledge_rewards(
    *,
    base_pose: wp.array,
    base_vel: wp.array,
    commands: wp.array2d,
    joint_torque: wp.array2d,
    joint_q: wp.array2d,
    joint_qd: wp.array2d,
    last_joint_qd: wp.array2d,
    soft_lower: wp.array2d,
    soft_upper: wp.array2d,
    foot_force: wp.array2d,
    feet_air_time: wp.array2d,
    actions: wp.array2d,
    last_actions: wp.array2d,
    weights: wp.array,
    terms: wp.array2d,
    total: wp.array,
    dt: float,
    sigma: float = 0.25,
    contact_threshold: float = 1.0,
    air_time_target: float = 0.5,
    torque_term: Literal["joint_torque_l2", "joint_torque_sum_sq"] = "joint_torque_l2",
    no_fly: Literal["at_least_one", "exactly_one"] = "at_least_one",
    command_frame: Literal["base", "world"] = "base",
    mask: wp.array | None = None,
) -> None:
    """Prior-knowledge reward terms (eqs. 2-8) into ``terms`` (world_count, 8) and ``total`` (eq. 1).

    Column order: ``prior_knowledge_term_names(torque_term)``. Shapes and units as in the kernel's
    docstring; ``feet_air_time`` and ``last_*`` are the bookkeeping state that ``update_reward_state``
    advances after this call. dt: control step [s]. command_frame: the frame of the commands' vx, vy
    (``COMMAND_FRAMES``). mask: optional int32 (world_count,); 0 = not written.
    """
    world_count, device = _check_base(base_pose, base_vel, commands, mask)
    _, joint_count = check_array("joint_torque", joint_torque, wp.float32, (world_count, None), device)
    for name, array in (
        ("joint_q", joint_q),
        ("joint_qd", joint_qd),
        ("last_joint_qd", last_joint_qd),
        ("soft_lower", soft_lower),
        ("soft_upper", soft_upper),
    ):
        check_array(name, array, wp.float32, (world_count, joint_count), device)
    _, foot_count = check_array("foot_force", foot_force, wp.float32, (world_count, None), device)
    check_array("feet_air_time", feet_air_time, wp.float32, (world_count, foot_count), device)
    _, action_count = check_array("actions", actions, wp.float32, (world_count, None), device)
    check_array("last_actions", last_actions, wp.float32, (world_count, action_count), device)
    _check_outputs(weights, terms, total, world_count, len(PRIOR_KNOWLEDGE_TERMS), device)
    dt = check_positive("dt", dt)
    sigma = check_positive("sigma", sigma)
    contact_threshold = check_finite("contact_threshold", contact_threshold)
    air_time_target = check_non_negative("air_time_target", air_time_target)
    check_choice("torque_term", torque_term, TORQUE_TERMS)
    check_choice("no_fly", no_fly, NO_FLY_MODES)
    check_choice("command_frame", command_frame, COMMAND_FRAMES)
    if world_count == 0:
        return
    wp.launch(
        compute_prior_knowledge_rewards_kernel,
        dim=world_count,
        inputs=[
            base_pose,
            base_vel,
            commands,
            joint_torque,
            joint_q,
            joint_qd,
            last_joint_qd,
            soft_lower,
            soft_upper,
            foot_force,
            feet_air_time,
            actions,
            last_actions,
            weights,
            sigma,
            dt,
            contact_threshold,
            air_time_target,
            TORQUE_TERMS.index(torque_term),
            NO_FLY_MODES.index(no_fly),
            COMMAND_FRAMES.index(command_frame),
            mask,
        ],
        outputs=[terms, total],
        device=device,
    )


def compute_contact_guided_rewards(
    *,
    base_pose: wp.array,
    base_vel: wp.array,
    commands: wp.array2d,
    terrain_z: wp.array,
    weights: wp.array,
    terms: wp.array2d,
    total: wp.array,
    base_height_target: float,
    sigma: float = 0.25,
    command_frame: Literal["base", "world"] = "base",
    mask: wp.array | None = None,
) -> None:
    """Contact-guided minimal reward: ``terms`` (world_count, 5) in ``CONTACT_GUIDED_TERMS`` order, ``total``.

    terrain_z: ``wp.array[float]`` (world_count,) [m], world frame (``compute_terrain_height``).
    base_height_target: [m] above the terrain under the base. sigma: [(m/s)^2]; the seed gives none, so
    the prior-knowledge value 0.25 is the default. command_frame: as ``compute_prior_knowledge_rewards``.
    mask: optional int32 (world_count,); 0 = not written.
    """
    world_count, device = _check_base(base_pose, base_vel, commands, mask)
    check_array("terrain_z", terrain_z, wp.float32, (world_count,), device)
    _check_outputs(weights, terms, total, world_count, len(CONTACT_GUIDED_TERMS), device)
    sigma = check_positive("sigma", sigma)
    base_height_target = check_finite("base_height_target", base_height_target)
    check_choice("command_frame", command_frame, COMMAND_FRAMES)
    if world_count == 0:
        return
    frame = COMMAND_FRAMES.index(command_frame)
    wp.launch(
        compute_contact_guided_rewards_kernel,
        dim=world_count,
        inputs=[base_pose, base_vel, commands, terrain_z, weights, sigma, base_height_target, frame, mask],
        outputs=[terms, total],
        device=device,
    )


def _check_pair(input_name, input_array, state_name, state_array, world_count, device):
    """An (input, state) pair of the bookkeeping: both None, or both (world_count, n) float32."""
    if (input_array is None) != (state_array is None):
        missing = input_name if input_array is None else state_name
        other = state_name if input_array is None else input_name
        raise ValueError(f"{missing}: required when {other} is given")
    if input_array is None:
        return
    _, columns = check_array(state_name, state_array, wp.float32, (world_count, None), device)
    check_array(input_name, input_array, wp.float32, (world_count, columns), device)


def update_reward_state(
    *,
    dt: float,
    foot_force: wp.array2d | None = None,
    feet_air_time: wp.array2d | None = None,
    actions: wp.array2d | None = None,
    last_actions: wp.array2d | None = None,
    joint_qd: wp.array2d | None = None,
    last_joint_qd: wp.array2d | None = None,
    terms: wp.array2d | None = None,
    weights: wp.array | None = None,
    episode_sums: wp.array2d | None = None,
    contact_threshold: float = 1.0,
    unsound: wp.array | None = None,
    mask: wp.array | None = None,
) -> None:
    """The step's bookkeeping (one place): feet air time, last actions, last joint velocities, episode sums.

    Call once per control step after the reward launch (the rewards read the state of the previous
    step). Each (input, state) pair is optional: (foot_force, feet_air_time), (actions, last_actions),
    (joint_qd, last_joint_qd), (terms + weights, episode_sums). episode_sums accumulate the weighted
    term values (weights * terms), i.e. each term's contribution to the return, except in worlds flagged
    ``unsound`` (optional, (world_count,) int32, ``metrics.detect_nonfinite``'s flags: a NaN or diverged
    world's terms of this step are garbage, so its episode keeps the sums of its sound steps).
    """
    arrays = {
        "feet_air_time": feet_air_time,
        "foot_force": foot_force,
        "last_actions": last_actions,
        "actions": actions,
        "last_joint_qd": last_joint_qd,
        "joint_qd": joint_qd,
        "episode_sums": episode_sums,
        "terms": terms,
    }
    given = [(name, array) for name, array in arrays.items() if array is not None]
    if not given:
        raise ValueError("feet_air_time: nothing to update (every state array is None)")
    name, first = given[0]  # world count and device come from the first array given
    world_count, _ = check_array(name, first, wp.float32, (None, None))
    device = first.device
    _check_pair("foot_force", foot_force, "feet_air_time", feet_air_time, world_count, device)
    _check_pair("actions", actions, "last_actions", last_actions, world_count, device)
    _check_pair("joint_qd", joint_qd, "last_joint_qd", last_joint_qd, world_count, device)
    _check_pair("terms", terms, "episode_sums", episode_sums, world_count, device)
    if episode_sums is not None:
        check_array("weights", weights, wp.float32, (episode_sums.shape[1],), device)
    else:
        check_optional_array("weights", weights, wp.float32, (None,), device)
    check_optional_array("unsound", unsound, wp.int32, (world_count,), device)
    check_mask(mask, world_count, device)
    dt = check_positive("dt", dt)
    contact_threshold = check_finite("contact_threshold", contact_threshold)
    if world_count == 0:
        return
    wp.launch(
        update_reward_state_kernel,
        dim=world_count,
        inputs=[foot_force, actions, joint_qd, terms, weights, dt, contact_threshold, unsound, mask],
        outputs=[feet_air_time, last_actions, last_joint_qd, episode_sums],
        device=device,
    )


def finish_rewards(
    total: wp.array,
    terminated: wp.array,
    *,
    termination_penalty: float,
    only_positive: bool = False,
    unsound: wp.array | None = None,
) -> None:
    """Once per control step, after ``resets.compute_dones``: ``total = 0`` where ``unsound`` (optional,
    (world_count,) int32, ``metrics.detect_nonfinite``'s flags: a diverged world's terms are finite but
    garbage), ``total = max(total, 0)`` if ``only_positive``, then
    ``total += termination_penalty`` where ``terminated`` (world_count,) float 0/1 is set.

    total: ``wp.array[float]`` (world_count,), updated in place. termination_penalty: reward units
    (one-shot; <= 0 to be a penalty, any finite value accepted).
    """
    (world_count,) = check_array("total", total, wp.float32, (None,))
    device = total.device
    check_array("terminated", terminated, wp.float32, (world_count,), device)
    check_optional_array("unsound", unsound, wp.int32, (world_count,), device)
    check_finite("termination_penalty", termination_penalty)
    if world_count == 0:
        return
    wp.launch(
        finish_rewards_kernel,
        dim=world_count,
        inputs=[terminated, unsound, float(termination_penalty), int(bool(only_positive))],
        outputs=[total],
        device=device,
    )


def reset_reward_state(
    *,
    mask: wp.array,
    feet_air_time: wp.array2d | None = None,
    last_actions: wp.array2d | None = None,
    last_joint_qd: wp.array2d | None = None,
    episode_sums: wp.array2d | None = None,
) -> None:
    """Zero the bookkeeping state of the worlds where ``mask`` (world_count,) int32 is nonzero.

    last_joint_qd is zeroed, matching a reset to rest (joint_qd = 0); read ``episode_sums`` for the
    logs before calling this.
    """
    (world_count,) = check_array("mask", mask, wp.int32, (None,))
    device = mask.device
    for name, array in (
        ("feet_air_time", feet_air_time),
        ("last_actions", last_actions),
        ("last_joint_qd", last_joint_qd),
        ("episode_sums", episode_sums),
    ):
        check_optional_array(name, array, wp.float32, (world_count, None), device)
    if world_count == 0:
        return
    wp.launch(
        reset_reward_state_kernel,
        dim=world_count,
        inputs=[mask],
        outputs=[feet_air_time, last_actions, last_joint_qd, episode_sums],
        device=device,
    )
