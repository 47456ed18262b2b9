"""The numbers this folder's README quotes: each P_x run's training curve (curriculum riser height, training
success) every 200 iterations next to the 12-19b bipeds' (P_x 0 and 0.75, the same variant before the 12-23 reset
fix), and the sweep's max single steps and five-riser results (COT: the median over the climbing episodes,
eq. 10 with the signed joint work, and with the positive work only) from sweep/report/, 12-19b's two bipeds at
it. 850 and 1275 measured by the same sweep command, and the device's grid measurements of four P_x (gpu_report/).

    python results/campaign_2026-12-23c_h200/numbers.py
"""

import gzip
import json
from pathlib import Path

HERE = Path(__file__).parent
ITERATIONS = (200, 400, 600, 799)
KEYS = {"riser [m]": "/terrain/riser_height", "success": "/episode/success"}
PX = ("px0", "px0.25", "px0.5", "px0.75", "px1", "px1.25")


def at(series: list, iteration: int) -> float:
    """The value logged last at ``iteration`` (a resumed run logs the iterations after its checkpoint again)."""
    return [v for it, v in series if it == iteration][-1]


def main() -> None:
    ours = json.loads(gzip.open(HERE / "curves.json.gz").read())
    before = json.loads(gzip.open(HERE.parent / "campaign_2026-12-19b_h200" / "curves.json.gz").read())
    runs = [(f"{px} (12-23c)", ours[px]) for px in PX]
    runs += [(f"{name} (12-19b)", series) for name, series in sorted(before.items()) if name.startswith("px")]
    print("| run | " + " | ".join(f"{label} at {it}" for label in KEYS for it in ITERATIONS) + " |")
    print("|---|" + "---|" * (len(KEYS) * len(ITERATIONS)))
    for name, series in runs:
        cells = [f"{at(series[key], it):.3f}" for key in KEYS.values() for it in ITERATIONS]
        print(f"| {name} | " + " | ".join(cells) + " |")
    print()
    report = HERE / "sweep" / "report"
    print(
        "| P_x [m] | max single step [m] | probes (height: success %) | five risers 10 / 16 / 20 cm: success % "
        "(climbed / falls) | COT 10 / 16 / 20 cm: signed (positive work) |"
    )
    print("|---|---|---|---|---|")
    for px in PX:
        step = json.loads((report / f"{px}.json").read_text())
        cot = json.loads((report / f"{px}_cot.json").read_text())["cot"]
        probes = ", ".join(
            f"{p['riser_height']:.3f}: {100 * p['success_rate']:.0f}"
            for p in sorted(step["probe_results"], key=lambda p: p["riser_height"])
        )
        stairs = " / ".join(f"{100 * c['success_rate']:.0f} ({c['climbed']} / {c['falls']})" for c in cot)
        cots = " / ".join(
            "-"
            if c["cost_of_transport"] is None
            else f"{c['cost_of_transport']:.3f} ({c['cost_of_transport_positive']:.3f})"
            for c in cot
        )
        height = "none" if step["max_step_height"] is None else f"{step['max_step_height']:.3f}"
        print(f"| {step['px']:g} | {height} | {probes} | {stairs} | {cots} |")
    print()
    print("12-19b's two bipeds measured by the same command (sweep_12-19b_it850/, sweep_12-19b_it1275/):")
    print()
    print("| biped | max single step [m] | five risers 10 / 16 / 20 cm: success % | COT 10 / 16 / 20 cm: signed |")
    print("|---|---|---|---|")
    for it in (850, 1275):
        for px in ("px0", "px0.75"):
            report = HERE / f"sweep_12-19b_it{it}" / "report"
            step = json.loads((report / f"{px}.json").read_text())
            cot = json.loads((report / f"{px}_cot.json").read_text())["cot"]
            stairs = " / ".join(f"{100 * c['success_rate']:.0f}" for c in cot)
            cots = " / ".join("-" if c["cost_of_transport"] is None else f"{c['cost_of_transport']:.3f}" for c in cot)
            height = "none" if step["max_step_height"] is None else f"{step['max_step_height']:.3f}"
            print(f"| P_x {step['px']:g}, 12-19b it. {it} | {height} | {stairs} | {cots} |")
    print()
    print("The device's own measurements before call 3 ended (gpu_report/: 0.05 m grid, 200 episodes per height):")
    print()
    print("| P_x [m] | max single step [m] | grid: success % | five risers 10 / 16 / 20 cm: success % (COT) |")
    print("|---|---|---|---|")
    for px in PX:
        path = HERE / "gpu_report" / f"{px}.json"
        if not path.exists():
            continue
        step = json.loads(path.read_text())
        grid = ", ".join(f"{100 * p['success_rate']:.0f}" for p in step["probe_results"])
        cot_path = HERE / "gpu_report" / f"{px}_cot.json"
        stairs = "-"
        if cot_path.exists():
            stairs = " / ".join(
                f"{100 * c['success_rate']:.1f} % ({c['cost_of_transport']:.3f})"
                for c in json.loads(cot_path.read_text())["cot"]
            )
        print(f"| {step['px']:g} | {step['max_step_height']:.2f} | {grid} | {stairs} |")


if __name__ == "__main__":
    main()
