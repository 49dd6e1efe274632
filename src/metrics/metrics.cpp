// Error measures against analytic circles and ground-truth polylines (ALGORITHM.md §8, Table 2),
// and the scoring of `fitconnect eval`.
#include "fitconnect/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "fitconnect/errors.h"
#include "metrics/segment_index.h"

namespace fitconnect {
namespace {

using detail::distance;
using detail::operator+;
using detail::operator-;
using detail::operator*;
using detail::SegmentIndex;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Accumulates weighted distances in call order (deterministic).
struct Accumulator {
  double max = 0, sum = 0, sum2 = 0, weight = 0;
  std::uint64_t count = 0;
  void add(double d, double w = 1.0) {
    max = std::max(max, d);
    sum += w * d;
    sum2 += w * d * d;
    weight += w;
    ++count;
  }
  [[nodiscard]] ErrorStats stats() const {
    if (count == 0) return {};
    if (!(weight > 0)) return {max, 0.0, 0.0, count};
    return {max, sum / weight, std::sqrt(sum2 / weight), count};
  }
};

void check_step(double step) {
  if (!(step > 0) || !std::isfinite(step))
    throw InvalidInput("metrics: the sampling step must be positive (got " + std::to_string(step) + ")");
}

std::size_t edge_count(std::size_t n, bool closed) {
  if (n < 2) return 0;
  return closed ? n : n - 1;
}

/// Calls f(x) for the Table 2 samples of every edge: j = 0 .. floor(|e|/step) - 1, far end excluded.
template <class F>
void table2_samples(std::span<const Curve> curves, double step, F&& f) {
  for (const Curve& c : curves) {
    const auto& p = c.points;
    for (std::size_t e = 0, m = edge_count(p.size(), c.closed); e < m; ++e) {
      const Point p0 = p[e], p1 = p[(e + 1) % p.size()];
      const double len = distance(p0, p1);
      if (!(len > 0)) continue;
      const auto n = static_cast<std::size_t>(std::floor(len / step));
      const Point dir = (1.0 / len) * (p1 - p0);
      for (std::size_t j = 0; j < n; ++j) f(p0 + (static_cast<double>(j) * step) * dir);
    }
  }
}

/// Calls f(x, weight, curve) for evenly spaced samples of a polyline: each edge split into
/// ceil(len/step) equal pieces, a sample at the start of each piece weighted by the piece length;
/// an open polyline adds its last vertex with weight 0 (so the end is checked but not counted).
template <class F>
void even_samples(const std::vector<Point>& p, bool closed, double step, F&& f) {
  if (p.size() == 1) {
    f(p[0], 0.0);
    return;
  }
  for (std::size_t e = 0, m = edge_count(p.size(), closed); e < m; ++e) {
    const Point p0 = p[e], p1 = p[(e + 1) % p.size()];
    const double len = distance(p0, p1);
    const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / step)));
    for (std::size_t j = 0; j < n; ++j)
      f(p0 + (static_cast<double>(j) / static_cast<double>(n)) * (p1 - p0), len / static_cast<double>(n));
  }
  if (!closed && !p.empty()) f(p.back(), 0.0);
}

double polyline_length(const std::vector<Point>& p, bool closed) {
  double l = 0;
  for (std::size_t e = 0, m = edge_count(p.size(), closed); e < m; ++e)
    l += distance(p[e], p[(e + 1) % p.size()]);
  return l;
}

/// A grid over the edges of polylines, remembering which polyline each edge belongs to. A
/// single-point polyline becomes one zero-length edge so that it still has a distance.
struct EdgeSet {
  SegmentIndex grid;
  std::vector<std::uint32_t> owner;
};

template <class Range, class GetPoints, class GetClosed>
EdgeSet make_edges(const Range& curves, GetPoints points_of, GetClosed closed_of) {
  std::vector<Point> a, b;
  EdgeSet set;
  std::uint32_t index = 0;
  for (const auto& c : curves) {
    const std::vector<Point>& p = points_of(c);
    if (p.size() == 1) {
      a.push_back(p[0]), b.push_back(p[0]), set.owner.push_back(index);
    }
    for (std::size_t e = 0, m = edge_count(p.size(), closed_of(c)); e < m; ++e) {
      a.push_back(p[e]), b.push_back(p[(e + 1) % p.size()]), set.owner.push_back(index);
    }
    ++index;
  }
  set.grid = SegmentIndex(std::move(a), std::move(b));
  return set;
}

