"""Author a staircase USD from parameters (the same engine as ``newton-stairs assets author stairs``).

python tools/author_stairs.py --riser-height 0.15 --tread-depth 0.3 --num-steps 6 --out s.usda
python tools/author_stairs.py --riser-height 0.42 --num-steps 1 --out single_step.usda
python tools/author_stairs.py --riser-height 0.15 --descent --out up_down.usda
"""

import sys

from newton_stairs.cli import main

if __name__ == "__main__":
    sys.exit(main(["assets", "author", "stairs", *sys.argv[1:]]))
