"""``python -m asymgear``: the command line."""

import sys

from asymgear import main

sys.exit(main())
