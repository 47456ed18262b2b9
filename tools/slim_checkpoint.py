"""Drop the optimizer state from rsl-rl checkpoints (2/3 of each file) before committing them.

    python tools/slim_checkpoint.py runs/gpu/contact-guided/teacher/model_699.pt --out results/x/teacher_model_699.pt
    python tools/slim_checkpoint.py a/model_1999.pt b/model_1999.pt --in-place

The weights, the iteration and the infos stay: evaluation, export, a frozen teacher and a resume use them
(a resumed run restarts Adam's moments and says so). Exit 2 on bad input.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import tyro

from newton_stairs.config import check, tool_main


@dataclasses.dataclass(frozen=True)
class Args:
    checkpoints: tyro.conf.Positional[tuple[Path, ...]]
    """rsl-rl model_<it>.pt files."""
    out: Path | None = None
    """Output file (one checkpoint only)."""
    in_place: bool = False
    """Rewrite each checkpoint where it is."""


def main(args: Args) -> None:
    from newton_stairs.runner import slim_checkpoint

    check(len(args.checkpoints) > 0, "checkpoints", "name at least one model_<it>.pt")
    check(args.in_place != (args.out is not None), "out", "give either --out FILE or --in-place")
    check(args.out is None or len(args.checkpoints) == 1, "out", "--out takes one checkpoint; use --in-place")
    for src in args.checkpoints:
        dst = args.out or src
        before, after = slim_checkpoint(src, dst)
        print(f"{src} -> {dst}: {before / 2**20:.1f} -> {after / 2**20:.1f} MiB")


if __name__ == "__main__":
    tool_main(main, Args)
