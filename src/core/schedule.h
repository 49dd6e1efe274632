// Which pending point FitConnect visits next (ALGORITHM.md §5.3). The visit loop talks to the
// schedule only through VisitSchedule, so the order can be changed (for speed) in one place, and
// tests can compare the results of two schedules.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::detail {

/// A set of indices in [0, n) with ordered successor queries: a bitset with a summary level, so
/// lower_bound() skips empty stretches 4096 indices at a time.
class IndexSet {
 public:
  explicit IndexSet(std::size_t n = 0);
  void insert(std::uint32_t i);
  void erase(std::uint32_t i);
  [[nodiscard]] bool contains(std::uint32_t i) const {
    return (words_[i >> 6] >> (i & 63)) & 1u;
  }
  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] std::size_t size() const { return count_; }
  /// The smallest element >= i, or kNone (UINT32_MAX).
  [[nodiscard]] std::uint32_t lower_bound(std::uint32_t i) const;

 private:
  std::size_t n_ = 0, count_ = 0;
  std::vector<std::uint64_t> words_;    // bit i: i is in the set
  std::vector<std::uint64_t> summary_;  // bit w: words_[w] != 0
};

/// The pending set U and the order in which its points are visited.
class VisitSchedule {
 public:
  virtual ~VisitSchedule() = default;
  /// p (re-)entered U (state UNVISITED, CONFORMING or NONCONFORMING).
  virtual void insert(std::uint32_t p) = 0;
  /// p left U (it was settled: CURVE, TERMINUS, CORNER or REMOVED).
  virtual void erase(std::uint32_t p) = 0;
  [[nodiscard]] virtual bool contains(std::uint32_t p) const = 0;
  [[nodiscard]] virtual std::size_t pending() const = 0;
  /// The next point to visit, called right before each visit; kNone when U is empty or the pass
  /// cap is reached.
  virtual std::uint32_t next() = 0;
  /// A guess at the point visited `ahead` (1 or 2) visits after the current one, or kNone: only
  /// a hint for prefetching memory, never used for a decision.
  [[nodiscard]] virtual std::uint32_t peek(int ahead) const = 0;
  /// The points of U in the order a pass started now would visit them (a guess at the rest of
  /// the current pass; used to fit ahead, never for a decision).
  virtual void pending_in_order(std::vector<std::uint32_t>& out) const = 0;
  /// Passes started so far (Table 1's "# Iter").
  [[nodiscard]] virtual std::uint64_t passes() const = 0;
  /// True once next() refused to start a pass because of the cap.
  [[nodiscard]] virtual bool cap_hit() const = 0;
};

/// REF's order (§5.3): passes over U in ascending index order. The successor of the visited point
/// is fixed before the visit; points re-entering U below it wait for the next pass.
/// With a permutation `rank` (spatial_order.h), "index order" means ascending rank[p].
class ReferenceSchedule final : public VisitSchedule {
 public:
  ReferenceSchedule(std::size_t n, std::uint64_t max_passes,
                    std::span<const std::uint32_t> rank = {},
                    std::span<const std::uint32_t> unrank = {});
  void insert(std::uint32_t p) override { pending_.insert(key(p)); }
  void erase(std::uint32_t p) override { pending_.erase(key(p)); }
  [[nodiscard]] bool contains(std::uint32_t p) const override { return pending_.contains(key(p)); }
  [[nodiscard]] std::size_t pending() const override { return pending_.size(); }
  std::uint32_t next() override;
  [[nodiscard]] std::uint32_t peek(int ahead) const override;
  void pending_in_order(std::vector<std::uint32_t>& out) const override;
  [[nodiscard]] std::uint64_t passes() const override { return passes_; }
  [[nodiscard]] bool cap_hit() const override { return cap_hit_; }

 private:
  [[nodiscard]] std::uint32_t key(std::uint32_t p) const { return rank_.empty() ? p : rank_[p]; }
  [[nodiscard]] std::uint32_t sample(std::uint32_t k) const {
    return unrank_.empty() ? k : unrank_[k];
  }
  IndexSet pending_;  // of keys
  std::span<const std::uint32_t> rank_, unrank_;
  std::uint64_t max_passes_;
  std::uint64_t passes_ = 0;
  bool in_pass_ = false;
  bool cap_hit_ = false;
  std::uint32_t successor_ = 0;  // fixed before the current visit
};

/// A schedule for Options::schedule over n points, all initially pending. Both kinds are REF's
/// passes; `rank`/`unrank` are the keys that order them: the work-set index for
/// Schedule::reference, make_tiled_visit_order()'s keys for Schedule::tiled (spatial_order.h).
std::unique_ptr<VisitSchedule> make_schedule(Schedule kind, std::size_t n, std::uint64_t max_passes,
                                             std::span<const std::uint32_t> rank = {},
                                             std::span<const std::uint32_t> unrank = {});

}  // namespace fitconnect::detail
