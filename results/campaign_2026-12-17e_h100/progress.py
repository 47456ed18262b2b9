"""Training progress of this folder's GPU call, from its logs: every 100th iteration of the teacher (both.log.gz,
which holds the contact-guided pipeline's in-process output) and of the two bipeds (their stage.log in both.tgz),
and each run's training time at its last logged iteration. ``rows`` also parses other rsl-rl stdout logs.

    python results/campaign_2026-12-17e_h100/progress.py
"""

import gzip
import re
import tarfile
from pathlib import Path

HERE = Path(__file__).parent
KEYS = (
    "/episode/success",
    "/episode/climbed",
    "/terrain/level",
    "/terrain/riser_height",
    "Mean action std",
    "Iteration time",
)


def rows(text: str, keys: tuple[str, ...] = KEYS) -> list[tuple[int, dict[str, float]]]:
    """(iteration, {key: value}) for every iteration block of an rsl-rl stdout log (NaN where a key is absent)."""
    parts = re.split(r"Learning iteration (\d+)/\d+", text)
    out = []
    for it, block in zip(parts[1::2], parts[2::2], strict=True):
        values = {}
        for key in keys:
            match = re.search(re.escape(key) + r":\s*([-\d.]+)", block)
            values[key] = float(match.group(1)) if match else float("nan")
        out.append((int(it), values))
    return out


def table(name: str, text: str) -> None:
    data = rows(text)
    print(f"\n{name}\n\n| iteration | " + " | ".join(KEYS) + " |\n|---|" + "---|" * len(KEYS))
    picked = [data[0]] + [r for r in data[1:-1] if r[0] % 100 == 0] + [data[-1]]
    for it, values in picked:
        print(f"| {it} | " + " | ".join(f"{values[k]:.3f}" for k in KEYS) + " |")


def elapsed(name: str, text: str) -> None:
    hours, minutes, seconds = map(int, re.findall(r"Time elapsed: (\d+):(\d+):(\d+)", text)[-1])
    print(f"{name}: {hours * 3600 + minutes * 60 + seconds} s of training at its last logged iteration")


if __name__ == "__main__":
    with gzip.open(HERE / "both.log.gz", "rt") as log:
        logs = {"teacher (contact-guided, wheels held)": log.read().split("=== exit")[0]}
    with tarfile.open(HERE / "both.tgz") as tar:
        for px in ("px0", "px0.75"):
            logs[f"biped {px}"] = tar.extractfile(f"runs/gpu/prior-knowledge/{px}/stage.log").read().decode()
    for name, text in logs.items():
        table(name, text)
    print()
    for name, text in logs.items():
        elapsed(name, text)
