"""``python -m tramdyn.docs``: regenerate the documentation of a source checkout."""

import sys

from tramdyn.docs import main

sys.exit(main())
