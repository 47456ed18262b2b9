"""Warp debug mode really bounds-checks our kernels, so the debug pass of the other test modules means
something.

In Warp 1.19 debug mode compiles array indexing with ``assert``; on CPU a failed assert prints
"Assertion failed" and traps (``__builtin_trap``), which kills the process. So the out-of-bounds launch
runs in a subprocess, with the same mechanism as conftest's ``warp_mode`` fixture
(``wp.set_module_options({"mode": "debug"}, module=...)``), against a real kernel of ours launched with
one thread more than its arrays have rows (the launchers would refuse that; the bare kernel does not).
A control run with the right launch dim must pass, so the failure is the bounds check and nothing else.
"""

import os
import subprocess
import sys

import pytest

SCRIPT = """
import sys
import warp as wp
wp.config.quiet = True
from newton_stairs.kernels import contact_gate

wp.set_module_options({"mode": sys.argv[1]}, module=contact_gate)
rows, dim = 4, int(sys.argv[2])
forces = wp.zeros((rows, 2), dtype=wp.vec3, device="cpu")
outs = [wp.zeros(rows, dtype=float, device="cpu") for _ in range(3)]
wp.launch(
    contact_gate.compute_contact_gates_kernel,
    dim=dim,
    inputs=[forces, 0, 0.0, 1.0, 0.0, 1.0, None],
    outputs=outs,
    device="cpu",
)
wp.synchronize_device("cpu")
print("launch finished")
"""


def run_script(mode: str, dim: int) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    return subprocess.run(
        [sys.executable, "-c", SCRIPT, mode, str(dim)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )


@pytest.mark.parametrize(("dim", "aborts"), [(4, False), (5, True)])
def test_debug_mode_aborts_on_out_of_bounds(dim, aborts):
    result = run_script("debug", dim)
    if aborts:
        assert result.returncode != 0, result.stdout + result.stderr
        assert "Assertion failed" in result.stderr and "arr.shape[0]" in result.stderr, result.stderr
        assert "launch finished" not in result.stdout
    else:
        assert result.returncode == 0, result.stdout + result.stderr
        assert "launch finished" in result.stdout


def test_mode_change_needs_set_module_options():
    """Why conftest's ``warp_mode`` uses ``set_module_options``: Warp caches a module's hash (which includes
    the mode), so assigning ``wp.config.mode`` after the module was hashed keeps the release binary, while
    ``set_module_options`` marks the module modified and the hash (hence the binary) follows the mode."""
    import warp as wp

    from newton_stairs.kernels import contact_gate

    module = wp.get_module(contact_gate.__name__)
    release = module.get_module_hash()
    previous = wp.config.mode
    try:
        wp.config.mode = "debug"
        assert module.get_module_hash() == release
    finally:
        wp.config.mode = previous
    try:
        wp.set_module_options({"mode": "debug"}, module=contact_gate)
        assert module.get_module_hash() != release
    finally:
        wp.set_module_options({"mode": None}, module=contact_gate)
    assert module.get_module_hash() == release
