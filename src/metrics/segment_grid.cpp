#include "metrics/segment_grid.h"

#include <algorithm>
#include <cmath>

#include "core/geometry.h"

namespace fitconnect::detail {

NearestSegment point_segment(Point q, Point a, Point b) {
  const Point d = b - a;
  const double l2 = squared_norm(d);
  double t = l2 > 0 ? dot(q - a, d) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return {distance(q, a + t * d), 0, t};
}

SegmentGrid::SegmentGrid(std::vector<Point> a, std::vector<Point> b) : a_(std::move(a)), b_(std::move(b)) {
  const std::size_t n = a_.size();
  if (n == 0) return;
  double xmin = a_[0].x, xmax = xmin, ymin = a_[0].y, ymax = ymin, total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (Point p : {a_[i], b_[i]}) {
      xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
      ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    }
    total += distance(a_[i], b_[i]);
  }
  const double w = xmax - xmin, h = ymax - ymin, extent = std::max(w, h);
  // About one cell per segment, but never smaller than a typical segment (each segment then
  // touches O(1) cells) nor so small that the grid exceeds 4096 cells a side.
  double cell = std::sqrt(std::max(w, extent * 1e-9) * std::max(h, extent * 1e-9) / static_cast<double>(n));
  cell = std::max({cell, total / static_cast<double>(n), extent / 4096.0});
  if (!(cell > 0) || !std::isfinite(cell)) cell = 1.0;
  cell_ = cell;
  x0_ = xmin, y0_ = ymin;
  nx_ = static_cast<long>(std::floor(w / cell)) + 1;
  ny_ = static_cast<long>(std::floor(h / cell)) + 1;
  auto cx = [&](double x) { return std::clamp(static_cast<long>(std::floor((x - x0_) / cell_)), 0L, nx_ - 1); };
  auto cy = [&](double y) { return std::clamp(static_cast<long>(std::floor((y - y0_) / cell_)), 0L, ny_ - 1); };
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  auto each_cell = [&](std::size_t i, auto&& f) {
    const long i0 = cx(std::min(a_[i].x, b_[i].x)), i1 = cx(std::max(a_[i].x, b_[i].x));
    const long j0 = cy(std::min(a_[i].y, b_[i].y)), j1 = cy(std::max(a_[i].y, b_[i].y));
    for (long j = j0; j <= j1; ++j)
      for (long k = i0; k <= i1; ++k) f(static_cast<std::size_t>(j * nx_ + k));
  };
  for (std::size_t i = 0; i < n; ++i) each_cell(i, [&](std::size_t c) { ++counts[c + 1]; });
  for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
  start_ = counts;
  items_.resize(counts.back());
  for (std::size_t i = 0; i < n; ++i)
    each_cell(i, [&](std::size_t c) { items_[counts[c]++] = static_cast<std::uint32_t>(i); });
}

NearestSegment SegmentGrid::nearest(Point q) const {
  NearestSegment best;
  if (a_.empty()) return best;
  const long ci = std::clamp(static_cast<long>(std::floor((q.x - x0_) / cell_)), 0L, nx_ - 1);
  const long cj = std::clamp(static_cast<long>(std::floor((q.y - y0_) / cell_)), 0L, ny_ - 1);
  auto visit = [&](long i, long j) {
    if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return;
    const std::size_t c = static_cast<std::size_t>(j * nx_ + i);
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
      const std::uint32_t s = items_[k];
      NearestSegment r = point_segment(q, a_[s], b_[s]);
      if (r.distance < best.distance || (r.distance == best.distance && s < best.segment)) {
        r.segment = s;
        best = r;
      }
    }
  };
  const long kmax = std::max(nx_, ny_);
  for (long k = 0; k <= kmax; ++k) {
    // Every cell of ring k is at least (k - 1) cells from q (or from q's projection onto the grid,
    // which is no farther from any grid point than q), so nothing closer remains.
    if (k >= 1 && best.distance < static_cast<double>(k - 1) * cell_) break;
    if (k == 0) {
      visit(ci, cj);
      continue;
    }
    // Only the part of the ring inside the grid (a flat grid would otherwise cost O(k) per ring).
    const long i0 = std::max(ci - k, 0L), i1 = std::min(ci + k, nx_ - 1);
    const long j0 = std::max(cj - k + 1, 0L), j1 = std::min(cj + k - 1, ny_ - 1);
    if (cj - k >= 0)
      for (long i = i0; i <= i1; ++i) visit(i, cj - k);
    if (cj + k < ny_)
      for (long i = i0; i <= i1; ++i) visit(i, cj + k);
    if (ci - k >= 0)
      for (long j = j0; j <= j1; ++j) visit(ci - k, j);
    if (ci + k < nx_)
      for (long j = j0; j <= j1; ++j) visit(ci + k, j);
  }
  return best;
}

}  // namespace fitconnect::detail
