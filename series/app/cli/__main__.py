"""Run the ``slump`` script as ``python -m slump.series.app.cli``."""

import sys

from slump.series.app.cli import main

sys.exit(main())
