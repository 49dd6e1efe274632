"""Bad input raises TypeError (wrong kind of data) or ValueError (wrong shape or values) with a
message that says what was expected; nothing reaches the C++ core unchecked."""

from __future__ import annotations

import numpy as np
import pytest

import fitconnect
from conftest import circle


@pytest.mark.parametrize(
    "points, got",
    [
        (np.zeros((10, 3)), r"\(10, 3\)"),
        (np.zeros((2, 10)), r"\(2, 10\)"),
        (np.zeros(10), r"\(10,\)"),
        (np.zeros((4, 2, 2)), r"\(4, 2, 2\)"),
        (np.float64(1.0), r"\(\)"),
        ([1.0, 2.0], r"\(2,\)"),
        ([], r"\(0,\)"),
    ],
)
def test_wrong_shapes_raise_value_error_naming_the_shape(points, got):
    with pytest.raises(ValueError, match=r"shape \(N, 2\).*" + got):
        fitconnect.reconstruct(points)


def test_empty_array_raises_value_error():
    with pytest.raises(ValueError, match="empty"):
        fitconnect.reconstruct(np.empty((0, 2)))


def test_ragged_lists_raise_value_error():
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        fitconnect.reconstruct([[0.0, 1.0], [2.0]])


@pytest.mark.parametrize(
    "points, what",
    [
        (np.array([["a", "b"], ["c", "d"]]), "dtype <U1"),
        (np.array([[1 + 1j, 2], [3, 4]]), "complex"),
        (np.array([[1.0, None], [2.0, 3.0]], dtype=object), "dtype object"),
        (np.array([[1.0, 2.0], [3.0, 4.0]], dtype=object), "dtype object"),
        (np.ones((3, 2), dtype=bool), "bool"),
        ("0 0\n1 1", "str"),
        (b"\x00" * 16, "bytes"),
    ],
)
def test_non_numeric_data_raises_type_error(points, what):
    with pytest.raises(TypeError, match=what):
        fitconnect.reconstruct(points)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_coordinates_raise_value_error_naming_the_point(bad):
    p = circle(20)
    p[7, 1] = bad
    with pytest.raises(ValueError, match="point 7 has a NaN or infinite coordinate"):
        fitconnect.reconstruct(p, method="hnn-crust")


def test_bad_method_and_denoise_arguments():
    p = circle(20)
    with pytest.raises(ValueError, match="unknown method 'crust'"):
        fitconnect.reconstruct(p, method="crust")
    with pytest.raises(TypeError, match="method must be a str"):
        fitconnect.reconstruct(p, method=1)
    with pytest.raises(TypeError, match="denoise must be a bool"):
        fitconnect.reconstruct(p, denoise="yes")
    with pytest.raises(TypeError):
        fitconnect.reconstruct(p, "hnn-crust")  # keyword-only


def test_core_refuses_arrays_it_would_have_to_copy():
    # The compiled call takes exactly C-contiguous float64; conversions are the package's job.
    p = circle(20)
    for bad in (p.astype(np.float32), np.asfortranarray(p), p[::2]):
        with pytest.raises(TypeError):
            fitconnect._core.reconstruct(bad, "hnn-crust", True)
    with pytest.raises(ValueError, match=r"shape \(N, 2\)"):
        fitconnect._core.reconstruct(np.zeros((4, 3)), "hnn-crust", True)


def test_results_cannot_be_built_or_modified_from_python():
    with pytest.raises(TypeError):
        fitconnect.Result()
    result = fitconnect.reconstruct(circle(20), method="hnn-crust")
    with pytest.raises(AttributeError):
        result.curves = []
    with pytest.raises(AttributeError):
        result.curves[0].closed = False
