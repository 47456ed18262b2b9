"""A biped checkpoint with its height scan cut or extended to another forward length P_x: a warm start.

    python tools/rescan_checkpoint.py results/cpu_pilot_2026-12-17i_rung_both/checkpoints/px0.75/model_7324.pt \
        --px 0.25 --out /tmp/sweep/px0.25/model_7324.pt

The checkpoint's run folder (its config.json) gives the P_x it was trained with. Rays both scans have keep their
weights and normaliser statistics, rays only the new scan has start with zero weights, rays only the old one had
are dropped (``runner.rescan_checkpoint``). Training on the ``--out`` folder with the new P_x resumes from it
(Adam restarts). Exit 2 on bad input.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import tyro

from newton_stairs.config import check, tool_main


@dataclasses.dataclass(frozen=True)
class Args:
    checkpoint: tyro.conf.Positional[Path]
    """rsl-rl model_<it>.pt of a biped run folder."""
    px: float
    """The new scan's forward length P_x [m], a multiple of 0.05 in [0, 1.25]; 0: no scan."""
    out: Path
    """Output checkpoint (a new run folder's model_<it>.pt; keep the iteration to continue its count)."""


def main(args: Args) -> None:
    from newton_stairs.runner import rescan_checkpoint

    check(args.out.resolve() != args.checkpoint.resolve(), "out", "must differ from the checkpoint")
    counts = rescan_checkpoint(args.checkpoint, args.out, args.px)
    before, after = counts["inputs"]
    print(
        f"{args.checkpoint} -> {args.out}: P_x {args.px:g} m, actor inputs {before} -> {after} "
        f"(rays kept {counts['kept']}, added {counts['added']}, dropped {counts['dropped']})"
    )


if __name__ == "__main__":
    tool_main(main, Args)
