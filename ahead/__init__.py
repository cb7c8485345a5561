"""AHEAD: anticipatory hand-driven robot teleoperation via human intent prediction."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("ahead-teleop")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
