"""Type stubs of the fitconnect package."""

import enum
from typing import Any

from ._core import Curve as Curve
from ._core import Result as Result

__version__: str
__all__: list[str]
METHODS: tuple[str, ...]

class SampleClass(enum.IntEnum):
    """What became of an input sample; the values stored in Result.sample_class."""

    CURVE = 0
    TERMINUS = 1
    CORNER = 2
    REMOVED = 3

def reconstruct(points: Any, *, method: str = "fitconnect", denoise: bool = True) -> Result:
    """Reconstructs the curves through a set of unordered 2D samples ((N, 2) array-like)."""
