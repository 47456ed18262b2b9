"""Fixtures for the kernel tests: devices, Warp debug mode, and small NumPy helpers.

Debug mode: the ``warp_mode`` fixture (module scope, used by every kernel test module through
``pytestmark``) runs each test module twice, once with the kernel modules compiled in release mode and
once in Warp's debug mode, where every array access is bounds-checked (an out-of-bounds index aborts the
process; ``test_debug_mode.py`` shows that in a subprocess). It uses ``wp.set_module_options({"mode": ...},
module=...)`` because that marks the module modified, so its hash (which includes the mode) is recomputed
and the debug binary is built or loaded; assigning ``wp.config.mode`` would not rebuild a module whose
hash Warp has already cached (``Module.hashers``) and the test would silently run release code.
"""

from __future__ import annotations

import importlib
import pkgutil
import types

import numpy as np
import pytest
import warp as wp

import newton_stairs.kernels

# Every public kernel module, so a new module is debug-checked without editing this list.
KERNEL_MODULES = tuple(
    importlib.import_module(f"newton_stairs.kernels.{info.name}")
    for info in pkgutil.iter_modules(newton_stairs.kernels.__path__)
    if not info.name.startswith("_")
)

wp.config.quiet = True


def _devices() -> list[str]:
    devices = ["cpu"]
    if wp.is_cuda_available():
        devices.append("cuda:0")
    return devices


@pytest.fixture(params=_devices())
def device(request) -> str:
    """Every kernel test runs on CPU Warp, and on the first GPU where there is one."""
    return request.param


@pytest.fixture(scope="module", params=["release", "debug"])
def warp_mode(request):
    """Compile the kernel modules in ``request.param`` mode for one test module, then restore."""
    for module in KERNEL_MODULES:
        wp.set_module_options({"mode": request.param}, module=module)
        assert wp.get_module_options(module)["mode"] == request.param
    yield request.param
    for module in KERNEL_MODULES:
        wp.set_module_options({"mode": None}, module=module)  # None = inherit wp.config.mode again


def _random_quats(rng: np.random.Generator, n: int, max_tilt: float = np.pi) -> np.ndarray:
    """(n, 4) unit quaternions (x, y, z, w): uniform yaw, roll and pitch up to ``max_tilt`` each."""
    yaw = rng.uniform(-np.pi, np.pi, n)
    pitch = rng.uniform(-max_tilt, max_tilt, n)
    roll = rng.uniform(-max_tilt, max_tilt, n)
    return quat_from_rpy(roll, pitch, yaw)


def quat_from_rpy(roll, pitch, yaw) -> np.ndarray:
    """(n, 4) quaternions (x, y, z, w) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = (np.atleast_1d(np.asarray(a, dtype=np.float64)) for a in (roll, pitch, yaw))
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.stack(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ],
        axis=-1,
    )


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of unit quaternions (n, 4) (x, y, z, w), float64."""
    q = np.asarray(q, dtype=np.float64)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )


def rotate_inv(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """R(q)^T v per row: world-frame vectors (n, 3) into the body frame."""
    return np.einsum("nji,nj->ni", quat_to_matrix(q), np.asarray(v, dtype=np.float64))


def random_poses(rng: np.random.Generator, n: int, low=(-1.0, -1.0, 0.2), high=(1.0, 1.0, 1.0), max_tilt=np.pi):
    """(n, 7) float32 transforms (p, q) with positions uniform in [low, high]."""
    pos = rng.uniform(low, high, (n, 3))
    return np.concatenate([pos, _random_quats(rng, n, max_tilt)], axis=1).astype(np.float32)


@pytest.fixture
def npref():
    """NumPy helpers shared by the reference implementations (float64 math on float32 inputs)."""
    return types.SimpleNamespace(
        quat_from_rpy=quat_from_rpy,
        quat_to_matrix=quat_to_matrix,
        rotate_inv=rotate_inv,
        random_poses=random_poses,
    )


@pytest.fixture
def world_mask():
    """Factory: an int32 mask for n worlds with every third world (1, 4, 7, ...) masked out."""

    def make(n: int, device: str):
        mask = np.ones(n, dtype=np.int32)
        mask[1::3] = 0
        return mask, wp.array(mask, dtype=wp.int32, device=device)

    return make
