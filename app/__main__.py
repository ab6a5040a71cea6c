"""`python -m app` runs the rotvis command line, as the `rotvis` console script does."""

import sys

from app.cli import main

sys.exit(main())
