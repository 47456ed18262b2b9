"""contact_gate: gates and BC weight (contact-guided seed, eqs. 4-6) against a NumPy reference."""

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.contact_gate import compute_contact_gates

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)

TAUS = {"tau_low_up": 20.0, "tau_high_up": 120.0, "tau_low_down": 40.0, "tau_high_down": 200.0}


def reference(forces: np.ndarray, reduction: str, taus=TAUS):
    """Eqs. 4-6 in float64; forces (W, K, 3), non-finite wheels dropped (the module's NaN policy)."""
    forces = np.asarray(forces, dtype=np.float64)
    finite = np.isfinite(forces).all(axis=-1, keepdims=True)
    forces = np.where(finite, forces, 0.0)
    f_xy = np.hypot(forces[..., 0], forces[..., 1])
    f_z = np.abs(forces[..., 2])
    reduce = np.max if reduction == "max" else np.sum
    f_xy, f_z = reduce(f_xy, axis=1), reduce(f_z, axis=1)
    up = np.clip((f_xy - taus["tau_low_up"]) / (taus["tau_high_up"] - taus["tau_low_up"]), 0, 1)
    down = np.clip((f_z - taus["tau_low_down"]) / (taus["tau_high_down"] - taus["tau_low_down"]), 0, 1)
    return up, down, (1 + up) * np.clip(1 - down, 0.2, 1)


def run(forces: np.ndarray, device, reduction="max", mask=None, taus=TAUS, fill=-7.0):
    world_count = forces.shape[0]
    outs = [wp.array(np.full(world_count, fill, np.float32), device=device) for _ in range(3)]
    compute_contact_gates(
        wp.array(forces.astype(np.float32), dtype=wp.vec3, device=device),
        *outs,
        reduction=reduction,
        mask=mask,
        **taus,
    )
    return [o.numpy() for o in outs]


def random_forces(rng, world_count, wheel_count=2):
    """Riser-like horizontal and tread-like vertical forces; about a third of the wheels off the ground."""
    forces = rng.normal(0.0, 1.0, (world_count, wheel_count, 3)) * [80.0, 30.0, 120.0]
    forces[rng.random((world_count, wheel_count)) < 0.3] = 0.0
    return forces.astype(np.float32)


@pytest.mark.parametrize("reduction", ["max", "sum"])
@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_matches_reference(device, world_count, reduction):
    forces = random_forces(np.random.default_rng(world_count), world_count)
    for got, want in zip(run(forces, device, reduction), reference(forces, reduction), strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6)


def test_clamp_boundaries(device):
    """f exactly at tau_low gives gate 0, at tau_high gives 1, halfway gives 0.5 (float32-exact values).

    Worlds: f_xy = 20 (tau_low_up), 120 (tau_high_up), 70 (half); f_z = 40, 200, 120 likewise.
    w = (1 + up) * clamp(1 - down, 0.2, 1): 1 * 1, 2 * 0.2, 1.5 * 0.5.
    """
    forces = np.zeros((3, 2, 3), np.float32)
    forces[:, 0, 0] = [20.0, 120.0, 70.0]
    forces[:, 1, 2] = [40.0, 200.0, 120.0]
    up, down, w = run(forces, device)
    np.testing.assert_array_equal(up, [0.0, 1.0, 0.5])
    np.testing.assert_array_equal(down, [0.0, 1.0, 0.5])
    np.testing.assert_array_equal(w, np.float32([1.0, 0.4, 0.75]))


def test_zero_contact(device):
    """No contact: both gates 0 and w = 1 (eq. 6 with gate_up = gate_down = 0)."""
    up, down, w = run(np.zeros((4, 2, 3), np.float32), device)
    np.testing.assert_array_equal(up, 0.0)
    np.testing.assert_array_equal(down, 0.0)
    np.testing.assert_array_equal(w, 1.0)


@pytest.mark.parametrize(("reduction", "f_xy", "f_z"), [("max", 50.0, 80.0), ("sum", 100.0, 160.0)])
def test_both_wheels_in_contact(device, reduction, f_xy, f_z):
    """Both wheels at (30, 40, 80) N (f_xy = 50 each): max keeps one wheel's force, sum doubles it."""
    forces = np.tile(np.array([30.0, 40.0, 80.0], np.float32), (1, 2, 1))
    up, down, w = run(forces, device, reduction)
    want_up = (f_xy - 20.0) / 100.0
    want_down = (f_z - 40.0) / 160.0
    np.testing.assert_allclose(up, [want_up], rtol=1e-6)
    np.testing.assert_allclose(down, [want_down], rtol=1e-6)
    np.testing.assert_allclose(w, [(1 + want_up) * max(1 - want_down, 0.2)], rtol=1e-6)


def test_max_reduces_components_independently(device):
    """A riser hit on one wheel and the load on the other: max takes f_xy and f_z from different wheels."""
    forces = np.array([[[-110.0, 0.0, 0.0], [0.0, 0.0, 200.0]]], np.float32)
    up, down, _ = run(forces, device, "max")
    np.testing.assert_allclose(up, [0.9], rtol=1e-6)
    np.testing.assert_array_equal(down, [1.0])


