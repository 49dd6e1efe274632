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
