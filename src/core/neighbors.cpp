// The only file that includes nanoflann (Debian's 1.4.3 API).
#include "core/neighbors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>
#include <utility>

#include "core/geometry.h"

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
/// nanoflann's radius result set, stopping the search once it holds more than `cap` samples.
struct CappedRadiusSet {
  double radius;  // squared; nanoflann's test is strict
  std::size_t cap;
  std::vector<std::pair<std::uint32_t, double>>& matches;
  bool overflow = false;
  CappedRadiusSet(double r, std::size_t c, std::vector<std::pair<std::uint32_t, double>>& m)
      : radius(r), cap(c), matches(m) {
    matches.clear();
  }
  void init() { matches.clear(); }
  [[nodiscard]] std::size_t size() const { return matches.size(); }
  [[nodiscard]] bool full() const { return true; }
  [[nodiscard]] double worstDist() const { return radius; }
  bool addPoint(double dist, std::uint32_t index) {
    if (dist < radius) matches.emplace_back(index, dist);
    overflow = matches.size() > cap;
    return !overflow;  // false stops the search
  }
};
/// The k+1 nearest samples to sample `self`'s position (`found`, m of them) without self: the first
/// k others, written to `out` (which may be `found` itself). If self is not among them, k+1
/// duplicates of lower index precede it, and the last is dropped. Returns the count written.
std::size_t without_self(const std::uint32_t* found, std::size_t m, std::uint32_t self,
                         std::size_t k, std::uint32_t* out) {
  std::size_t written = 0;
  bool dropped = false;
  for (std::size_t i = 0; i < m && written < k; ++i) {
    if (!dropped && found[i] == self) {
      dropped = true;
      continue;
    }
    out[written++] = found[i];  // written <= i: safe in place
  }
  return written;
}
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                 Cloud, 2, std::uint32_t>;
}  // namespace

// Points per k-d tree leaf: 16 builds 8-26 % and queries 5-7 % faster than nanoflann's usual 10
// on curve samples in Morton order (10^3-10^6); the lists do not depend on it.
constexpr std::size_t kLeafSize = 16;

struct NeighborIndex::Impl {
  Cloud cloud;
  Tree tree;
  // nanoflann's constructor builds the tree unless told not to (SkipInitialBuildIndex): without
  // the flag it would be built twice, there and by the buildIndex() below.
  explicit Impl(std::span<const Point> p)
      : cloud{p},
        tree(2, cloud,
             nanoflann::KDTreeSingleIndexAdaptorParams(
                 kLeafSize, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)) {
    if (!p.empty()) tree.buildIndex();
  }
};

NeighborIndex::NeighborIndex(std::span<const Point> points, std::span<const std::uint32_t> rank,
                             std::span<const std::uint32_t> unrank)
    : points_(points), rank_(rank), unrank_(unrank), impl_(std::make_unique<Impl>(points)) {}
NeighborIndex::NeighborIndex(const NeighborIndex& whole, std::uint32_t offset, std::size_t count)
    : whole_(&whole), offset_(offset), points_(whole.points().subspan(offset, count)) {}

std::size_t NeighborIndex::into_view(std::uint32_t* list, std::size_t m) const {
  for (std::size_t i = 0; i < m; ++i) {
    if (list[i] < offset_ || list[i] - offset_ >= points_.size()) return i;
    list[i] -= offset_;
  }
  return m;
}

NeighborIndex::~NeighborIndex() = default;
NeighborIndex::NeighborIndex(NeighborIndex&&) noexcept = default;
NeighborIndex& NeighborIndex::operator=(NeighborIndex&&) noexcept = default;

std::vector<std::uint32_t> NeighborIndex::nearest(Point query, std::size_t k, double radius_hint,
                                                  double radius_step) const {
  if (whole_) {
    std::vector<std::uint32_t> out = whole_->nearest(query, k, radius_hint, radius_step);
    out.resize(into_view(out.data(), out.size()));
    return out;
  }
  k = std::min(k, points_.size());
  if (k == 0) return {};
  if (k > kSmallQuery) return nearest_by_radius(query, k, radius_hint, radius_step);
  std::vector<std::uint32_t> out(k);
  out.resize(nearest_small(query, k, out.data()));
  return out;
}