def test_vertical_sign_ignored(device):
    """|fz|: force on the wheel (+z) and force on the stairs (-z) give the same gate."""
    down_pos = run(np.array([[[0.0, 0.0, 120.0]]], np.float32), device)[1]
    down_neg = run(np.array([[[0.0, 0.0, -120.0]]], np.float32), device)[1]
    np.testing.assert_array_equal(down_pos, down_neg)


def test_nonfinite_force_is_zero_contact(device):
    """NaN/inf wheel forces count as zero contact; the other wheel still counts; outputs stay finite.

    World 0: NaN on wheel 0, wheel 1 = (70, 0, 120) -> up 0.5, down 0.5, w 0.75.
    World 1: every wheel NaN or inf -> the zero-contact result (0, 0, 1).
    """
    forces = np.array(
        [
            [[np.nan, 0.0, 0.0], [70.0, 0.0, 120.0]],
            [[0.0, 0.0, np.inf], [np.nan, np.nan, np.nan]],
        ],
        np.float32,
    )
    for reduction in ("max", "sum"):
        up, down, w = run(forces, device, reduction)
        np.testing.assert_array_equal(up, [0.5, 0.0])
        np.testing.assert_array_equal(down, [0.5, 0.0])
        np.testing.assert_array_equal(w, [0.75, 1.0])


def test_masked_world_not_written(device, world_mask):
    world_count = 7
    forces = random_forces(np.random.default_rng(3), world_count)
    mask_np, mask = world_mask(world_count, device)
    got = run(forces, device, mask=mask)
    want = reference(forces, "max")
    for g, r in zip(got, want, strict=True):
        np.testing.assert_array_equal(g[mask_np == 0], -7.0)
        np.testing.assert_allclose(g[mask_np != 0], r[mask_np != 0], rtol=1e-5, atol=1e-6)


def test_strided_wheel_force_view(device):
    """A column view (every other wheel column of a wider sensor array) is read through its strides."""
    rng = np.random.default_rng(5)
    wide = random_forces(rng, 9, wheel_count=4)
    view = wp.array(wide, dtype=wp.vec3, device=device)[:, 1:3]
    outs = [wp.zeros(9, dtype=float, device=device) for _ in range(3)]
    compute_contact_gates(view, *outs, **TAUS)
    for got, want in zip(outs, reference(wide[:, 1:3], "max"), strict=True):
        np.testing.assert_allclose(got.numpy(), want, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize(
    ("override", "name"),
    [
        ({"tau_high_up": 20.0}, "tau_high_up"),
        ({"tau_high_up": 10.0}, "tau_high_up"),
        ({"tau_high_down": 40.0}, "tau_high_down"),
        ({"tau_high_down": float("nan")}, "tau_high_down"),
        ({"tau_low_up": float("inf")}, "tau_low_up"),
    ],
)
def test_rejects_degenerate_thresholds(device, override, name):
    """tau_high <= tau_low (or a non-finite threshold) has no ramp: the launcher refuses it by name."""
    with pytest.raises(ValueError, match=f"^{name}:"):
        run(np.zeros((2, 2, 3), np.float32), device, taus={**TAUS, **override})


def test_launcher_validation(device):
    forces = wp.zeros((7, 2), dtype=wp.vec3, device=device)
    good = [wp.zeros(7, dtype=float, device=device) for _ in range(3)]
    with pytest.raises(ValueError, match=r"^gate_up: expected shape \(7,\), got \(6,\)"):
        compute_contact_gates(forces, wp.zeros(6, dtype=float, device=device), *good[1:], **TAUS)
    with pytest.raises(ValueError, match="^bc_weight: expected dtype float32, got int32"):
        compute_contact_gates(forces, *good[:2], wp.zeros(7, dtype=wp.int32, device=device), **TAUS)
    with pytest.raises(ValueError, match="^wheel_forces: expected dtype vec3f"):
        compute_contact_gates(wp.zeros((7, 2), dtype=float, device=device), *good, **TAUS)
    with pytest.raises(ValueError, match="^wheel_forces: expected a wp.array"):
        compute_contact_gates(np.zeros((7, 2, 3)), *good, **TAUS)
    with pytest.raises(ValueError, match="^wheel_forces: expected at least one wheel"):
        compute_contact_gates(wp.zeros((7, 0), dtype=wp.vec3, device=device), *good, **TAUS)
    with pytest.raises(ValueError, match="^reduction: expected one of 'max', 'sum', got 'mean'"):
        compute_contact_gates(forces, *good, reduction="mean", **TAUS)
    with pytest.raises(ValueError, match=r"^mask: expected shape \(7,\)"):
        compute_contact_gates(forces, *good, mask=wp.zeros(8, dtype=wp.int32, device=device), **TAUS)


@pytest.mark.skipif(not wp.is_cuda_available(), reason="needs a second device")
def test_launcher_rejects_mixed_devices():
    forces = wp.zeros((3, 2), dtype=wp.vec3, device="cpu")
    outs = [wp.zeros(3, dtype=float, device="cpu") for _ in range(2)]
    with pytest.raises(ValueError, match="^bc_weight: expected device cpu, got cuda:0"):
        compute_contact_gates(forces, *outs, wp.zeros(3, dtype=float, device="cuda:0"), **TAUS)
