"""The three 12-16c students (wheel std 0.2 from iteration 1100) checkpoint by checkpoint, 1649-2099: the
mean-action success at 5 and 10 cm from each committed evaluation (evals/*-from1100-wstd0.2_mean_it*/eval.json),
episodes that climbed and that fell, the mean over the checkpoints, and at how many checkpoints the gated
student is ahead of the uniform one (intervals apart) and of the PPO one:

    python results/cpu_pilot_2026-12-17f_teacher_legs/checkpoint_trend.py
"""

import json
import statistics
from pathlib import Path

HERE = Path(__file__).parent
ALGOS = ("ppo", "ppo-bc", "gated-ppo-bc")
HEIGHTS = (0.05, 0.10)


def rows(algo: str) -> dict[int, dict[float, dict]]:
    """iteration -> riser height -> that height's result, over every evaluation of the student."""
    out: dict[int, dict[float, dict]] = {}
    for path in sorted(HERE.glob(f"evals/{algo}-from1100-wstd0.2_mean_it*/eval.json")):
        for result in json.loads(path.read_text())["results"]:
            iteration = int(Path(result["checkpoint"]).stem.removeprefix("model_"))
            for height in result["heights"]:
                out.setdefault(iteration, {})[round(height["riser_height"], 2)] = height
    return {it: by_height for it, by_height in sorted(out.items()) if it >= 1649}


def cell(height: dict) -> str:
    lo, hi = height["interval"]
    return (
        f"{100 * height['success_rate']:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] ({height['climbed']} / {height['falls']})"
    )


if __name__ == "__main__":
    data = {algo: rows(algo) for algo in ALGOS}
    iterations = sorted(set.intersection(*(set(d) for d in data.values())))
    header = " | ".join(f"{a} {int(100 * h)} cm" for h in HEIGHTS for a in ALGOS)
    print(f"| iteration | {header} |\n|---|" + "---|" * (len(ALGOS) * len(HEIGHTS)))
    for it in iterations:
        print(f"| {it} | " + " | ".join(cell(data[a][it][h]) for h in HEIGHTS for a in ALGOS) + " |")
    means = [
        f"{100 * statistics.mean(data[a][it][h]['success_rate'] for it in iterations):.1f}"
        for h in HEIGHTS
        for a in ALGOS
    ]
    print(f"| mean of {len(iterations)} | " + " | ".join(means) + " |")
    print("\n(success [%] [Wilson 95 %] (episodes that climbed / that fell) of 200 per height)\n")
    for other in ("ppo-bc", "ppo"):
        apart = sum(
            data["gated-ppo-bc"][it][0.05]["interval"][0] > data[other][it][0.05]["interval"][1] for it in iterations
        )
        ahead = sum(
            data["gated-ppo-bc"][it][0.05]["success_rate"] > data[other][it][0.05]["success_rate"] for it in iterations
        )
        print(f"5 cm, gated against {other}: ahead at {ahead} of {len(iterations)}, intervals apart at {apart}")
