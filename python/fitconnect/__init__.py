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
import json
import math
import numbers
import os
from typing import Any, Callable, Iterable, Sequence, Union

import numpy as np

from . import _core
from ._core import Curve, Result, Sampling, Truth

__version__: str = _core.__version__

__all__ = [
    "Curve",
    "FORMATS",
    "LAYERS",
    "METHODS",
    "Result",
    "SCHEDULES",
    "SHAPES",
    "SampleClass",
    "Sampling",
    "Truth",
    "__version__",
    "circle_errors",
    "evaluate",
    "read_points",
    "read_truth",
    "reconstruct",
    "render",
    "reserve_heap",
    "sample",
    "write",
]

#: Output formats of write(), chosen from the file extension unless given.
FORMATS: tuple[str, ...] = ("json", "obj", "xy", "svg", "geojson")

#: The algorithms reconstruct() offers: FitConnect (noisy input, open curves, outliers) and
#: HNN-Crust (the noise-free base case).
METHODS: tuple[str, ...] = ("fitconnect", "hnn-crust")

#: Visit orders of FitConnect's loop: REF's passes tile by tile (the default), or over all points.
SCHEDULES: tuple[str, ...] = ("tiled", "reference")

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
    """Reconstructs the curves through a set of unordered 2D samples.

    Args:
        points: the samples, any (N, 2) array-like of real numbers, in any order. A C-contiguous
            float64 array is read in place (never copied); anything else (float32, int,
            a transposed or sliced view, nested lists) is converted first. Exact duplicates are
            merged.
        method: ``"fitconnect"`` (noisy samples, open curves, outliers, sharp corners) or
            ``"hnn-crust"`` (the noise-free base case, faster).
        denoise: move the output vertices onto the blended circle fits (FitConnect only).
        max_work: stop with RuntimeError once the fitted neighbourhoods add up to more than this
            many points (``stats["operations"]``); 0 (the default) = no limit. Bounds the time on
            inputs that are not curve samples (grids, filled areas).
        max_passes: stop the visit loop after this many passes and return what is settled;
            ``stats["pass_cap_hit"]`` then says so. The default is REF's cap; with
            ``ref_open_ends=True`` an open curve of n samples needs about n passes.
        ref_open_ends: let open curve ends grow until their neighbourhood holds the whole input,
            as the authors' program does, instead of stopping them at 1,024 neighbours (the ends
            of noise-free curves at 8 times their neighbours' fits + 32) and clearing what blocks
            them (noise loops, termini out of reach). For comparisons with REF: the same result
            on the paper's data, much slower on large noisy inputs and on noise-free open curves.
        ref_outliers: keep a point that lies far outside its own fitted circle (more than 10
            times farther than the median of its 31 or more fitted neighbours), as the authors'
            program does, instead of removing it as an outlier: it may conform, link and cut the
            curve beside it, or grow into a curve of outliers; and let an isolated point (its
            nearest neighbour more than 4 times its neighbours' spacing away) become a sharp
            corner, joining the ends of a gap in a curve through it, the end of an open curve or
            a detour of a curve. For comparisons with REF:
            the same result on the paper's data; beside 1 % outliers a dense curve loses about a
            quarter of its samples.
        ref_end_fits: let a linked open curve end take a larger fit that conforms only by
            reaching over another stretch of curve (32 points or more, 4 of them more than 3
            times as far off as the noise of its last conforming fit) or across a gap (its
            nearest fitted neighbour on one side more than 12 local spacings away), and keep
            the edges that cross empty space (more than 3 sample spacings from every sample)
            between the ends of separate curves, as the authors' program does: the end then
            links into that curve and cuts it (an open arc beside a closed curve is joined into
            it), and separate noisy strokes come out joined. For comparisons with REF: of the
            paper's 29 files only bot.txt changes (43 vertices instead of 60; REF 62).
        ref_purges: let a fit that is not clean cut a clean stretch of curve (a fit of 6 points
            or more that none leaves by more than 1/1000 of its reach), as the authors' program
            does, let a linked point take such a fit, let a sharp corner beside such a
            stretch link to a run far away, settle the end of a noise-free curve only once
            its neighbourhood holds every sample, let a fit of noise-free samples of two
            curves conform (it links across the junction and removes the samples between),
            and let a point without links or an open end cut a noise-free curve its fit
            reaches. For comparisons with REF: the same result on the paper's data but Cup0
            (131 vertices instead of 132, REF 136); noise-free drawings with junctions are
            eaten from their ends where the ends grow far enough (with ref_open_ends=True a
            T of 1,800 samples keeps 706 of them instead of 1,688).
        ref_blend: blend every vertex with every fit that covers it, as the authors' program
            does, instead of leaving out the fits of curve points that grew far past their
            neighbours' (more than 8 times their curve partners' fits + 16 points: open ends
            grown over the bends of an open curve) and, on noise-free stretches, fits that are
            not exact. For comparisons with REF: the same result on the paper's data but its
            noise-free sine (fig14a_features_0, whose vertices then move off their samples), and
            open curves are flattened towards those fits (a sine of 500 samples with noise 0.002:
            RMS error 0.0135 against its truth instead of 0.0007).
        schedule: the visit order of the FitConnect loop. ``"tiled"`` (the default) makes REF's
            passes tile by tile over spatial tiles of up to 8,192 points: the same result as
            ``"reference"`` on inputs of up to 8,192 points; on larger ones the tiles are first
            reconstructed on their own, in parallel, then their seams (faster, and the same
            result for any ``threads``).
            ``"reference"``: REF's passes over all points in input order, for comparisons.
        threads: how many threads a run may use (k-NN lists, the tiles, fits made ahead,
            blending); 0 (the default) = all cores. The result is the same for any count.
        progress: called now and then (at each pass, and as spatial tiles finish) from the
            calling thread with the share of samples settled so far, a float in [0, 1] that
            never decreases. An exception it raises stops the run and is raised by
            reconstruct(). Ctrl-C (KeyboardInterrupt) stops a run at those moments too, with or
            without a callback.

    Returns:
        A Result: ``curves`` (list of Curve), per-sample arrays (``sample_class``, ``noise``,
        ``fit_center``, ``fit_radius``, ...), ``removed``, ``stats`` and ``to_json()``.

    Raises:
        TypeError: points are not real numbers (strings, complex, objects), or an argument has
            the wrong type.
        ValueError: points do not have shape (N, 2), are empty, hold a NaN or infinite
            coordinate, or method or schedule is unknown.
        RuntimeError: the work limit was reached (the message says so), or an internal guarantee
            broke (a bug in fitconnect; please report it).
    """
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, one of {METHODS}, got {type(method).__name__}")
    if method.replace("_", "-") not in METHODS:
        raise ValueError(f"unknown method {method!r}; expected one of {METHODS}")
    if not isinstance(denoise, (bool, np.bool_)):
        raise TypeError(f"denoise must be a bool, got {type(denoise).__name__}")
    if isinstance(max_work, (bool, np.bool_)) or not isinstance(max_work, (int, np.integer)):
        raise TypeError(f"max_work must be an int, got {type(max_work).__name__}")
    if max_work < 0:
        raise ValueError(f"max_work must be >= 0, got {max_work}")
    if isinstance(max_passes, (bool, np.bool_)) or not isinstance(max_passes, (int, np.integer)):
        raise TypeError(f"max_passes must be an int, got {type(max_passes).__name__}")
    if max_passes < 1:
        raise ValueError(f"max_passes must be >= 1, got {max_passes}")
    if not isinstance(ref_open_ends, (bool, np.bool_)):
        raise TypeError(f"ref_open_ends must be a bool, got {type(ref_open_ends).__name__}")
    if not isinstance(ref_outliers, (bool, np.bool_)):
        raise TypeError(f"ref_outliers must be a bool, got {type(ref_outliers).__name__}")
    if not isinstance(ref_end_fits, (bool, np.bool_)):
        raise TypeError(f"ref_end_fits must be a bool, got {type(ref_end_fits).__name__}")
    if not isinstance(ref_purges, (bool, np.bool_)):
        raise TypeError(f"ref_purges must be a bool, got {type(ref_purges).__name__}")
    if not isinstance(ref_blend, (bool, np.bool_)):
        raise TypeError(f"ref_blend must be a bool, got {type(ref_blend).__name__}")
    if not isinstance(schedule, str):
        raise TypeError(
            f"schedule must be a str, one of {SCHEDULES}, got {type(schedule).__name__}"
        )
    if schedule not in SCHEDULES:
        raise ValueError(f"unknown schedule {schedule!r}; expected one of {SCHEDULES}")
    if isinstance(threads, (bool, np.bool_)) or not isinstance(threads, (int, np.integer)):
        raise TypeError(f"threads must be an int, got {type(threads).__name__}")
    if not 0 <= threads <= 1024:
        raise ValueError(f"threads must be between 0 (all cores) and 1024, got {threads}")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable or None, got {type(progress).__name__}")
    return _core.reconstruct(
        _as_points(points),
        method,
        bool(denoise),
        int(max_work),
        int(max_passes),
        bool(ref_open_ends),
        bool(ref_outliers),
        bool(ref_end_fits),
        bool(ref_purges),
        bool(ref_blend),
        schedule,
        int(threads),
        progress,
    )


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


