"""`python -m app` runs the rotvis command line, as the `rotvis` console script does."""

import sys

from app.cli.main import main

if __name__ == "__main__":  # not again in a process pool's workers, which import __main__
    sys.exit(main())
