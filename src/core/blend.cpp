#include "core/blend.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/geometry.h"
#include "core/huge_pages.h"
#include "core/parallel.h"

namespace fitconnect::detail {
namespace {

// Arc-end tolerance (ALGORITHM.md §6.3): the arc ends lie exactly on samples, so a strict test
// would make the result depend on rounding. Radians for circles, normalised length for lines.
constexpr double kArcTolerance = 1e-9;

bool fixed_by_corner(const std::vector<State>& state, const Links& links, std::uint32_t k) {
  if (state[k] == State::corner) return true;
  for (std::uint32_t t : links[k])  // REF-BUG fix: an empty slot is "not a corner"
    if (t != kNone && state[t] == State::corner) return true;
  return false;
}

/// The unit normal of k's own fit at k, or {0,0} if undefined (k at its centre).
Point own_normal(std::span<const Point> pts, const PointFit& f, std::uint32_t k) {
  return f.circle.normal_at(pts[k]);
}

}  // namespace

std::vector<std::uint8_t> clean_samples(std::span<const Point> pts, const std::vector<State>& state,
                                        const std::vector<PointFit>& fit, unsigned threads,
                                        const std::function<bool(std::uint32_t)>& is_clean) {
  const std::size_t n = pts.size();
  std::vector<std::uint8_t> asked = large_vector<std::uint8_t>(n, std::uint8_t{0});
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (auto i = static_cast<std::uint32_t>(begin); i < end; ++i)
      if (state[i] == State::curve && fit[i].exists() && !is_exact_fit(fit[i], pts, i)) asked[i] = 2;
  });
  // The samples of the inexact fits (one thread: writes to shared bytes; such fits are few).
  for (std::uint32_t i = 0; i < n; ++i)
    if (asked[i] == 2)
      for (std::uint32_t k : fit[i].side.all()) asked[k] = std::max<std::uint8_t>(asked[k], 1);
  std::vector<std::uint8_t> clean = large_vector<std::uint8_t>(n, std::uint8_t{0});
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (auto k = static_cast<std::uint32_t>(begin); k < end; ++k)
      if (asked[k]) clean[k] = is_clean(k) ? 1 : 0;
  });
  return clean;
}

bool grown_fit(const std::vector<State>& state, const Links& links, const std::vector<PointFit>& fit,
               std::uint32_t i) {
  std::size_t feature = 0;
  for (std::uint32_t t : links[i])
    if (t != kNone && state[t] == State::curve && fit[t].exists()) feature = std::max(feature, fit[t].size());
  return feature > 0 && fit[i].size() > kGrowthFactor * feature + kGrownFitSlack;
}

