/// \file metrics.h
/// \brief Error measures of a reconstruction against a ground truth: the paper's Table 2 measures
/// against an analytic circle (ALGORITHM.md §8), the same against ground-truth polylines in both
/// directions, and the scoring used by `fitconnect eval` (coverage, precision, curve matching,
/// manifold check).
///
/// All reductions run in a fixed order on one thread, so the figures are identical on every run.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fitconnect/errors.h"
#include "fitconnect/types.h"

namespace fitconnect {

/// max, mean and root mean square of a set of (possibly weighted) distances.
struct ErrorStats {
  double max = 0.0;
  double mean = 0.0;
  double rms = 0.0;
  std::uint64_t count = 0;  ///< number of distance samples the figures were taken over
};

/// A ground-truth curve: a polyline, closed (the last point joins the first, not repeated) or open.
struct Polyline {
  std::vector<Point> points;
  bool closed = false;
};

/// The Table 2 step: output edges are sampled every 0.01 (radius units of the unit circle).
inline constexpr double kTable2Step = 0.01;

/// \brief Table 2 input measure: d(s) = | |s - center| - radius | over every sample, unweighted.
ErrorStats circle_error(std::span<const Point> samples, Point center, double radius);

/// \brief Table 2 output measure: every edge p0->p1 of every curve (closed curves include the
/// closing edge) sampled at p0 + j*step*(p1-p0)/|p1-p0|, j = 0 .. floor(|p1-p0|/step) - 1 (the far
/// end excluded, so an edge shorter than `step` contributes nothing), each sample scored by
/// | |x - center| - radius |. The samples are evenly spaced, so the figures are length-weighted.
/// \throw InvalidInput if step <= 0.
ErrorStats curve_circle_error(std::span<const Curve> curves, Point center, double radius,
                              double step = kTable2Step);

/// \brief The exact one-sided maximum output -> circle: per edge max(|p0|-r, |p1|-r, r - dist(c, edge))
/// (ALGORITHM.md §8), taken over all edges of all curves; 0 for no edge.
double curve_circle_exact_max(std::span<const Curve> curves, Point center, double radius);

/// \brief The reverse direction: the circle sampled at arc length `step`, the largest distance of
/// a circle sample to the nearest output edge (or vertex). Infinity when there is no curve.
double circle_to_curves_max(std::span<const Curve> curves, Point center, double radius,
                            double step = kTable2Step);

/// \brief Distance of each sample to the nearest point of the truth polylines (exact
/// point-to-segment distance, grid accelerated), as max, mean, RMS. Infinity if truth is empty.
ErrorStats polyline_error(std::span<const Point> samples, std::span<const Polyline> truth);

/// \brief Table 2 output measure against polylines: the curves' edges sampled by the same rule as
/// curve_circle_error(), each sample scored by its exact distance to the truth polylines.
ErrorStats curve_polyline_error(std::span<const Curve> curves, std::span<const Polyline> truth,
                                double step = kTable2Step);

/// Distances in both directions between output curves and a truth.
struct TwoSidedError {
  ErrorStats output_to_truth;        ///< output edges sampled at `step` (ends included) -> truth
  double truth_to_output_max = 0.0;  ///< truth sampled at `step` -> output; shows a missing piece
  double hausdorff = 0.0;            ///< the larger of output_to_truth.max and truth_to_output_max
};

/// \brief Two-sided distances between curves and truth polylines, both sampled at `step` (each
/// edge split into ceil(len/step) equal pieces, open ends included, length-weighted).
/// \throw InvalidInput if step <= 0.
TwoSidedError two_sided_error(std::span<const Curve> curves, std::span<const Polyline> truth,
                              double step);

/// Options of evaluate().
struct EvalOptions {
  /// Distance within which output and truth count as agreeing (coverage, precision, matching).
  /// 0 = tolerance_fraction times the diagonal of the truth's bounding box.
  double tolerance = 0.0;
  double tolerance_fraction = 0.01;
  /// Sampling step along output edges and truth polylines; 0 = tolerance / 4.
  double step = 0.0;
};

/// How one truth curve was reconstructed.
struct CurveMatch {
  static constexpr std::uint32_t none = 0xffffffffu;
  std::uint32_t truth = 0;       ///< index of the truth curve
  std::uint32_t output = none;   ///< the output curve overlapping it most, or none
  bool truth_closed = false;
  bool output_closed = false;    ///< closed flag of `output` (false when none)
  bool closed_agrees = false;    ///< a match exists and its closed flag equals the truth's
  double truth_length = 0.0;
  double coverage = 0.0;         ///< share of this truth curve within tolerance of any output
  double overlap = 0.0;          ///< length of `output` within tolerance of this truth curve
};

/// The score of a result against a truth, as computed by evaluate().
struct Evaluation {
  double tolerance = 0.0;  ///< the tolerance used (absolute)
  double step = 0.0;       ///< the sampling step used (absolute)
  std::size_t truth_curves = 0;
  std::size_t output_curves = 0;
  std::size_t matched_truth = 0;       ///< truth curves with a matching output curve
  std::size_t unmatched_output = 0;    ///< output curves within tolerance of no truth curve
  std::size_t closed_agreements = 0;   ///< matched truth curves whose closed flag agrees
  std::vector<CurveMatch> matches;     ///< one per truth curve, in truth order
  std::vector<std::uint32_t> output_match;  ///< per output curve: truth curve it overlaps most, or none
  bool manifold = true;        ///< every vertex index appears at most once over all curves
  std::string manifold_problem;  ///< why not, when manifold is false
  TwoSidedError distance;      ///< output <-> truth distances
  double coverage = 0.0;       ///< share of truth length within tolerance of the output
  double precision = 0.0;      ///< share of output length within tolerance of the truth
  double truth_length = 0.0;
  double output_length = 0.0;
};

/// \brief Scores a reconstruction against ground-truth polylines.
///
/// Output curves are matched to truth curves by overlap: output length (sampled at `step`) whose
/// nearest truth point is within tolerance counts for that truth curve; each output curve goes to
/// the truth curve it overlaps most, and each truth curve's match is the output curve overlapping
/// it most. Curves use Curve::points (the positions reconstruct() output).
/// \throw InvalidInput if the truth is empty or has no length, or tolerance/step are negative.
Evaluation evaluate(const Result& result, std::span<const Polyline> truth,
                    const EvalOptions& options = {});

/// The evaluation as a JSON document (object with the fields of Evaluation).
std::string to_json(const Evaluation& evaluation);

/// A short human-readable report of an evaluation, one figure per line.
std::string to_text(const Evaluation& evaluation);

}  // namespace fitconnect