def reserve_heap(points: int) -> int:
    """Optional and process-wide: readies the C heap for reconstructing about ``points`` samples.

    On Linux with glibc it grows the heap now by about 1 KB per sample (16 MB to 1 GB of address
    space) and asks for that part to be backed by 2 MB pages, which saves the page faults of fresh
    4 KB pages: about 10 % of a run on the paper's larger files, up to a third at 10^4 to 10^5
    samples on a virtual machine. From 200,000 samples a thread of idle priority then faults in
    the first ~400 bytes per sample of it ahead of the run (about 7-9 % at 10^6 samples). Results
    are the same with or without it. Lasting: glibc then
    serves blocks up to 32 MB (NumPy arrays too) from the heap and keeps freed memory for reuse
    instead of returning it to the system, so call it in programs that mostly reconstruct, once,
    from the main thread. Below 256 samples, and on other systems, it does nothing.

    Returns:
        The bytes newly advised for huge pages; 0 if nothing was done (also when an earlier call
        left enough free heap).

    Raises:
        ValueError: ``points`` is negative or not an integer.
    """
    if isinstance(points, bool) or not isinstance(points, numbers.Integral) or points < 0:
        raise ValueError(f"reserve_heap: points must be a non-negative integer, not {points!r}")
    return _core.reserve_heap(int(points))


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


