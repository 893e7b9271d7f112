"""``python -m crw_sym.cli``: the ``crw`` command."""
import sys

from .parser import main

sys.exit(main())
