#include "core/fit_state.h"

#include <algorithm>
#include <numeric>
#include <utility>

#include "core/geometry.h"

namespace fitconnect::detail {

int PointFit::side_of(std::uint32_t q) const {
  for (int s = 0; s < 2; ++s)
    if (std::find(side[s].begin(), side[s].end(), q) != side[s].end()) return s;
  return -1;
}

int PointFit::rank_in(int s, std::uint32_t q) const {
  const auto& list = side[static_cast<std::size_t>(s)];
  const auto it = std::find(list.begin(), list.end(), q);
  return it == list.end() ? -1 : static_cast<int>(it - list.begin());
}

PointFit make_fit(std::span<const Point> points, std::uint32_t p,
                  std::span<const std::uint32_t> neighbours) {
  PointFit fit;
  // Scratch buffers reused across calls (one set per thread): make_fit runs once per visit.
  thread_local std::vector<std::uint32_t> members;
  thread_local std::vector<std::pair<double, std::uint32_t>> order;
  members.clear();
  members.push_back(p);
  members.insert(members.end(), neighbours.begin(), neighbours.end());
  fit.circle = fit_circle(points, members);
  if (!fit.circle.valid) return fit;

  // Signed position of every fitted point along the fit, relative to p (θ(p) = 0), sorted stably
  // (ties keep the kNN order, p first): the pair's second member is the kNN rank.
  order.clear();
  for (std::uint32_t j = 0; j < members.size(); ++j)
    order.emplace_back(j == 0 ? 0.0 : fit.circle.coordinate(points[p], points[members[j]]), j);
  std::sort(order.begin(), order.end());
  std::size_t self = 0;
  while (order[self].second != 0) ++self;
  fit.side[0].reserve(self);
  fit.side[1].reserve(order.size() - self - 1);
  for (std::size_t j = self; j-- > 0;) fit.side[0].push_back(members[order[j].second]);
  for (std::size_t j = self + 1; j < order.size(); ++j) fit.side[1].push_back(members[order[j].second]);
  fit.conforming = is_conforming(fit, points, p);
  return fit;
}

bool is_conforming(const PointFit& fit, std::span<const Point> points, std::uint32_t p) {
  if (!fit.circle.valid || fit.side[0].empty() || fit.side[1].empty()) return false;
  const CircleFit& c = fit.circle;
  const std::uint32_t t0 = fit.side[0].back(), t1 = fit.side[1].back();
  if (c.is_line) {
    // L0 holds u < 0 by construction; L1's far end must be strictly beyond p.
    return c.coordinate(points[p], points[t1]) > 0.0;
  }
  // A fitted point at the centre has no angle: the fit cannot order it (§9.6).
  const double tiny = 1e-12 * c.radius;
  if (distance(points[p], c.center) < tiny) return false;
  for (int s = 0; s < 2; ++s)
    for (std::uint32_t q : fit.side[static_cast<std::size_t>(s)])
      if (distance(points[q], c.center) < tiny) return false;
  const Point ph = c.project(points[p]), h0 = c.project(points[t0]), h1 = c.project(points[t1]);
  const double d = squared_distance(h0, h1);
  return d > squared_distance(ph, h0) && d > squared_distance(ph, h1);
}

}  // namespace fitconnect::detail
