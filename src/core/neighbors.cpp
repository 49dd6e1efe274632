// The only file that includes nanoflann (Debian's 1.4.3 API).
#include "core/neighbors.h"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <utility>

namespace fitconnect::detail {

namespace {
struct Cloud {
  std::span<const Point> pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts.size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return dim == 0 ? pts[i].x : pts[i].y;
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                 Cloud, 2, std::uint32_t>;
}  // namespace

// Points per k-d tree leaf: 16 builds 8-26 % and queries 5-7 % faster than nanoflann's usual 10
// on curve samples in Morton order (10^3-10^6); the lists do not depend on it.
constexpr std::size_t kLeafSize = 16;

struct NeighborIndex::Impl {
  Cloud cloud;
  Tree tree;
  explicit Impl(std::span<const Point> p)
      : cloud{p}, tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
    if (!p.empty()) tree.buildIndex();
  }
};

NeighborIndex::NeighborIndex(std::span<const Point> points, std::span<const std::uint32_t> rank,
                             std::span<const std::uint32_t> unrank)
    : points_(points), rank_(rank), unrank_(unrank), impl_(std::make_unique<Impl>(points)) {}
NeighborIndex::~NeighborIndex() = default;
NeighborIndex::NeighborIndex(NeighborIndex&&) noexcept = default;
NeighborIndex& NeighborIndex::operator=(NeighborIndex&&) noexcept = default;

std::vector<std::uint32_t> NeighborIndex::nearest(Point query, std::size_t k,
                                                  double radius_hint) const {
  const std::size_t n = points_.size();
  k = std::min(k, n);
  std::vector<std::uint32_t> out;
  if (k == 0) return out;
  const double q[2] = {query.x, query.y};
  if (k > 64) return nearest_by_radius(query, k, radius_hint);
  // Ask for one more than needed: if the extra one is strictly farther than the k-th, the k
  // nearest are unambiguous; otherwise collect the whole tie shell by a radius search.
  const std::size_t m = std::min(k + 1, n);
  // Scratch reused across calls (one set per thread): this runs once per sample and growth.
  thread_local std::vector<std::uint32_t> idx;
  thread_local std::vector<double> d2;
  thread_local std::vector<std::pair<double, std::uint32_t>> cand;
  idx.resize(m);
  d2.resize(m);
  const std::size_t found = impl_->tree.knnSearch(q, m, idx.data(), d2.data());
  cand.resize(found);
  for (std::size_t i = 0; i < found; ++i) cand[i] = {d2[i], key(idx[i])};
  std::sort(cand.begin(), cand.end());
  if (found > k && cand[k].first == cand[k - 1].first) {
    // A tie straddles the boundary: gather every sample within the boundary distance.
    const double shell = cand[k - 1].first;
    std::vector<std::pair<std::uint32_t, double>> matches;
    nanoflann::SearchParams params;
    params.sorted = false;
    // nanoflann's radius test is strict, so widen it by a hair and filter exactly below.
    const double radius = shell + std::max(shell * 1e-12, std::numeric_limits<double>::min());
    impl_->tree.radiusSearch(q, radius, matches, params);
    cand.clear();
    for (const auto& [i, d] : matches) {
      const double exact = (points_[i].x - query.x) * (points_[i].x - query.x) +
                           (points_[i].y - query.y) * (points_[i].y - query.y);
      if (exact <= shell) cand.emplace_back(exact, key(i));
    }
    std::sort(cand.begin(), cand.end());
  }
  out.reserve(k);
  for (std::size_t i = 0; i < k && i < cand.size(); ++i) out.push_back(sample(cand[i].second));
  return out;
}

std::vector<std::uint32_t> NeighborIndex::nearest_by_radius(Point query, std::size_t k,
                                                            double radius_hint) const {
  // nanoflann's k-NN result set inserts by shifting (O(k) per point, O(k^2) per query), so large
  // batches are collected by radius searches of doubling radius instead and sorted once.
  const double q[2] = {query.x, query.y};
  const std::size_t n = points_.size();
  double radius = radius_hint / 4.0;  // the loop below widens before each search
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    // Start from the distance of the 64th neighbour, a cheap k-NN query.
    const std::size_t m = std::min<std::size_t>(64, n);
    std::vector<std::uint32_t> idx(m);
    std::vector<double> d2(m);
    impl_->tree.knnSearch(q, m, idx.data(), d2.data());
    radius = std::max(d2[m - 1], std::numeric_limits<double>::min());
  }
  std::vector<std::pair<std::uint32_t, double>> matches;
  nanoflann::SearchParams params;
  params.sorted = false;
  while (true) {
    radius *= 4.0;  // squared radius: doubles the distance
    matches.clear();
    impl_->tree.radiusSearch(q, radius, matches, params);
    if (matches.size() > k || matches.size() == n) break;
  }
  std::vector<std::pair<double, std::uint32_t>> cand(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const Point& p = points_[matches[i].first];
    cand[i] = {(p.x - query.x) * (p.x - query.x) + (p.y - query.y) * (p.y - query.y),
               key(matches[i].first)};
  }
  // Every sample strictly inside the radius was found, so the k smallest (with the tie shell) are
  // exact; sort only the prefix that is needed. (d², key) pairs are distinct, so selecting the
  // prefix and sorting it gives partial_sort's result, at a third of its cost (no heap).
  const std::size_t take = std::min(k, cand.size());
  const auto mid = cand.begin() + static_cast<std::ptrdiff_t>(take);
  if (mid != cand.end()) std::nth_element(cand.begin(), mid, cand.end());
  std::sort(cand.begin(), mid);
  std::vector<std::uint32_t> out(take);
  for (std::size_t i = 0; i < take; ++i) out[i] = sample(cand[i].second);
  return out;
}

