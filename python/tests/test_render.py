"""render(): pictures of a reconstruction from Python (cairo, the fitconnect_render library).
The picture has the requested size, is the same as a file or as bytes, draws something, and bad
arguments raise clear errors without leaving a file behind."""

from __future__ import annotations

import struct

import numpy as np
import pytest

import fitconnect
from conftest import circle

pytestmark = pytest.mark.skipif(
    not fitconnect._core.HAS_RENDER, reason="fitconnect built without the cairo renderer"
)


def png_size(data: bytes) -> tuple[int, int]:
    """Width and height from a PNG's IHDR chunk."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def ellipse_result():
    s = fitconnect.sample("ellipse", semi_axes=(2.0, 1.0), count=200, noise=0.02, seed=3)
    return s, fitconnect.reconstruct(s.points)


@pytest.mark.parametrize("size", [64, 300, 1001])
def test_png_file_has_the_requested_size(tmp_path, ellipse_result, size):
    _, r = ellipse_result
    path = tmp_path / "pic.png"
    assert fitconnect.render(r, path, size=size) is None
    width, height = png_size(path.read_bytes())
    # The longer side is `size` (a 2:1 ellipse: the width); the aspect ratio is kept.
    assert width == size
    assert 0.4 * size < height < size


def test_file_and_bytes_are_the_same_picture(tmp_path, ellipse_result):
    s, r = ellipse_result
    fitconnect.render(r, tmp_path / "a.png", size=200, layers="all", truth=s)
    assert (tmp_path / "a.png").read_bytes() == fitconnect.render(r, size=200, layers="all", truth=s)


def test_picture_shows_the_curve_not_a_blank_page(tmp_path):
    mpimg = pytest.importorskip("matplotlib.image")
    r = fitconnect.reconstruct(circle(100))
    path = tmp_path / "c.png"
    fitconnect.render(r, path, size=200, layers=["curves"])
    img = mpimg.imread(path)[:, :, :3]
    assert img.shape[1] == 200
    ink = (img < 0.9).any(axis=2)
    assert 0.005 < ink.mean() < 0.2  # a thin ring, not empty, not filled
    assert not ink[img.shape[0] // 2, img.shape[1] // 2]  # the centre of the circle stays white


@pytest.mark.parametrize("fmt, magic", [("png", b"\x89PNG"), ("svg", b"<?xml"), ("pdf", b"%PDF")])
def test_formats_as_bytes_and_from_extension(tmp_path, ellipse_result, fmt, magic):
    _, r = ellipse_result
    assert fitconnect.render(r, format=fmt, size=100).startswith(magic)
    fitconnect.render(r, tmp_path / f"p.{fmt}", size=100)
    assert (tmp_path / f"p.{fmt}").read_bytes().startswith(magic)


def test_truth_as_arrays_and_color_by_closure(ellipse_result):
    s, r = ellipse_result
    a = fitconnect.render(r, size=120, truth=list(s.truth.curves), truth_closed=True, color_by="closure")
    assert png_size(a)[0] == 120


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (dict(layers="points,bogus"), ValueError, "unknown layer 'bogus'"),
        (dict(layers=[1]), TypeError, "layers must be names"),
        (dict(size=8), ValueError, "size must be in"),
        (dict(size=100.5), TypeError, "size must be an int"),
        (dict(margin=0.5), ValueError, "margin must be in"),
        (dict(color_by="rainbow"), ValueError, "unknown color_by"),
        (dict(format="jpg"), ValueError, "unknown format 'jpg'"),
        (dict(caption=3), TypeError, "caption must be a str"),
        (dict(truth_closed=True), ValueError, "truth_closed needs truth"),
    ],
)
def test_bad_arguments_raise_clear_errors(ellipse_result, kwargs, error, message):
    _, r = ellipse_result
    with pytest.raises(error, match=message):
        fitconnect.render(r, **kwargs)


def test_bad_path_raises_and_writes_nothing(tmp_path, ellipse_result):
    _, r = ellipse_result
    with pytest.raises(ValueError, match="unknown picture extension '.jpg'"):
        fitconnect.render(r, tmp_path / "p.jpg")
    with pytest.raises(ValueError, match="path or format, not both"):
        fitconnect.render(r, tmp_path / "p.png", format="png")
    with pytest.raises(OSError):
        fitconnect.render(r, tmp_path / "no_such_folder" / "p.png")
    with pytest.raises(TypeError, match="result must be a fitconnect.Result"):
        fitconnect.render(np.zeros((3, 2)), tmp_path / "p.png")
    assert list(tmp_path.iterdir()) == []
