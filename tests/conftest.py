"""Fixtures shared by every test folder."""

import importlib.util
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
