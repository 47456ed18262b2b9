"""The 12-16c students (wheel std 0.2 from iteration 1100) checkpoint by checkpoint, from every committed
evaluation (evals/*-from1100-wstd0.2[-seed1]_mean_it*/eval.json, read with EvalResult.from_json; each result's
algorithm from its method, its iteration from its checkpoint's name): the mean-action success, episodes that
climbed and that fell, the mean over the checkpoints, and at how many checkpoints the gated student is ahead of
the others at 5 cm (and with the intervals apart).
Table 1: the three students, seed 0, 1649-2099, at 5 and 10 cm. Table 2: the two BC students, training seeds 0
and 1, 1500-1649, at 5 cm:

    python results/cpu_pilot_2026-12-17f_teacher_legs/checkpoint_trend.py
"""

import json
import statistics
from pathlib import Path

from newton_stairs.evaluation import EvalResult, HeightResult

HERE = Path(__file__).parent


Runs = dict[str, dict[int, dict[float, HeightResult]]]


def rows(seed_suffix: str, first: int, last: int) -> Runs:
    """algorithm -> iteration -> riser height -> that height's result, for iterations first..last."""
    out: Runs = {}
    for path in sorted(HERE.glob(f"evals/*-from1100-wstd0.2{seed_suffix}_mean_it*/eval.json")):
        for result in map(EvalResult.from_json, json.loads(path.read_text())["results"]):
            algo = result.method.split(" (")[0]
            iteration = int(Path(result.checkpoint).stem.removeprefix("model_"))
            if first <= iteration <= last:
                out.setdefault(algo, {}).setdefault(iteration, {}).update(
                    {round(h.riser_height, 2): h for h in result.heights}
                )
    return out


def cell(h: HeightResult) -> str:
    lo, hi = h.interval
    return f"{100 * h.success_rate:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] ({h.climbed} / {h.falls})"


def table(columns: Runs, heights: tuple[float, ...]) -> list[int]:
    """Print one row per iteration that every column has, and the means; the iterations."""
    iterations = sorted(set.intersection(*(set(c) for c in columns.values())))
    header = " | ".join(f"{name} {round(100 * h)} cm" for h in heights for name in columns)
    print(f"| iteration | {header} |\n|---|" + "---|" * (len(columns) * len(heights)))
    for it in iterations:
        print(f"| {it} | " + " | ".join(cell(c[it][h]) for h in heights for c in columns.values()) + " |")
    means = [
        f"{100 * statistics.mean(c[it][h].success_rate for it in iterations):.1f}"
        for h in heights
        for c in columns.values()
    ]
    print(f"| mean of {len(iterations)} | " + " | ".join(means) + " |")
    print("\n(success [%] [Wilson 95 %] (episodes that climbed / that fell) of 200 per height)\n")
    return iterations


def ahead(
    gated: dict[int, dict[float, HeightResult]],
    other: dict[int, dict[float, HeightResult]],
    iterations: list[int],
    name: str,
):
    five = [(gated[it][0.05], other[it][0.05]) for it in iterations]
    more = sum(g.success_rate > o.success_rate for g, o in five)
    apart = sum(g.interval[0] > o.interval[1] for g, o in five)
    print(f"5 cm, gated against {name}: ahead at {more} of {len(five)}, intervals apart at {apart}")


if __name__ == "__main__":
    late = rows("", 1649, 2099)
    seed0 = {algo: late[algo] for algo in ("ppo", "ppo-bc", "gated-ppo-bc")}
    iterations = table(seed0, (0.05, 0.10))
    for other in ("ppo-bc", "ppo"):
        ahead(seed0["gated-ppo-bc"], seed0[other], iterations, other)
    print()
    early0, early1 = rows("", 1500, 1649), rows("-seed1", 1500, 1649)
    columns = {
        f"{algo} seed {seed}": runs.get(algo, {})
        for seed, runs in ((0, early0), (1, early1))
        for algo in ("ppo-bc", "gated-ppo-bc")
    }
    if all(columns.values()):
        iterations = table(columns, (0.05,))
        for seed, runs in ((0, early0), (1, early1)):
            ahead(runs["gated-ppo-bc"], runs["ppo-bc"], iterations, f"ppo-bc (seed {seed})")
