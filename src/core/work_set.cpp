#include "core/work_set.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/geometry.h"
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
  w.unique_of.assign(n, 0);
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
    representative[i] =
        (j > 0 && input[order[j - 1]] == input[i]) ? representative[order[j - 1]] : i;
  }
  // Distinct samples keep input order, so the index-order-dependent rules see the caller's order.
  for (std::uint32_t i = 0; i < n; ++i) {
    if (representative[i] != i) continue;
    w.unique_of[i] = static_cast<std::uint32_t>(w.points.size());
    w.original.push_back(i);
    w.points.push_back({std::ldexp(input[i].x, -exponent), std::ldexp(input[i].y, -exponent)});
  }
  for (std::uint32_t i = 0; i < n; ++i) w.unique_of[i] = w.unique_of[representative[i]];
  return w;
}

}  // namespace fitconnect::detail
