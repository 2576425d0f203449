"""parakin: analysis, motion planning and simulation of parallel robots."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("parakin")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
