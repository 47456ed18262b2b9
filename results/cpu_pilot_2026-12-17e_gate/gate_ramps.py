"""What the contact gates (eqs. 4-6) give on the 12-16c GPU students' wheel forces under two gate_down ramps.

gates_it1100_5cm.json is one 20 s mean-action episode per student on the 5 cm staircase (env seed 0), written by

    newton-stairs eval --checkpoint <run>/ppo/seed0/model_1100.pt --checkpoint <run>/gated-ppo-bc/seed0/model_1100.pt \
        --policy-name ppo --policy-name gated --riser-heights 0.05 --episodes 2 --device cpu --gate-trace-height 0.05

(<run> = runs/gpu/contact-guided from ../campaign_2026-12-16c_h200/runs_logs.tgz, the checkpoints from its
checkpoints/students/). This recomputes gate_up, gate_down and w from the recorded per-wheel forces, reduced with
the env's "max" over the wheels, in three zones of base x: the flat (< 0.7 m), the first riser (1.25-1.55 m) and
the stairs beyond it. Run: python gate_ramps.py (in this folder).
"""

import json
from pathlib import Path

import numpy as np

TAU_UP = (0.3, 1.0)  # the preset's gate_up ramp [m g]; the trace records it in N, which gives m g
RAMPS = {"preset (0.6, 1.5)": (0.6, 1.5), "low (0.1, 0.4)": (0.1, 0.4)}


def gates(f_xy, f_z, tau_down, mg):
    ramp = lambda f, lo, hi: np.clip((f - lo * mg) / ((hi - lo) * mg), 0.0, 1.0)  # noqa: E731
    up, down = ramp(f_xy.max(1), *TAU_UP), ramp(f_z.max(1), *tau_down)
    return (1 + up) * np.clip(1 - down, 0.2, 1.0), up, down


traces = json.loads((Path(__file__).parent / "gates_it1100_5cm.json").read_text())
print("| student | zone | control steps | per-wheel f_z median [m g] | ramp | w | gate_up | gate_down |")
print("|---|---|---|---|---|---|---|---|")
for name, t in traces.items():
    f_xy, f_z, x = np.array(t["f_xy"]), np.array(t["f_z"]), np.array(t["base_x"])
    mg = t["tau_up"][1] / TAU_UP[1]  # the robot's weight [N]
    zones = {"flat": x < 0.7, "first riser": (x > 1.25) & (x < 1.55), "stairs": x >= 1.55}
    for zone, mask in zones.items():
        if not mask.any():
            continue
        for label, tau_down in RAMPS.items():
            w, up, down = gates(f_xy[mask], f_z[mask], tau_down, mg)
            print(
                f"| {name} | {zone} | {mask.sum()} | {np.median(f_z[mask]) / mg:.2f} | {label} | {w.mean():.2f} | "
                f"{up.mean():.2f} | {down.mean():.2f} |"
            )
