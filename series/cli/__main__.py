"""Run the ``slump`` script as ``python -m series.cli``."""

import sys

from . import main

sys.exit(main())