EdgeSet truth_edges(std::span<const Polyline> truth) {
  return make_edges(truth, [](const Polyline& l) -> const std::vector<Point>& { return l.points; },
                    [](const Polyline& l) { return l.closed; });
}
EdgeSet curve_edges(std::span<const Curve> curves) {
  return make_edges(curves, [](const Curve& c) -> const std::vector<Point>& { return c.points; },
                    [](const Curve& c) { return c.closed; });
}

}  // namespace

ErrorStats circle_error(std::span<const Point> samples, Point center, double radius) {
  Accumulator acc;
  for (Point s : samples) acc.add(std::abs(distance(s, center) - radius));
  return acc.stats();
}

ErrorStats curve_circle_error(std::span<const Curve> curves, Point center, double radius, double step) {
  check_step(step);
  Accumulator acc;
  table2_samples(curves, step, [&](Point x) { acc.add(std::abs(distance(x, center) - radius)); });
  return acc.stats();
}

double curve_circle_exact_max(std::span<const Curve> curves, Point center, double radius) {
  double best = 0;
  for (const Curve& c : curves) {
    const auto& p = c.points;
    for (std::size_t e = 0, m = edge_count(p.size(), c.closed); e < m; ++e) {
      const Point p0 = p[e], p1 = p[(e + 1) % p.size()];
      // |x - c| is convex along the edge: its maximum is at an end, its minimum is the distance of
      // the centre to the segment; the error | |x-c| - r | peaks at one of those.
      const double inner = detail::point_segment(center, p0, p1).distance;
      best = std::max({best, distance(p0, center) - radius, distance(p1, center) - radius, radius - inner});
    }
  }
  return best;
}

double circle_to_curves_max(std::span<const Curve> curves, Point center, double radius, double step) {
  check_step(step);
  const EdgeSet edges = curve_edges(curves);
  if (edges.grid.size() == 0) return kInf;
  const auto n = std::max<std::size_t>(8, static_cast<std::size_t>(std::ceil(2 * std::numbers::pi * radius / step)));
  double best = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const Point x{center.x + radius * std::cos(a), center.y + radius * std::sin(a)};
    best = std::max(best, edges.grid.nearest(x).distance);
  }
  return best;
}

ErrorStats polyline_error(std::span<const Point> samples, std::span<const Polyline> truth) {
  const EdgeSet edges = truth_edges(truth);
  Accumulator acc;
  for (Point s : samples) acc.add(edges.grid.nearest(s).distance);
  return acc.stats();
}

ErrorStats curve_polyline_error(std::span<const Curve> curves, std::span<const Polyline> truth, double step) {
  check_step(step);
  const EdgeSet edges = truth_edges(truth);
  Accumulator acc;
  table2_samples(curves, step, [&](Point x) { acc.add(edges.grid.nearest(x).distance); });
  return acc.stats();
}

TwoSidedError two_sided_error(std::span<const Curve> curves, std::span<const Polyline> truth, double step) {
  check_step(step);
  TwoSidedError out;
  const EdgeSet t = truth_edges(truth);
  const EdgeSet o = curve_edges(curves);
  Accumulator fwd;
  for (const Curve& c : curves)
    even_samples(c.points, c.closed, step, [&](Point x, double w) { fwd.add(t.grid.nearest(x).distance, w); });
  out.output_to_truth = fwd.stats();
  if (o.grid.size() == 0 && t.grid.size() == 0) out.output_to_truth = {};
  double rev = 0;
  for (const Polyline& l : truth)
    even_samples(l.points, l.closed, step, [&](Point x, double) { rev = std::max(rev, o.grid.nearest(x).distance); });
  out.truth_to_output_max = rev;
  out.hausdorff = std::max(out.output_to_truth.max, rev);
  return out;
}

