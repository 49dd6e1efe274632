"""Type stubs of the fitconnect package."""

import enum
import os
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from ._core import Curve as Curve
from ._core import Result as Result

__version__: str
__all__: list[str]
METHODS: tuple[str, ...]
FORMATS: tuple[str, ...]
PathLike = Union[str, os.PathLike[str]]

class SampleClass(enum.IntEnum):
    """What became of an input sample; the values stored in Result.sample_class."""

    CURVE = 0
    TERMINUS = 1
    CORNER = 2
    REMOVED = 3

def reconstruct(points: Any, *, method: str = "fitconnect", denoise: bool = True) -> Result:
    """Reconstructs the curves through a set of unordered 2D samples ((N, 2) array-like)."""

def read_points(path: PathLike) -> npt.NDArray[np.float64]:
    """Reads a point file (text or PLY) into a float64 array of shape (N, 2)."""

def write(
    result: Result, path: PathLike, *, format: str | None = None, details: bool = False
) -> None:
    """Writes a result (json, obj, xy, svg, geojson), completely or not at all."""
