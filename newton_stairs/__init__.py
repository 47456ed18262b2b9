"""newton-stairs: reinforcement-learning stair climbing for bipedal robots on NVIDIA Warp/Newton.

Importing the package is cheap: no Warp initialisation, no USD loading. The Warp kernels live in the
repository's top-level ``kernels/`` folder and install as :mod:`newton_stairs.kernels`.
"""

from pathlib import Path as _Path

__version__ = "0.1.0"

# Run from a source tree without installation (PYTHONPATH=<repo>, as on the GPU machine), the top-level
# kernels/ folder is not yet mapped to newton_stairs.kernels: make it findable as that subpackage.
_source_kernels = _Path(__file__).resolve().parent.parent / "kernels"
if (_source_kernels / "__init__.py").is_file() and str(_source_kernels.parent) not in __path__:
    __path__.append(str(_source_kernels.parent))
