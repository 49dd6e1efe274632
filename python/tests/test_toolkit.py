"""sample(), read_truth(), Truth, evaluate() and circle_errors(): the toolkit of issue 5 from
Python. Determinism, agreement with the command-line tool byte for byte (FITCONNECT_CLI), scores of
perfect and half-missing results, and clear errors for bad arguments."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import fitconnect
from conftest import circle

CLI = os.environ.get("FITCONNECT_CLI")
DATA = Path(os.environ.get("FITCONNECT_DATA_DIR", "/nonexistent"))


def test_same_seed_gives_same_points_and_truth():
    kw = dict(count=300, noise="0.02diag", outliers=0.1, jitter=0.5, seed=11)
    a = fitconnect.sample("ellipse", **kw)
    b = fitconnect.sample("ellipse", **kw)
    assert np.array_equal(a.points, b.points)
    assert np.array_equal(a.curve, b.curve)
    assert a.truth.to_json() == b.truth.to_json()
    c = fitconnect.sample("ellipse", **{**kw, "seed": 12})
    assert c.points.shape == a.points.shape
    assert not np.array_equal(a.points, c.points)


def test_count_outliers_and_provenance():
    s = fitconnect.sample("rectangle", count=200, outliers=0.25, seed=2)
    assert len(s) == s.points.shape[0] == 250
    assert s.outliers == 50
    assert s.points.dtype == np.float64 and s.points.shape == (250, 2)
    assert (s.curve == -1).sum() == 50 and (s.curve == 0).sum() == 200
    assert not s.points.flags.writeable


def test_ordered_clean_circle_lies_on_the_circle_in_order():
    s = fitconnect.sample("circle", count=64, radius=2.0, center=(1.0, -1.0), ordered=True)
    d = s.points - np.array([1.0, -1.0])
    np.testing.assert_allclose(np.hypot(d[:, 0], d[:, 1]), 2.0, atol=1e-12)
    angles = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    assert np.all(np.diff(angles) > 0)  # one direction around, uniform in arc length
    np.testing.assert_allclose(np.diff(angles), 2 * np.pi / 64, rtol=1e-9)
    assert s.truth.circle == ((1.0, -1.0), 2.0)
    assert s.truth.shape == "circle" and s.truth.closed == [True]


def test_paper_noise_stays_within_delta():
    s = fitconnect.sample("circle", count=500, noise=0.1, seed=5)
    r = np.hypot(s.points[:, 0], s.points[:, 1])
    assert np.all(np.abs(r - 1.0) <= 0.1 + 1e-12)
    assert np.abs(r - 1.0).max() > 0.05  # the noise is really there


def test_truth_write_and_read_round_trip(tmp_path):
    s = fitconnect.sample("sine", count=80, noise=0.01, seed=4)
    path = tmp_path / "truth.json"
    s.truth.write(path)
    assert path.read_text() == s.truth.to_json()
    t = fitconnect.read_truth(path)
    assert t.closed == s.truth.closed == [False]
    for a, b in zip(t.curves, s.truth.curves):
        assert np.array_equal(a, b)
    # The polyline shape re-samples a truth file.
    again = fitconnect.sample("polyline", path, count=80, noise=0.01, seed=4)
    assert again.points.shape == (80, 2)


@pytest.mark.skipif(not CLI, reason="FITCONNECT_CLI not set (the CLI is not built)")
def test_same_bytes_as_the_cli(tmp_path):
    args = ["--count", "150", "--noise", "1/3lfs", "--noise-profile", "varying", "--seed", "9"]
    subprocess.run([CLI, "sample", "ellipse", *args, "-o", str(tmp_path / "p.xy"),
                    "--truth", str(tmp_path / "t.json"), "-q"], check=True)
    s = fitconnect.sample("ellipse", count=150, noise="1/3lfs", noise_profile="varying", seed=9)
    # The CLI writes 17 significant digits: the points round-trip exactly.
    assert np.array_equal(np.loadtxt(tmp_path / "p.xy").reshape(-1, 2), s.points)
    assert (tmp_path / "t.json").read_text() == s.truth.to_json()


@pytest.mark.skipif(not (DATA / "svg" / "blob2.svg").exists(), reason=f"shared data not found at {DATA}")
def test_svg_eps_sampling_reconstructs_one_closed_curve():
    s = fitconnect.sample("svg", DATA / "svg" / "blob2.svg", eps=0.3, noise="1/3lfs", seed=1)
    assert s.truth.shape == "svg" and s.truth.closed == [True]
    r = fitconnect.reconstruct(s.points)
    ev = fitconnect.evaluate(r, s)
    assert ev["truth_curves"] == 1 and ev["output_curves"] == 1
    assert ev["closed_agreements"] == 1
    assert ev["manifold"] is True


def test_evaluate_a_perfect_result_scores_coverage_one():
    s = fitconnect.sample("circle", count=400, seed=1)
    r = fitconnect.reconstruct(s.points)
    ev = fitconnect.evaluate(r, s.truth)
    assert ev["coverage"] == pytest.approx(1.0, abs=1e-9)
    assert ev["precision"] == pytest.approx(1.0, abs=1e-9)
    # 400 chords of the unit circle: sagitta 1 - cos(pi/400) ~ 3e-5.
    assert ev["hausdorff"] < 1e-4
    assert ev["matched_truth"] == 1 and ev["closed_agreements"] == 1 and ev["manifold"]


def test_evaluate_half_a_circle_scores_coverage_one_half():
    s = fitconnect.sample("circle", count=400, ordered=True, seed=1)
    upper = s.points[s.points[:, 1] > 0]
    r = fitconnect.reconstruct(upper, method="hnn-crust")
    ev = fitconnect.evaluate(r, s)
    assert ev["coverage"] == pytest.approx(0.5, abs=0.02)
    assert ev["precision"] == pytest.approx(1.0, abs=1e-9)
    # The bottom point (0, -1) is sqrt(2) from the nearest arc ends (+-1, 0).
    assert ev["truth_to_output_max"] == pytest.approx(np.sqrt(2), abs=0.02)


def test_evaluate_accepts_truth_as_path_arrays_and_sampling(tmp_path):
    s = fitconnect.sample("ellipse", count=200, noise=0.01, seed=3)
    r = fitconnect.reconstruct(s.points)
    s.truth.write(tmp_path / "t.json")
    by_truth = fitconnect.evaluate(r, s.truth)
    assert fitconnect.evaluate(r, s) == by_truth
    assert fitconnect.evaluate(r, tmp_path / "t.json") == by_truth
    assert fitconnect.evaluate(r, str(tmp_path / "t.json")) == by_truth
    assert fitconnect.evaluate(r, list(s.truth.curves), closed=True) == by_truth
    assert fitconnect.evaluate(r, s.truth.curves[0], closed=[True]) == by_truth
    # Open instead of closed: the same geometry but the flag disagrees.
    assert fitconnect.evaluate(r, list(s.truth.curves))["closed_agreements"] == 0


@pytest.mark.skipif(not CLI, reason="FITCONNECT_CLI not set (the CLI is not built)")
def test_evaluate_matches_cli_eval_json(tmp_path):
    s = fitconnect.sample("rhombus", count=150, noise=0.01, seed=6)
    r = fitconnect.reconstruct(s.points)
    fitconnect.write(r, tmp_path / "r.json")
    s.truth.write(tmp_path / "t.json")
    out = subprocess.run([CLI, "eval", str(tmp_path / "r.json"), "--truth", str(tmp_path / "t.json"),
                          "--json", "--tolerance", "0.02"], check=True, capture_output=True, text=True)
    assert json.loads(out.stdout) == fitconnect.evaluate(r, s, tolerance=0.02)


def test_circle_errors_are_the_table2_measures():
    s = fitconnect.sample("circle", count=100, noise=0.25, noise_profile="varying", seed=2)
    r = fitconnect.reconstruct(s.points)
    e = fitconnect.circle_errors(r)
    d = np.abs(np.hypot(s.points[:, 0], s.points[:, 1]) - 1.0)
    assert e["input"]["max"] == pytest.approx(d.max(), rel=1e-12)
    assert e["input"]["mean"] == pytest.approx(d.mean(), rel=1e-12)
    assert e["input"]["rms"] == pytest.approx(np.sqrt((d * d).mean()), rel=1e-12)
    assert e["input"]["count"] == 100
    assert 0 < e["output"]["max"] <= e["output_exact_max"] + 1e-12
    assert e["output"]["count"] > 0


def test_circle_errors_of_a_clean_circle_are_tiny():
    r = fitconnect.reconstruct(circle(200))
    e = fitconnect.circle_errors(r, (0.0, 0.0), 1.0)
    assert e["input"]["max"] < 1e-12
    assert e["output_exact_max"] < 2e-4 and e["circle_to_output_max"] < 2e-4


@pytest.mark.parametrize(
    "call, error, message",
    [
        (lambda: fitconnect.sample("hexagon"), ValueError, "unknown shape 'hexagon'"),
        (lambda: fitconnect.sample(3), TypeError, "shape must be a str"),
        (lambda: fitconnect.sample("svg"), ValueError, "needs a file"),
        (lambda: fitconnect.sample("circle", "x.svg"), ValueError, "takes no file"),
        (lambda: fitconnect.sample("circle", count=10, eps=0.3), ValueError, "only one of count, spacing and eps"),
        (lambda: fitconnect.sample("circle", count=0), ValueError, "count must be in"),
        (lambda: fitconnect.sample("circle", count=2.5), TypeError, "count must be an int"),
        (lambda: fitconnect.sample("circle", count=True), TypeError, "count must be an int"),
        (lambda: fitconnect.sample("circle", noise=-0.1), ValueError, "noise must be >= 0"),
        (lambda: fitconnect.sample("circle", noise=float("nan")), ValueError, "noise must be finite"),
        (lambda: fitconnect.sample("circle", noise="0.3parsec"), ValueError, "bad amount '0.3parsec'"),
        (lambda: fitconnect.sample("circle", spacing="0.1lfs"), ValueError, "use eps"),
        (lambda: fitconnect.sample("circle", eps=0), ValueError, "eps must be positive"),
        (lambda: fitconnect.sample("circle", jitter=2), ValueError, "jitter must be <= 1"),
        (lambda: fitconnect.sample("circle", seed=-1), ValueError, "seed must be in"),
        (lambda: fitconnect.sample("circle", noise_model="laplace"), ValueError, "unknown noise_model"),
        (lambda: fitconnect.sample("circle", noise_profile="wavy"), ValueError, "unknown noise_profile"),
        (lambda: fitconnect.sample("circle", radius=0), ValueError, "radius must be positive"),
        (lambda: fitconnect.sample("ellipse", semi_axes=(1,)), TypeError, "semi_axes must be a pair"),
        (lambda: fitconnect.sample("circle", ordered="yes"), TypeError, "ordered must be a bool"),
        (lambda: fitconnect.sample("svg", "/nonexistent/x.svg"), OSError, "cannot open SVG file"),
        (lambda: fitconnect.read_truth("/nonexistent/t.json"), OSError, "cannot open truth file"),
    ],
)
def test_bad_sample_arguments_raise_clear_errors(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_bad_evaluate_arguments_raise_clear_errors(tmp_path):
    s = fitconnect.sample("circle", count=50)
    r = fitconnect.reconstruct(s.points)
    with pytest.raises(TypeError, match="result must be a fitconnect.Result"):
        fitconnect.evaluate(s, s)
    with pytest.raises(TypeError, match="truth must be a Truth"):
        fitconnect.evaluate(r, 42)
    with pytest.raises(ValueError, match="truth has no curve"):
        fitconnect.evaluate(r, [])
    with pytest.raises(ValueError, match=r"truth\[0\] has 1 point"):
        fitconnect.evaluate(r, [[[0.0, 0.0]]])
    with pytest.raises(ValueError, match=r"truth\[0\] must have shape \(N, 2\)"):
        fitconnect.evaluate(r, [np.zeros((5, 3))])
    with pytest.raises(ValueError, match="NaN or infinite"):
        fitconnect.evaluate(r, [[[0.0, 0.0], [np.nan, 1.0]]])
    with pytest.raises(ValueError, match="one bool per curve"):
        fitconnect.evaluate(r, list(s.truth.curves), closed=[True, False])
    with pytest.raises(ValueError, match="closed= is only for"):
        fitconnect.evaluate(r, s, closed=True)
    with pytest.raises(ValueError, match="tolerance must be positive"):
        fitconnect.evaluate(r, s, tolerance=0)
    (tmp_path / "bad.json").write_text('{"format": "fitconnect", "version": 1}')
    with pytest.raises(ValueError, match="not a fitconnect truth file"):
        fitconnect.evaluate(r, tmp_path / "bad.json")


def test_ref_blend_reaches_the_core_and_is_checked():
    # A noisy open sine: its ends grow over the bends and are linked with fits of most of the
    # curve. Local blending (the default) leaves those fits out and stays on the truth; REF's
    # blend (ref_blend=True) flattens the sine. The curves are the same, only positions move.
    s = fitconnect.sample("sine", count=500, noise=0.002, seed=1)
    local = fitconnect.reconstruct(s.points)
    ref = fitconnect.reconstruct(s.points, ref_blend=True)
    assert [list(c.indices) for c in local.curves] == [list(c.indices) for c in ref.curves]
    ev_local, ev_ref = fitconnect.evaluate(local, s), fitconnect.evaluate(ref, s)
    assert ev_local["output_to_truth"]["rms"] < 0.002 < 0.005 < ev_ref["output_to_truth"]["rms"]
    assert ev_local["precision"] > 0.999 > 0.95 > ev_ref["precision"]
    with pytest.raises(TypeError, match="ref_blend must be a bool"):
        fitconnect.reconstruct(s.points, ref_blend=1)
