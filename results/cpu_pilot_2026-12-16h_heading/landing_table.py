"""Prints the README's re-evaluation tables: success [%] (Wilson 95 %) and falls per height, on the 2 m landing
and on the long one, from the eval.json files the README names (python landing_table.py, in this folder)."""

import json
from pathlib import Path

R = Path("..")
TABLES = {  # title: [(label, 2 m landing report, long landing report)]
    "12-16c GPU students, 1100 iterations": [
        (
            a,
            R / f"campaign_2026-12-16c_h200/contact-guided/cpu_eval_it1100/{a}/eval.json",
            R / f"campaign_2026-12-16c_h200/contact-guided/cpu_eval_it1100_long_landing/{a}/eval.json",
        )
        for a in ("mean", "sampled")
    ],
    "12-16d CPU pilot students, entropy 0.001, 2599 iterations": [
        (
            a,
            R / f"cpu_pilot_2026-12-16d/eval_it2599_three/{a}/eval.json",
            R / f"cpu_pilot_2026-12-16d/eval_it2599_three_long_landing/{a}/eval.json",
        )
        for a in ("mean", "sampled")
    ],
    "12-16b GPU teacher (wheels held), 700 iterations": [
        (a, None, R / f"campaign_2026-12-16b_h100/contact-guided/cpu_eval_teacher_it700_long_landing/{a}/eval.json")
        for a in ("mean", "sampled")
    ],
    "12-16b GPU bipeds, 2000 iterations, single step": [
        (
            "mean",
            R / "campaign_2026-12-16b_h100/prior-knowledge/cpu_single_step_it2000/eval.json",
            R / "campaign_2026-12-16b_h100/prior-knowledge/cpu_single_step_it2000_long_landing/eval.json",
        )
    ],
}


def rows(path):
    if path is None or not path.is_file():
        return {}
    out = {}
    for r in json.loads(path.read_text())["results"]:
        cells = [f"{h['success_rate'] * 100:.1f} [{h['interval'][0] * 100:.1f}, {h['interval'][1] * 100:.1f}]"
                 for h in r["heights"]]  # fmt: skip
        falls = " / ".join(str(h["falls"]) for h in r["heights"])
        heights = " / ".join(f"{h['riser_height'] * 100:g}" for h in r["heights"])
        out[r["name"]] = (cells, falls, heights)
    return out


for title, reports in TABLES.items():
    print(f"\n{title}\n")
    print("| policy | actions | landing | success [%] per height | falls |")
    print("|---|---|---|---|---|")
    for actions, old, new in reports:
        before, after = rows(old), rows(new)
        for name in after or before:
            for landing, table in (("2 m", before), ("long", after)):
                if name in table:
                    cells, falls, heights = table[name]
                    print(f"| {name} | {actions} | {landing} | {heights} cm: {' / '.join(cells)} | {falls} |")
