#!/usr/bin/env python3
"""Reconstructs a noisy sampled shape with fitconnect and plots the result to a PNG.

    PYTHONPATH=build/python python3 examples/python/reconstruct_and_plot.py out.png

The shape, a flower-like closed curve plus an open arc, is sampled in NumPy with a seeded
generator, each sample moved by up to 1% of the shape's size (the paper's noise model), and a
few outliers are sprinkled around. The plot shows the input, the curves (closed ones filled
lightly) and the removed samples. Needs matplotlib; renders headless (Agg backend).

`--arc-radius 1.9` brings the arc within a few sample spacings of the petals and shows the known
limitation of open curves (README, "Known limitations"): the arc's ends keep growing their
neighbourhoods, one of them links into the flower, and the flower is cut. With the authors' rule
for such ends (`ref_end_fits=True`) this happens already at 2.2, where the two are joined into
one open curve.
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")  # headless: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fitconnect  # noqa: E402


def noisy_shape(seed: int = 2018, arc_radius: float = 2.6) -> np.ndarray:
    """An (N, 2) array: a noisy five-petal closed curve, a noisy open arc and a few outliers."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, 400))
    r = 1.0 + 0.25 * np.cos(5 * t)
    flower = np.c_[r * np.cos(t), r * np.sin(t)]
    s = np.sort(rng.uniform(0.2 * np.pi, 0.8 * np.pi, 120))
    arc = np.c_[arc_radius * np.cos(s), arc_radius * np.sin(s) - 0.4]
    points = np.vstack([flower, arc])
    # Noise: a length uniform in [0, delta] along a uniformly random direction.
    delta = 0.01 * np.ptp(points, axis=0).max()
    length = rng.uniform(0, delta, len(points))
    angle = rng.uniform(0, 2 * np.pi, len(points))
    points += np.c_[length * np.cos(angle), length * np.sin(angle)]
    outliers = rng.uniform(-2.5, 2.5, (12, 2))
    return rng.permutation(np.vstack([points, outliers]))


def plot(points: np.ndarray, result: fitconnect.Result, path: str) -> None:
    """Draws the input points, the reconstructed curves and the removed samples to `path`."""
    fig, ax = plt.subplots(figsize=(6, 6), dpi=100)
    ax.scatter(points[:, 0], points[:, 1], s=4, color="0.6", label="input", zorder=1)
    for k, curve in enumerate(result.curves):  # one colour per curve
        xy = curve.points
        if curve.closed:
            xy = np.vstack([xy, xy[:1]])
            ax.fill(xy[:, 0], xy[:, 1], alpha=0.08, color=f"C{k % 10}")
        ax.plot(xy[:, 0], xy[:, 1], lw=1.5, color=f"C{k % 10}", zorder=2)
    closed = sum(curve.closed for curve in result.curves)
    ax.plot([], [], lw=1.5, color="C0",
            label=f"{len(result.curves)} curves ({closed} closed, {len(result.curves) - closed} open)")
    removed = points[result.removed]
    ax.scatter(removed[:, 0], removed[:, 1], s=12, marker="x", color="crimson",
               label=f"removed ({len(removed)})", zorder=3)
    ax.set_aspect("equal")
    ax.set_title(f"fitconnect {fitconnect.__version__}: {result.stats['method']}")
    ax.legend(loc="lower left", fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("png", help="output PNG file")
    parser.add_argument("--method", default="fitconnect", choices=fitconnect.METHODS)
    parser.add_argument("--seed", type=int, default=2018, help="seed of the sampled shape")
    parser.add_argument("--arc-radius", type=float, default=2.6,
                        help="radius of the open arc (the flower's petals reach 1.25; at 1.9 an "
                             "arc end grows into the flower, a known limitation)")
    args = parser.parse_args()
    points = noisy_shape(args.seed, args.arc_radius)
    result = fitconnect.reconstruct(points, method=args.method)
    plot(points, result, args.png)
    print(f"{result!r} -> {args.png}")


if __name__ == "__main__":
    main()
