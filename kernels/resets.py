"""Episode resets, done flags, push disturbances and the device RNG seed.

- ``reset_worlds``: the reset worlds' joint state is the spawn state plus noise, their velocities zero,
  new commands are sampled and their episode length is zeroed. The base position gets U(-n, n) on x and
  y; the base orientation becomes a world-frame yaw of U(-n, n) applied on top of the spawn orientation
  (``q = q_yaw * q_spawn``, which is the yaw quaternion itself for the usual identity spawn orientation);
  each actuated coordinate (from ``joint_start``) gets U(-n, n). Commands per world: (forward speed
  U(command_range) [m/s], lateral speed U(lin_vel_y_range) [m/s], yaw rate U(yaw_rate_range) [rad/s]),
  with the forward range read from the device array the command curriculum widens.
- ``compute_dones``: once per control step, ``episode_length += 1``; ``terminated = fallen or nonfinite``;
  ``time_out = episode_length >= max_episode_length and not terminated`` (a world that terminates on its
  last step is a termination, which must not be bootstrapped); ``reset_mask = terminated or time_out``;
  ``nan_resets[0] +=`` the number of worlds flagged non-finite (1), ``diverged_resets[0] +=`` those flagged
  diverged (2) (running counts the env logs).
  Output dtypes: ``time_outs`` and ``terminated`` are float32 0/1, what the learner consumes (rsl-rl
  multiplies ``extras["time_outs"]`` into the bootstrap term; torch views need no cast). ``reset_mask``
  is int32 0/1 because it is the ``mask`` every other launcher takes (and rsl-rl's ``dones``, which it
  casts itself).
- ``apply_pushes``: domain randomisation by pushes: every ``interval`` control steps of a world's episode
  (``episode_length % interval == 0`` and ``> 0``) U(-v, v) [m/s] is added to the base's linear velocity x
  and y (world frame). A NaN velocity stays NaN (``metrics.detect_nonfinite`` resets the world).
- ``solver_world_mask``: the env's int32 reset mask as the ``(world_count + 1,)`` bool world mask that
  Newton's ``SolverMuJoCo.reset`` takes (entry ``w`` is ``mask[w] != 0``; the last entry, Newton's global
  world -1, is False), so that the reset worlds' MuJoCo warm start and actuator buffers are cleared with
  their state. The solver warm-starts each step's constraint solve from the previous step's accelerations;
  a world reset without clearing it starts from the accelerations of whatever it was doing before, and
  with the iteration-limited solve the next steps depend on that (a NaN world kept a NaN warm start; with
  the observed last action, which the env now also clears, it made a policy evaluated after another draw
  other episodes than evaluated alone).
- ``advance_seed``: ``seed[0] += 1`` on device (wrapping to 0 after int32 max, i.e. never in practice), so
  a captured graph that ends with it draws fresh numbers at every replay.

Randomness: every draw comes from ``seed`` (1,) read on device with a per-kernel stream (``_rng``), so all
of these launches are graph-capturable and reproducible for a given seed. Per world, ``reset_worlds``
draws from one stream in this order: dx, dy, yaw, each actuated coordinate's noise in coordinate order,
then the three commands; ``apply_pushes`` draws dvx then dvy. Draws are made even where a noise or a
range is zero, so changing one noise setting does not shift the others' numbers.

NaN policy: ``reset_worlds`` writes finite values given finite inputs (the launcher checks the noise
scales and ranges; spawn_q and command_range are the env's own arrays and are copied as they are).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import warp as wp

from ._checks import check_array, check_non_negative
from ._rng import STREAM_PUSH, STREAM_RESET, world_rng

BASE_COORDS = wp.constant(7)
"""Coordinates of the free base joint: position xyz, quaternion xyzw."""

INT32_MAX = wp.constant(2147483647)


@wp.kernel(enable_backward=False)
def reset_worlds_kernel(
    mask: wp.array[wp.int32],
    seed: wp.array[wp.int32],
    spawn_q: wp.array[float],
    spawn_xy_noise: float,
    spawn_yaw_noise: float,
    joint_pos_noise: float,
    joint_start: int,
    command_range: wp.array[float],
    lin_vel_y_lo: float,
    lin_vel_y_hi: float,
    yaw_rate_lo: float,
    yaw_rate_hi: float,
    # outputs
    joint_q: wp.array2d[float],
    joint_qd: wp.array2d[float],
    commands: wp.array2d[float],
    episode_length: wp.array[wp.int32],
):
    """Spawn state plus noise, zero velocity, new commands and episode length 0 for one reset world.

    Launch with dim=(world_count,).
    mask: (world_count,), nonzero = reset. seed: (1,) device RNG seed. spawn_q: (coords_per_world,), the
    spawn joint coordinates (base position [m], base quaternion xyzw, joint positions [rad]).
    spawn_xy_noise: [m]. spawn_yaw_noise: [rad]. joint_pos_noise: [rad]. joint_start: first actuated
    coordinate (7). command_range: [m/s] (2,). lin_vel_y_*: [m/s]. yaw_rate_*: [rad/s].
    joint_q: (world_count, coords_per_world). joint_qd: (world_count, dofs_per_world).
    commands: (world_count, 3) = (vx [m/s], vy [m/s], yaw rate [rad/s]). episode_length: [steps] (world_count,).
    """
    world = wp.tid()
    if mask[world] == 0:
        return
    state = world_rng(seed, world, STREAM_RESET)
    dx = wp.randf(state, -spawn_xy_noise, spawn_xy_noise)
    dy = wp.randf(state, -spawn_xy_noise, spawn_xy_noise)
    yaw = wp.randf(state, -spawn_yaw_noise, spawn_yaw_noise)

    joint_q[world, 0] = spawn_q[0] + dx
    joint_q[world, 1] = spawn_q[1] + dy
    joint_q[world, 2] = spawn_q[2]
    spawn_rotation = wp.quat(spawn_q[3], spawn_q[4], spawn_q[5], spawn_q[6])
    # World-frame yaw on top of the spawn orientation: the robot keeps its resting pitch/roll.
    rotation = wp.quat_from_axis_angle(wp.vec3(0.0, 0.0, 1.0), yaw) * spawn_rotation
    for k in range(4):
        joint_q[world, 3 + k] = rotation[k]
    for j in range(BASE_COORDS, joint_start):
        joint_q[world, j] = spawn_q[j]
    for j in range(joint_start, joint_q.shape[1]):
        joint_q[world, j] = spawn_q[j] + wp.randf(state, -joint_pos_noise, joint_pos_noise)
    for j in range(joint_qd.shape[1]):
        joint_qd[world, j] = 0.0

    commands[world, 0] = wp.randf(state, command_range[0], command_range[1])
    commands[world, 1] = wp.randf(state, lin_vel_y_lo, lin_vel_y_hi)
    commands[world, 2] = wp.randf(state, yaw_rate_lo, yaw_rate_hi)
    episode_length[world] = 0


@wp.kernel(enable_backward=False)
def compute_dones_kernel(
    fallen: wp.array[wp.int32],
    nonfinite: wp.array[wp.int32],
    max_episode_length: int,
    # outputs (episode_length incremented, nan_resets accumulated in place)
    episode_length: wp.array[wp.int32],
    time_outs: wp.array[float],
    terminated: wp.array[float],
    reset_mask: wp.array[wp.int32],
    nan_resets: wp.array[wp.int32],
    diverged_resets: wp.array[wp.int32],
):
    """Advance the episode clock and write time-out, termination and reset flags of one world.

    Launch with dim=(world_count,).
    fallen, nonfinite: (world_count,) int32 flags (``metrics``; nonfinite 1 non-finite, 2 diverged).
    max_episode_length: [control steps].
    episode_length: [steps] (world_count,). time_outs, terminated: (world_count,) float32 0/1.
    reset_mask: (world_count,) int32 0/1. nan_resets, diverged_resets: (1,) running counts of the worlds
    flagged 1 and 2.
    """
    world = wp.tid()
    length = episode_length[world] + 1
    episode_length[world] = length
    is_nonfinite = nonfinite[world] != 0
    is_terminal = fallen[world] != 0 or is_nonfinite
    is_time_out = length >= max_episode_length and not is_terminal
    time_outs[world] = wp.where(is_time_out, 1.0, 0.0)
    terminated[world] = wp.where(is_terminal, 1.0, 0.0)
    reset_mask[world] = wp.where(is_terminal or is_time_out, 1, 0)
    if nonfinite[world] == 1:
        wp.atomic_add(nan_resets, 0, 1)
    elif is_nonfinite:
        wp.atomic_add(diverged_resets, 0, 1)


@wp.kernel(enable_backward=False)
def apply_pushes_kernel(
    episode_length: wp.array[wp.int32],
    seed: wp.array[wp.int32],
    interval: int,
    max_velocity: float,
    # outputs (updated in place)
    body_qd_base: wp.array[wp.spatial_vector],
):
    """Add a random horizontal velocity to the base of a world whose episode is at a push step.

    Launch with dim=(world_count,).
    episode_length: [control steps] (world_count,). seed: (1,) device RNG seed. interval: [control steps],
    <= 0 disables. max_velocity: [m/s]. body_qd_base: (world_count,), linear [m/s] first, world frame.
    """
    world = wp.tid()
    length = episode_length[world]
    if interval <= 0 or length <= 0 or length % interval != 0:
        return
    state = world_rng(seed, world, STREAM_PUSH)
    qd = body_qd_base[world]
    qd[0] = qd[0] + wp.randf(state, -max_velocity, max_velocity)
    qd[1] = qd[1] + wp.randf(state, -max_velocity, max_velocity)
    body_qd_base[world] = qd


@wp.kernel(enable_backward=False)
def advance_seed_kernel(
    # outputs (updated in place)
    seed: wp.array[wp.int32],
):
    """``seed[0] += 1``, wrapping to 0 after int32 max (signed overflow is undefined in the generated C++).

    Launch with dim=(1,). seed: (1,).
    """
    value = seed[0]
    if value == INT32_MAX:
        seed[0] = 0
    else:
        seed[0] = value + 1


@wp.kernel(enable_backward=False)
def solver_world_mask_kernel(
    # inputs
    mask: wp.array[wp.int32],
    # outputs
    world_mask: wp.array[wp.bool],
):
    """``world_mask[w] = mask[w] != 0`` for every world, ``world_mask[world_count] = False``.

    Launch with dim=(world_count + 1,). mask: (world_count,); world_mask: (world_count + 1,).
    """
    w = wp.tid()
    if w < mask.shape[0]:
        world_mask[w] = mask[w] != 0
    else:
        world_mask[w] = False


def _check_range(name: str, value: Sequence[float]) -> tuple[float, float]:
    """A (lo, hi) pair of finite floats with lo <= hi (lo == hi gives that constant)."""
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected (lo, hi), got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    if hi < lo:
        raise ValueError(f"{name}: expected lo <= hi, got {value!r}")
    return lo, hi


def _check_seed(seed, device) -> None:
    check_array("seed", seed, wp.int32, (1,), device)


def reset_worlds(
    mask: wp.array,
    seed: wp.array,
    spawn_q: wp.array,
    joint_q: wp.array2d,
    joint_qd: wp.array2d,
    commands: wp.array2d,
    command_range: wp.array,
    episode_length: wp.array,
    *,
    spawn_xy_noise: float,
    spawn_yaw_noise: float,
    joint_pos_noise: float,
    joint_start: int = BASE_COORDS,
    lin_vel_y_range: Sequence[float] = (0.0, 0.0),
    yaw_rate_range: Sequence[float] = (0.0, 0.0),
) -> None:
    """Reset the worlds with ``mask`` != 0: spawn state + noise, zero velocity, new commands, length 0.

    mask: ``wp.array[wp.int32]`` (world_count,). seed: ``wp.array[wp.int32]`` (1,). spawn_q:
    ``wp.array[float]`` (coords_per_world,). joint_q (world_count, coords_per_world), joint_qd
    (world_count, dofs_per_world): ``wp.array2d[float]``, views of the state allowed. commands:
    ``wp.array2d[float]`` (world_count, 3). command_range: ``wp.array[float]`` (2,) [m/s], forward speed
    range on device (``curriculum.update_command_range``). episode_length: ``wp.array[wp.int32]``
    (world_count,). spawn_xy_noise [m], spawn_yaw_noise [rad], joint_pos_noise [rad]: half widths, >= 0.
    joint_start: first actuated coordinate, 7..coords_per_world. lin_vel_y_range [m/s], yaw_rate_range
    [rad/s]: (lo, hi), lo <= hi.
    """
    (world_count,) = check_array("mask", mask, wp.int32, (None,))
    device = mask.device
    _check_seed(seed, device)
    _, coord_count = check_array("joint_q", joint_q, wp.float32, (world_count, None), device)
    check_array("spawn_q", spawn_q, wp.float32, (coord_count,), device)
    check_array("joint_qd", joint_qd, wp.float32, (world_count, None), device)
    check_array("commands", commands, wp.float32, (world_count, 3), device)
    check_array("command_range", command_range, wp.float32, (2,), device)
    check_array("episode_length", episode_length, wp.int32, (world_count,), device)
    if coord_count < BASE_COORDS:
        raise ValueError(f"joint_q: expected at least {BASE_COORDS} coordinates per world, got {coord_count}")
    if isinstance(joint_start, bool) or not isinstance(joint_start, int):
        raise ValueError(f"joint_start: expected an int, got {joint_start!r}")
    if not BASE_COORDS <= joint_start <= coord_count:
        raise ValueError(f"joint_start: must be in [{BASE_COORDS}, {coord_count}], got {joint_start}")
    spawn_xy_noise = check_non_negative("spawn_xy_noise", spawn_xy_noise)
    spawn_yaw_noise = check_non_negative("spawn_yaw_noise", spawn_yaw_noise)
    joint_pos_noise = check_non_negative("joint_pos_noise", joint_pos_noise)
    lin_vel_y_lo, lin_vel_y_hi = _check_range("lin_vel_y_range", lin_vel_y_range)
    yaw_rate_lo, yaw_rate_hi = _check_range("yaw_rate_range", yaw_rate_range)
    if world_count == 0:
        return
    wp.launch(
        reset_worlds_kernel,
        dim=world_count,
        inputs=[
            mask,
            seed,
            spawn_q,
            spawn_xy_noise,
            spawn_yaw_noise,
            joint_pos_noise,
            joint_start,
            command_range,
            lin_vel_y_lo,
            lin_vel_y_hi,
            yaw_rate_lo,
            yaw_rate_hi,
        ],
        outputs=[joint_q, joint_qd, commands, episode_length],
        device=device,
    )


def compute_dones(
    episode_length: wp.array,
    fallen: wp.array,
    nonfinite: wp.array,
    time_outs: wp.array,
    terminated: wp.array,
    reset_mask: wp.array,
    nan_resets: wp.array,
    diverged_resets: wp.array,
    *,
    max_episode_length: int,
) -> None:
    """Once per control step: ``episode_length += 1`` and the done flags of every world.

    episode_length: ``wp.array[wp.int32]`` (world_count,), incremented in place. fallen, nonfinite:
    ``wp.array[wp.int32]`` (world_count,) (``metrics.compute_fall``, ``metrics.detect_nonfinite``).
    time_outs, terminated: ``wp.array[float]`` (world_count,), 0/1. reset_mask: ``wp.array[wp.int32]``
    (world_count,), 0/1. nan_resets, diverged_resets: ``wp.array[wp.int32]`` (1,), += the number of worlds
    whose nonfinite flag is 1 (NaN/inf) and 2 (diverged); either flag terminates the world.
    max_episode_length: [control steps], >= 1.
    """
    (world_count,) = check_array("episode_length", episode_length, wp.int32, (None,))
    device = episode_length.device
    check_array("fallen", fallen, wp.int32, (world_count,), device)
    check_array("nonfinite", nonfinite, wp.int32, (world_count,), device)
    check_array("time_outs", time_outs, wp.float32, (world_count,), device)
    check_array("terminated", terminated, wp.float32, (world_count,), device)
    check_array("reset_mask", reset_mask, wp.int32, (world_count,), device)
    check_array("nan_resets", nan_resets, wp.int32, (1,), device)
    check_array("diverged_resets", diverged_resets, wp.int32, (1,), device)
    if isinstance(max_episode_length, bool) or not isinstance(max_episode_length, int) or max_episode_length < 1:
        raise ValueError(f"max_episode_length: must be an int >= 1, got {max_episode_length!r}")
    if world_count == 0:
        return
    wp.launch(
        compute_dones_kernel,
        dim=world_count,
        inputs=[fallen, nonfinite, max_episode_length],
        outputs=[episode_length, time_outs, terminated, reset_mask, nan_resets, diverged_resets],
        device=device,
    )


def apply_pushes(
    episode_length: wp.array,
    seed: wp.array,
    body_qd_base: wp.array,
    *,
    interval: int,
    max_velocity: float,
) -> None:
    """Push: add U(-max_velocity, max_velocity) [m/s] to the base's world-frame linear velocity x and y of
    every world whose ``episode_length`` is a positive multiple of ``interval`` [control steps].

    episode_length: ``wp.array[wp.int32]`` (world_count,). seed: ``wp.array[wp.int32]`` (1,).
    body_qd_base: ``wp.array[wp.spatial_vector]`` (world_count,), linear first: a strided view of the free
    joint's 6 qd per world, or of the base bodies' ``body_qd``. interval <= 0 disables pushes (nothing is
    launched).
    """
    (world_count,) = check_array("episode_length", episode_length, wp.int32, (None,))
    device = episode_length.device
    _check_seed(seed, device)
    check_array("body_qd_base", body_qd_base, wp.spatial_vector, (world_count,), device)
    if isinstance(interval, bool) or not isinstance(interval, int):
        raise ValueError(f"interval: expected an int, got {interval!r}")
    max_velocity = check_non_negative("max_velocity", max_velocity)
    if world_count == 0 or interval <= 0:
        return
    wp.launch(
        apply_pushes_kernel,
        dim=world_count,
        inputs=[episode_length, seed, interval, max_velocity],
        outputs=[body_qd_base],
        device=device,
    )


def solver_world_mask(mask: wp.array, world_mask: wp.array) -> None:
    """The reset mask as Newton's solver-reset world mask (no host synchronisation; capturable).

    mask: ``wp.array[wp.int32]`` (world_count,), 0/1 (nonzero: reset). world_mask: ``wp.array[wp.bool]``
    (world_count + 1,), written; its last entry (Newton's global world -1) is always False.
    """
    (world_count,) = check_array("mask", mask, wp.int32, (None,))
    check_array("world_mask", world_mask, wp.bool, (world_count + 1,), mask.device)
    wp.launch(solver_world_mask_kernel, dim=world_count + 1, inputs=[mask], outputs=[world_mask], device=mask.device)


def advance_seed(seed: wp.array) -> None:
    """``seed[0] += 1`` on device (one thread), so the next draws differ; capture it with the step."""
    _check_seed(seed, seed.device if isinstance(seed, wp.array) else None)
    wp.launch(advance_seed_kernel, dim=1, outputs=[seed], device=seed.device)
