"""``python -m squeal_delay.cli``: the ``squeal-delay`` command."""

import sys

from squeal_delay.cli.main import main

sys.exit(main())
