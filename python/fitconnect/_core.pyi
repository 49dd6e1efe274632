"""Type stubs of the compiled module fitconnect._core (use the fitconnect package instead)."""

import os
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

__version__: str
SAMPLE_CLASS_NAMES: tuple[str, ...]
HAS_RENDER: bool
LAYER_NAMES: str

class Curve:
    """One reconstructed curve: an ordered path (open) or cycle (closed) through input samples."""

    @property
    def closed(self) -> bool:
        """True for a closed curve (a cycle; the first index is not repeated at the end)."""
    @property
    def indices(self) -> npt.NDArray[np.uint32]:
        """Input indices of the vertices in curve order, shape (M,), read-only."""
    @property
    def points(self) -> npt.NDArray[np.float64]:
        """Output positions of the vertices, shape (M, 2), read-only."""
    @property
    def noise(self) -> dict[str, float]:
        """Noise of the fits along the curve: 'max', 'mean' and 'rms'."""
    def __len__(self) -> int:
        """The number of vertices."""

class Result:
    """The output of reconstruct(): curves, per-sample arrays and run statistics."""

    @property
    def curves(self) -> list[Curve]:
        """Every curve found, closed and open."""
    @property
    def removed(self) -> npt.NDArray[np.uint32]:
        """Input indices on no curve, ascending."""
    @property
    def sample_class(self) -> npt.NDArray[np.uint8]:
        """fitconnect.SampleClass value of each sample, shape (N,)."""
    @property
    def noise(self) -> npt.NDArray[np.float64]:
        """Noise extent of each sample's fit, shape (N,); NaN without a fit."""
    @property
    def fit_center(self) -> npt.NDArray[np.float64]:
        """Centre of each sample's circle fit, shape (N, 2); NaN without a fit."""
    @property
    def fit_radius(self) -> npt.NDArray[np.float64]:
        """Radius of each sample's circle fit, shape (N,); 0 for a line, NaN without a fit."""
    @property
    def fit_is_line(self) -> npt.NDArray[np.bool_]:
        """True where the fit is a straight line, shape (N,)."""
    @property
    def has_fit(self) -> npt.NDArray[np.bool_]:
        """True where the sample has a fit, shape (N,)."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """Output position of each sample, shape (N, 2)."""
    @property
    def curve_index(self) -> npt.NDArray[np.int64]:
        """Index into curves of each sample's curve, -1 if none, shape (N,)."""
    @property
    def duplicate_of(self) -> npt.NDArray[np.int64]:
        """Sample an exact duplicate was merged into, -1 otherwise, shape (N,)."""
    @property
    def stats(self) -> dict[str, Any]:
        """Counters of the run: method, seconds, passes, visits, fits, operations, ..."""
    def to_json(self, details: bool = False) -> str:
        """The result as the JSON document the CLI writes."""
    @property
    def input_points(self) -> npt.NDArray[np.float64]:
        """The points the result was computed from, shape (N, 2), read-only."""

def reconstruct(
    points: npt.NDArray[np.float64],
    method: str,
    denoise: bool,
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
    """Unchecked core call: points must be C-contiguous float64 of shape (N, 2)."""

def reserve_heap(points: int) -> int:
    """The C++ fitconnect::reserve_heap(), behind fitconnect.reserve_heap()."""

def read_points(path: str) -> npt.NDArray[np.float64]:
    """Unchecked core call behind fitconnect.read_points()."""

def write(result: Result, path: str, format: str | None, details: bool) -> None:
    """Unchecked core call behind fitconnect.write()."""

class Truth:
    """A ground truth: dense polylines with closed flags, and how its samples were made."""

    @property
    def curves(self) -> list[npt.NDArray[np.float64]]:
        """The dense ground-truth polylines, each of shape (M, 2), read-only."""
    @property
    def closed(self) -> list[bool]:
        """closed[i]: curve i is closed."""
    @property
    def circle(self) -> tuple[tuple[float, float], float] | None:
        """((cx, cy), r) for an analytic circle, else None."""
    @property
    def shape(self) -> str:
        """The shape's name."""
    @property
    def seed(self) -> int:
        """The sampling seed."""
    def to_json(self) -> str:
        """The truth file's JSON text."""
    def write(self, path: str | os.PathLike[str]) -> None:
        """Writes the truth file, completely or not at all (added by the fitconnect package)."""

class Sampling:
    """Points sampled from a shape with a known truth."""

    @property
    def points(self) -> npt.NDArray[np.float64]:
        """The sampled points, shape (N, 2), read-only."""
    @property
    def curve(self) -> npt.NDArray[np.int64]:
        """Truth curve of each point, -1 for an outlier, shape (N,)."""
    @property
    def outliers(self) -> int:
        """How many of the points are outliers."""
    @property
    def truth(self) -> Truth:
        """The Truth the points were sampled from."""
    def __len__(self) -> int:
        """The number of points."""

def sample(shape: str, params: dict[str, Any]) -> Sampling:
    """Unchecked core call behind fitconnect.sample()."""

def read_truth(path: str) -> Truth:
    """Unchecked core call behind fitconnect.read_truth()."""

def evaluate(
    result: Result,
    curves: list[npt.NDArray[np.float64]],
    closed: list[bool],
    tolerance: float,
    tolerance_fraction: float,
    step: float,
) -> str:
    """Unchecked core call behind fitconnect.evaluate(): the evaluation as JSON text."""

def circle_errors(
    result: Result, input: npt.NDArray[np.float64], cx: float, cy: float, radius: float, step: float
) -> dict[str, Any]:
    """Unchecked core call behind fitconnect.circle_errors()."""

def render(
    result: Result,
    path: str | None,
    format: str | None,
    params: dict[str, Any],
    truth: list[npt.NDArray[np.float64]],
    truth_closed: list[bool],
) -> bytes | None:
    """Unchecked core call behind fitconnect.render() (present when HAS_RENDER)."""
