// reconstruct(): validate, normalise, merge duplicates, connect (FitConnect or HNN-Crust), order
// the curves, check the guarantees, and map everything back to the caller's frame and indices.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "core/curves.h"
#include "core/geometry.h"
#include "core/hnn_crust.h"
#include "core/neighbors.h"
#include "fitconnect/fitconnect.h"

namespace fitconnect {
namespace {

using detail::kNone;
using detail::operator-;
using detail::operator*;

/// The input mapped to a unit frame (bounding-box centre at 0, diagonal 1) with exact duplicates
/// merged (ALGORITHM.md §9.1 and §9.5): thresholds and tie-breaks then do not depend on scale.
struct WorkSet {
  Point center;
  double scale = 1.0;                    // original = center + scale * work
  std::vector<Point> points;             // distinct samples, work frame
  std::vector<std::uint32_t> original;   // distinct sample -> its input index (the smallest)
  std::vector<std::uint32_t> unique_of;  // input index -> distinct sample
};

void validate(std::span<const Point> input, const Options& options) {
  if (input.size() > options.max_points)
    throw InvalidInput("input has " + std::to_string(input.size()) +
                       " points, more than the limit of " + std::to_string(options.max_points) +
                       " (Options::max_points, CLI --max-points)");
  if (input.size() >= Sample::none)
    throw InvalidInput("input has too many points for 32-bit indices");
  for (std::size_t i = 0; i < input.size(); ++i)
    if (!std::isfinite(input[i].x) || !std::isfinite(input[i].y))
      throw InvalidInput("point " + std::to_string(i) + " has a NaN or infinite coordinate");
}

WorkSet make_work_set(std::span<const Point> input) {
  WorkSet w;
  const auto n = static_cast<std::uint32_t>(input.size());
  w.unique_of.assign(n, 0);
  if (n == 0) return w;
  double x0 = input[0].x, x1 = x0, y0 = input[0].y, y1 = y0;
  for (const Point& p : input) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  w.center = {0.5 * x0 + 0.5 * x1, 0.5 * y0 + 0.5 * y1};
  const double diag = std::hypot(x1 - x0, y1 - y0);
  w.scale = diag > 0 && std::isfinite(diag) ? diag : 1.0;
  // Exact duplicates: sort indices by coordinates; each run maps to its smallest index.
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (input[a].x != input[b].x) return input[a].x < input[b].x;
    if (input[a].y != input[b].y) return input[a].y < input[b].y;
    return a < b;
  });
  std::vector<std::uint32_t> representative(n);
  for (std::uint32_t j = 0; j < n; ++j) {
    const std::uint32_t i = order[j];
    representative[i] = (j > 0 && input[order[j - 1]] == input[i]) ? representative[order[j - 1]] : i;
  }
  // Distinct samples keep input order, so index-order-dependent rules see the caller's order.
  for (std::uint32_t i = 0; i < n; ++i) {
    if (representative[i] != i) continue;
    w.unique_of[i] = static_cast<std::uint32_t>(w.points.size());
    w.original.push_back(i);
    w.points.push_back((1.0 / w.scale) * (input[i] - w.center));
  }
  for (std::uint32_t i = 0; i < n; ++i) w.unique_of[i] = w.unique_of[representative[i]];
  return w;
}

}  // namespace

Result reconstruct(std::span<const Point> input, const Options& options) {
  const auto start = std::chrono::steady_clock::now();
  validate(input, options);
  const WorkSet work = make_work_set(input);
  const detail::NeighborIndex index(work.points);

  detail::Links links;
  Result result;
  result.stats.method = to_string(options.method);
  switch (options.method) {
    case Method::hnn_crust:
      links = detail::hnn_crust(index);
      break;
    case Method::fitconnect:
      throw InvalidInput("method fitconnect is not implemented yet; use hnn-crust");
  }
  const auto chains = detail::extract_chains(links);

  // Per-sample data in the caller's indices; duplicates point at their representative.
  const auto n = static_cast<std::uint32_t>(input.size());
  result.samples.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    Sample& s = result.samples[i];
    s.position = input[i];
    const std::uint32_t rep = work.original[work.unique_of[i]];
    if (rep != i) {
      s.duplicate_of = rep;
      ++result.stats.duplicates;
    }
  }
  for (const auto& chain : chains) {
    Curve curve;
    curve.closed = chain.closed;
    const auto curve_id = static_cast<std::uint32_t>(result.curves.size());
    for (std::uint32_t u : chain.vertices) {
      const std::uint32_t i = work.original[u];
      curve.indices.push_back(i);
      Sample& s = result.samples[i];
      s.curve = curve_id;
      s.kind = detail::degree(links, u) == 2 ? SampleClass::curve : SampleClass::terminus;
      curve.points.push_back(s.position);
    }
    result.curves.push_back(std::move(curve));
  }
  result.stats.threads = 1;
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace fitconnect
