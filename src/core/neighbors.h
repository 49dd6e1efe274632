// Nearest-neighbour queries on the samples: a k-d tree (nanoflann, hidden in neighbors.cpp) and
// the growing per-sample lists K(p) that FitConnect extends one neighbour at a time (§4.1).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::detail {

/// A static k-d tree over a point set. Results are ordered by (squared distance, index), so ties
/// are broken deterministically by the smaller index (ALGORITHM.md §7.3). With a permutation
/// `rank` (and its inverse `unrank`), ties go by the smaller rank instead (spatial_order.h).
class NeighborIndex {
 public:
  explicit NeighborIndex(std::span<const Point> points, std::span<const std::uint32_t> rank = {},
                         std::span<const std::uint32_t> unrank = {});
  /// A view of `whole`'s samples [offset, offset + count), numbered from 0 (the tile phase,
  /// tile_phase.h). Its queries are whole's, renumbered, and each list ends before the first
  /// sample outside the range: a prefix of the list the whole input has, maybe shorter than asked
  /// for. `whole` must outlive the view.
  NeighborIndex(const NeighborIndex& whole, std::uint32_t offset, std::size_t count);
  ~NeighborIndex();
  NeighborIndex(NeighborIndex&&) noexcept;
  NeighborIndex& operator=(NeighborIndex&&) noexcept;

  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] std::span<const Point> points() const { return points_; }

  /// The min(k, N) samples nearest to `query`, by (squared distance, index). `radius_hint`, if
  /// > 0, is a guess at the squared distance that holds a little more than k samples, and
  /// `radius_step`, if > 0, how far (a distance) to widen it when it holds too few: each further
  /// try widens twice as far as the one before (without a step, each try doubles the distance).
  /// Both only decide where the radius searches of a large k start; the result is the same.
  [[nodiscard]] std::vector<std::uint32_t> nearest(Point query, std::size_t k,
                                                   double radius_hint = 0.0,
                                                   double radius_step = 0.0) const;
  /// The min(k, N - 1) samples nearest to sample `self`, self excluded (duplicates of it included).
  [[nodiscard]] std::vector<std::uint32_t> nearest_others(std::uint32_t self, std::size_t k,
                                                          double radius_hint = 0.0,
                                                          double radius_step = 0.0) const;

  /// The sample nearest to `query` (the smallest index on ties), without allocating; the index
  /// must not be empty.
  [[nodiscard]] std::uint32_t nearest_one(Point query) const {
    std::uint32_t out = 0;
    nearest_small(query, 1, &out);
    return out;
  }

  /// nearest_others() for k < kSmallQuery, written to `out` without allocating: the first
  /// min(k, N - 1, out.size()) of that list; returns how many were written.
  static constexpr std::size_t kSmallQuery = 64;
  std::size_t nearest_others(std::uint32_t self, std::size_t k, std::span<std::uint32_t> out) const;

 private:
  /// nearest() for k <= kSmallQuery, written to out[0, k); returns the count.
  std::size_t nearest_small(Point query, std::size_t k, std::uint32_t* out) const;
  std::vector<std::uint32_t> nearest_by_radius(Point query, std::size_t k, double radius_hint,
                                               double radius_step) const;
  // The tie-breaking key of sample i, and back.
  [[nodiscard]] std::uint32_t key(std::uint32_t i) const { return rank_.empty() ? i : rank_[i]; }
  [[nodiscard]] std::uint32_t sample(std::uint32_t key) const {
    return unrank_.empty() ? key : unrank_[key];
  }
  /// For a view: renumbers list[0, m) into the view and returns the length of the prefix that
  /// lies inside it.
  std::size_t into_view(std::uint32_t* list, std::size_t m) const;
  struct Impl;
  const NeighborIndex* whole_ = nullptr;  // a view's index (impl_ is then empty)
  std::uint32_t offset_ = 0;
  std::span<const Point> points_;
  std::span<const std::uint32_t> rank_, unrank_;
  std::unique_ptr<Impl> impl_;
};

/// K(p): the growing list of a sample's nearest other samples, sorted, append-only. It fetches
/// neighbours from the tree in doubling batches, so growing by one is amortised O(log N).
class GrowingNeighbors {
 public:
  /// The current list K(p) (its first size() entries).
  [[nodiscard]] std::span<const std::uint32_t> list() const { return cached().first(size_); }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::uint32_t operator[](std::size_t j) const { return cached()[j]; }
  /// The cached neighbours (K(p) and the prefetched ones beyond it).
  [[nodiscard]] std::span<const std::uint32_t> cached() const {
    return own_.empty() ? std::span<const std::uint32_t>(borrowed_, borrowed_count_)
                        : std::span<const std::uint32_t>(own_);
  }
  /// True when K(p) holds every other sample.
  [[nodiscard]] bool exhausted(const NeighborIndex& index) const { return size_ + 1 >= index.size(); }
  /// Extends K(p) to min(k, N - 1) entries.
  void grow_to(const NeighborIndex& index, std::uint32_t self, std::size_t k);
  /// Makes the cache hold at least min(k, N - 1) samples (fetching in doubling batches), without
  /// growing K(p). It touches only this list, so lists can be filled in parallel.
  void ensure_cached(const NeighborIndex& index, std::uint32_t self, std::size_t k);
  /// True when ensure_cached(index, self, k) would fetch (the cache holds fewer than
  /// min(k, N - 1) samples).
  [[nodiscard]] bool needs_fetch(const NeighborIndex& index, std::size_t k) const;
  /// The cache ensure_cached(index, self, k) makes from `cache` when it fetches: pure, so another
  /// thread can make it ahead from a copy of the cache's span (PassFits), for adopt().
  static std::vector<std::uint32_t> fetch(const NeighborIndex& index, std::uint32_t self,
                                          std::size_t k, std::span<const std::uint32_t> cache);
  /// How many neighbours fetch(index, self, k, cache) returns for a cache of `cached` entries:
  /// min(k, N - 1) or more (doubling the cache, at least 8), capped at N - 1.
  static std::size_t fetch_count(const NeighborIndex& index, std::size_t k, std::size_t cached);
  /// Replaces the cache by `longer`, which must begin with it (throws std::logic_error if not):
  /// a fetch made elsewhere. K(p) is unchanged.
  void adopt(std::vector<std::uint32_t>&& longer);
  /// Appends the next nearest sample; false when already exhausted.
  bool grow(const NeighborIndex& index, std::uint32_t self);
  /// Takes `nearest` (the first neighbours of the sample, in order, from storage that outlives
  /// this list) as the cache, in place of an empty one: prefetch_neighbours() fills one buffer
  /// for all samples instead of a heap block per sample (docs/performance.md, 11th round).
  void borrow(std::span<const std::uint32_t> nearest);
  /// borrow(), with all of `nearest` as K(p) (a list grown elsewhere: the tile phase, tile_phase.h).
  void borrow_as_list(std::span<const std::uint32_t> nearest) {
    borrow(nearest);
    size_ = borrowed_count_;
  }
  /// Takes `list` (the sample's nearest neighbours, in order) as K(p) and its cache, in place of
  /// an empty one (the tile phase, for lists longer than a borrowed slot).
  void assign(std::vector<std::uint32_t>&& list);

 private:
  std::vector<std::uint32_t> own_;  // the cache once fetched here; sorted; first size_ are K(p)
  const std::uint32_t* borrowed_ = nullptr;  // the cache until then (borrow())
  std::uint32_t borrowed_count_ = 0;
  std::uint32_t size_ = 0;
};

}  // namespace fitconnect::detail
