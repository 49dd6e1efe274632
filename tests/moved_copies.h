// Copies of a point set with every coordinate moved by a tiny uniform amount, for measuring how
// far a result is a property of the input (bench/paper_tables --only stability, and the tests of
// the noisiest shared circles). Public API only; the moves come from splitmix64, so the copies
// are the same with every compiler and standard library.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::test {

/// A uniform number in [-1, 1) from splitmix64 (std:: distributions differ between libraries).
inline double signed_unit(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
}

/// `points` with each coordinate moved by a uniform amount in [-amount, amount]; copy `seed`.
inline std::vector<Point> moved_copy(std::span<const Point> points, double amount, std::uint64_t seed) {
  std::vector<Point> moved(points.begin(), points.end());
  std::uint64_t state = seed;
  for (Point& q : moved) {
    q.x += amount * signed_unit(state);
    q.y += amount * signed_unit(state);
  }
  return moved;
}

/// Median distance from a sample to its nearest other sample (brute force: for the shared files,
/// of at most a few thousand points); 0 if no two samples are apart.
inline double median_spacing(std::span<const Point> pts) {
  std::vector<double> nearest;
  nearest.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < pts.size(); ++j)
      if (j != i) best = std::min(best, std::hypot(pts[i].x - pts[j].x, pts[i].y - pts[j].y));
    if (std::isfinite(best) && best > 0) nearest.push_back(best);
  }
  if (nearest.empty()) return 0.0;
  const auto mid = nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2);
  std::nth_element(nearest.begin(), mid, nearest.end());
  if (nearest.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(nearest.begin(), mid));
}

/// Where `value` falls among `counts`, in per cent: the share below it plus half the share
/// equal to it (50 where it is typical, 0 or 100 where every count lies on one side of it).
inline double percentile_of(double value, std::span<const double> counts) {
  if (counts.empty()) return 50.0;
  double below = 0, equal = 0;
  for (double c : counts) {
    below += c < value ? 1 : 0;
    equal += c == value ? 1 : 0;
  }
  return 100.0 * (below + 0.5 * equal) / static_cast<double>(counts.size());
}

}  // namespace fitconnect::test
