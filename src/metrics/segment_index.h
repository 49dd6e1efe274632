// Nearest-segment queries on a set of line segments: a bounding-box tree with branch-and-bound
// search, exact point-to-segment distances. Used by the metrics (distance to truth or output
// polylines) and by the sampler (distance to medial-axis samples, stored as zero-length segments).
#pragma once

#include <array>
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

/// A static tree of bounding boxes over segments a[i] -> b[i] (median splits, a few segments per
/// leaf). A query descends into the nearer box first and skips every box farther than the best
/// segment found: O(log n) boxes whether q lies on a curve or far from all of them. (A uniform
/// grid, used before, rang through (distance / cell)^2 empty cells for a far query, and held
/// hundreds of segments per cell along a dense curve: evaluating the outlier curves of a 10^6
/// sample result against a dense truth took more than ten minutes.)
class SegmentIndex {
 public:
  SegmentIndex() = default;
  SegmentIndex(std::vector<Point> a, std::vector<Point> b);

  [[nodiscard]] std::size_t size() const { return a_.size(); }
  [[nodiscard]] Point a(std::size_t i) const { return a_[i]; }
  [[nodiscard]] Point b(std::size_t i) const { return b_[i]; }
  /// The nearest segment to q; distance infinity when the set is empty.
  [[nodiscard]] NearestSegment nearest(Point q) const;

 private:
  static constexpr std::uint32_t kLeafSize = 4;
  struct Node {
    double x0, y0, x1, y1;       // bounding box of its segments
    std::uint32_t first, count;  // leaf: order_[first .. first + count); inner: count == 0
    std::uint32_t left, right;   // inner: children (node indices)
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count);

  std::vector<Point> a_, b_;
  std::vector<std::uint32_t> order_;  // segment indices, grouped by leaf
  std::vector<Node> nodes_;           // nodes_[0] is the root
};

/// Exact distance from q to segment a-b, and the parameter of the nearest point.
NearestSegment point_segment(Point q, Point a, Point b);

}  // namespace fitconnect::detail
