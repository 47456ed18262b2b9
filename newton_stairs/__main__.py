import sys

from newton_stairs.cli import main

sys.exit(main())
