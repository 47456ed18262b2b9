"""The numbers the 12-20b READMEs quote from training curves: this folder's and
../cpu_pilot_2026-12-20b_teacher_cpu/'s.

    python results/campaign_2026-12-20b_h200/curve_numbers.py [--e17 <curves.json of the 12-17e teacher>]

The 12-17e teacher's curves (its learning-rate count) come from its events file:
    mkdir /tmp/e17 && tar -xzf results/campaign_2026-12-17e_h100/both.tgz -C /tmp/e17 runs/gpu/contact-guided/teacher
    python tools/training_curves.py /tmp/e17/runs/gpu/contact-guided/teacher --out /tmp/e17/c
then pass --e17 /tmp/e17/c.json.
"""

import argparse
import gzip
import json
from pathlib import Path
from statistics import mean, median

HERE = Path(__file__).parent
LR_FLOOR = 1.1e-5  # rsl-rl's adaptive schedule stops at 1e-5


def load(path: Path) -> dict:
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as f:
        return json.load(f)


def window(run: dict, key: str, lo: int, hi: int) -> float:
    return mean(y for x, y in run[key] if lo <= x <= hi)


def lr_floor(run: dict, start: int = 0) -> str:
    values = [y for x, y in run["Loss/learning_rate"] if x >= start]
    return f"{sum(y <= LR_FLOOR for y in values)} of {len(values)} iterations (median {median(values):.2g})"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--e17", type=Path, help="curves.json of the 12-17e teacher (see the docstring)")
    args = parser.parse_args()

    cpu = load(HERE.parent / "cpu_pilot_2026-12-20b_teacher_cpu" / "curves.json.gz")["teacher"]
    print("CPU pilot teacher (256 worlds): window means")
    for lo, hi in ((2050, 2099), (2150, 2249), (2685, 2734)):
        row = [
            window(cpu, k, lo, hi)
            for k in ("/episode/success", "/terrain/riser_height", "/terrain/level", "Train/mean_episode_length")
        ]
        print(f"  {lo}-{hi}: success {row[0]:.3f}, riser {row[1]:.4f} m, level {row[2]:.2f}, length {row[3]:.0f}")
    peak = max(cpu["/terrain/riser_height"], key=lambda t: t[1])
    print(f"  riser peak {peak[1]:.4f} m at {peak[0]}; learning rate at the floor in {lr_floor(cpu)}")

    gpu = load(HERE / "curves.json.gz")
    teacher = gpu["teacher"]
    print("12-20b GPU teacher (4096 worlds)")
    rows = {x: {} for x, _ in teacher["/episode/success"] if x % 100 == 0 or x == teacher["/episode/success"][-1][0]}
    for key in ("/episode/success", "/terrain/riser_height", "/terrain/level"):
        for x, y in teacher[key]:
            if x in rows:
                rows[x][key] = y
    for x, r in rows.items():
        print(
            f"  {x}: success {r['/episode/success']:.3f}, riser {r['/terrain/riser_height']:.3f} m, "
            f"level {r['/terrain/level']:.2f}"
        )
    print(f"  learning rate at the floor in {lr_floor(teacher)}")

    ppo = dict(map(tuple, gpu["seed0"]["/episode/success"]))
    ppo_riser = dict(map(tuple, gpu["seed0"]["/terrain/riser_height"]))
    old = load(HERE.parent / "campaign_2026-12-20_h200" / "curves.json.gz")["ppo/seed0"]
    old_success, old_riser = dict(map(tuple, old["/episode/success"])), dict(map(tuple, old["/terrain/riser_height"]))
    print(
        f"PPO at iteration 750: success {ppo[750]:.3f} (12-20: {old_success[750]:.3f}), "
        f"riser {ppo_riser[750]:.3f} m (12-20: {old_riser[750]:.3f} m)"
    )

    if args.e17:
        e17 = load(args.e17)["teacher"]
        print(f"12-17e GPU teacher, iterations 1500 on: learning rate at the floor in {lr_floor(e17, 1500)}")


if __name__ == "__main__":
    main()
