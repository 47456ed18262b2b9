"""Fixtures shared by every test folder."""

import importlib.util
import subprocess
import sys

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
