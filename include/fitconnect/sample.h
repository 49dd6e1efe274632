/// \file sample.h
/// \brief Synthetic inputs with a known truth: shapes (analytic, SVG paths, truth files), their
/// dense ground-truth polylines, local feature size, sampling (count, spacing, ε-sampling), the
/// paper's noise models and outliers, and the truth file that `fitconnect eval` scores against.
///
/// Randomness: one std::mt19937_64 seeded with SampleOptions::seed; doubles are made from the raw
/// engine output ((x >> 11) * 2^-53), never from std distributions, so a seed gives the same points
/// with every standard library.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fitconnect/errors.h"
#include "fitconnect/metrics.h"
#include "fitconnect/types.h"

namespace fitconnect {

/// The shapes sample_shape() knows.
enum class ShapeKind { circle, ellipse, rectangle, rhombus, sine, spiral, svg, polyline };

/// "circle", "ellipse", ...
std::string to_string(ShapeKind kind);
/// Parses a shape name; throws InvalidInput naming the known shapes otherwise.
ShapeKind parse_shape(const std::string& name);

/// A shape and its parameters (each field is used by the shapes named in its comment).
struct ShapeSpec {
  ShapeKind kind = ShapeKind::circle;
  Point center{0, 0};     ///< circle, ellipse, rectangle, rhombus, spiral
  double radius = 1.0;    ///< circle; spiral: outer radius
  double a = 1.0;         ///< ellipse: semi-axis along x
  double b = 0.5;         ///< ellipse: semi-axis along y
  double width = 2.0;     ///< rectangle: side along x; rhombus: diagonal along x
  double height = 1.0;    ///< rectangle: side along y; rhombus: diagonal along y
  double amplitude = 0.1; ///< sine: y = amplitude * (x+1)/2 * sin(2 pi periods (x+1)/2), x in [-1, 1]
  double periods = 5.0;   ///< sine: number of periods over x in [-1, 1]
  double turns = 2.0;     ///< spiral: r = radius * tau, angle = 2 pi turns tau, tau in [0.1, 1]
  std::filesystem::path file;  ///< svg: the SVG file; polyline: a truth file
};

/// The ground truth of a shape: dense polylines (closed flags), and the analytic circle when the
/// shape is one (for the Table 2 measures).
struct GroundTruth {
  std::vector<Polyline> curves;
  bool is_circle = false;
  Point circle_center{0, 0};
  double circle_radius = 0.0;
};

/// \brief The dense ground-truth discretisation of a shape. Corners (rectangle, rhombus, SVG line
/// joins) are vertices; smooth parts use about 4096 points per curve (SVG: per length).
/// \throw InvalidInput for bad parameters or a malformed file; IoError if a file cannot be read.
GroundTruth make_shape(const ShapeSpec& spec);

/// \brief Every path of an SVG document as polylines (M/L/H/V/C/S/Q/T/A/Z, absolute and
/// relative, implicit repeated commands; `transform` on any element, nested). Each subpath is a
/// curve, closed when it ends with Z or returns to its start. Content of defs, clipPath, mask,
/// marker, pattern and symbol is not drawn and is skipped. Coordinates are SVG user units (y down).
/// \param name used in error messages ("NAME: reason")
/// \throw InvalidInput if the document is malformed or holds no path
std::vector<Polyline> parse_svg(std::string_view text, const std::string& name);
/// \brief parse_svg() on a file. \throw IoError if it cannot be read.
std::vector<Polyline> read_svg(const std::filesystem::path& path);

/// \brief Local feature size at every vertex of every curve (same shape as `curves`).
///
/// Computed on a uniform re-discretisation of at most `max_points` points (ALGORITHM.md §8): at
/// each point p with unit normal n, the smallest circle tangent at p through another curve point q
/// has radius |v|^2 / (2 |v.n|), v = q - p, on each side of the curve; its centre is a medial-axis
/// sample. lfs(p) is the distance to the nearest such centre, floored at 1e-4 of the bounding-box
/// diagonal (sharp corners would make it 0) and capped at the diagonal (straight lines), then
/// interpolated along arc length to the vertices.
std::vector<std::vector<double>> local_feature_size(std::span<const Polyline> curves,
                                                    std::size_t max_points = 4000);

/// The paper's noise model or a Gaussian.
enum class NoiseModel {
  paper,  ///< a length uniform in [0, delta] along a uniformly random direction (paper §5)
  gauss,  ///< each coordinate plus a normal deviate of standard deviation delta (Box-Muller)
};
/// How the noise level varies along a curve.
enum class NoiseProfile {
  uniform,  ///< delta everywhere
  /// the paper's circles: level |1 - ((4i/N) mod 2)| for the i-th of a curve's N samples (ordered
  /// along the curve from its start), 1 at the start and halfway (a circle's sides), 0 between.
  varying,
};

/// A length, absolute or relative to the truth's bounding-box diagonal or the local feature size.
struct Amount {
  enum class Unit { absolute, diag, lfs };
  double value = 0.0;
  Unit unit = Unit::absolute;
};
/// Parses "0.05", "0.01diag", "0.33lfs" or "1/3lfs"; throws InvalidInput otherwise.
Amount parse_amount(const std::string& text);
/// The inverse of parse_amount (shortest round-trip form).
std::string to_string(const Amount& amount);

/// How to sample a ground truth. Give one of count, spacing and eps (none: count 100).
struct SampleOptions {
  std::size_t count = 0;   ///< total samples, spread over the curves by length, uniform in arc length
  Amount spacing;          ///< arc-length spacing <= spacing (absolute or relative)
  double eps = 0.0;        ///< ε-sampling: distance between neighbours <= eps * lfs (both ends)
  double jitter = 0.0;     ///< each sample's arc position moves by a uniform [-j/2, j/2] * spacing
  Amount noise;            ///< noise magnitude delta
  NoiseModel noise_model = NoiseModel::paper;
  NoiseProfile noise_profile = NoiseProfile::uniform;
  double outliers = 0.0;   ///< extra points, this fraction of the samples, uniform in the bounding box
  std::uint64_t seed = 1;
  bool ordered = false;    ///< keep the samples in curve order (outliers last); else shuffle
};

/// Sampled points with their provenance.
struct SampleSet {
  std::vector<Point> points;
  /// per point: the truth curve it was sampled from, or CurveMatch::none for an outlier
  std::vector<std::uint32_t> curve;
  std::size_t outliers = 0;
};

/// \brief Samples a ground truth. Order of random draws, per curve then for all: jitter (one per
/// sample), noise (two per sample), outliers (two per outlier), shuffle (one per point).
/// Samples of an analytic circle are put exactly on it before noise.
/// \throw InvalidInput for inconsistent options (several of count/spacing/eps, negative values,
/// more than 50 million points).
SampleSet sample_truth(const GroundTruth& truth, const SampleOptions& options);

/// What a truth file holds: the dense truth and how the samples were made.
struct TruthFile {
  ShapeSpec shape;
  SampleOptions sampling;
  GroundTruth truth;
  std::size_t points = 0;    ///< number of points written (samples + outliers)
  std::size_t outliers = 0;  ///< of which outliers
};

/// The truth file's JSON text (format in docs/toolkit.md).
std::string to_json(const TruthFile& truth);
/// \brief Writes a truth file completely or not at all. \throw IoError on failure.
void write_truth(const std::filesystem::path& path, const TruthFile& truth);
/// \brief Reads a truth file written by write_truth(). \throw IoError, InvalidInput (file: reason).
TruthFile read_truth(const std::filesystem::path& path);

/// \brief Writes points as "x y" lines (17 significant digits), completely or not at all; "-" is
/// stdout. \throw IoError on failure.
void write_points_xy(const std::filesystem::path& path, std::span<const Point> points);

}  // namespace fitconnect