std::vector<std::uint32_t> NeighborIndex::nearest_others(std::uint32_t self, std::size_t k,
                                                         double radius_hint) const {
  const std::size_t n = points_.size();
  k = std::min(k, n > 0 ? n - 1 : 0);
  if (k == 0) return {};
  std::vector<std::uint32_t> out = nearest(points_[self], k + 1, radius_hint);
  // If self is not among the k+1 nearest, k+1 duplicates of lower index precede it: drop the last.
  auto it = std::find(out.begin(), out.end(), self);
  if (it != out.end()) out.erase(it);
  else out.pop_back();
  return out;
}

void GrowingNeighbors::grow_to(const NeighborIndex& index, std::uint32_t self, std::size_t k) {
  k = std::min(k, index.size() > 0 ? index.size() - 1 : 0);
  ensure_cached(index, self, k);
  size_ = std::max(size_, k);
}

void GrowingNeighbors::ensure_cached(const NeighborIndex& index, std::uint32_t self,
                                     std::size_t k) {
  k = std::min(k, index.size() > 0 ? index.size() - 1 : 0);
  if (k > cache_.size()) {
    const std::size_t fetch = std::min(std::max<std::size_t>({k, 2 * cache_.size(), 8}),
                                       index.size() - 1);
    // Samples of a curve: the count grows about linearly with the distance, so the distance of
    // the last cached neighbour scaled by fetch / cached (and 10 %) should hold them all in one
    // radius search (a guess; too small costs another search, never a wrong list).
    double hint = 0.0;
    if (cache_.size() >= 16) {
      const double ratio = 1.1 * static_cast<double>(fetch) / static_cast<double>(cache_.size());
      const Point a = index.points()[self], b = index.points()[cache_.back()];
      hint = ((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)) * ratio * ratio;
    }
    cache_ = index.nearest_others(self, fetch, hint);
  }
}

bool GrowingNeighbors::grow(const NeighborIndex& index, std::uint32_t self) {
  if (exhausted(index)) return false;
  grow_to(index, self, size_ + 1);
  return true;
}

}  // namespace fitconnect::detail
