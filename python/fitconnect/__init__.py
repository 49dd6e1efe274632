"""fitconnect: curves from unordered, noisy 2D points.

An implementation of FitConnect (S. Ohrhallinger and M. Wimmer, "FitConnect: Connecting Noisy 2D
Samples by Fitted Neighbourhoods", Computer Graphics Forum 2019) and its noise-free base case
HNN-Crust. Give it an (N, 2) array of points in any order; get back the curves through them (open
or closed, several at once, outliers left out), each an ordered list of input indices with
denoised positions, plus per-sample classes and circle fits. No parameter needs tuning.

Example::

    import numpy as np, fitconnect
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    result = fitconnect.reconstruct(np.c_[np.cos(t), np.sin(t)])
    curve = result.curves[0]          # curve.closed, curve.indices, curve.points

This package is a thin layer over the compiled module ``fitconnect._core``: it checks the input
and converts it to a C-contiguous float64 array only when it is not one already (such an array is
read in place, never copied), and the computation runs with the GIL released.
"""

from __future__ import annotations

import enum
import os
from typing import Any, Union

import numpy as np

from . import _core
from ._core import Curve, Result

__version__: str = _core.__version__

__all__ = [
    "Curve",
    "FORMATS",
    "METHODS",
    "Result",
    "SampleClass",
    "__version__",
    "read_points",
    "reconstruct",
    "write",
]

#: Output formats of write(), chosen from the file extension unless given.
FORMATS: tuple[str, ...] = ("json", "obj", "xy", "svg", "geojson")

#: The algorithms reconstruct() offers: FitConnect (noisy input, open curves, outliers) and
#: HNN-Crust (the noise-free base case).
METHODS: tuple[str, ...] = ("fitconnect", "hnn-crust")

PathLike = Union[str, "os.PathLike[str]"]


class SampleClass(enum.IntEnum):
    """What became of an input sample; the values stored in ``Result.sample_class``.

    An IntEnum, so ``result.sample_class == SampleClass.REMOVED`` gives a boolean mask and
    ``SampleClass(result.sample_class[i]).name`` a readable label.
    """

    CURVE = 0
    """An interior vertex of a curve (two links)."""
    TERMINUS = 1
    """An end of an open curve (one link)."""
    CORNER = 2
    """A sharp-corner vertex (two links)."""
    REMOVED = 3
    """On no curve: an outlier, a redundant sample in a noisy cluster, or a duplicate."""


# The enum mirrors the C++ fitconnect::SampleClass; fail loudly at import if they ever diverge.
if tuple(k.name.lower() for k in SampleClass) != tuple(_core.SAMPLE_CLASS_NAMES):
    raise ImportError(
        f"fitconnect.SampleClass {[k.name for k in SampleClass]} does not match the compiled "
        f"module's {_core.SAMPLE_CLASS_NAMES}; rebuild fitconnect"
    )


def _as_points(points: Any, name: str = "points") -> np.ndarray:
    """Returns `points` as a C-contiguous float64 (N, 2) array, copying only if it is not one.

    Raises TypeError for non-numeric data and ValueError for a wrong shape or no points.
    """
    if isinstance(points, (str, bytes)):
        raise TypeError(f"{name} must be an (N, 2) array of numbers, got {type(points).__name__}")
    try:
        array = np.asarray(points)
    except (ValueError, TypeError) as error:  # ragged nested lists and the like
        raise ValueError(f"{name} must be an (N, 2) array of numbers: {error}") from None
    kind = array.dtype.kind
    if kind == "c":
        raise TypeError(f"{name} must be real numbers, got complex dtype {array.dtype}")
    if kind not in "fiu":
        raise TypeError(
            f"{name} must be an (N, 2) array of real numbers, got dtype {array.dtype}"
            + (" (bool)" if kind == "b" else "")
        )
    if array.ndim != 2 or array.shape[1] != 2:
        raise ValueError(
            f"{name} must have shape (N, 2), one row per point, got shape {array.shape}"
        )
    if array.shape[0] == 0:
        raise ValueError(f"{name} is empty: need at least one point")
    # No copy when the array already is C-contiguous native float64.
    return np.ascontiguousarray(array, dtype=np.float64)