Evaluation evaluate(const Result& result, std::span<const Polyline> truth, const EvalOptions& options) {
  if (!(options.tolerance >= 0) || !(options.step >= 0) || !(options.tolerance_fraction >= 0))
    throw InvalidInput("eval: tolerance, tolerance fraction and step must not be negative");
  Evaluation ev;
  ev.truth_curves = truth.size();
  ev.output_curves = result.curves.size();
  double xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
  for (const Polyline& l : truth) {
    for (Point p : l.points) {
      xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
      ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    }
    ev.truth_length += polyline_length(l.points, l.closed);
  }
  if (truth.empty() || !(ev.truth_length > 0))
    throw InvalidInput("eval: the truth has no curve of positive length");
  const double diag = std::hypot(xmax - xmin, ymax - ymin);
  ev.tolerance = options.tolerance > 0 ? options.tolerance : options.tolerance_fraction * diag;
  if (!(ev.tolerance > 0)) throw InvalidInput("eval: the tolerance must be positive");
  ev.step = options.step > 0 ? options.step : ev.tolerance / 4;

  // Manifold check: each input index on at most one curve, at most once.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> seen;  // (index, curve)
  for (std::uint32_t c = 0; c < result.curves.size(); ++c) {
    const Curve& curve = result.curves[c];
    if (curve.points.size() != curve.indices.size() && ev.manifold) {
      ev.manifold = false;
      ev.manifold_problem = "curve " + std::to_string(c) + " has " + std::to_string(curve.points.size()) +
                            " points but " + std::to_string(curve.indices.size()) + " indices";
    }
    for (std::uint32_t i : curve.indices) seen.emplace_back(i, c);
  }
  std::sort(seen.begin(), seen.end());
  for (std::size_t k = 1; k < seen.size() && ev.manifold; ++k)
    if (seen[k].first == seen[k - 1].first) {
      ev.manifold = false;
      ev.manifold_problem = "vertex " + std::to_string(seen[k].first) +
                            (seen[k].second == seen[k - 1].second
                                 ? " appears twice on curve " + std::to_string(seen[k].second)
                                 : " is on curves " + std::to_string(seen[k - 1].second) + " and " +
                                       std::to_string(seen[k].second));
    }

  const std::span<const Curve> curves(result.curves);
  ev.distance = two_sided_error(curves, truth, ev.step);
  const EdgeSet t = truth_edges(truth);
  const EdgeSet o = curve_edges(curves);

  // Precision and overlap: output samples within tolerance of truth, credited to the nearest
  // truth curve.
  const std::size_t nt = truth.size(), no = curves.size();
  std::vector<double> overlap(nt * no, 0.0);  // [output * nt + truth]
  double precise = 0;
  for (std::size_t c = 0; c < no; ++c) {
    ev.output_length += polyline_length(curves[c].points, curves[c].closed);
    even_samples(curves[c].points, curves[c].closed, ev.step, [&](Point x, double w) {
      const auto r = t.grid.nearest(x);
      if (r.distance <= ev.tolerance) {
        precise += w;
        overlap[c * nt + t.owner[r.segment]] += w;
      }
    });
  }
  ev.precision = ev.output_length > 0 ? precise / ev.output_length : 0.0;

  // Coverage: truth samples within tolerance of any output.
  double covered_total = 0;
  ev.matches.resize(nt);
  for (std::size_t k = 0; k < nt; ++k) {
    CurveMatch& m = ev.matches[k];
    m.truth = static_cast<std::uint32_t>(k);
    m.truth_closed = truth[k].closed;
    m.truth_length = polyline_length(truth[k].points, truth[k].closed);
    double covered = 0;
    even_samples(truth[k].points, truth[k].closed, ev.step, [&](Point x, double w) {
      if (o.grid.nearest(x).distance <= ev.tolerance) covered += w;
    });
    m.coverage = m.truth_length > 0 ? covered / m.truth_length : 0.0;
    covered_total += covered;
    for (std::size_t c = 0; c < no; ++c) {
      const double v = overlap[c * nt + k];
      if (v > m.overlap) m.overlap = v, m.output = static_cast<std::uint32_t>(c);
    }
    if (m.output != CurveMatch::none) {
      m.output_closed = curves[m.output].closed;
      m.closed_agrees = m.output_closed == m.truth_closed;
      ++ev.matched_truth;
      if (m.closed_agrees) ++ev.closed_agreements;
    }
  }
  ev.coverage = covered_total / ev.truth_length;
  ev.output_match.assign(no, CurveMatch::none);
  for (std::size_t c = 0; c < no; ++c) {
    double best = 0;
    for (std::size_t k = 0; k < nt; ++k)
      if (overlap[c * nt + k] > best) best = overlap[c * nt + k], ev.output_match[c] = static_cast<std::uint32_t>(k);
    if (ev.output_match[c] == CurveMatch::none) ++ev.unmatched_output;
  }
  return ev;
}

