"""Prints the README's tables from the eval*/eval.json of this folder and of the two pilots it continues
(python table.py, in this folder)."""

import json
from pathlib import Path

MIXED = Path("../cpu_pilot_2026-12-17b_mixed")
SINGLE = Path("../cpu_pilot_2026-12-17_single_step")
# (eval folder of the single-step table, of the five-riser one, row label)
ROWS = [
    (
        MIXED / "eval_mixed_it5195",
        MIXED / "eval5_mixed_it5195",
        "scan, start: drawn 1600 it. (it. 5195, the 12-17b pilot)",
    ),
    (Path("eval_scan_it5600"), Path("eval5_scan_it5600"), "scan, drawn 2000 it. (it. 5600)"),
    (Path("eval_scan_it6000"), Path("eval5_scan_it6000"), "scan, drawn 2400 it. (it. 6000)"),
    (Path("eval_scan_it6394"), Path("eval5_scan_it6394"), "scan, drawn 2800 it. (it. 6394)"),
    (Path("eval_pw_it5600"), Path("eval5_pw_it5600"), "scan, drawn 1600 + per world 400 it. (it. 5600)"),
    (Path("eval_pw_it5994"), Path("eval5_pw_it5994"), "scan, drawn 1600 + per world 800 it. (it. 5994)"),
    (Path("eval_pw_it6393"), Path("eval5_pw_it6393"), "scan, drawn 1600 + per world 1200 it. (it. 6393)"),
    (Path("eval_pws1_it5800"), None, "scan, drawn 1600 + per world 600 it., seed 1 (it. 5800)"),
    (Path("eval_pws1_it5993"), Path("eval5_pws1_it5993"), "scan, drawn 1600 + per world 800 it., seed 1 (it. 5993)"),
    (SINGLE / "eval_px0_it2798", None, "blind, start: single steps (it. 2798, the 12-17 pilot)"),
    (Path("eval_blind_it3350"), Path("eval5_blind_it3350"), "blind, drawn 552 it. (it. 3350)"),
]


def evaluation(folder: Path | None):
    path = folder / "eval.json" if folder is not None else None
    return json.loads(path.read_text())["results"][0] if path is not None and path.is_file() else None


def cell(h) -> str:
    lo, hi = h["interval"]
    return f"{100 * h['success_rate']:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] ({h['climbed']} / {h['falls']})"


def max_step(r) -> str:
    """The highest evaluated single step climbed in >= 50 % of the episodes (the perception sweep's rule)."""
    ok = [h["riser_height"] for h in r["heights"] if h["success_rate"] >= 0.5]
    return f"{max(ok):.2f} m" if ok else "none"


for index, title in ((0, "Single step"), (1, "Five-riser staircase")):
    rows = [(label, r) for *folders, label in ROWS if (r := evaluation(folders[index])) is not None]
    heights = sorted({h["riser_height"] for _, r in rows for h in r["heights"]})
    extra = " max step (>= 50 %) |" if index == 0 else ""
    print(f"\n{title}: success % [Wilson 95 %] (climbed / falls), 100 episodes per height\n")
    print("| checkpoint | " + " | ".join(f"{100 * h:.0f} cm" for h in heights) + f" |{extra}")
    print("|---|" + "---|" * (len(heights) + (index == 0)))
    for label, r in rows:
        by = {h["riser_height"]: h for h in r["heights"]}
        cells = " | ".join(cell(by[h]) if h in by else "-" for h in heights)
        print(f"| {label} | {cells} |" + (f" {max_step(r)} |" if index == 0 else ""))
