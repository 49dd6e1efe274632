// Seeded inputs for the benchmarks and bench/scaling: the circles of the data README's "How REF
// scales" and an open spiral with outliers. Only the public type Point is used, so bench/scaling
// can be compiled against older revisions of the library (bench/compare.sh).
//
// Randomness comes from the raw std::mt19937_64 output only ((x >> 11) * 2^-53): the std
// distributions differ between standard libraries, and a seed must mean the same points everywhere.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::bench {

/// A uniform double in [0, 1) from the raw engine output.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// n samples of the unit circle at uniformly random angles (the README's noise-free case).
inline std::vector<Point> random_circle(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Point> p(n);
  for (Point& q : p) {
    const double t = 2 * std::numbers::pi * uniform01(rng);
    q = {std::cos(t), std::sin(t)};
  }
  return p;
}

/// The paper's noise model (§5): each point moves by a length uniform in [0, delta] along a
/// uniformly random direction.
inline void add_noise(std::vector<Point>& p, double delta, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (Point& q : p) {
    const double m = delta * uniform01(rng);
    const double a = 2 * std::numbers::pi * uniform01(rng);
    q.x += m * std::cos(a);
    q.y += m * std::sin(a);
  }
}

/// random_circle() moved by up to 3 h, h = 2 pi / n the mean spacing (the README's noisy case).
inline std::vector<Point> noisy_circle(std::size_t n, std::uint64_t seed) {
  auto p = random_circle(n, seed);
  add_noise(p, 3 * 2 * std::numbers::pi / static_cast<double>(n), seed + 1);
  return p;
}

/// \brief n samples evenly spaced in arc length on the open spiral r = tau, angle = 4 pi tau,
/// tau in [0.1, 1] (two turns, 0.5 apart), plus round(n / 100) outliers uniform in its bounding
/// box; all shuffled so the input order says nothing about the curve.
inline std::vector<Point> spiral_with_outliers(std::size_t n, std::uint64_t seed) {
  constexpr double t0 = 0.1, t1 = 1.0, w = 4 * std::numbers::pi;
  auto at = [](double t) { return Point{t * std::cos(w * t), t * std::sin(w * t)}; };
  // Arc length table (|d/dt| = sqrt(1 + (w t)^2)), trapezoids; inverted by linear interpolation.
  constexpr std::size_t m = 1 << 14;
  std::vector<double> s(m + 1, 0.0);
  auto speed = [](double t) { return std::sqrt(1 + w * w * t * t); };
  const double dt = (t1 - t0) / m;
  for (std::size_t i = 0; i < m; ++i) {
    const double a = t0 + dt * static_cast<double>(i);
    s[i + 1] = s[i] + 0.5 * dt * (speed(a) + speed(a + dt));
  }
  std::vector<Point> p;
  p.reserve(n + n / 100 + 1);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double target = n > 1 ? s[m] * static_cast<double>(i) / static_cast<double>(n - 1) : 0.0;
    while (j + 1 < m && s[j + 1] < target) ++j;
    const double f = s[j + 1] > s[j] ? (target - s[j]) / (s[j + 1] - s[j]) : 0.0;
    p.push_back(at(t0 + dt * (static_cast<double>(j) + std::min(1.0, std::max(0.0, f)))));
  }
  double x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
  for (const Point& q : p) {
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
  }
  std::mt19937_64 rng(seed);
  const auto outliers = static_cast<std::size_t>(std::llround(static_cast<double>(n) / 100.0));
  for (std::size_t i = 0; i < outliers; ++i) {
    const double x = x0 + (x1 - x0) * uniform01(rng);
    p.push_back({x, y0 + (y1 - y0) * uniform01(rng)});
  }
  for (std::size_t i = p.size(); i > 1; --i) std::swap(p[i - 1], p[rng() % i]);
  return p;
}

/// The three cases of bench/scaling, by name.
inline const std::vector<std::string>& case_names() {
  static const std::vector<std::string> names{"circle", "noisy-circle", "spiral-outliers"};
  return names;
}

/// The input of case `name` (one of case_names()) with n curve samples.
inline std::vector<Point> make_case(const std::string& name, std::size_t n, std::uint64_t seed) {
  if (name == "circle") return random_circle(n, seed);
  if (name == "noisy-circle") return noisy_circle(n, seed);
  return spiral_with_outliers(n, seed);
}

}  // namespace fitconnect::bench