std::vector<Point> blend_positions(std::span<const Point> pts, const std::vector<State>& state,
                                   const Links& links, const std::vector<PointFit>& fit,
                                   unsigned threads, std::span<const std::uint32_t> sum_order,
                                   bool local, std::span<const std::uint8_t> clean) {
  const std::size_t n = pts.size();
  // 0. Local blending. A grown owner gives no projection at all (tested where it is used, below);
  // of the inexact fits with a clean sample in reach, 1 marks one no sample takes a projection
  // from (its owner is clean too), 2 one that only the clean samples take none from.
  const bool clean_rule = local && !clean.empty();
  std::vector<char> skipped;
  if (clean_rule) {
    skipped = large_vector<char>(n, char{0});
    parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
      for (auto i = static_cast<std::uint32_t>(begin); i < end; ++i) {
        if (state[i] != State::curve || !fit[i].exists()) continue;
        bool covers_clean = clean[i] != 0;
        for (std::uint32_t k : fit[i].side.all()) covers_clean |= clean[k] != 0;
        if (covers_clean && !is_exact_fit(fit[i], pts, i)) skipped[i] = clean[i] ? 1 : 2;
      }
    });
  }
  const auto grown = [&](std::uint32_t i) { return local && grown_fit(state, links, fit, i); };
  // Whether owner i's projection counts for sample k (i not grown).
  const auto takes = [&](std::uint32_t k, std::uint32_t i) {
    return !clean_rule || skipped[i] == 0 || (skipped[i] == 2 && !clean[k]);
  };
  std::vector<Point> sum = large_vector<Point>(n, Point{0.0, 0.0});
  std::vector<double> weight = large_vector<double>(n, 0.0);
  std::vector<char> frozen = large_vector<char>(n, char{0});
  // 1. Initialisation (each sample on its own: in parallel).
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (auto k = static_cast<std::uint32_t>(begin); k < end; ++k) {
      if (fixed_by_corner(state, links, k)) {
        frozen[k] = 1;
      } else if (state[k] == State::curve && fit[k].exists() && !grown(k) && takes(k, k)) {
        sum[k] = fit[k].circle.project(pts[k]);
        weight[k] = 1.0;
      }
    }
  });
  // 2. Every CURVE owner contributes to each sample of its neighbourhood. The intersections are
  // computed in parallel per owner into an owner-major table; they are then added in ascending
  // owner order (sum_order), so the sums are bit-identical whatever the thread count (ALGORITHM.md §10).
  std::vector<std::size_t> offset = large_vector<std::size_t>(n + 1, std::size_t{0});
  for (std::uint32_t i = 0; i < n; ++i)
    offset[i + 1] = offset[i] + (state[i] == State::curve && fit[i].exists() ? fit[i].size() - 1 : 0);
  std::vector<Point> contribution = large_vector<Point>(offset[n]);
  std::vector<char> has = large_vector<char>(offset[n], char{0});
  // The smallest and largest sample each owner contributes to ({1, 0}: none), for the sums.
  std::vector<std::array<std::uint32_t, 2>> reach =
      large_vector<std::array<std::uint32_t, 2>>(n, std::array<std::uint32_t, 2>{1, 0});
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t ii = begin; ii < end; ++ii) {
      const auto i = static_cast<std::uint32_t>(ii);
      if (offset[i + 1] == offset[i] || grown(i)) continue;
      const PointFit& fi = fit[i];
      const CircleFit& gi = fi.circle;
      if (fi.side[0].empty() || fi.side[1].empty()) continue;
      std::uint32_t first = UINT32_MAX, last = 0;
      for (std::uint32_t k : fi.side.all()) {
        first = std::min(first, k);
        last = std::max(last, k);
      }
      reach[i] = {first, last};
      const double lo = gi.coordinate(pts[i], pts[fi.side[0].back()]);
      const double hi = gi.coordinate(pts[i], pts[fi.side[1].back()]);
      const double scale = gi.is_line ? std::max(hi - lo, 1e-300) : 1.0;
      // The arc [lo, hi] lies within a quarter turn of i, with room for the tolerance.
      const bool quarter_arc = std::max(-lo, hi) < 1.5;
      std::size_t slot = offset[i];
      for (int s = 0; s < 2; ++s) {
        for (std::uint32_t k : fi.side[static_cast<std::size_t>(s)]) {
          const std::size_t at = slot++;
          if (frozen[k] || !fit[k].exists() || !takes(k, i)) continue;
          const Point nk = own_normal(pts, fit[k], k);
          if (nk.x == 0.0 && nk.y == 0.0) continue;  // k at its own centre (§9.6)
          // Intersections of the line pts[k] + t·nk with Γ(i).
          Point cand[2];
          int count = 0;
          if (gi.is_line) {
            const Point normal = gi.normal_at(pts[k]);
            const double denom = dot(nk, normal);
            if (std::abs(denom) < 1e-12) continue;
            const double t = -dot(pts[k] - gi.center, normal) / denom;
            cand[count++] = pts[k] + t * nk;
          } else {
            const Point d = pts[k] - gi.center;
            const double b = dot(nk, d), c = squared_norm(d) - gi.radius * gi.radius;
            const double disc = b * b - c;
            if (disc < 0.0) continue;
            const double root = std::sqrt(disc);
            cand[count++] = pts[k] + (-b - root) * nk;
            cand[count++] = pts[k] + (-b + root) * nk;
          }
          const double tol = kArcTolerance * scale;
          double theta[2];
          bool inside[2] = {false, false};
          for (int j = 0; j < count; ++j) {
            // Behind the centre (over a quarter turn from i) is off an arc within a quarter turn:
            // no atan2 needed (the far intersection usually is).
            if (!gi.is_line && quarter_arc && dot(cand[j] - gi.center, pts[i] - gi.center) < 0.0)
              continue;
            theta[j] = gi.coordinate(pts[i], cand[j]);
            if (theta[j] < lo - tol || theta[j] > hi + tol) continue;  // outside i's arc
            if ((s == 0) != (theta[j] < 0.0) && std::abs(theta[j]) > tol) continue;  // k's side
            inside[j] = true;
          }
          // Both qualify: the one angularly closer to k (REF, ALGORITHM.md §6.3).
          int best = inside[0] ? 0 : inside[1] ? 1 : -1;
          if (inside[0] && inside[1]) {
            const double theta_k = gi.coordinate(pts[i], pts[k]);
            best = std::abs(theta[1] - theta_k) < std::abs(theta[0] - theta_k) ? 1 : 0;
          }
          if (best < 0) continue;
          contribution[at] = cand[best];
          has[at] = 1;
        }
      }
    }
  }, 1024);
  // The sums: each sample's contributions are added in ascending owner order (sum_order), so
  // the samples are split into ranges, one per thread, and every thread walks the owners in that
  // order but adds only into its own range, skipping owners whose fitted samples all lie outside
  // it (reach[i]). The same additions in the same order per sample as on one thread:
  // bit-identical.
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    const auto lo = static_cast<std::uint32_t>(begin), hi = static_cast<std::uint32_t>(end);
    for (std::uint32_t j = 0; j < n; ++j) {
      const std::uint32_t i = sum_order.empty() ? j : sum_order[j];
      if (reach[i][0] > reach[i][1] || reach[i][1] < lo || reach[i][0] >= hi) continue;
      std::size_t at = offset[i];
      for (int s = 0; s < 2; ++s)
        for (std::uint32_t k : fit[i].side[static_cast<std::size_t>(s)]) {
          if (has[at] && k >= lo && k < hi) {
            sum[k] = sum[k] + contribution[at];
            weight[k] += 1.0;
          }
          ++at;
        }
    }
  });
  // 3. The mean of the contributions, or the raw sample.
  std::vector<Point> out = large_vector<Point>(n);
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k)
      out[k] = !frozen[k] && weight[k] > 0.0 ? (1.0 / weight[k]) * sum[k] : pts[k];
  });
  return out;
}

}  // namespace fitconnect::detail