std::size_t NeighborIndex::nearest_small(Point query, std::size_t k, std::uint32_t* out) const {
  const std::size_t n = points_.size();
  const double q[2] = {query.x, query.y};
  // Ask for one more than needed: if the extra one is strictly farther than the k-th, the k
  // nearest are unambiguous; otherwise collect the whole tie shell by a radius search.
  const std::size_t m = std::min(k + 1, n);
  if (m > kSmallQuery + 1) throw std::invalid_argument("nearest_small: k too large");
  std::uint32_t idx[kSmallQuery + 1];
  double d2[kSmallQuery + 1];
  const std::size_t found = impl_->tree.knnSearch(q, m, idx, d2);
  // nanoflann returns them sorted by distance. With no two at the same distance that is the
  // (distance, key) order, and the k-th is strictly nearer than the one after it: the answer.
  bool distinct = true;
  for (std::size_t i = 1; i < found && distinct; ++i) distinct = d2[i - 1] < d2[i];
  if (distinct) {
    const std::size_t count = std::min(k, found);
    std::copy(idx, idx + count, out);
    return count;
  }
  // Scratch reused across calls (one per thread) for the rare ties.
  thread_local std::vector<std::pair<double, std::uint32_t>> cand;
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
  const std::size_t count = std::min(k, cand.size());
  for (std::size_t i = 0; i < count; ++i) out[i] = sample(cand[i].second);
  return count;
}

