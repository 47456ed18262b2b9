"""One comparison report from several eval.json files (e.g. the seeds of one method evaluated in different
device calls): the rows of every file, in order, re-rendered by ``evaluation.write_report`` (eval.json with the
per-method mean +- std over seeds, eval.md, eval.png). Nothing is re-evaluated.

    python tools/merge_eval.py results/campaign_a/contact-guided/eval.json results/campaign_b/contact-guided/eval.json \
        --out results/campaign_b/contact-guided/eval_all_seeds

Every file must share the riser heights; a policy name that repeats across the files is an error, as are rows
of different episode lengths, commands or staircases (their success rates do not compare).
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path

import tyro

from newton_stairs.config import ConfigError, check
from newton_stairs.evaluation import EvalResult, write_report

COMPARED = ("episode_length_s", "lin_vel_x_range", "num_steps", "tread_depth")
"""Settings that must agree between the merged rows (the device, world count and seed may differ)."""


@dataclass
class Args:
    reports: tyro.conf.Positional[tuple[Path, ...]]
    """eval.json files, merged in this order."""
    out: Path
    """Folder of the merged eval.json, eval.md and eval.png."""


def merge(paths: list[Path]) -> list[EvalResult]:
    check(len(paths) > 0, "reports", "needs at least one eval.json")
    results: list[EvalResult] = []
    for path in paths:
        check(Path(path).is_file(), "reports", f"no such file: {path}")
        rows = json.loads(Path(path).read_text()).get("results")
        check(isinstance(rows, list) and rows, "reports", f"{path} has no 'results' rows (not an eval.json)")
        results += [EvalResult.from_json(row) for row in rows]
    names = [r.name for r in results]
    repeated = sorted({n for n in names if names.count(n) > 1})
    check(not repeated, "reports", f"policy names repeat across the files: {', '.join(repeated)}")
    heights = {tuple(h.riser_height for h in r.heights) for r in results}
    check(len(heights) == 1, "reports", f"the files evaluate different riser heights: {sorted(heights)}")
    for key in COMPARED:
        values = {json.dumps(r.settings.get(key)) for r in results}
        check(len(values) == 1, "reports", f"setting {key} differs between the files: {sorted(values)}")
    return results


def main(args: Args) -> list[Path]:
    return write_report(merge(list(args.reports)), args.out)


if __name__ == "__main__":
    try:
        for file in main(tyro.cli(Args)):
            print(file)
    except ConfigError as err:
        print(f"error: {err.field}: {err.message}", file=sys.stderr)
        raise SystemExit(2) from None
