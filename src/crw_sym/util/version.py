"""The installed distribution's version, written once, in pyproject.toml."""
from importlib.metadata import version

VERSION: str = version("crw-sym")
