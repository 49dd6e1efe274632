"""Type stubs of the fitconnect package."""

import enum
import os
from typing import Any, Callable, Iterable, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._core import Curve as Curve
from ._core import Result as Result
from ._core import Sampling as Sampling
from ._core import Truth as Truth

__version__: str
__all__: list[str]
METHODS: tuple[str, ...]
SCHEDULES: tuple[str, ...]
FORMATS: tuple[str, ...]
SHAPES: tuple[str, ...]
LAYERS: tuple[str, ...]
PathLike = Union[str, os.PathLike[str]]

class SampleClass(enum.IntEnum):
    """What became of an input sample; the values stored in Result.sample_class."""

    CURVE = 0
    TERMINUS = 1
    CORNER = 2
    REMOVED = 3

def reconstruct(
    points: Any,
    *,
    method: str = "fitconnect",
    denoise: bool = True,
    max_work: int = 0,
    max_passes: int = 99999,
    ref_open_ends: bool = False,
    ref_outliers: bool = False,
    ref_end_fits: bool = False,
    ref_purges: bool = False,
    ref_blend: bool = False,
    schedule: str = "tiled",
    threads: int = 0,
    progress: Callable[[float], Any] | None = None,
) -> Result:
    """Reconstructs the curves through a set of unordered 2D samples ((N, 2) array-like)."""

def read_points(path: PathLike) -> npt.NDArray[np.float64]:
    """Reads a point file (text or PLY) into a float64 array of shape (N, 2)."""

def reserve_heap(points: int) -> int:
    """Readies the C heap for reconstructing about ``points`` samples (Linux/glibc; process-wide)."""

def write(
    result: Result, path: PathLike, *, format: str | None = None, details: bool = False
) -> None:
    """Writes a result (json, obj, xy, svg, geojson), completely or not at all."""

def sample(
    shape: str,
    file: PathLike | None = None,
    *,
    count: int | None = None,
    spacing: float | str | None = None,
    eps: float | None = None,
    jitter: float = 0.0,
    noise: float | str = 0.0,
    noise_model: str = "paper",
    noise_profile: str = "uniform",
    outliers: float = 0.0,
    seed: int = 1,
    ordered: bool = False,
    center: tuple[float, float] = (0.0, 0.0),
    radius: float = 1.0,
    semi_axes: tuple[float, float] = (1.0, 0.5),
    size: tuple[float, float] = (2.0, 1.0),
    amplitude: float = 0.1,
    periods: float = 5.0,
    turns: float = 2.0,
) -> Sampling:
    """Samples a shape with a known truth (one of SHAPES); same seed, same points."""

def read_truth(path: PathLike) -> Truth:
    """Reads a truth file written by `fitconnect sample --truth` or Truth.write()."""

TruthLike = Union[Truth, Sampling, PathLike, Sequence[npt.ArrayLike], npt.NDArray[np.float64]]

def evaluate(
    result: Result,
    truth: TruthLike,
    *,
    closed: bool | Sequence[bool] | None = None,
    tolerance: float | None = None,
    tolerance_fraction: float = 0.01,
    step: float | None = None,
) -> dict[str, Any]:
    """Scores a result against a truth: the fields of `fitconnect eval --json`."""

def circle_errors(
    result: Result,
    center: tuple[float, float] = (0.0, 0.0),
    radius: float = 1.0,
    *,
    step: float = 0.01,
) -> dict[str, Any]:
    """The paper's Table 2 measures against an analytic circle (input and output)."""

def render(
    result: Result,
    path: PathLike | None = None,
    *,
    format: str | None = None,
    size: int = 800,
    layers: str | Iterable[str] | None = None,
    color_by: str = "curve",
    truth: TruthLike | None = None,
    truth_closed: bool | Sequence[bool] | None = None,
    caption: str = "",
    margin: float = 0.05,
) -> bytes | None:
    """Draws a result to a PNG/SVG/PDF file, or returns the image bytes when no path is given."""
