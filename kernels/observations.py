"""Observation groups: an ``ObsLayout`` (ordered terms -> offsets) and one kernel that fills a group's buffer.

A group (policy, critic, teacher, ...) is one ``ObsLayout`` plus one ``compute_observations`` launch into
its own contiguous ``(world_count, obs_dim)`` buffer; all groups share the kernel and the input arrays.
Offsets come from the ordered term sizes, never typed by hand. A term whose input has a different
number of columns than the term's size is rejected, so a teacher group with 6 leg actions passes a
column view such as ``last_actions[:, :6]`` (Warp slices are views, no copy).

Terms (``OBS_TERMS``), raw units before scaling:

- ``base_lin_vel_b`` (3) [m/s], ``base_ang_vel_b`` (3) [rad/s]: base velocity rotated into the base frame.
- ``projected_gravity_b`` (3) [-]: unit gravity direction in the base frame.
- ``commands`` (C) [m/s, m/s, rad/s]: as given (vx, vy, yaw rate).
- ``commands_b`` (3) [m/s, m/s, rad/s]: a world-frame velocity command (vx, vy) rotated into the base's
  heading (yaw) frame, the yaw rate as given: what the policy needs to follow a world-frame command
  (the rewards' ``command_frame="world"``).
- ``joint_pos_rel`` (J) [rad]: joint_pos - joint_default_pos. ``joint_vel`` (J) [rad/s].
- ``last_actions`` (A) [-]. ``height_scan`` (R) [m]: the height-scan kernel's base_z - terrain_z.

Each column is ``clip((raw - offset + U(-noise, noise)) * scale, -clip, clip)``: offset and noise are in
the term's raw unit (so noise levels read as physical quantities, e.g. 0.1 m/s), the clip applies to the
scaled value that the network sees. The noise is ``wp.randf`` from ``wp.rand_init(seed, world * obs_dim +
column)``: the env passes a new ``seed`` every step (and a different one per group) so draws never repeat.
The seed is a launch argument, so a captured graph would replay one seed: launch this kernel outside the
capture.

NaN policy: a non-finite value (after scaling) is written as 0 (before clipping) so the learner never sees
NaN or inf; the env's ``detect_nonfinite`` resets that world and counts it.

Parallelism: one thread per (world, column) on GPU, one thread per world walking its columns on CPU
(2-3x faster on CPU for 4096 worlds x 322 columns, tools/bench_kernels.py); both layouts call the same
``observation_value``, so their buffers are bitwise equal.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import warp as wp

from ._checks import check_array, check_mask, check_non_negative
from ._math import heading_cos_sin, projected_gravity, world_is_active

OBS_TERMS = (
    "base_lin_vel_b",
    "base_ang_vel_b",
    "projected_gravity_b",
    "commands",
    "joint_pos_rel",
    "joint_vel",
    "last_actions",
    "height_scan",
    "commands_b",
)
"""Known term names; a term's index here is its kind code in the kernel."""

_VECTOR_TERMS = ("base_lin_vel_b", "base_ang_vel_b", "projected_gravity_b", "commands_b")
"""Terms of exactly 3 columns that read the base pose; the first two also read the base velocity."""


@dataclass(frozen=True)
class ObsTerm:
    """One observation term of a group.

    name: one of ``OBS_TERMS``. size: number of columns. scale: multiplies the noisy raw value.
    noise: half-width of the uniform noise U(-noise, noise), raw units. clip: bound on the scaled value
    (inf = no clipping). offset: subtracted from the raw value (e.g. the nominal base height for
    ``height_scan``).
    """

    name: str
    size: int
    scale: float = 1.0
    noise: float = 0.0
    clip: float = math.inf
    offset: float = 0.0

    def __post_init__(self):
        if self.name not in OBS_TERMS:
            raise ValueError(f"name: expected one of {', '.join(OBS_TERMS)}, got {self.name!r}")
        if not isinstance(self.size, int) or self.size < 0:
            raise ValueError(f"size: {self.name} must have a non-negative int size, got {self.size!r}")
        if self.name in _VECTOR_TERMS and self.size != 3:
            raise ValueError(f"size: {self.name} has 3 columns, got {self.size}")
        for field in ("scale", "offset"):
            if not math.isfinite(getattr(self, field)):
                raise ValueError(f"{field}: {self.name} must be finite, got {getattr(self, field)}")
        check_non_negative("noise", self.noise)
        if not self.clip > 0.0:
            raise ValueError(f"clip: {self.name} must be > 0, got {self.clip}")