namespace {
nlohmann::json stats_json(const ErrorStats& s) {
  return {{"max", s.max}, {"mean", s.mean}, {"rms", s.rms}, {"count", s.count}};
}
// JSON has no infinity; an empty side reports null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

std::string to_json(const Evaluation& ev) {
  nlohmann::json j;
  j["tolerance"] = ev.tolerance;
  j["step"] = ev.step;
  j["truth_curves"] = ev.truth_curves;
  j["output_curves"] = ev.output_curves;
  j["matched_truth"] = ev.matched_truth;
  j["unmatched_output"] = ev.unmatched_output;
  j["closed_agreements"] = ev.closed_agreements;
  j["manifold"] = ev.manifold;
  if (!ev.manifold) j["manifold_problem"] = ev.manifold_problem;
  nlohmann::json d = stats_json(ev.distance.output_to_truth);
  for (const char* k : {"max", "mean", "rms"}) d[k] = number(d[k].get<double>());
  j["output_to_truth"] = d;
  j["truth_to_output_max"] = number(ev.distance.truth_to_output_max);
  j["hausdorff"] = number(ev.distance.hausdorff);
  j["coverage"] = ev.coverage;
  j["precision"] = ev.precision;
  j["truth_length"] = ev.truth_length;
  j["output_length"] = ev.output_length;
  auto idx = [](std::uint32_t v) { return v == CurveMatch::none ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json ms = nlohmann::json::array();
  for (const CurveMatch& m : ev.matches)
    ms.push_back({{"truth", m.truth}, {"output", idx(m.output)}, {"truth_closed", m.truth_closed},
                  {"output_closed", m.output_closed}, {"closed_agrees", m.closed_agrees},
                  {"truth_length", m.truth_length}, {"coverage", m.coverage}, {"overlap", m.overlap}});
  j["matches"] = ms;
  nlohmann::json om = nlohmann::json::array();
  for (std::uint32_t v : ev.output_match) om.push_back(idx(v));
  j["output_match"] = om;
  return j.dump(2) + "\n";
}

std::string to_text(const Evaluation& ev) {
  std::ostringstream s;
  s.precision(6);
  s << "curves:            " << ev.output_curves << " found, " << ev.truth_curves << " true, "
    << ev.matched_truth << " matched, " << ev.unmatched_output << " unmatched output\n";
  s << "open/closed:       " << ev.closed_agreements << " of " << ev.matched_truth << " matched curves agree\n";
  s << "manifold:          " << (ev.manifold ? "yes" : "no: " + ev.manifold_problem) << "\n";
  const auto& d = ev.distance;
  s << "output -> truth:   max " << d.output_to_truth.max << "  mean " << d.output_to_truth.mean << "  rms "
    << d.output_to_truth.rms << "\n";
  s << "truth -> output:   max " << d.truth_to_output_max << "  (Hausdorff " << d.hausdorff << ")\n";
  s << "coverage:          " << ev.coverage << "\n";
  s << "precision:         " << ev.precision << "\n";
  s << "tolerance:         " << ev.tolerance << " (step " << ev.step << ")\n";
  for (const CurveMatch& m : ev.matches) {
    s << "  truth " << m.truth << (m.truth_closed ? " closed" : " open") << ": ";
    if (m.output == CurveMatch::none)
      s << "no match";
    else
      s << "output " << m.output << (m.output_closed ? " closed" : " open") << (m.closed_agrees ? "" : " (MISMATCH)");
    s << ", coverage " << m.coverage << "\n";
  }
  return s.str();
}

}  // namespace fitconnect
