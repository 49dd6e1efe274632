// Input preparation (ALGORITHM.md §9.1, §9.5): validation, a unit scale (coordinates multiplied by
// the power of two that brings the bounding-box diagonal into [0.5, 1), an exact operation) so
// thresholds do not depend on the units, and merging of exact duplicates.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::detail {

/// The distinct samples in the unit frame, with the maps to and from the caller's indices.
struct WorkSet {
  int exponent = 0;                      ///< original = 2^exponent * work (exact)
  std::vector<Point> points;             ///< distinct samples (work frame), in input order
  std::vector<std::uint32_t> original;   ///< distinct sample -> its smallest input index
  std::vector<std::uint32_t> unique_of;  ///< input index -> distinct sample

  [[nodiscard]] Point to_original(Point p) const {
    return {std::ldexp(p.x, exponent), std::ldexp(p.y, exponent)};
  }
  /// A length in the work frame, in the caller's units.
  [[nodiscard]] double to_original(double length) const { return std::ldexp(length, exponent); }
};

/// Throws InvalidInput for a non-finite coordinate or more than max_points points.
void validate_input(std::span<const Point> input, std::uint64_t max_points);

/// Normalises the input and merges exact duplicates (each maps to its smallest index).
WorkSet make_work_set(std::span<const Point> input);

}  // namespace fitconnect::detail
