#include "core/work_set.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>

#include "core/geometry.h"
#include "core/huge_pages.h"
#include "fitconnect/errors.h"

namespace fitconnect::detail {

void validate_input(std::span<const Point> input, std::uint64_t max_points) {
  if (input.size() > max_points)
    throw InvalidInput("input has " + std::to_string(input.size()) +
                       " points, more than the limit of " + std::to_string(max_points) +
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
  w.unique_of = large_vector<std::uint32_t>(n, 0u);
  if (n == 0) return w;
  const Bounds box = bounds_of(input);
  // Scale by a power of two near the bounding-box diagonal, without translating: multiplying by
  // 2^-e is exact, so no sample moves and small features far from the centre keep every bit
  // (subtracting a far-away centre would round them away, ALGORITHM.md §9.5).
  // The half-diagonal cannot overflow where the diagonal itself could (coordinates near ±1e308).
  const double half_diag = std::hypot(0.5 * box.x1 - 0.5 * box.x0, 0.5 * box.y1 - 0.5 * box.y0);
  int exponent = 0;
  if (half_diag > 0 && std::isfinite(half_diag)) {
    std::frexp(half_diag, &exponent);
    exponent += 1;  // diagonal / 2^exponent in [0.5, 1)
  }
  w.exponent = exponent;
  w.factor = power_of_two_factor(exponent);
  const double to_work = power_of_two_factor(-exponent);
  // Exact duplicates: a hash table of the distinct points seen so far, filled in index order, so
  // each point maps to the smallest index holding the same coordinates (O(n); a sort by
  // coordinates was a third of the set-up time at 10^6 points). +0.0 makes -0.0 hash like 0.0,
  // as they compare equal.
  auto bits = [](double v) {
    v += 0.0;
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  auto hash = [&](Point q) {
    std::uint64_t h = bits(q.x) * 0x9E3779B97F4A7C15ull ^ (bits(q.y) + 0x632BE59BD9B4E019ull);
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    return h ^ (h >> 29);
  };
  std::size_t slots = 16;
  while (slots < 2 * static_cast<std::size_t>(n)) slots *= 2;
  std::vector<std::uint32_t> table = large_vector<std::uint32_t>(slots, Sample::none);
  std::vector<std::uint32_t> representative = large_vector<std::uint32_t>(n);
  // Room for every point (exact duplicates are rare), advised before the appends touch it.
  w.original.reserve(n);
  advise_huge_pages(w.original.data(), n * sizeof(std::uint32_t));
  w.points.reserve(n);
  advise_huge_pages(w.points.data(), n * sizeof(Point));
  for (std::uint32_t i = 0; i < n; ++i) {
    std::size_t at = hash(input[i]) & (slots - 1);
    while (table[at] != Sample::none && !(input[table[at]] == input[i]))
      at = (at + 1) & (slots - 1);
    if (table[at] == Sample::none) table[at] = i;
    representative[i] = table[at];
  }
  // Distinct samples keep input order, so the index-order-dependent rules see the caller's order.
  for (std::uint32_t i = 0; i < n; ++i) {
    if (representative[i] != i) continue;
    w.unique_of[i] = static_cast<std::uint32_t>(w.points.size());
    w.original.push_back(i);
    w.points.push_back({times_power_of_two(input[i].x, -exponent, to_work),
                        times_power_of_two(input[i].y, -exponent, to_work)});
  }
  for (std::uint32_t i = 0; i < n; ++i) w.unique_of[i] = w.unique_of[representative[i]];
  return w;
}

}  // namespace fitconnect::detail
