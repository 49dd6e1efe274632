"""examples/python/reconstruct_and_plot.py runs headless and writes a real picture."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from conftest import fitconnect_available

EXAMPLES = Path(os.environ.get("FITCONNECT_EXAMPLES_DIR",
                               Path(__file__).resolve().parents[2] / "examples" / "python"))


def test_reconstruct_and_plot_writes_a_non_trivial_png(tmp_path):
    import matplotlib.image

    png = tmp_path / "plot.png"
    method = "fitconnect" if fitconnect_available() else "hnn-crust"
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    run = subprocess.run(
        [sys.executable, str(EXAMPLES / "reconstruct_and_plot.py"), str(png), "--method", method],
        env=env, capture_output=True, text=True, timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert "fitconnect.Result" in run.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(png)
    assert image.shape[:2] == (600, 600)
    # Non-trivial: many distinct colours (points, curves, legend), not a blank canvas.
    colours = np.unique(image.reshape(-1, image.shape[-1]), axis=0)
    assert len(colours) > 50
    white = np.all(image[..., :3] > 0.99, axis=-1).mean()
    assert 0.3 < white < 0.995


def _example_module():
    """The example script as a module (for its noisy_shape()); skips without the built module."""
    if not fitconnect_available():
        import pytest
        pytest.skip("the fitconnect module is not built")
    import importlib.util

    spec = importlib.util.spec_from_file_location("example", EXAMPLES / "reconstruct_and_plot.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    return example


def test_the_examples_shape_gives_a_closed_flower_and_an_open_arc():
    example = _example_module()
    import fitconnect

    points = example.noisy_shape()  # 400 flower samples, 120 arc samples, 12 outliers
    result = fitconnect.reconstruct(points)
    sizes = sorted(((len(c.indices), bool(c.closed)) for c in result.curves), reverse=True)
    # The flower is one closed curve, the arc one open curve; most samples are on them.
    assert sizes[0][1] and sizes[0][0] >= 250, sizes
    assert not sizes[1][1] and sizes[1][0] >= 80, sizes
    # The flower's vertices all lie within its petals' reach (1.25 plus the noise), the open
    # curve's nearly all on the arc (y >= 1.13; an end may take an outlier).
    arc = result.curves[[len(c.indices) for c in result.curves].index(sizes[1][0])]
    flower = result.curves[[len(c.indices) for c in result.curves].index(sizes[0][0])]
    assert np.all(np.hypot(points[flower.indices, 0], points[flower.indices, 1]) < 1.4)
    assert np.mean(points[arc.indices, 1] > 0.9) > 0.9


def _apart(result, points, arc_radius):
    """The flower is one closed curve of 200 vertices or more, all of them within the petals'
    reach, the arc one open curve of 50 or more, all of them on the arc, each with at most two of
    the example's outliers; no other curve has 20 vertices."""
    radius = np.hypot(points[:, 0], points[:, 1])
    on_flower = radius < 1.4
    on_arc = np.abs(np.hypot(points[:, 0], points[:, 1] + 0.4) - arc_radius) < 0.1
    flowers = arcs = 0
    for c in result.curves:
        m = len(c.indices)
        if m < 20:
            continue
        if c.closed and m >= 200 and np.count_nonzero(~on_flower[c.indices]) <= 2:
            flowers += 1
        elif not c.closed and m >= 50 and np.count_nonzero(~on_arc[c.indices]) <= 2:
            arcs += 1
        else:
            return False
    return flowers == 1 and arcs == 1


def test_ref_end_fits_reaches_the_core_and_is_checked():
    # With the arc close to the petals (radius 2.0), an arc end's fit grows until it conforms
    # across the flower, and REF's rule links it there and cuts the flower; the default does not
    # take a fit that much noisier than the end's last conforming one (seeds 2018-2037: both
    # curves right 15 times, 5 with REF's rule).
    example = _example_module()
    import pytest
    import fitconnect

    apart = apart_ref = 0
    for seed in range(2018, 2038):
        points = example.noisy_shape(seed, 2.0)
        apart += _apart(fitconnect.reconstruct(points), points, 2.0)
        apart_ref += _apart(fitconnect.reconstruct(points, ref_end_fits=True), points, 2.0)
    assert apart >= 13 and apart_ref <= 7, (apart, apart_ref)
    with pytest.raises(TypeError, match="ref_end_fits must be a bool"):
        fitconnect.reconstruct(points, ref_end_fits=1)
