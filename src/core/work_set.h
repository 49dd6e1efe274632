// Input preparation (ALGORITHM.md §9.1, §9.5): validation, a unit scale (coordinates multiplied by
// the power of two that brings the bounding-box diagonal into [0.5, 1), an exact operation) so
// thresholds do not depend on the units, and merging of exact duplicates.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::detail {

/// The distinct samples in the unit frame, with the maps to and from the caller's indices.
struct WorkSet {
  Point center;                          ///< original = center + scale * work (center is 0)
  double scale = 1.0;
  std::vector<Point> points;             ///< distinct samples (work frame), in input order
  std::vector<std::uint32_t> original;   ///< distinct sample -> its smallest input index
  std::vector<std::uint32_t> unique_of;  ///< input index -> distinct sample

  [[nodiscard]] Point to_original(Point p) const { return {center.x + scale * p.x, center.y + scale * p.y}; }
};

/// Throws InvalidInput for a non-finite coordinate or more than max_points points.
void validate_input(std::span<const Point> input, std::uint64_t max_points);

/// Normalises the input and merges exact duplicates (each maps to its smallest index).
WorkSet make_work_set(std::span<const Point> input);

}  // namespace fitconnect::detail
