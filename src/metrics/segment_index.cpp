#include "metrics/segment_index.h"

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

SegmentIndex::SegmentIndex(std::vector<Point> a, std::vector<Point> b) : a_(std::move(a)), b_(std::move(b)) {
  const std::size_t n = a_.size();
  if (n == 0) return;
  order_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order_[i] = i;
  nodes_.reserve(2 * (n / kLeafSize + 1));
  build(0, static_cast<std::uint32_t>(n));
}

std::uint32_t SegmentIndex::build(std::uint32_t first, std::uint32_t count) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  double cx0 = x0, cy0 = x0, cx1 = -x0, cy1 = -x0;  // box of the segments' midpoints
  for (std::uint32_t k = first; k < first + count; ++k) {
    const Point p = a_[order_[k]], q = b_[order_[k]];
    x0 = std::min({x0, p.x, q.x}), x1 = std::max({x1, p.x, q.x});
    y0 = std::min({y0, p.y, q.y}), y1 = std::max({y1, p.y, q.y});
    const double mx = 0.5 * (p.x + q.x), my = 0.5 * (p.y + q.y);
    cx0 = std::min(cx0, mx), cx1 = std::max(cx1, mx), cy0 = std::min(cy0, my), cy1 = std::max(cy1, my);
  }
  if (count <= kLeafSize) {
    nodes_[id] = {x0, y0, x1, y1, first, count, 0, 0};
    return id;
  }
  // Split at the median midpoint along the wider side of the midpoints' box (ties by index, so
  // the tree does not depend on the library's nth_element).
  const bool by_x = cx1 - cx0 >= cy1 - cy0;
  auto key = [&](std::uint32_t s) {
    return by_x ? 0.5 * (a_[s].x + b_[s].x) : 0.5 * (a_[s].y + b_[s].y);
  };
  const std::uint32_t half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](std::uint32_t s, std::uint32_t t) {
                     const double ks = key(s), kt = key(t);
                     return ks < kt || (ks == kt && s < t);
                   });
  const std::uint32_t left = build(first, half);
  const std::uint32_t right = build(first + half, count - half);
  nodes_[id] = {x0, y0, x1, y1, first, 0, left, right};
  return id;
}

namespace {
/// Distance from q to an axis-aligned box (0 inside).
double box_distance(Point q, double x0, double y0, double x1, double y1) {
  const double dx = std::max({x0 - q.x, 0.0, q.x - x1});
  const double dy = std::max({y0 - q.y, 0.0, q.y - y1});
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

NearestSegment SegmentIndex::nearest(Point q) const {
  NearestSegment best;
  if (nodes_.empty()) return best;
  // Depth-first, nearer child first. A box exactly as far as the best is still opened: a segment
  // in it could tie, and ties go to the smaller index.
  std::array<std::pair<std::uint32_t, double>, 128> stack;  // depth <= 2 log2(n) + 2
  std::size_t top = 0;
  const Node& root = nodes_[0];
  stack[top++] = {0, box_distance(q, root.x0, root.y0, root.x1, root.y1)};
  while (top > 0) {
    const auto [id, reach] = stack[--top];
    // (Less a relative 1e-12: the computed distance of a segment on the box's edge may round
    // below the box's.)
    if (reach * (1.0 - 1e-12) > best.distance) continue;
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const std::uint32_t s = order_[k];
        NearestSegment r = point_segment(q, a_[s], b_[s]);
        if (r.distance < best.distance || (r.distance == best.distance && s < best.segment)) {
          r.segment = s;
          best = r;
        }
      }
      continue;
    }
    const Node& l = nodes_[node.left];
    const Node& r = nodes_[node.right];
    const double dl = box_distance(q, l.x0, l.y0, l.x1, l.y1);
    const double dr = box_distance(q, r.x0, r.y0, r.x1, r.y1);
    // The farther child goes below the nearer one on the stack.
    if (dl <= dr) {
      stack[top++] = {node.right, dr};
      stack[top++] = {node.left, dl};
    } else {
      stack[top++] = {node.left, dl};
      stack[top++] = {node.right, dr};
    }
  }
  return best;
}

}  // namespace fitconnect::detail
