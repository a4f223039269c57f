"""``python -m qcar``: see :mod:`qcar.cli`."""

import sys

from .cli import main

sys.exit(main())
