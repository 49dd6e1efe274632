// Memory layout for speed: the samples are renumbered along a Morton (Z-order) curve, so that
// spatial neighbours sit close in memory and a visit touches a few cache lines instead of one per
// neighbour. The algorithm's order (visit order §5.3, Q sweeps §5.4 I, k-NN and corner ties) stays
// the sample order of the work set: every such comparison goes through `rank`, so results do not
// change (docs/performance.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/curves.h"
#include "fitconnect/types.h"

namespace fitconnect::detail {

/// A permutation between the work set's sample order and the internal (spatial) numbering.
struct SpatialOrder {
  std::vector<std::uint32_t> rank;    ///< internal index -> work-set index (the order that counts)
  std::vector<std::uint32_t> unrank;  ///< work-set index -> internal index

  [[nodiscard]] std::size_t size() const { return rank.size(); }
  /// Work-set index of internal index i (kNone stays kNone).
  [[nodiscard]] std::uint32_t to_work(std::uint32_t i) const { return i == kNone ? kNone : rank[i]; }
};

/// The Morton order of the points (ties by index).
SpatialOrder make_spatial_order(std::span<const Point> points);

/// The points in internal order: out[i] = points[order.rank[i]].
std::vector<Point> permute_points(std::span<const Point> points, const SpatialOrder& order);

/// Links over internal indices -> links over work-set indices (slot order kept).
Links links_to_work(const Links& links, const SpatialOrder& order);

}  // namespace fitconnect::detail
