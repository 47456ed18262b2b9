"""How the 12-17f wheel-std pilot's start was made: a copy of a wheeled student's checkpoint with the std of its
two wheel actions (indices 6-7 of the actor's Gaussian) set to STD, the rest (weights, Adam's state) unchanged.

    python results/cpu_pilot_2026-12-17f_teacher_legs/set_wheel_std.py SRC DST [STD]   # STD default 0.2

``newton-stairs train --algo-cfg.wheel-init-noise-std STD`` does the same once when it resumes a checkpoint
trained without the flag (the 12-17f runs from the 12-16c students used the flag).
"""

import sys

import torch

src, dst = sys.argv[1], sys.argv[2]
std = float(sys.argv[3]) if len(sys.argv) > 3 else 0.2
saved = torch.load(src, map_location="cpu", weights_only=False)
saved["actor_state_dict"]["distribution.std_param"][6:] = std
torch.save(saved, dst)
print(f"{src} -> {dst}: std {saved['actor_state_dict']['distribution.std_param'].tolist()}")
