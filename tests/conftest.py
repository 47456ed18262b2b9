"""Fixtures shared by every test folder: tools as modules or processes, NumPy geometry helpers (``npref``)."""

import importlib.util
import subprocess
import sys
import types

import numpy as np
import pytest

from newton_stairs.config import REPO_ROOT


@pytest.fixture(scope="session")
def load_tool():
    """``load_tool("bench")``: the script ``tools/bench.py`` imported as module ``bench`` (the tools are
    scripts, not a package); registered in ``sys.modules``, through which dataclasses resolve its
    annotations, and loaded once per session."""

    def load(name: str):
        if name not in sys.modules:
            spec = importlib.util.spec_from_file_location(name, REPO_ROOT / "tools" / f"{name}.py")
            module = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            spec.loader.exec_module(module)
        return sys.modules[name]

    return load


@pytest.fixture(scope="session")
def run_tool():
    """``run_tool("merge_eval", [flags], cwd)``: the script run as a process (its exit code and one-line
    errors are what a user sees); returns the ``subprocess.CompletedProcess`` with text output."""

    def run(name: str, flags: list[str], cwd) -> subprocess.CompletedProcess:
        script = REPO_ROOT / "tools" / f"{name}.py"
        return subprocess.run([sys.executable, str(script), *flags], cwd=cwd, capture_output=True, text=True)

    return run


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
