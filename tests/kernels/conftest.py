"""Fixtures for the kernel tests: devices, Warp debug mode, world masks (``npref``: tests/conftest.py).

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


@pytest.fixture
def world_mask():
    """Factory: an int32 mask for n worlds with every third world (1, 4, 7, ...) masked out."""

    def make(n: int, device: str):
        mask = np.ones(n, dtype=np.int32)
        mask[1::3] = 0
        return mask, wp.array(mask, dtype=wp.int32, device=device)

    return make
