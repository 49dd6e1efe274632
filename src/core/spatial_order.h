// Memory layout for speed: the samples are renumbered along a Morton (Z-order) curve, so that
// spatial neighbours sit close in memory and a visit touches a few cache lines instead of one per
// neighbour. The algorithm's order (visit order §5.3, Q sweeps §5.4 I, k-NN and corner ties) stays
// the sample order of the work set: every such comparison goes through `rank`, so results do not
// change (docs/performance.md).
//
// Tiles, for Schedule::tiled: the Morton order cut into runs of at most kTileSize samples along
// quadtree cells. The tiled schedule visits a pass tile by tile, each tile in REF's (work-set)
// order, so a pass sweeps memory once instead of jumping at every visit; an input of at most
// kTileSize samples is one tile, and its visit order is REF's.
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
  /// The first internal index of each tile, ascending, starting at 0 (empty for no samples). Tile t
  /// is [tile_start[t], tile_start[t + 1]) (the last one ends at size()).
  std::vector<std::uint32_t> tile_start;

  /// One past the last internal index of tile t.
  [[nodiscard]] std::uint32_t tile_end(std::size_t t) const {
    return t + 1 < tile_start.size() ? tile_start[t + 1] : static_cast<std::uint32_t>(size());
  }

  [[nodiscard]] std::size_t size() const { return rank.size(); }
  /// Work-set index of internal index i (kNone stays kNone).
  [[nodiscard]] std::uint32_t to_work(std::uint32_t i) const { return i == kNone ? kNone : rank[i]; }
};

/// Samples per tile at most (unless more share one finest Morton cell). 8,192 records of a visit's
/// state stay in the second- and third-level caches; 1,024–8,192 are equally fast at 10^6 samples,
/// 65,536 no faster than no tiles (docs/performance.md, eighth round). Every shared data file is
/// smaller, so each is one tile.
inline constexpr std::size_t kTileSize = 8192;

/// The Morton order of the points (ties by index), cut into tiles of at most `tile_size`.
SpatialOrder make_spatial_order(std::span<const Point> points, std::size_t tile_size = kTileSize);

/// The visit order of Schedule::tiled as a permutation for ReferenceSchedule: key[i] is internal
/// index i's place in the order "tile by tile, by work-set index inside a tile"; unkey its inverse.
/// Inside one tile the keys keep the tile's internal range, so a single tile gives key == rank.
void make_tiled_visit_order(const SpatialOrder& order, std::vector<std::uint32_t>& key,
                            std::vector<std::uint32_t>& unkey);

/// The points in internal order: out[i] = points[order.rank[i]].
std::vector<Point> permute_points(std::span<const Point> points, const SpatialOrder& order);

/// Links over internal indices -> links over work-set indices (slot order kept).
Links links_to_work(const Links& links, const SpatialOrder& order);

}  // namespace fitconnect::detail
