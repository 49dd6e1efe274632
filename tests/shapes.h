// Point sets built in code for the tests ("#P by 2" as std::vector<Point>). Seeded, and noise is
// derived from the raw std::mt19937_64 output, so the sets are identical on every platform.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::test {

/// A uniform double in [0, 1) from the raw engine output (not std::uniform_real_distribution,
/// whose algorithm differs between standard libraries).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// n samples of the unit circle at random angles, each moved by up to `delta` in a random
/// direction (the visit-loop tests' noisy input: random order, growth, ties in nothing).
inline std::vector<Point> noisy_circle_at_random_angles(std::size_t n, double delta, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Point> p(n);
  for (Point& q : p) {
    const double t = 2 * std::numbers::pi * uniform01(rng);
    const double m = delta * uniform01(rng), a = 2 * std::numbers::pi * uniform01(rng);
    q = {std::cos(t) + m * std::cos(a), std::sin(t) + m * std::sin(a)};
  }
  return p;
}

/// n samples of a circle at equal angles, starting at angle `phase`.
inline std::vector<Point> circle(std::size_t n, double r = 1.0, Point c = {0, 0}, double phase = 0) {
  std::vector<Point> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = phase + 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    p[i] = {c.x + r * std::cos(t), c.y + r * std::sin(t)};
  }
  return p;
}

/// n samples of an axis-aligned ellipse with semi-axes a, b, at equal parameter steps.
inline std::vector<Point> ellipse(std::size_t n, double a, double b, Point c = {0, 0}) {
  std::vector<Point> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    p[i] = {c.x + a * std::cos(t), c.y + b * std::sin(t)};
  }
  return p;
}

/// n samples of a circular arc from angle t0 to t1 (both ends included).
inline std::vector<Point> arc(std::size_t n, double r, double t0, double t1, Point c = {0, 0}) {
  std::vector<Point> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(n - 1);
    p[i] = {c.x + r * std::cos(t), c.y + r * std::sin(t)};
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

/// Concatenation of point sets.
inline std::vector<Point> concat(std::vector<Point> a, const std::vector<Point>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// A seeded permutation of the points.
inline std::vector<Point> shuffled(std::vector<Point> p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (std::size_t i = p.size(); i > 1; --i) std::swap(p[i - 1], p[rng() % i]);
  return p;
}

/// An n x n grid of unit spacing, shuffled (exact distance ties everywhere).
inline std::vector<Point> shuffled_grid(int n, std::uint64_t seed) {
  std::vector<Point> pts;
  pts.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) pts.push_back({static_cast<double>(i), static_cast<double>(j)});
  return shuffled(pts, seed);
}

/// The permutation behind shuffled(): shuffled(p, seed)[i] == p[shuffle_order(p.size(), seed)[i]].
inline std::vector<std::size_t> shuffle_order(std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::mt19937_64 rng(seed);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
  return order;
}

/// A noise-free T: a bar y = 0, x in [-1, 1) (two samples in three) and a stem x = 0, y in
/// [0, 1), at positions drawn by splitmix64 (the same on every platform). Its open ends eat into
/// the curve under REF's purges (docs/robustness.md, "The shape campaign").
inline std::vector<Point> t_junction(std::size_t n, std::uint64_t seed) {
  auto next01 = [&seed] {
    seed += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = seed;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1p-53;
  };
  std::vector<Point> pts;
  for (std::size_t i = 0; i < n; ++i)
    pts.push_back(i % 3 == 2 ? Point{0.0, next01()} : Point{2.0 * next01() - 1.0, 0.0});
  return pts;
}

}  // namespace fitconnect::test