std::vector<std::uint32_t> NeighborIndex::nearest_by_radius(Point query, std::size_t k,
                                                            double radius_hint,
                                                            double radius_step) const {
  // nanoflann's k-NN result set inserts by shifting (O(k) per point, O(k^2) per query), so large
  // batches are collected by radius searches of growing radius instead and sorted once.
  const double q[2] = {query.x, query.y};
  const std::size_t n = points_.size();
  double distance = std::sqrt(radius_hint), step = radius_step;
  // With a step, the distance grows by step, 2 step, 4 step, ... from the hint; without one
  // (or without a usable hint) each try doubles it.
  bool additive = step > 0.0 && std::isfinite(step) && distance > 0.0 && std::isfinite(distance);
  if (!(distance > 0.0) || !std::isfinite(distance)) {
    // Start from twice the distance of the 64th neighbour, a cheap k-NN query.
    const std::size_t m = std::min<std::size_t>(64, n);
    std::vector<std::uint32_t> idx(m);
    std::vector<double> d2(m);
    impl_->tree.knnSearch(q, m, idx.data(), d2.data());
    distance = 2.0 * std::sqrt(std::max(d2[m - 1], std::numeric_limits<double>::min()));
    additive = false;
  }
  // At least a thousandth of the distance, so that a tiny step reaches any extent in a few tries.
  if (additive) step = std::max(step, 1e-3 * distance);
  // A search costs as much as it finds, and a guess can be far too wide (an outlier beside a
  // dense curve: 35,000 samples within a distance guessed for 64). So a search stops once it has
  // found `cap` samples, and the distance is halved back towards the last one that held too few.
  // Ties that no distance separates (many samples at one distance) end the capped tries: the
  // last search is uncapped.
  const std::size_t cap = 4 * k + 64;
  constexpr int kCappedTries = 24;
  double too_few = 0.0, too_many = std::numeric_limits<double>::infinity();
  std::vector<std::pair<std::uint32_t, double>> matches;
  for (int tries = 0;; ++tries) {
    const bool capped = tries < kCappedTries;
    CappedRadiusSet found(distance * distance, capped ? cap : n, matches);
    impl_->tree.findNeighbors(found, q, nanoflann::SearchParams());
    if (found.overflow) {
      too_many = distance;
      distance = too_few > 0.0 ? 0.5 * (too_few + too_many) : 0.25 * too_many;
      continue;
    }
    if (matches.size() > k || matches.size() == n) break;
    too_few = distance;
    if (too_many < std::numeric_limits<double>::infinity()) {
      // More than cap > k samples lie strictly within too_many: the uncapped try goes there.
      distance = tries + 1 < kCappedTries ? 0.5 * (too_few + too_many) : too_many;
    } else if (additive) {
      distance += step;
      step *= 2.0;
    } else {
      distance *= 2.0;
    }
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
                                                         double radius_hint,
                                                         double radius_step) const {
  if (whole_) {
    std::vector<std::uint32_t> out =
        whole_->nearest_others(offset_ + self, k, radius_hint, radius_step);
    out.resize(into_view(out.data(), out.size()));
    return out;
  }
  const std::size_t n = points_.size();
  k = std::min(k, n > 0 ? n - 1 : 0);
  if (k == 0) return {};
  std::vector<std::uint32_t> out = nearest(points_[self], k + 1, radius_hint, radius_step);
  out.resize(without_self(out.data(), out.size(), self, k, out.data()));
  return out;
}

std::size_t NeighborIndex::nearest_others(std::uint32_t self, std::size_t k,
                                          std::span<std::uint32_t> out) const {
  if (whole_) {
    const std::size_t m = whole_->nearest_others(offset_ + self, k, out);
    return into_view(out.data(), m);
  }
  const std::size_t n = points_.size();
  k = std::min({k, n > 0 ? n - 1 : 0, out.size()});
  if (k == 0) return 0;
  if (k >= kSmallQuery) throw std::invalid_argument("nearest_others: k too large for a buffer");
  std::uint32_t found[kSmallQuery];
  const std::size_t m = nearest_small(points_[self], k + 1, found);
  return without_self(found, m, self, k, out.data());
}

void GrowingNeighbors::grow_to(const NeighborIndex& index, std::uint32_t self, std::size_t k) {
  k = std::min(k, index.size() > 0 ? index.size() - 1 : 0);
  ensure_cached(index, self, k);
  size_ = std::max(size_, static_cast<std::uint32_t>(k));
}

void GrowingNeighbors::ensure_cached(const NeighborIndex& index, std::uint32_t self,
                                     std::size_t k) {
  if (needs_fetch(index, k)) own_ = fetch(index, self, k, cached());
}

bool GrowingNeighbors::needs_fetch(const NeighborIndex& index, std::size_t k) const {
  return std::min(k, index.size() > 0 ? index.size() - 1 : 0) > cached().size();
}

std::vector<std::uint32_t> GrowingNeighbors::fetch(const NeighborIndex& index, std::uint32_t self,
                                                   std::size_t k,
                                                   std::span<const std::uint32_t> cache) {
  const std::size_t count = fetch_count(index, k, cache.size());
  // Where the next radius search should reach (a guess; too small costs another search, never
  // a wrong list): the count of the outer quarter of the cache, over the distance it spans,
  // extrapolated linearly (and 10 % more). On a curve through the sample that is the distance
  // of the last cached neighbour scaled by count / cached; on a curve passing at a distance
  // (an outlier's neighbourhood), where all of them lie at nearly the same distance, it widens
  // by little, where scaling the distance would take in a long arc of the curve.
  double hint = 0.0, step = 0.0;
  if (const std::size_t have = cache.size(); have >= 16) {
    const Point a = index.points()[self];
    const double last = std::sqrt(squared_distance(a, index.points()[cache.back()]));
    const Point inner = index.points()[cache[have - have / 4]];  // the outer quarter's start
    const double quarter = std::sqrt(squared_distance(a, inner));
    step = 1.1 * (last - quarter) * static_cast<double>(count - have) /
           static_cast<double>(have / 4);
    if (last > 0.0 && std::isfinite(step)) hint = (last + step) * (last + step);
    else step = 0.0;
  }
  return index.nearest_others(self, count, hint, step);
}

std::size_t GrowingNeighbors::fetch_count(const NeighborIndex& index, std::size_t k,
                                          std::size_t cached) {
  if (index.size() == 0) return 0;
  return std::min(std::max<std::size_t>({std::min(k, index.size() - 1), 2 * cached, 8}),
                  index.size() - 1);
}

void GrowingNeighbors::adopt(std::vector<std::uint32_t>&& longer) {
  if (longer.size() <= cached().size() ||
      !std::equal(cached().begin(), cached().end(), longer.begin()))
    throw std::logic_error("GrowingNeighbors::adopt: not a longer list of the same neighbours");
  own_ = std::move(longer);
}

void GrowingNeighbors::borrow(std::span<const std::uint32_t> nearest) {
  if (!own_.empty() || borrowed_count_ > 0)
    throw std::logic_error("GrowingNeighbors::borrow: not empty");
  borrowed_ = nearest.data();
  borrowed_count_ = static_cast<std::uint32_t>(nearest.size());
}

void GrowingNeighbors::assign(std::vector<std::uint32_t>&& list) {
  if (!own_.empty() || borrowed_count_ > 0)
    throw std::logic_error("GrowingNeighbors::assign: not empty");
  own_ = std::move(list);
  size_ = static_cast<std::uint32_t>(own_.size());
}

bool GrowingNeighbors::grow(const NeighborIndex& index, std::uint32_t self) {
  if (exhausted(index)) return false;
  grow_to(index, self, size_ + 1);
  return true;
}

}  // namespace fitconnect::detail
