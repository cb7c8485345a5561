"""``python -m ahead`` is the ``ahead`` command."""

import sys

from ahead.cli import main

sys.exit(main())