class ObsLayout:
    """Ordered observation terms -> (offset, size) per term, and the per-column tables the kernel reads."""

    def __init__(self, terms: Iterable[ObsTerm | tuple]):
        self.terms: tuple[ObsTerm, ...] = tuple(t if isinstance(t, ObsTerm) else ObsTerm(*t) for t in terms)
        names = [t.name for t in self.terms]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"terms: each term may appear once, repeated: {', '.join(duplicates)}")
        self.slices: dict[str, tuple[int, int]] = {}
        offset = 0
        for term in self.terms:
            self.slices[term.name] = (offset, term.size)
            offset += term.size
        self.obs_dim = offset
        # Per-column tables: which term kind, which element of it, and its transform parameters.
        self._column_term = np.repeat([OBS_TERMS.index(t.name) for t in self.terms], [t.size for t in self.terms])
        self._column_element = np.concatenate([np.arange(t.size) for t in self.terms] or [np.zeros(0)])
        self._column_params = np.repeat(
            [[t.scale, t.noise, t.clip, t.offset] for t in self.terms] or np.zeros((0, 4)),
            [t.size for t in self.terms],
            axis=0,
        )
        self._device_tables: dict[str, tuple[wp.array, wp.array, wp.array]] = {}

    def __repr__(self) -> str:
        parts = ", ".join(f"{name}[{o}:{o + s}]" for name, (o, s) in self.slices.items())
        return f"ObsLayout(obs_dim={self.obs_dim}: {parts})"

    def slice(self, name: str) -> slice:
        """Columns of ``name`` in the group's buffer."""
        if name not in self.slices:
            raise ValueError(f"name: {name!r} is not in this layout ({', '.join(self.slices)})")
        offset, size = self.slices[name]
        return slice(offset, offset + size)

    def size(self, name: str) -> int:
        """Columns of ``name``, 0 if the layout does not contain it."""
        return self.slices.get(name, (0, 0))[1]

    def device_tables(self, device) -> tuple[wp.array, wp.array, wp.array]:
        """Device copies of (column_term int32, column_element int32, column_params vec4).

        column_params holds (scale, noise, clip, offset) per column.

        Built once per device (the first launch copies them, so make one launch before any graph capture);
        later launches reuse them.
        """
        key = str(wp.get_device(device))
        if key not in self._device_tables:
            self._device_tables[key] = (
                wp.array(self._column_term.astype(np.int32), dtype=wp.int32, device=device),
                wp.array(self._column_element.astype(np.int32), dtype=wp.int32, device=device),
                wp.array(self._column_params.astype(np.float32), dtype=wp.vec4, device=device),
            )
        return self._device_tables[key]


