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

/// v * 2^e, correctly rounded as by std::ldexp. `factor` is 2^e precomputed, or 0 where 2^e is not
/// a normal double: a plain product rounds exactly once too, and costs a tenth of ldexp.
inline double times_power_of_two(double v, int e, double factor) {
  return factor != 0.0 ? v * factor : std::ldexp(v, e);
}
/// 2^e if it is a normal double, else 0 (for times_power_of_two).
inline double power_of_two_factor(int e) {
  return e >= -1022 && e <= 1023 ? std::ldexp(1.0, e) : 0.0;
}

/// The distinct samples in the unit frame, with the maps to and from the caller's indices.
struct WorkSet {
  int exponent = 0;                      ///< original = 2^exponent * work (exact)
  double factor = 1.0;                   ///< power_of_two_factor(exponent)
  std::vector<Point> points;             ///< distinct samples (work frame), in input order
  std::vector<std::uint32_t> original;   ///< distinct sample -> its smallest input index
  std::vector<std::uint32_t> unique_of;  ///< input index -> distinct sample

  [[nodiscard]] Point to_original(Point p) const {
    return {times_power_of_two(p.x, exponent, factor), times_power_of_two(p.y, exponent, factor)};
  }
  /// A length in the work frame, in the caller's units.
  [[nodiscard]] double to_original(double length) const {
    return times_power_of_two(length, exponent, factor);
  }
};

/// Throws InvalidInput for a non-finite coordinate or more than max_points points.
void validate_input(std::span<const Point> input, std::uint64_t max_points);

/// Normalises the input and merges exact duplicates (each maps to its smallest index).
WorkSet make_work_set(std::span<const Point> input);

}  // namespace fitconnect::detail
