"""Frozen configuration dataclasses. Importing this module loads no Warp, Newton or USD.

Presets are instances built by functions and varied with :func:`dataclasses.replace`; ``__post_init__``
validates and raises ``ValueError`` naming the field, never rewrites a value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

REPO_ROOT = Path(__file__).resolve().parent.parent
USD_ASSETS = REPO_ROOT / "usd_assets"

RobotKind = Literal["wheeled_biped", "biped"]


class ConfigError(Exception):
    """An invalid configuration value; ``field`` is its dotted path (``sim.physics_dt``).

    Not a ValueError on purpose: tyro turns a ValueError raised while it builds a dataclass into a
    multi-line box, while a ConfigError reaches the CLI, which prints the one-line
    ``error: --sim.physics-dt must be > 0, got 0`` and exits 2.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field} {message}")


def check(condition: bool, field: str, message: str) -> None:
    """Raises :class:`ConfigError` for ``field`` unless ``condition`` holds."""
    if not condition:
        raise ConfigError(field, message)


@dataclass(frozen=True)
class RobotCfg:
    """Which robot, from which USD file, and what the loader expects to find in it."""

    kind: RobotKind = "wheeled_biped"
    usd_path: Path | None = None
    """Robot USD; None takes the committed asset of ``kind`` under usd_assets/."""
    spawn_height_margin: float = 0.02
    """Extra height over the standing base height at reset [m], so the robot drops onto the ground."""
    fixed_base: bool = False
    """Weld the base to the world at its authored height (legs in the air), for leg PD checks."""

    @property
    def resolved_usd_path(self) -> Path:
        return self.usd_path if self.usd_path is not None else USD_ASSETS / self.kind / f"{self.kind}.usda"


@dataclass(frozen=True)
class SimCfg:
    """Physics stepping: SolverMuJoCo (mujoco_warp) with MuJoCo's own contacts, see NEWTON_NOTES.md."""

    physics_dt: float = 0.005
    """Physics substep [s] (200 Hz)."""
    control_dt: float = 0.02
    """Policy step [s] (50 Hz); must be a whole multiple of physics_dt."""
    iterations: int = 10
    """MuJoCo constraint solver iterations per substep."""
    ls_iterations: int = 10
    """MuJoCo line-search iterations per solver iteration."""
    enable_multiccd: bool = True
    """Two contact points for a cylinder wheel on a box (steady force); one point rocks the wheel."""
    nconmax: int | None = None
    """MuJoCo contact capacity per world; None lets Newton size it from the model."""
    njmax: int | None = None
    """MuJoCo constraint-row capacity per world; None lets Newton size it."""
    use_graph: bool = True
    """Capture the substep loop as a graph (CUDA graph on GPU, Warp CPU graph on CPU)."""

    def __post_init__(self):
        check(self.physics_dt > 0, "sim.physics_dt", f"must be > 0, got {self.physics_dt}")
        check(self.control_dt > 0, "sim.control_dt", f"must be > 0, got {self.control_dt}")
        ratio = self.control_dt / self.physics_dt if self.physics_dt > 0 else 0.0
        check(
            ratio >= 1 and math.isclose(ratio, round(ratio), rel_tol=0, abs_tol=1e-9),
            "sim.control_dt",
            f"must be a whole multiple of sim.physics_dt ({self.physics_dt}), got {self.control_dt}",
        )
        check(self.iterations > 0, "sim.iterations", f"must be > 0, got {self.iterations}")
        check(self.ls_iterations > 0, "sim.ls_iterations", f"must be > 0, got {self.ls_iterations}")

    @property
    def decimation(self) -> int:
        """Physics substeps per control step."""
        return round(self.control_dt / self.physics_dt)
