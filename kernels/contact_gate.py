"""Soft contact gates and the behaviour-cloning weight (contact-guided PPO-BC seed, eqs. 4-6).

Per world, from the wheels' contact force vectors (world frame, N):

- per wheel: ``f_xy = sqrt(fx^2 + fy^2)`` (horizontal response: a riser pushing back on the wheel) and
  ``f_z = |fz|`` (vertical response: tread support). ``|fz|`` rather than ``fz`` makes the gate independent
  of whether the sensor reports the force on the wheel or on the stairs.
- reduce over the wheels, each of ``f_xy`` and ``f_z`` on its own (so with ``"max"`` they may come from
  different wheels):

  * ``"max"`` (default): the thresholds then mean "one wheel's force", which is the physical scale they
    are chosen on (a riser impact of one wheel, about half the robot's weight on one tread, see
    NEWTON_NOTES), and an event at one wheel is neither diluted nor doubled by the other wheel.
  * ``"sum"``: total force over the wheels; ``f_z`` is then about the robot's weight whenever both wheels
    support it, whatever the load split.

- ``gate_up = clamp((f_xy - tau_low_up) / (tau_high_up - tau_low_up), 0, 1)`` (eq. 4),
  ``gate_down = clamp((f_z - tau_low_down) / (tau_high_down - tau_low_down), 0, 1)`` (eq. 5),
  ``w = (1 + gate_up) * clamp(1 - gate_down, 0.2, 1)`` (eq. 6), so ``w`` lies in [0.2, 2].

NaN policy: a wheel whose force vector has any non-finite component counts as zero contact (it adds
nothing to either reduction), so gate_up, gate_down and w are always finite; w multiplies the BC loss of
the whole batch (eq. 7), where one NaN would poison every gradient. The env's ``detect_nonfinite``
(metrics) still sees the non-finite state and resets that world.
"""

from __future__ import annotations

from typing import Literal

import warp as wp

from ._checks import check_array, check_choice, check_interval, check_mask
from ._math import world_is_active

REDUCTIONS = ("max", "sum")
"""Accepted values of ``reduction`` (index = the kernel's ``reduction`` code)."""

BC_WEIGHT_MIN = wp.constant(0.2)
"""Lower clamp of ``1 - gate_down`` in eq. 6."""


@wp.func
def gate_ramp(force: float, tau_low: float, tau_high: float) -> float:
    """clamp((f - tau_low) / (tau_high - tau_low), 0, 1): eqs. 4 and 5 share this ramp."""
    return wp.clamp((force - tau_low) / (tau_high - tau_low), 0.0, 1.0)


@wp.kernel(enable_backward=False)
def compute_contact_gates_kernel(
    wheel_forces: wp.array2d[wp.vec3],
    reduction: int,
    tau_low_up: float,
    tau_high_up: float,
    tau_low_down: float,
    tau_high_down: float,
    mask: wp.array[wp.int32],
    # outputs
    gate_up: wp.array[float],
    gate_down: wp.array[float],
    bc_weight: wp.array[float],
):
    """Gates and BC weight per world.

    Launch with dim=(world_count,).
    wheel_forces: [N], world frame, shape (world_count, wheel_count).
    reduction: 0 = max over wheels, 1 = sum over wheels.
    tau_*: [N], ramp thresholds, tau_high > tau_low (checked by the launcher).
    mask: shape (world_count,) or empty (all worlds); zero leaves the world's outputs untouched.
    gate_up, gate_down: [-], shape (world_count,), in [0, 1]. bc_weight: w of eq. 6 [-], in [0.2, 2].
    """
    world = wp.tid()
    if not world_is_active(mask, world):
        return

    # wp.float32(0.0) declares a mutable (dynamic) Warp variable; a bare 0.0 literal (what ruff's
    # UP018 turns float(0.0) into) is a constant that Warp refuses to update inside a loop.
    f_xy = wp.float32(0.0)
    f_z = wp.float32(0.0)
    for wheel in range(wheel_forces.shape[1]):
        force = wheel_forces[world, wheel]
        if not wp.isfinite(force):
            continue  # NaN policy: a non-finite wheel force is zero contact
        wheel_xy = wp.sqrt(force[0] * force[0] + force[1] * force[1])
        wheel_z = wp.abs(force[2])
        if reduction == 0:
            f_xy = wp.max(f_xy, wheel_xy)
            f_z = wp.max(f_z, wheel_z)
        else:
            f_xy += wheel_xy
            f_z += wheel_z

    up = gate_ramp(f_xy, tau_low_up, tau_high_up)  # gate_up, eq. 4
    down = gate_ramp(f_z, tau_low_down, tau_high_down)  # gate_down, eq. 5
    gate_up[world] = up
    gate_down[world] = down
    bc_weight[world] = (1.0 + up) * wp.clamp(1.0 - down, BC_WEIGHT_MIN, 1.0)  # w, eq. 6


def compute_contact_gates(
    wheel_forces: wp.array2d,
    gate_up: wp.array,
    gate_down: wp.array,
    bc_weight: wp.array,
    *,
    tau_low_up: float,
    tau_high_up: float,
    tau_low_down: float,
    tau_high_down: float,
    reduction: Literal["max", "sum"] = "max",
    mask: wp.array | None = None,
) -> None:
    """Fill ``gate_up``, ``gate_down`` and ``bc_weight`` (w, eq. 6) per world from wheel contact forces.

    wheel_forces: ``wp.array2d[wp.vec3]`` (world_count, wheel_count) [N], world frame (Newton's
    ``SensorContact.total_force`` reshaped per world). Outputs: ``wp.array[float]`` (world_count,).
    tau_*: ramp thresholds [N]; ``tau_high_* <= tau_low_*`` raises ``ValueError``.
    reduction: ``"max"`` (default) or ``"sum"`` over the wheels (see the module docstring for why).
    mask: optional int32 (world_count,); worlds with 0 are not written.
    """
    world_count, wheel_count = check_array("wheel_forces", wheel_forces, wp.vec3, (None, None))
    if wheel_count == 0:
        raise ValueError("wheel_forces: expected at least one wheel, got shape (world_count, 0)")
    device = wheel_forces.device
    for name, array in (("gate_up", gate_up), ("gate_down", gate_down), ("bc_weight", bc_weight)):
        check_array(name, array, wp.float32, (world_count,), device)
    check_mask(mask, world_count, device)
    tau_low_up, tau_high_up = check_interval("tau_low_up", tau_low_up, "tau_high_up", tau_high_up)
    tau_low_down, tau_high_down = check_interval("tau_low_down", tau_low_down, "tau_high_down", tau_high_down)
    check_choice("reduction", reduction, REDUCTIONS)
    if world_count == 0:
        return
    wp.launch(
        compute_contact_gates_kernel,
        dim=world_count,
        inputs=[
            wheel_forces,
            REDUCTIONS.index(reduction),
            tau_low_up,
            tau_high_up,
            tau_low_down,
            tau_high_down,
            mask,
        ],
        outputs=[gate_up, gate_down, bc_weight],
        device=device,
    )