def reconstruct(points: Any, *, method: str = "fitconnect", denoise: bool = True) -> Result:
    """Reconstructs the curves through a set of unordered 2D samples.

    Args:
        points: the samples, any (N, 2) array-like of real numbers, in any order. A C-contiguous
            float64 array is read in place (never copied); anything else (float32, int,
            a transposed or sliced view, nested lists) is converted first. Exact duplicates are
            merged.
        method: ``"fitconnect"`` (noisy samples, open curves, outliers, sharp corners) or
            ``"hnn-crust"`` (the noise-free base case, faster).
        denoise: move the output vertices onto the blended circle fits (FitConnect only).

    Returns:
        A Result: ``curves`` (list of Curve), per-sample arrays (``sample_class``, ``noise``,
        ``fit_center``, ``fit_radius``, ...), ``removed``, ``stats`` and ``to_json()``.

    Raises:
        TypeError: points are not real numbers (strings, complex, objects), or an argument has
            the wrong type.
        ValueError: points do not have shape (N, 2), are empty, hold a NaN or infinite
            coordinate, or method is unknown.
        RuntimeError: an internal guarantee broke (a bug in fitconnect; please report it).
    """
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, one of {METHODS}, got {type(method).__name__}")
    if method.replace("_", "-") not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {METHODS}")
    if not isinstance(denoise, (bool, np.bool_)):
        raise TypeError(f"denoise must be a bool, got {type(denoise).__name__}")
    return _core.reconstruct(_as_points(points), method, bool(denoise))


def _as_path(path: Any, name: str = "path") -> str:
    """`path` (str or os.PathLike) as a str; TypeError for anything else."""
    try:
        path = os.fspath(path)
    except TypeError:
        raise TypeError(
            f"{name} must be a str or os.PathLike, got {type(path).__name__}"
        ) from None
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if not path:
        raise ValueError(f"{name} is empty")
    return path


def read_points(path: PathLike) -> np.ndarray:
    """Reads a point file into a float64 array of shape (N, 2).

    Text files hold one point per line (``x y``, separated by spaces, tabs or a comma; ``#``
    comments, blank lines and one header line are skipped; extra columns are ignored); PLY files
    (ascii or binary_little_endian) need an ``element vertex`` with float or double ``x`` and
    ``y``. The kind is detected from the first bytes. ``"-"`` reads standard input.

    Raises:
        OSError: the file cannot be opened or read.
        ValueError: its contents are malformed (the message names file and line), a coordinate
            is not finite, or it holds no point.
    """
    return _core.read_points(_as_path(path))


def write(
    result: Result,
    path: PathLike,
    *,
    format: str | None = None,
    details: bool = False,
) -> None:
    """Writes a reconstruction result to a file, completely or not at all.

    Args:
        result: what reconstruct() returned (it keeps the input points, which SVG draws).
        path: the output file; ``"-"`` writes JSON to the process's standard output.
        format: one of FORMATS; by default taken from the extension (.json .obj .xy .txt .svg
            .geojson).
        details: JSON only: add a ``samples`` array with each sample's class, fit and noise.

    The bytes are exactly those of the command-line tool (``fitconnect reconstruct IN -o OUT``).

    Raises:
        TypeError: result is not a Result, or an argument has the wrong type.
        ValueError: unknown format or extension.
        OSError: the folder does not exist or the write fails.
    """
    if not isinstance(result, Result):
        raise TypeError(f"result must be a fitconnect.Result, got {type(result).__name__}")
    path = _as_path(path)
    if format is not None:
        if not isinstance(format, str):
            raise TypeError(f"format must be a str or None, got {type(format).__name__}")
        if format not in FORMATS:
            raise ValueError(f"unknown format {format!r}; expected one of {FORMATS}")
    if not isinstance(details, (bool, np.bool_)):
        raise TypeError(f"details must be a bool, got {type(details).__name__}")
    _core.write(result, path, format, bool(details))


# The toolkit (sample, evaluate) and render() go here once their C++ modules land, in the same
# pattern: check the arguments in Python, compute in _core with the GIL released.
