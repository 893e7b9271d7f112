"""The ``crw`` command: ``parser`` parses, ``commands`` wires each command to its workflow,
``options`` reads the shared arguments, ``reports`` writes what the commands print and
``pipeline`` runs a sweep's steps in order (stores, CSV, summaries, figures).
"""
from .commands import main

__all__ = ["main"]
