"""Run the ``slump`` script as ``python -m slump.series.cli``."""

import sys

from . import main

sys.exit(main())
