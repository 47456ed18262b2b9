"""Authoring of staircases as static UsdPhysics box colliders, from a parameter dataclass.

Layout along +X (the robot starts at x = 0 facing +X): a flat approach, ``num_steps`` risers up, a top
landing, optionally the same steps down and a flat exit. Each step is one solid box from the ground to
its tread, spanning exactly its tread in x, so risers are exact vertical faces (no ramps) and no two
boxes overlap. Optionally (``wall_height`` > 0) two walls flank the stairs along the whole ground, so a
robot cannot walk around them. :meth:`StairsParams.boxes` (steps from :meth:`StairsParams.segments`, then
walls) is the single description both the USD boxes and the terrain height grid are made from.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pxr import Usd

from newton_stairs.authoring import usd_build as ub
from newton_stairs.config import RISER_HEIGHT_RANGE, TREAD_DEPTH_RANGE, check, check_length

ROOT = "Stairs"
"""Default prim of every stairs file; contact sensors match counterpart shapes with ``/Stairs/*``."""


@dataclass(frozen=True)
class StairsParams:
    """A straight staircase. Lengths [m], within RISER_HEIGHT_RANGE and TREAD_DEPTH_RANGE (seeds: risers 5-30 cm)."""

    riser_height: float = 0.10
    tread_depth: float = 0.35
    num_steps: int = 5
    """Risers going up; 1 gives the single-step terrain used for max-step-height tests."""
    approach_length: float = 2.0
    """Flat ground from the robot's start (x = 0) to the first riser."""
    top_length: float = 2.0
    """Depth of the top landing (it is the last step's tread)."""
    width: float = 1.5
    """Stair width across the robot's path (y)."""
    descent: bool = False
    """Mirror the steps down after the landing."""
    exit_length: float = 2.0
    """Flat ground after the descent (used only with ``descent``)."""
    ground_margin: float = 2.0
    """Ground extends this far behind the start, past the end, and beyond each stair side."""
    ground_thickness: float = 0.2
    friction: float = 1.0
    wall_height: float = 0.0
    """Side walls along the whole ground (both stair sides, from behind the start to past the end), this
    much higher than the top landing [m]; 0: no walls, flat ground beside the stairs."""
    wall_thickness: float = 0.1

    def __post_init__(self):
        check_length(self.riser_height, RISER_HEIGHT_RANGE, "riser_height")
        check_length(self.tread_depth, TREAD_DEPTH_RANGE, "tread_depth")
        check(self.num_steps >= 1, "num_steps", f"must be >= 1, got {self.num_steps}")
        for name in ("approach_length", "top_length", "width", "exit_length", "ground_thickness", "wall_thickness"):
            check(getattr(self, name) > 0, name, f"must be > 0, got {getattr(self, name)}")
        check(self.wall_height >= 0, "wall_height", f"must be >= 0 (0: no walls), got {self.wall_height}")

    @property
    def first_riser_x(self) -> float:
        return self.approach_length

    @property
    def last_riser_x(self) -> float:
        """x of the top riser: a robot past it (and on the landing) has climbed the stairs."""
        return self.approach_length + (self.num_steps - 1) * self.tread_depth

    @property
    def top_height(self) -> float:
        return self.num_steps * self.riser_height

    @property
    def length(self) -> float:
        """x where the authored stair geometry ends (ground continues for ``ground_margin``)."""
        end = self.last_riser_x + self.top_length
        if self.descent:
            end += (self.num_steps - 1) * self.tread_depth + self.exit_length
        return end

    def segments(self) -> list[tuple[float, float, float]]:
        """Raised blocks as (x_start, x_end, top height) [m], in x order; ground (height 0) elsewhere."""
        h, t, n = self.riser_height, self.tread_depth, self.num_steps
        blocks = [(self.first_riser_x + i * t, self.first_riser_x + (i + 1) * t, (i + 1) * h) for i in range(n - 1)]
        top_start = self.last_riser_x
        blocks.append((top_start, top_start + self.top_length, n * h))
        if self.descent:
            x = top_start + self.top_length
            for i in range(n - 1, 0, -1):
                blocks.append((x, x + t, i * h))
                x += t
        return blocks

    def boxes(self) -> list[tuple[str, tuple[float, float, float], tuple[float, float, float]]]:
        """Every stair box as (prim name, centre, half extents) [m]: ``step_NN`` in segment order, then with
        ``wall_height`` the walls ``wall_0`` (-y side) and ``wall_1`` (+y side), each on the ground."""
        out = [
            (f"step_{i:02d}", ((x0 + x1) / 2, 0.0, top / 2), ((x1 - x0) / 2, self.width / 2, top / 2))
            for i, (x0, x1, top) in enumerate(self.segments())
        ]
        if self.wall_height > 0:
            x0, x1 = -self.ground_margin, self.length + self.ground_margin
            half_z = (self.top_height + self.wall_height) / 2
            y = (self.width + self.wall_thickness) / 2
            half = ((x1 - x0) / 2, self.wall_thickness / 2, half_z)
            out += [(f"wall_{k}", ((x0 + x1) / 2, side * y, half_z), half) for k, side in enumerate((-1.0, 1.0))]
        return out

    def height_at(self, x: float) -> float:
        """Terrain height [m] at world x on the stair's centre line; a riser at x belongs to the block it starts."""
        for x0, x1, top in self.segments():
            if x0 <= x < x1:
                return top
        return 0.0


def author_stairs(params: StairsParams, path: str | Path | None = None) -> Usd.Stage:
    """Authors the staircase under ``/Stairs`` and, with ``path``, writes it."""
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        if Path(path).exists():
            Path(path).unlink()
    p = params
    doc = (
        f"newton-stairs staircase: {p.num_steps} x {p.riser_height:.3f} m risers, {p.tread_depth:.3f} m treads"
        f"{', with descent' if p.descent else ''}; authored by tools/author_stairs.py"
    )
    stage, _ = ub.new_stage(None if path is None else str(path), ROOT, "stairs", doc)
    material = ub.add_material(stage, f"/{ROOT}/physics_material", p.friction, p.friction)
    x0, x1 = -p.ground_margin, p.length + p.ground_margin
    ground_width = p.width + 2 * p.ground_margin
    ub.add_box_collider(
        stage,
        f"/{ROOT}/ground",
        (x1 - x0, ground_width, p.ground_thickness),
        ((x0 + x1) / 2, 0.0, -p.ground_thickness / 2),
        material,
    )
    for name, centre, half in p.boxes():
        ub.add_box_collider(stage, f"/{ROOT}/{name}", tuple(2 * h for h in half), centre, material)
    if path is not None:
        stage.GetRootLayer().Save()
    return stage


STAIRS_PRESETS: dict[str, StairsParams] = {
    "stairs/up_05cm.usda": StairsParams(riser_height=0.05),
    "stairs/up_10cm.usda": StairsParams(riser_height=0.10),
    "stairs/up_15cm.usda": StairsParams(riser_height=0.15),
    "stairs/up_down_15cm.usda": StairsParams(riser_height=0.15, descent=True),
    "stairs/single_step_20cm.usda": StairsParams(riser_height=0.20, num_steps=1),
}
"""The committed stair files under usd_assets/ (path relative to it) and the parameters they come from."""