@wp.func
def observation_value(
    world: int,
    column: int,
    base_pose: wp.array[wp.transform],
    base_vel: wp.array[wp.spatial_vector],
    commands: wp.array2d[float],
    joint_pos: wp.array2d[float],
    joint_default_pos: wp.array2d[float],
    joint_vel: wp.array2d[float],
    last_actions: wp.array2d[float],
    height_scan: wp.array2d[float],
    column_term: wp.array[wp.int32],
    column_element: wp.array[wp.int32],
    column_params: wp.array[wp.vec4],
    seed: int,
    obs_dim: int,
) -> float:
    """The value of one column of one world (both thread layouts call this, so they agree bitwise)."""
    kind = column_term[column]
    i = column_element[column]
    # wp.float32(0.0) declares a mutable (dynamic) Warp variable; a bare 0.0 literal (what ruff's
    # UP018 turns float(0.0) into) is a constant that Warp refuses to update inside a loop.
    raw = wp.float32(0.0)
    if kind == 0:
        rotation = wp.transform_get_rotation(base_pose[world])
        raw = wp.quat_rotate_inv(rotation, wp.spatial_top(base_vel[world]))[i]
    elif kind == 1:
        rotation = wp.transform_get_rotation(base_pose[world])
        raw = wp.quat_rotate_inv(rotation, wp.spatial_bottom(base_vel[world]))[i]
    elif kind == 2:
        raw = projected_gravity(wp.transform_get_rotation(base_pose[world]))[i]
    elif kind == 3:
        raw = commands[world, i]
    elif kind == 4:
        raw = joint_pos[world, i] - joint_default_pos[world, i]
    elif kind == 5:
        raw = joint_vel[world, i]
    elif kind == 6:
        raw = last_actions[world, i]
    elif kind == 7:
        raw = height_scan[world, i]
    else:
        raw = commands[world, i]
        if i < 2:
            heading = heading_cos_sin(wp.transform_get_rotation(base_pose[world]))
            cx = commands[world, 0]
            cy = commands[world, 1]
            raw = cx * heading[0] + cy * heading[1]
            if i == 1:
                raw = cy * heading[0] - cx * heading[1]

    params = column_params[column]
    value = raw - params[3]
    if params[1] > 0.0:
        # One stream per (world, column): independent of the thread layout and of the other groups' sizes.
        state = wp.rand_init(seed, world * obs_dim + column)
        value += wp.randf(state, -params[1], params[1])
    value *= params[0]
    if not wp.isfinite(value):
        value = 0.0  # NaN policy: the learner never sees a non-finite observation
    return wp.clamp(value, -params[2], params[2])


@wp.kernel(enable_backward=False)
def compute_observations_kernel(
    base_pose: wp.array[wp.transform],
    base_vel: wp.array[wp.spatial_vector],
    commands: wp.array2d[float],
    joint_pos: wp.array2d[float],
    joint_default_pos: wp.array2d[float],
    joint_vel: wp.array2d[float],
    last_actions: wp.array2d[float],
    height_scan: wp.array2d[float],
    column_term: wp.array[wp.int32],
    column_element: wp.array[wp.int32],
    column_params: wp.array[wp.vec4],
    seed: int,
    mask: wp.array[wp.int32],
    # outputs
    obs: wp.array2d[float],
):
    """One observation column of one world per thread (GPU layout).

    Launch with dim=(world_count, obs_dim).
    base_pose: world frame, (world_count,). base_vel: [m/s, rad/s], world frame, linear first, (world_count,).
    commands (world_count, C); joint_pos, joint_default_pos [rad], joint_vel [rad/s] (world_count, J);
    last_actions (world_count, A); height_scan [m] (world_count, R). Arrays of absent terms may be empty.
    column_term, column_element: (obs_dim,) term kind (index in OBS_TERMS) and element of each column.
    column_params: (obs_dim,) (scale, noise, clip, offset). seed: noise seed of this call.
    obs: (world_count, obs_dim).
    """
    world, column = wp.tid()
    if not world_is_active(mask, world):
        return
    obs[world, column] = observation_value(
        world,
        column,
        base_pose,
        base_vel,
        commands,
        joint_pos,
        joint_default_pos,
        joint_vel,
        last_actions,
        height_scan,
        column_term,
        column_element,
        column_params,
        seed,
        obs.shape[1],
    )


