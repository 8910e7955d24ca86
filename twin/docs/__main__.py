"""``python -m twin.docs``: the same as ``twin docs``."""

import sys

from ..cli import main

sys.exit(main(["docs", *sys.argv[1:]]))
