import sys

from newton_stairs.cli import main

if __name__ == "__main__":  # a spawned training process (experiments --jobs) imports this module too
    sys.exit(main())
