"""``python -m qcar``: see :mod:`qcar.cli`."""

import sys

from qcar.cli import main

sys.exit(main())
