#include "core/spatial_order.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>

#include "core/geometry.h"
#include "core/huge_pages.h"

namespace fitconnect::detail {
namespace {

/// The bits of v spread to the even positions of a 64-bit word.
std::uint64_t spread_bits(std::uint32_t v) {
  std::uint64_t x = v;
  x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
  x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
  x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}

using KeyedPoint = std::pair<std::uint64_t, std::uint32_t>;  // (Morton code, work-set index)

/// The quadtree cells that hold at most tile_size of the sorted samples [lo, hi): their first
/// indices, in Morton order. `level` is the number of bit pairs the cell's codes share.
void split_into_cells(std::span<const KeyedPoint> keyed, std::size_t lo, std::size_t hi, int level,
                      std::size_t tile_size, std::vector<std::uint32_t>& cell_start) {
  if (hi - lo <= tile_size || level == 32) {  // small enough, or one finest cell
    cell_start.push_back(static_cast<std::uint32_t>(lo));
    return;
  }
  const int shift = 62 - 2 * level;
  std::size_t a = lo;
  for (std::uint64_t child = 0; child < 4 && a < hi; ++child) {
    // The codes share their top `level` pairs, so the child pair is non-decreasing in [lo, hi).
    const auto end = std::partition_point(keyed.begin() + static_cast<std::ptrdiff_t>(a),
                                          keyed.begin() + static_cast<std::ptrdiff_t>(hi),
                                          [&](const KeyedPoint& k) {
                                            return ((k.first >> shift) & 3u) <= child;
                                          });
    const auto b = static_cast<std::size_t>(end - keyed.begin());
    if (b > a) split_into_cells(keyed, a, b, level + 1, tile_size, cell_start);
    a = b;
  }
}

/// Consecutive cells merged while a tile stays within tile_size (fewer, fuller tiles: fewer
/// places where one side of a curve is visited a whole tile before the other).
std::vector<std::uint32_t> merge_cells(const std::vector<std::uint32_t>& cell_start, std::size_t n,
                                       std::size_t tile_size) {
  std::vector<std::uint32_t> tile_start;
  for (std::size_t c = 0; c < cell_start.size(); ++c) {
    const std::size_t cell_end = c + 1 < cell_start.size() ? cell_start[c + 1] : n;
    if (tile_start.empty() || cell_end - tile_start.back() > tile_size)
      tile_start.push_back(cell_start[c]);
  }
  return tile_start;
}

/// Sorts (code, index) pairs that are in index order, as std::sort would (the pairs are distinct,
/// so there is one sorted order): from kRadixFrom pairs an LSD radix sort by the code, 8 bits a
/// pass, which is stable and so keeps equal codes in index order; digits that all codes share are
/// skipped. At 10^6 samples 77 -> 37 ms; below 2^16, std::sort, as the second buffer's fresh pages
/// cost more than the sort saves (docs/performance.md, third and fourteenth rounds).
void sort_by_code(std::vector<KeyedPoint>& keyed) {
  constexpr std::size_t kRadixFrom = std::size_t{1} << 16;
  const std::size_t n = keyed.size();
  if (n < kRadixFrom) {
    std::sort(keyed.begin(), keyed.end());
    return;
  }
  constexpr int kDigits = 8;
  std::vector<std::array<std::uint32_t, 256>> count(kDigits);
  for (auto& c : count) c.fill(0);
  for (const KeyedPoint& k : keyed)
    for (int d = 0; d < kDigits; ++d) ++count[d][(k.first >> (8 * d)) & 0xff];
  std::vector<KeyedPoint> other = large_vector<KeyedPoint>(n);
  for (int d = 0; d < kDigits; ++d) {
    auto& c = count[d];
    if (c[(keyed[0].first >> (8 * d)) & 0xff] == n) continue;  // every code has this digit
    std::uint32_t sum = 0;
    for (std::uint32_t& x : c) sum += std::exchange(x, sum);
    for (const KeyedPoint& k : keyed) other[c[(k.first >> (8 * d)) & 0xff]++] = k;
    keyed.swap(other);
  }
}

}  // namespace

SpatialOrder make_spatial_order(std::span<const Point> points, std::size_t tile_size) {
  const std::size_t n = points.size();
  SpatialOrder order;
  order.rank = large_vector<std::uint32_t>(n);
  order.unrank = large_vector<std::uint32_t>(n);
  if (n == 0) return order;
  const Bounds box = bounds_of(points);
  // One scale for both axes (cells stay square); halves avoid overflow of the extent.
  const double extent = std::max(0.5 * box.x1 - 0.5 * box.x0, 0.5 * box.y1 - 0.5 * box.y0);
  const double to_cell = extent > 0.0 ? 2147483647.0 / extent : 0.0;  // 2^31 - 1 cells per half
  std::vector<KeyedPoint> keyed = large_vector<KeyedPoint>(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    auto cell = [&](double v, double lo) {
      return static_cast<std::uint32_t>(std::clamp((0.5 * v - 0.5 * lo) * to_cell, 0.0, 4294967295.0));
    };
    const std::uint32_t cx = cell(points[i].x, box.x0), cy = cell(points[i].y, box.y0);
    keyed[i] = {spread_bits(cx) | (spread_bits(cy) << 1), i};
  }
  sort_by_code(keyed);
  for (std::uint32_t j = 0; j < n; ++j) {
    order.rank[j] = keyed[j].second;
    order.unrank[keyed[j].second] = j;
  }
  const std::size_t tile_capacity = std::max<std::size_t>(tile_size, 1);
  std::vector<std::uint32_t> cell_start;
  split_into_cells(keyed, 0, n, 0, tile_capacity, cell_start);
  order.tile_start = merge_cells(cell_start, n, tile_capacity);
  return order;
}

void make_tiled_visit_order(const SpatialOrder& order, std::vector<std::uint32_t>& key,
                            std::vector<std::uint32_t>& unkey) {
  const std::size_t n = order.size();
  unkey = large_vector<std::uint32_t>(n);
  key = large_vector<std::uint32_t>(n);
  if (n == 0) return;
  // Each tile's internal indices by work-set index: the work set's order dealt out to the tiles,
  // one cursor per tile (a counting sort by tile, so each tile comes out in ascending rank, as a
  // sort of each tile by rank would have it, in O(n) instead of O(n log n): 48 -> 3 ms at 10^6).
  std::vector<std::uint32_t> tile_of = large_vector<std::uint32_t>(n);
  for (std::size_t t = 0; t < order.tile_start.size(); ++t)
    std::fill(tile_of.begin() + order.tile_start[t], tile_of.begin() + order.tile_end(t),
              static_cast<std::uint32_t>(t));
  std::vector<std::uint32_t> cursor(order.tile_start);
  for (std::uint32_t u = 0; u < n; ++u) {
    const std::uint32_t i = order.unrank[u];
    unkey[cursor[tile_of[i]]++] = i;
  }
  for (std::uint32_t k = 0; k < n; ++k) key[unkey[k]] = k;
}

std::vector<Point> permute_points(std::span<const Point> points, const SpatialOrder& order) {
  std::vector<Point> out = large_vector<Point>(order.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = points[order.rank[i]];
  return out;
}

Links links_to_work(const Links& links, const SpatialOrder& order) {
  Links out = large_vector<std::array<std::uint32_t, 2>>(links.size(), std::array{kNone, kNone});
  for (std::size_t i = 0; i < links.size(); ++i)
    out[order.rank[i]] = {order.to_work(links[i][0]), order.to_work(links[i][1])};
  return out;
}

}  // namespace fitconnect::detail
