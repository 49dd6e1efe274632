#include "core/spatial_order.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/geometry.h"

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

}  // namespace

SpatialOrder make_spatial_order(std::span<const Point> points) {
  const std::size_t n = points.size();
  SpatialOrder order;
  order.rank.resize(n);
  order.unrank.resize(n);
  if (n == 0) return order;
  const Bounds box = bounds_of(points);
  // One scale for both axes (cells stay square); halves avoid overflow of the extent.
  const double extent = std::max(0.5 * box.x1 - 0.5 * box.x0, 0.5 * box.y1 - 0.5 * box.y0);
  const double to_cell = extent > 0.0 ? 2147483647.0 / extent : 0.0;  // 2^31 - 1 cells per half
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    auto cell = [&](double v, double lo) {
      return static_cast<std::uint32_t>(std::clamp((0.5 * v - 0.5 * lo) * to_cell, 0.0, 4294967295.0));
    };
    const std::uint32_t cx = cell(points[i].x, box.x0), cy = cell(points[i].y, box.y0);
    keyed[i] = {spread_bits(cx) | (spread_bits(cy) << 1), i};
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::uint32_t j = 0; j < n; ++j) {
    order.rank[j] = keyed[j].second;
    order.unrank[keyed[j].second] = j;
  }
  return order;
}

std::vector<Point> permute_points(std::span<const Point> points, const SpatialOrder& order) {
  std::vector<Point> out(order.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = points[order.rank[i]];
  return out;
}

Links links_to_work(const Links& links, const SpatialOrder& order) {
  Links out(links.size(), {kNone, kNone});
  for (std::size_t i = 0; i < links.size(); ++i)
    out[order.rank[i]] = {order.to_work(links[i][0]), order.to_work(links[i][1])};
  return out;
}

}  // namespace fitconnect::detail