@wp.kernel(enable_backward=False)
def compute_observations_per_world_kernel(
    base_pose: wp.array[wp.transform],
    base_vel: wp.array[wp.spatial_vector],
    commands: wp.array2d[float],
    joint_pos: wp.array2d[float],
    joint_default_pos: wp.array2d[float],
    joint_vel: wp.array2d[float],
    last_actions: wp.array2d[float],
    height_scan: wp.array2d[float],
    column_term: wp.array[wp.int32],
    column_element: wp.array[wp.int32],
    column_params: wp.array[wp.vec4],
    seed: int,
    mask: wp.array[wp.int32],
    # outputs
    obs: wp.array2d[float],
):
    """One world per thread, walking its columns (CPU layout); same values as the kernel above.

    Launch with dim=(world_count,). Arguments as ``compute_observations_kernel``.
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return
    for column in range(obs.shape[1]):
        obs[world, column] = observation_value(
            world,
            column,
            base_pose,
            base_vel,
            commands,
            joint_pos,
            joint_default_pos,
            joint_vel,
            last_actions,
            height_scan,
            column_term,
            column_element,
            column_params,
            seed,
            obs.shape[1],
        )


def compute_observations(
    layout: ObsLayout,
    obs: wp.array2d,
    *,
    base_pose: wp.array | None = None,
    base_vel: wp.array | None = None,
    commands: wp.array2d | None = None,
    joint_pos: wp.array2d | None = None,
    joint_default_pos: wp.array2d | None = None,
    joint_vel: wp.array2d | None = None,
    last_actions: wp.array2d | None = None,
    height_scan: wp.array2d | None = None,
    seed: int = 0,
    mask: wp.array | None = None,
    per_column: bool | None = None,
) -> None:
    """Fill one group's ``obs`` (world_count, layout.obs_dim) float32 buffer from the layout's terms.

    Only the inputs of the layout's terms are required (others may be None); each must have exactly the
    term's size in columns. base_pose ``wp.array[wp.transform]`` and base_vel ``wp.array[wp.spatial_vector]``
    (world_count,), world frame; the 2D inputs ``wp.array2d[float]`` (world_count, size), views allowed.
    seed: int32 noise seed of this call. mask: optional int32 (world_count,); 0 = row not written.
    per_column: thread layout; ``None`` picks one thread per (world, column) on CUDA and one per world on
    CPU (Warp's CPU backend runs threads in one loop, where per-thread overhead dominates short threads).
    Both give bitwise identical buffers, noise included.
    """
    if not isinstance(layout, ObsLayout):
        raise ValueError(f"layout: expected an ObsLayout, got {type(layout).__name__}")
    world_count, _ = check_array("obs", obs, wp.float32, (None, layout.obs_dim))
    device = obs.device
    check_mask(mask, world_count, device)
    if not -(2**31) <= int(seed) < 2**31:
        raise ValueError(f"seed: must fit in int32, got {seed}")

    def needed(name, array, dtype, columns, terms):
        """The input array when one of ``terms`` has columns in the layout, else None (not launched)."""
        used = [term for term in terms if layout.size(term) > 0]
        if not used:
            return None
        if array is None:
            raise ValueError(f"{name}: required by the layout's {used[0]!r} term")
        shape = (world_count,) if columns is None else (world_count, columns)
        check_array(name, array, dtype, shape, device)
        return array

    command_columns = layout.size("commands") or layout.size("commands_b")
    if layout.size("commands") and layout.size("commands_b") and layout.size("commands") != 3:
        raise ValueError(f"commands: commands_b reads 3 columns, the commands term has {layout.size('commands')}")
    inputs = [
        needed("base_pose", base_pose, wp.transform, None, _VECTOR_TERMS),
        needed("base_vel", base_vel, wp.spatial_vector, None, _VECTOR_TERMS[:2]),
        needed("commands", commands, wp.float32, command_columns, ("commands", "commands_b")),
        needed("joint_pos", joint_pos, wp.float32, layout.size("joint_pos_rel"), ("joint_pos_rel",)),
        needed(
            "joint_default_pos",
            joint_default_pos,
            wp.float32,
            layout.size("joint_pos_rel"),
            ("joint_pos_rel",),
        ),
        needed("joint_vel", joint_vel, wp.float32, layout.size("joint_vel"), ("joint_vel",)),
        needed("last_actions", last_actions, wp.float32, layout.size("last_actions"), ("last_actions",)),
        needed("height_scan", height_scan, wp.float32, layout.size("height_scan"), ("height_scan",)),
    ]
    if world_count == 0 or layout.obs_dim == 0:
        return
    if per_column is None:
        per_column = device.is_cuda
    column_term, column_element, column_params = layout.device_tables(device)
    wp.launch(
        compute_observations_kernel if per_column else compute_observations_per_world_kernel,
        dim=(world_count, layout.obs_dim) if per_column else world_count,
        inputs=[*inputs, column_term, column_element, column_params, int(seed), mask],
        outputs=[obs],
        device=device,
    )