# ---- toolkit: synthetic inputs with a known truth, scoring, pictures -----------------------------
# Same pattern as above: the arguments are checked here, _core computes with the GIL released.

#: The shapes sample() knows (svg and polyline read a file).
SHAPES: tuple[str, ...] = (
    "circle", "ellipse", "rectangle", "rhombus", "sine", "spiral", "svg", "polyline",
)
_NOISE_MODELS = ("paper", "gauss")
_NOISE_PROFILES = ("uniform", "varying")
_COLOR_BY = ("curve", "closure")
_IMAGE_FORMATS = ("png", "svg", "pdf")

#: The picture layers render() can draw (``layers=``); "all" and "default" are shorthands.
LAYERS: tuple[str, ...] = tuple(_core.LAYER_NAMES.split(",")) if _core.LAYER_NAMES else ()


def _number(value: Any, name: str, *, minimum: float | None = None, positive: bool = False,
            maximum: float | None = None) -> float:
    """`value` as a finite float within bounds; TypeError / ValueError naming `name` otherwise."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    if positive and value <= 0:
        raise ValueError(f"{name} must be positive, got {value}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise ValueError(f"{name} must be <= {maximum}, got {value}")
    return value


def _integer(value: Any, name: str, *, minimum: int = 0, maximum: int = 2**64 - 1) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, got {type(value).__name__}")
    value = int(value)
    if not minimum <= value <= maximum:
        raise ValueError(f"{name} must be in [{minimum}, {maximum}], got {value}")
    return value


def _pair(value: Any, name: str, *, positive: bool = False) -> tuple[float, float]:
    try:
        a, b = value
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a pair of numbers (x, y), got {value!r}") from None
    return (_number(a, f"{name}[0]", positive=positive), _number(b, f"{name}[1]", positive=positive))


def _amount(value: Any, name: str) -> str:
    """A length for the core: a number (absolute) or a str such as "0.01diag", "1/3lfs"."""
    if isinstance(value, str):
        if not value.strip():
            raise ValueError(f"{name} is empty")
        return value.strip()  # the core parses it and names the problem
    return repr(_number(value, name, minimum=0.0))


def _choice(value: Any, name: str, choices: Sequence[str]) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a str, one of {tuple(choices)}, got {type(value).__name__}")
    if value not in choices:
        raise ValueError(f"unknown {name} {value!r}; expected one of {tuple(choices)}")
    return value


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
    """Samples a shape with a known truth (the library behind ``fitconnect sample``).

    Args:
        shape: one of SHAPES: ``circle``, ``ellipse``, ``rectangle`` (sharp corners),
            ``rhombus``, ``sine`` (amplitude growing along x, paper Fig. 17), ``spiral`` (open),
            ``svg`` (every path of ``file``) or ``polyline`` (the curves of a truth file).
        file: the SVG file (svg) or truth file (polyline); not allowed for the other shapes.
        count: number of samples, uniform in arc length (the default, 100, when none of
            count, spacing and eps is given).
        spacing: arc-length spacing at most this: a number, or relative as ``"0.01diag"``.
        eps: ε-sampling: neighbouring samples at most eps times the local feature size apart.
        jitter: moves each sample along the curve by up to ±jitter/2 of its gap (0..1).
        noise: magnitude δ: a number (absolute) or ``"0.01diag"``, ``"0.33lfs"``, ``"1/3lfs"``.
        noise_model: ``"paper"`` (length uniform in [0, δ] along a random direction) or
            ``"gauss"`` (standard deviation δ per coordinate).
        noise_profile: ``"uniform"`` or ``"varying"`` (the paper's circles: 0 at top and bottom,
            δ at the sides).
        outliers: add this fraction of points, uniform in the truth's bounding box.
        seed: random seed; the same seed gives the same points on every platform.
        ordered: keep the points in curve order (outliers last) instead of shuffling them.
        center, radius, semi_axes, size, amplitude, periods, turns: shape parameters, as the
            CLI's options of the same names (docs/toolkit.md).

    Returns:
        A Sampling: ``points`` (N, 2), ``curve`` (truth curve of each point, -1 for outliers),
        ``outliers`` and ``truth`` (a Truth for evaluate(), render() and ``Truth.write()``).

    Raises:
        TypeError: an argument has the wrong type.
        ValueError: unknown shape or option value, several of count/spacing/eps, a negative or
            non-finite number, a malformed file.
        OSError: the file cannot be read.
    """
    shape = _choice(shape, "shape", SHAPES)
    needs_file = shape in ("svg", "polyline")
    if needs_file and file is None:
        raise ValueError(f"shape {shape!r} needs a file: fitconnect.sample({shape!r}, 'FILE', ...)")
    if not needs_file and file is not None:
        raise ValueError(f"shape {shape!r} takes no file (got {file!r})")
    modes = [name for name, v in (("count", count), ("spacing", spacing), ("eps", eps)) if v is not None]
    if len(modes) > 1:
        raise ValueError(f"give only one of count, spacing and eps (got {', '.join(modes)})")
    params: dict[str, Any] = {
        "jitter": _number(jitter, "jitter", minimum=0.0, maximum=1.0),
        "noise": _amount(noise, "noise"),
        "noise_model": _choice(noise_model, "noise_model", _NOISE_MODELS),
        "noise_profile": _choice(noise_profile, "noise_profile", _NOISE_PROFILES),
        "outliers": _number(outliers, "outliers", minimum=0.0),
        "seed": _integer(seed, "seed"),
        "center": _pair(center, "center"),
        "radius": _number(radius, "radius", positive=True),
        "semi_axes": _pair(semi_axes, "semi_axes", positive=True),
        "size": _pair(size, "size", positive=True),
        "amplitude": _number(amplitude, "amplitude"),
        "periods": _number(periods, "periods", positive=True),
        "turns": _number(turns, "turns", positive=True),
    }
    if not isinstance(ordered, (bool, np.bool_)):
        raise TypeError(f"ordered must be a bool, got {type(ordered).__name__}")
    params["ordered"] = bool(ordered)
    if file is not None:
        params["file"] = _as_path(file, "file")
    if count is not None:
        params["count"] = _integer(count, "count", minimum=1, maximum=50_000_000)
    if spacing is not None:
        params["spacing"] = _amount(spacing, "spacing")
    if eps is not None:
        params["eps"] = _number(eps, "eps", positive=True)
    return _core.sample(shape, params)


def read_truth(path: PathLike) -> Truth:
    """Reads a truth file written by ``fitconnect sample --truth`` or ``Truth.write()``.

    Raises:
        OSError: the file cannot be read.
        ValueError: it is not a valid truth file (the message names the file and the problem).
    """
    return _core.read_truth(_as_path(path))


def _truth_write(self: Truth, path: PathLike) -> None:
    """Writes the truth file (JSON, docs/toolkit.md), completely or not at all.

    The bytes are those of ``fitconnect sample ... --truth FILE`` for the same sampling.

    Raises:
        OSError: the folder does not exist or the write fails.
    """
    self._write(_as_path(path))


Truth.write = _truth_write  # type: ignore[attr-defined]


def _as_truth(truth: Any, closed: Any, name: str = "truth") -> tuple[list[np.ndarray], list[bool]]:
    """Truth polylines and closed flags from a Truth, a Sampling, a truth-file path or arrays."""
    if isinstance(truth, Sampling):
        truth = truth.truth
    if isinstance(truth, (str, os.PathLike)):
        truth = read_truth(truth)
    if isinstance(truth, Truth):
        if closed is not None:
            raise ValueError(f"closed= is only for a {name} given as arrays; a Truth has its own flags")
        return list(truth.curves), list(truth.closed)
    if isinstance(truth, np.ndarray) and truth.ndim == 2:
        truth = [truth]  # one polyline
    if not isinstance(truth, (list, tuple)):
        raise TypeError(
            f"{name} must be a Truth, a Sampling, a truth-file path, or a list of (M, 2) arrays, "
            f"got {type(truth).__name__}"
        )
    if len(truth) == 0:
        raise ValueError(f"{name} has no curve")
    curves = []
    for k, curve in enumerate(truth):
        array = _as_points(curve, f"{name}[{k}]")
        if array.shape[0] < 2:
            raise ValueError(f"{name}[{k}] has {array.shape[0]} point; a curve needs at least 2")
        if not np.isfinite(array).all():
            raise ValueError(f"{name}[{k}] holds a NaN or infinite coordinate")
        curves.append(array)
    if closed is None:
        closed = False
    if isinstance(closed, (bool, np.bool_)):
        flags = [bool(closed)] * len(curves)
    else:
        flags = list(closed)
        if len(flags) != len(curves) or not all(isinstance(f, (bool, np.bool_)) for f in flags):
            raise ValueError(f"closed must be a bool or one bool per curve ({len(curves)}), got {closed!r}")
        flags = [bool(f) for f in flags]
    return curves, flags


def evaluate(
    result: Result,
    truth: Any,
    *,
    closed: bool | Sequence[bool] | None = None,
    tolerance: float | None = None,
    tolerance_fraction: float = 0.01,
    step: float | None = None,
) -> dict[str, Any]:
    """Scores a reconstruction against a ground truth (the library behind ``fitconnect eval``).

    Args:
        result: what reconstruct() returned. Curves are scored at their output positions
            (``Curve.points``).
        truth: a Truth (``sample(...).truth``, read_truth()), a Sampling, the path of a truth
            file, or the truth polylines as a list of (M, 2) arrays (or one (M, 2) array).
        closed: for polylines given as arrays: whether they are closed (one bool for all, or
            one per curve; default open).
        tolerance: distance within which output and truth agree (coverage, precision,
            matching); default ``tolerance_fraction`` times the truth's bounding-box diagonal.
        tolerance_fraction: see tolerance (default 0.01).
        step: sampling step along curves; default tolerance / 4.

    Returns:
        A dict with the fields of ``fitconnect eval --json`` (docs/toolkit.md): ``coverage``,
        ``precision``, ``hausdorff``, ``output_to_truth`` (max, mean, rms), ``truth_to_output_max``,
        ``truth_curves``, ``output_curves``, ``matched_truth``, ``closed_agreements``,
        ``manifold``, ``matches`` (one per truth curve), ``tolerance``, ``step``, ...

    Raises:
        TypeError, ValueError: bad arguments or truth; OSError: a truth file cannot be read.
    """
    if not isinstance(result, Result):
        raise TypeError(f"result must be a fitconnect.Result, got {type(result).__name__}")
    curves, flags = _as_truth(truth, closed)
    tol = 0.0 if tolerance is None else _number(tolerance, "tolerance", positive=True)
    frac = _number(tolerance_fraction, "tolerance_fraction", positive=True)
    st = 0.0 if step is None else _number(step, "step", positive=True)
    return json.loads(_core.evaluate(result, curves, flags, tol, frac, st))


def circle_errors(
    result: Result,
    center: tuple[float, float] = (0.0, 0.0),
    radius: float = 1.0,
    *,
    step: float = 0.01,
) -> dict[str, Any]:
    """The paper's Table 2 measures against an analytic circle, d = | |p - center| - radius |.

    Returns:
        A dict: ``input`` (max, mean, rms, count over the input samples), ``output`` (the same
        over the output polygon, each edge sampled every ``step`` with its far end excluded),
        ``output_exact_max`` (exact largest distance of the polygon) and
        ``circle_to_output_max`` (the reverse direction, the circle sampled every ``step``).
    """
    if not isinstance(result, Result):
        raise TypeError(f"result must be a fitconnect.Result, got {type(result).__name__}")
    cx, cy = _pair(center, "center")
    r = _number(radius, "radius", positive=True)
    return _core.circle_errors(result, result.input_points, cx, cy, r,
                               _number(step, "step", positive=True))


def render(
    result: Result,
    path: PathLike | None = None,
    *,
    format: str | None = None,
    size: int = 800,
    layers: str | Iterable[str] | None = None,
    color_by: str = "curve",
    truth: Any = None,
    truth_closed: bool | Sequence[bool] | None = None,
    caption: str = "",
    margin: float = 0.05,
) -> bytes | None:
    """Draws a reconstruction (input samples, curves, fits, noise bands, truth) with cairo.

    Args:
        result: what reconstruct() returned (its input points are drawn too).
        path: the picture file, format from its extension (.png, .svg, .pdf), written completely
            or not at all. Without a path the image is returned as bytes.
        format: ``"png"``, ``"svg"`` or ``"pdf"`` when no path is given (default png).
        size: length of the picture's longer side in pixels (PNG) or points (SVG, PDF), 16..20000.
        layers: the layers to draw, a comma-separated str or a list of names from LAYERS
            (``"all"``, ``"default"`` allowed); default: points, curves, features, truth,
            legend, caption.
        color_by: ``"curve"`` (one colour per curve) or ``"closure"`` (closed blue, open orange).
        truth: ground truth to draw (layer ``truth``): as for evaluate().
        truth_closed: closed flags when truth is given as arrays.
        caption: caption text; counts and time are appended.
        margin: blank border as a fraction of size, in [0, 0.4).

    Returns:
        None when written to ``path``, else the image file's bytes.

    Raises:
        TypeError, ValueError: bad arguments (unknown layer, size out of range, extension);
        OSError: the write fails; RuntimeError: fitconnect was built without cairo.
    """
    if not _core.HAS_RENDER:
        raise RuntimeError("fitconnect was built without the renderer (cairo); rebuild with "
                           "FITCONNECT_BUILD_RENDER=ON and libcairo2-dev installed")
    if not isinstance(result, Result):
        raise TypeError(f"result must be a fitconnect.Result, got {type(result).__name__}")
    if path is not None:
        path = _as_path(path)
        if format is not None:
            raise ValueError("give path or format, not both (a path's extension is its format)")
    elif format is not None:
        format = _choice(format, "format", _IMAGE_FORMATS)
    params: dict[str, Any] = {
        "size": _integer(size, "size", minimum=16, maximum=20000),
        "margin": _number(margin, "margin", minimum=0.0),
        "color_by": _choice(color_by, "color_by", _COLOR_BY),
    }
    if params["margin"] >= 0.4:
        raise ValueError(f"margin must be in [0, 0.4), got {params['margin']}")
    if not isinstance(caption, str):
        raise TypeError(f"caption must be a str, got {type(caption).__name__}")
    params["caption"] = caption
    if layers is not None:
        names = layers.split(",") if isinstance(layers, str) else list(layers)
        for name in names:
            if not isinstance(name, str):
                raise TypeError(f"layers must be names (str), got {type(name).__name__}")
            if name.strip() not in LAYERS:
                raise ValueError(f"unknown layer {name!r}; expected some of {LAYERS}")
        params["layers"] = ",".join(n.strip() for n in names)
    curves: list[np.ndarray] = []
    flags: list[bool] = []
    if truth is not None:
        curves, flags = _as_truth(truth, truth_closed)
    elif truth_closed is not None:
        raise ValueError("truth_closed needs truth")
    return _core.render(result, path, format, params, curves, flags)
