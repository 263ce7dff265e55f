"""``python -m auvpf.reference [--check]``: regenerate the reference pages of docs/."""

import sys

from auvpf.reference import main

sys.exit(main())
