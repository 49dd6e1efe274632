// Nearest-segment queries on a set of line segments: a uniform grid of buckets with a ring search,
// exact point-to-segment distances. Used by the metrics (distance to truth or output polylines)
// and by the sampler (distance to medial-axis samples, stored as zero-length segments).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::detail {

/// The nearest point of a segment set to a query.
struct NearestSegment {
  double distance = std::numeric_limits<double>::infinity();
  std::uint32_t segment = 0xffffffffu;  ///< index of the segment (smallest on ties)
  double t = 0.0;                       ///< parameter of the nearest point, a + t (b - a)
};

/// A static uniform grid over segments a[i] -> b[i]. Cells are about the mean segment length (and
/// about as many as segments), so a query inspects O(1) cells on curve-like data.
class SegmentGrid {
 public:
  SegmentGrid() = default;
  SegmentGrid(std::vector<Point> a, std::vector<Point> b);

  [[nodiscard]] std::size_t size() const { return a_.size(); }
  [[nodiscard]] Point a(std::size_t i) const { return a_[i]; }
  [[nodiscard]] Point b(std::size_t i) const { return b_[i]; }
  /// The nearest segment to q; distance infinity when the grid is empty.
  [[nodiscard]] NearestSegment nearest(Point q) const;

 private:
  std::vector<Point> a_, b_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  long nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;  // CSR: cell c holds items_[start_[c] .. start_[c+1])
  std::vector<std::uint32_t> items_;
};

/// Exact distance from q to segment a-b, and the parameter of the nearest point.
NearestSegment point_segment(Point q, Point a, Point b);

}  // namespace fitconnect::detail
