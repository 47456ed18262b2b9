"""Training progress of this folder's GPU call, from its logs: every 100th iteration of the teacher (both.log.gz,
which holds the contact-guided pipeline's in-process output) and of the two bipeds (their stage.log in both.tgz).

    python results/campaign_2026-12-17e_h100/progress.py
"""

import gzip
import re
import tarfile
from pathlib import Path

HERE = Path(__file__).parent
KEYS = ("/episode/success", "/episode/climbed", "/terrain/level", "/terrain/riser_height", "Mean action std")


def rows(text: str) -> list[tuple[int, dict[str, float]]]:
    parts = re.split(r"Learning iteration (\d+)/\d+", text)
    out = []
    for it, block in zip(parts[1::2], parts[2::2], strict=True):
        values = {}
        for key in KEYS:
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


with gzip.open(HERE / "both.log.gz", "rt") as log:
    table("teacher (contact-guided, wheels held)", log.read().split("=== exit")[0])
with tarfile.open(HERE / "both.tgz") as tar:
    for px in ("px0", "px0.75"):
        table(f"biped {px}", tar.extractfile(f"runs/gpu/prior-knowledge/{px}/stage.log").read().decode())
