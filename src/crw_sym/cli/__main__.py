"""``python -m crw_sym.cli``: the ``crw`` command."""
import sys

from .commands import main

sys.exit(main())
