"""Author a robot USD from parameters (the same engine as ``newton-stairs assets author``).

python tools/author_robot.py all                                   # re-author every committed file
python tools/author_robot.py wheeled-biped --robot.wheel-radius 0.08 --out my_robot.usda
python tools/author_robot.py biped --robot.thigh-length 0.5 --out tall_biped.usda
"""

import sys

from newton_stairs.cli import main

if __name__ == "__main__":
    sys.exit(main(["assets", "author", *sys.argv[1:]]))
