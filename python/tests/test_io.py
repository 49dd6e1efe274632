"""read_points(), write() and Result.to_json(): files round-trip, and the JSON is byte for byte
what the command-line tool writes for the same input (FITCONNECT_CLI names the binary; ctest
sets it whenever the CLI is built)."""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import fitconnect
from conftest import circle, ellipse

CLI = os.environ.get("FITCONNECT_CLI")


def noisy_two_curves():
    """A circle and an ellipse, shuffled, with deterministic (non-RNG) perturbations."""
    p = np.vstack([circle(150, r=1.0), ellipse(200, 2.0, 0.7, c=(4.0, 0.5))])
    k = np.arange(len(p))
    p += 1e-3 * np.c_[np.sin(7.3 * k), np.cos(5.1 * k)]
    return p[np.argsort(np.sin(k * 12.9898) * 43758.5453 % 1)]


def save_xy(points, path):
    # %.17g round-trips every double exactly, so the CLI and Python see identical inputs.
    np.savetxt(path, points, fmt="%.17g", header="x y")


def mask_seconds(text):
    """Wall times (the total and its split by phase) are the only fields that legitimately differ
    between two runs."""
    text = re.sub(r'"seconds":[-+0-9.eE]+', '"seconds":0', text)
    return re.sub(r'"phases":\{[^}]*\}', '"phases":{}', text)


def assert_same_text(ours, theirs):
    """Equality of two long JSON texts, reported as the first difference: pytest's own diff of two
    100 kB one-line strings takes minutes (a stale module against a fresh CLI took ten)."""
    if ours == theirs:
        return
    at = next((i for i, (a, b) in enumerate(zip(ours, theirs)) if a != b),
              min(len(ours), len(theirs)))
    lo, hi = max(0, at - 60), at + 60
    raise AssertionError(f"texts differ at offset {at} (lengths {len(ours)}, {len(theirs)}): "
                         f"...{ours[lo:hi]!r} vs ...{theirs[lo:hi]!r}")


def test_read_points_round_trips_text_exactly(tmp_path):
    p = noisy_two_curves()
    save_xy(p, tmp_path / "in.xy")
    read = fitconnect.read_points(tmp_path / "in.xy")
    assert read.dtype == np.float64 and read.shape == p.shape and read.flags.c_contiguous
    np.testing.assert_array_equal(read, p)
    np.testing.assert_array_equal(fitconnect.read_points(str(tmp_path / "in.xy")), p)


def test_read_points_errors(tmp_path):
    with pytest.raises(OSError, match="missing.xy"):
        fitconnect.read_points(tmp_path / "missing.xy")
    bad = tmp_path / "bad.xy"
    bad.write_text("0 0\n1 1\n2 oops\n")
    with pytest.raises(ValueError, match="bad.xy:3"):
        fitconnect.read_points(bad)
    empty = tmp_path / "empty.xy"
    empty.write_text("# nothing\n")
    with pytest.raises(ValueError):
        fitconnect.read_points(empty)
    with pytest.raises(TypeError, match="path must be a str or os.PathLike"):
        fitconnect.read_points(3)


@pytest.mark.parametrize("details", [False, True])
def test_write_json_is_to_json_and_parses(tmp_path, method, details):
    p = noisy_two_curves()
    result = fitconnect.reconstruct(p, method=method)
    fitconnect.write(result, tmp_path / "out.json", details=details)
    text = (tmp_path / "out.json").read_text()
    assert text == result.to_json(details=details)
    doc = json.loads(text)
    assert doc["input_count"] == len(p)
    assert [c["indices"] for c in doc["curves"]] == [c.indices.tolist() for c in result.curves]
    assert doc["removed"] == result.removed.tolist()
    assert doc["stats"]["method"] == method
    assert ("samples" in doc) == details


def test_write_every_format_and_its_errors(tmp_path):
    result = fitconnect.reconstruct(circle(60), method="hnn-crust")
    for ext in ("json", "obj", "xy", "svg", "geojson"):
        fitconnect.write(result, tmp_path / f"out.{ext}")
        assert (tmp_path / f"out.{ext}").stat().st_size > 0, ext
    fitconnect.write(result, tmp_path / "curves.txt", format="svg")
    assert "<svg" in (tmp_path / "curves.txt").read_text()
    with pytest.raises(ValueError):
        fitconnect.write(result, tmp_path / "out.unknown")
    with pytest.raises(ValueError, match="unknown format 'png'"):
        fitconnect.write(result, tmp_path / "out.json", format="png")
    with pytest.raises(OSError):
        fitconnect.write(result, tmp_path / "no" / "such" / "folder" / "out.json")
    assert not (tmp_path / "no").exists()
    with pytest.raises(TypeError, match="result must be a fitconnect.Result"):
        fitconnect.write({"curves": []}, tmp_path / "out.json")


def run_cli(*args):
    if not CLI:
        pytest.skip("FITCONNECT_CLI not set (the ctest entry sets it when the CLI is built)")
    assert Path(CLI).is_file(), f"FITCONNECT_CLI={CLI} does not exist"
    run = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    return run


@pytest.mark.parametrize("details", [False, True])
@pytest.mark.parametrize("denoise", [True, False])
def test_to_json_matches_the_cli_byte_for_byte(tmp_path, method, details, denoise):
    p = noisy_two_curves()
    save_xy(p, tmp_path / "in.xy")
    args = ["reconstruct", tmp_path / "in.xy", "-o", tmp_path / "cli.json", "--method", method]
    args += ["--details"] if details else []
    args += [] if denoise else ["--no-denoise"]
    run_cli(*args)
    cli = (tmp_path / "cli.json").read_text()
    result = fitconnect.reconstruct(fitconnect.read_points(tmp_path / "in.xy"), method=method,
                                    denoise=denoise)
    ours = result.to_json(details=details)
    assert re.search(r'"seconds":[-+0-9.eE]+', ours)
    assert_same_text(mask_seconds(ours), mask_seconds(cli))
    # And Python's own array, not re-read from the file, gives the same bytes.
    direct = fitconnect.reconstruct(p, method=method, denoise=denoise).to_json(details=details)
    assert_same_text(mask_seconds(direct), mask_seconds(cli))
