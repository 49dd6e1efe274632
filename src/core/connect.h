// Links, Condition 4 and the visit loop of FitConnect's Algorithm 1 (paper §4, ALGORITHM.md §4.4,
// §4.5, §5). The per-point state lives in ConnectState, a plain aggregate of arrays that every
// stage (connect, features) reads and updates; the rules of one visit are in visit().
#pragma once

#include <array>
#include <cstdint>
#include <algorithm>
#include <functional>
#include <memory>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "core/curves.h"
#include "core/fit_state.h"
#include "core/huge_pages.h"
#include "core/neighbors.h"
#include "core/schedule.h"

namespace fitconnect::detail {

/// Per-point states (ALGORITHM.md §0; REF's names in brackets in the comments).
enum class State : std::uint8_t {
  unvisited,      ///< no fit yet [INITIAL]
  conforming,     ///< current fit satisfies Condition 3; 0 or 1 link [CONFORM]
  nonconforming,  ///< current fit fails Condition 3; no links [NONCONFORM]
  curve,          ///< two links [MANIFOLD]
  terminus,       ///< end of an open curve, one link [LEAF]
  corner,         ///< sharp corner, two links, exempt from consistency [SHARP]
  removed,        ///< discarded: redundant, outlier, obstacle [ELIMINATED]
};

/// How smooth a sample's neighbourhood is, for settle_smooth_end() (features.h): p and its 5
/// nearest fit within kSmoothEndResidual of p's spacing (yes), within kSmoothEndLoose (loose), or
/// not (no).
enum class SmoothNearest : std::uint8_t { unknown, no, loose, yes };

/// True for the states that keep a point in the pending set U.
inline bool is_pending(State s) {
  return s == State::unvisited || s == State::conforming || s == State::nonconforming;
}

/// Counters of the visit loop (Table 1).
struct ConnectCounters {
  std::uint64_t visits = 0;
  std::uint64_t fits = 0;
  std::uint64_t operations = 0;  ///< Σ over visits of the fit size 1 + |L0| + |L1|
  bool stalled = false;  ///< a whole pass changed nothing; the loop stopped (REF would spin)
};

/// Stamps on samples, so that "is x in this set" costs O(1) for sets rebuilt over and over (the
/// side list and chain of a walk): a set is the samples whose stamp equals its tag.
struct SampleMarks {
  std::vector<std::uint32_t> stamp;
  std::uint32_t current = 0;
  std::uint32_t fresh() {
    if (++current == 0) {  // wrapped: clear and restart
      std::fill(stamp.begin(), stamp.end(), 0u);
      current = 1;
    }
    return current;
  }
  [[nodiscard]] bool has(std::uint32_t x, std::uint32_t tag) const { return stamp[x] == tag; }
};

/// Q, the points affected by one visit (§5.4 I): a small sorted vector, as Q rarely holds more
/// than a handful of points (a node-based set would allocate on every insert).
/// "Ascending order" is by rank[p] when a permutation is set (spatial_order.h).
class AffectedSet {
 public:
  void set_order(std::span<const std::uint32_t> rank, std::span<const std::uint32_t> unrank) {
    rank_ = rank;
    unrank_ = unrank;
  }
  void insert(std::uint32_t p) {
    const std::uint32_t x = key(p);
    const auto it = std::lower_bound(items_.begin(), items_.end(), x);
    if (it == items_.end() || *it != x) items_.insert(it, x);
  }
  void erase(std::uint32_t p) {
    const std::uint32_t x = key(p);
    const auto it = std::lower_bound(items_.begin(), items_.end(), x);
    if (it != items_.end() && *it == x) items_.erase(it);
  }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] std::size_t count(std::uint32_t p) const {
    return std::binary_search(items_.begin(), items_.end(), key(p)) ? 1 : 0;
  }
  /// The first element in ascending order, or kNone.
  [[nodiscard]] std::uint32_t first() const { return items_.empty() ? kNone : sample(items_[0]); }
  /// The first element after p in ascending order (p need not be in the set), or kNone.
  [[nodiscard]] std::uint32_t after(std::uint32_t p) const {
    const auto it = std::upper_bound(items_.begin(), items_.end(), key(p));
    return it == items_.end() ? kNone : sample(*it);
  }
  /// p if it is in the set, else the first element after p, or kNone.
  [[nodiscard]] std::uint32_t from(std::uint32_t p) const {
    const auto it = std::lower_bound(items_.begin(), items_.end(), key(p));
    return it == items_.end() ? kNone : sample(*it);
  }

 private:
  [[nodiscard]] std::uint32_t key(std::uint32_t p) const { return rank_.empty() ? p : rank_[p]; }
  [[nodiscard]] std::uint32_t sample(std::uint32_t k) const { return unrank_.empty() ? k : unrank_[k]; }
  std::vector<std::uint32_t> items_;  // keys, sorted
  std::span<const std::uint32_t> rank_, unrank_;
};

/// R(q) = {p : q ∈ K(p)} for every q (§5.2), append-only, in insertion order. The first few
/// referrers of each q sit inline in a flat array (indexed like the samples, so a visit finds
/// those of its neighbours close together); the rest are chained in one pool.
class ReferrerLists {
 public:
  explicit ReferrerLists(std::size_t n)
      : inline_(large_vector<std::array<std::uint32_t, kInline>>(n)),
        count_(large_vector<std::uint8_t>(n, std::uint8_t{0})),
        head_(large_vector<std::uint32_t>(n, kNone)),
        tail_(large_vector<std::uint32_t>(n, kNone)) {}
  /// Records that p's neighbourhood now holds q.
  void add(std::uint32_t q, std::uint32_t p) {
    if (count_[q] < kInline) {
      inline_[q][count_[q]++] = p;
      return;
    }
    if (pool_.size() >= kNone) throw std::length_error("fitconnect: neighbourhoods too large");
    const auto e = static_cast<std::uint32_t>(pool_.size());
    pool_.push_back({p, kNone});
    if (tail_[q] == kNone) head_[q] = e;
    else pool_[tail_[q]].next = e;
    tail_[q] = e;
  }
  /// A memory hint: q's list will be read or appended to soon.
  void prefetch(std::uint32_t q) const {
    __builtin_prefetch(&inline_[q]);
    __builtin_prefetch(&count_[q]);
  }
  /// Calls f(p) for every p with q ∈ K(p), in the order they were added.
  template <class F>
  void for_each(std::uint32_t q, F&& f) const {
    for (std::uint8_t i = 0; i < count_[q]; ++i) f(inline_[q][i]);
    for (std::uint32_t e = head_[q]; e != kNone; e = pool_[e].next) f(pool_[e].referrer);
  }

 private:
  static constexpr std::uint8_t kInline = 6;
  struct Entry {
    std::uint32_t referrer, next;
  };
  std::vector<std::array<std::uint32_t, kInline>> inline_;
  std::vector<std::uint8_t> count_;  // inline entries used
  std::vector<Entry> pool_;          // the overflow, chained per q from head_ to tail_
  std::vector<std::uint32_t> head_, tail_;
};

/// Everything the visit loop knows about the samples.
class PassFits;
class TileFrontier;

struct ConnectState {
  /// `rank`/`unrank`: the permutation that defines index order (spatial_order.h); empty for the
  /// identity. Both must outlive the state, as must the schedule's.
  ConnectState(const NeighborIndex& index, std::unique_ptr<VisitSchedule> schedule,
               std::span<const std::uint32_t> rank = {}, std::span<const std::uint32_t> unrank = {});

  const NeighborIndex& index;
  std::span<const Point> points;
  std::vector<GrowingNeighbors> knn;                 ///< K(p)
  /// Every sample's first kPrefetched neighbours, which the K(p) borrow (prefetch_neighbours()).
  std::vector<std::uint32_t> prefetched;
  std::vector<PointFit> fit;                         ///< Γ(p), L0(p), L1(p)
  std::vector<State> state;
  Links links;                                       ///< T0(p), T1(p)
  ReferrerLists referrers;                           ///< R(q) = {p : q ∈ K(p)}, append-only
  std::unique_ptr<VisitSchedule> pending;            ///< U
  AffectedSet affected;                              ///< Q of the current visit
  ConnectCounters counters;
  bool changed = false;  ///< some state or link changed during the current pass
  mutable SampleMarks side_marks;   ///< scratch for chain walks (membership in a side list)
  mutable SampleMarks chain_marks;  ///< scratch for chain walks (membership in the chain)
  /// propagate(): the linked points found consistent since the state last changed (their test
  /// would give the same answer again).
  SampleMarks consistent_marks;

  std::span<const std::uint32_t> rank;  ///< internal index -> the index whose order counts
  PassFits* ahead = nullptr;  ///< fits made ahead on a helper thread (pass_fits.h), if any
  /// In the tile phase (tile_phase.h), the state of one tile: visits that would take a neighbour
  /// from outside it are deferred. Null otherwise.
  TileFrontier* frontier = nullptr;
  /// Options::bound_open_ends: linked open ends stop growing at kOpenEndGrowthFloor and more.
  bool bound_open_ends = true;
  /// Options::remove_fit_outliers: a pending point whose new fit has it far outside
  /// (PointFit::p_is_outlier) is removed at once.
  bool remove_fit_outliers = true;
  /// Options::reject_noisier_end_fits: a linked open end's refit that is much noisier than its
  /// last conforming fit (much_noisier_fit(), features.h) does not conform.
  bool reject_noisier_end_fits = true;
  /// Options::spare_clean_curves: where F6 would cut a curve point with a clean fit for a purging
  /// point whose fit is not, the purging point gives up that link instead; a linked point does
  /// not take such a fit if it would hold one off its chain; and a corner beside one keeps its
  /// edges short (try_sharp_corner(); docs/algorithm.md "Clean curves").
  bool spare_clean_curves = true;
  /// 1 where the sample is on a curve (is_on_curve()) with a clean fit (is_clean_fit()), kept in
  /// step by set_state() (a fixed point is not refitted), and how many there are: on noisy
  /// samples none, and the rule costs nothing (the bytes are allocated with the first one).
  std::vector<std::uint8_t> clean_fixed;
  std::size_t clean_fixed_count = 0;
  /// Sets clean_fixed[p] from p's state and fit.
  void note_clean_fixed(std::uint32_t p);
  /// clean_neighbourhood() of p, computed on first use and kept (it depends on the samples alone).
  [[nodiscard]] bool locally_clean(std::uint32_t p);
  /// locally_clean()'s answers so far: 0 not asked yet, 1 no, 2 yes (allocated on first use),
  /// and how many were yes (in the tile phase, summed over the tiles).
  std::vector<std::uint8_t> local_clean;
  std::size_t local_clean_found = 0;
  /// nearest_fit_residual() of p against kSmoothEndResidual and kSmoothEndLoose (features.h),
  /// computed on first use and kept in smooth_nearest (allocated on first use; 0 not asked yet):
  /// settle_smooth_end() asks it at every visit of a one-sided NONCONFORMING point, which noisy
  /// inputs make by the thousand.
  [[nodiscard]] SmoothNearest smooth_nearest_cached(std::uint32_t p);
  /// Fills smooth_nearest for p from its new fit if that is the fit of p and its
  /// kChainEndSamples nearest (K(p) of that size), the same fit nearest_fit_residual() makes: on
  /// noisy inputs almost every sample passes that size, and fit_blends_smooth_curves() and
  /// holds_smooth_curve() ask the class of every fitted point.
  void note_nearest_fit(std::uint32_t p);
  std::vector<std::uint8_t> smooth_nearest;
  /// Termini woken by a blocked open end (unblock_open_end()), each with that end: they grow at
  /// least until the end is in their K (rare, hence a map).
  std::unordered_map<std::uint32_t, std::uint32_t> woken_by;
  /// p was at its growth bound at its last visit and stayed pending only because pending
  /// neighbours were not settled (locally_exhausted()): its neighbours do not wait for it.
  std::vector<std::uint8_t> waits_at_bound;

  [[nodiscard]] std::size_t size() const { return state.size(); }
  /// The position of p in index order (ties in the rules go by it).
  [[nodiscard]] std::uint32_t order_of(std::uint32_t p) const { return rank.empty() ? p : rank[p]; }
  [[nodiscard]] int degree(std::uint32_t p) const { return detail::degree(links, p); }
  /// The slot of p holding q, or -1.
  [[nodiscard]] int slot_of(std::uint32_t p, std::uint32_t q) const {
    return links[p][0] == q ? 0 : links[p][1] == q ? 1 : -1;
  }
  /// The side list of fit[owner] that holds q (0 or 1), or -1 when q is not in that fit, in O(1)
  /// instead of a search of the lists: the fitted neighbours are always the first |fit| - 1
  /// entries of K(owner) (a revert restores an earlier, shorter prefix), so membership is a
  /// distance comparison with the last of them, and the side is the sign make_fit() split by.
  [[nodiscard]] int side_in(std::uint32_t owner, std::uint32_t q) const;
  /// Sets the state and keeps U in step with it.
  void set_state(std::uint32_t p, State s);
  /// Links p (slot sp) and q (slot sq); both slots must be free.
  void link(std::uint32_t p, int sp, std::uint32_t q, int sq);
  /// The first free slot of p, or -1.
  [[nodiscard]] int free_slot(std::uint32_t p) const {
    return links[p][0] == kNone ? 0 : links[p][1] == kNone ? 1 : -1;
  }
};

/// Local exhaustion's bound (connect.cpp, locally_exhausted()): a pending point stops growing at
/// kGrowthFactor times the largest fit among its settled neighbours plus kGrowthSlack. Blending
/// uses the same measure for a fit that grew past its neighbours' (blend_positions()).
inline constexpr std::size_t kGrowthFactor = 8;
inline constexpr std::size_t kGrowthSlack = 32;
/// The smallest K a linked open end is bounded at (connect.cpp, locally_exhausted()).
inline constexpr std::size_t kOpenEndGrowthFloor = 1024;
/// The floor is also where an unlinked pending point stops (connect.cpp). No pending point grows
/// past kGrowthCap (with Options::bound_open_ends): twice the floor, 3.5 times the largest
/// neighbourhood on the paper's data (578, bot); only linked ends get there.
inline constexpr std::size_t kGrowthCap = 2 * kOpenEndGrowthFloor;
/// Where a visit starts to grow K(p) by more than one (with Options::bound_open_ends): above the
/// largest neighbourhood of any shared data file (578, bot), so their runs are REF's step by step.
inline constexpr std::size_t kStepGrowthFrom = 640;

/// The size of K(p) after a visit that grows it (§5.4 C), not counting exhaustion: one more, as
/// in REF; from kStepGrowthFrom on (bounded runs only) a sixteenth more, stopping at the floor and
/// at the cap on the way, so that every bound is met exactly. Past 640 neighbours a point is an
/// open end or an outlier on its way to a bound (docs/algorithm.md "Growth in steps"): growing one
/// at a time, each fit of O(k) points, made them the bulk of all work on inputs with outliers
/// (the spiral with 1 % outliers of 10^6: 85 % of the fitted points).
inline std::size_t grown_size(std::size_t k, bool bounded) {
  if (!bounded || k < kStepGrowthFrom) return k + 1;
  std::size_t next = k + k / 16;
  for (const std::size_t stop : {kOpenEndGrowthFloor, kGrowthCap})
    if (k < stop && next > stop) next = stop;
  return next;
}

/// True when q is in K(p), i.e. no farther from p than the last of K(p).
bool holds_in_knn(const ConnectState& st, std::uint32_t p, std::uint32_t q);

/// Whether sample p and its kCleanFitMinSize - 1 nearest other samples make a clean fit
/// (is_clean_fit()): p lies on a noise-free stretch of curve, whatever K(p) has grown to. The
/// points of a noise-free curve mostly settle with fits of 3 to 5 points, which is_clean_fit()
/// cannot judge (three points always lie on a circle), and its open ends grow fits over several
/// bends, which are not clean. `knn`: p's cached neighbours, used when they are enough.
bool clean_neighbourhood(const NeighborIndex& index, std::uint32_t p, const GrowingNeighbors& knn);

/// An open end of a noise-free curve (docs/algorithm.md "Clean open ends"): p's fit is clean
/// (is_clean_fit()) or its neighbourhood is (clean_neighbourhood()).
bool is_clean_end(ConnectState& st, std::uint32_t p);

/// UnlinkOne (§5.5): clears slot i of p at both ends, demotes the former partner, adds p to Q.
void unlink_one(ConnectState& st, std::uint32_t p, int i);
/// UnlinkAll (§5.5): both slots; CURVE/TERMINUS -> CONFORMING, CORNER -> NONCONFORMING; p to Q.
void unlink_all(ConnectState& st, std::uint32_t p);

/// Chain(p, i) (§4.4): walk from p through T_i(p) along the curve while inside L_i(p).
/// `side_list` is the side list to stay in (normally L_i(p)). Returns the points visited.
std::vector<std::uint32_t> chain(const ConnectState& st, std::uint32_t p, int i,
                                 std::span<const std::uint32_t> side_list);

/// Chain(p, i) as a set: marks the walked points in st.chain_marks and returns their tag (O(k),
/// where the vector form with list searches was O(k^2)). Valid until the next walk.
std::uint32_t mark_chain(const ConnectState& st, std::uint32_t p, int i,
                         std::span<const std::uint32_t> side_list);

/// True for CURVE, TERMINUS and CORNER: points fixed on a curve.
inline bool is_on_curve(State s) {
  return s == State::curve || s == State::terminus || s == State::corner;
}

/// Condition 4 in REF's form (§4.5, rules 1-3) for a point with at least one link.
bool is_consistent(const ConnectState& st, std::uint32_t n);

/// One visit of p: steps A-J of ALGORITHM.md §5.4.
void visit(ConnectState& st, std::uint32_t p);

/// How many neighbours prefetch_neighbours() fetches per sample.
inline constexpr std::size_t kPrefetched = 8;
/// Fetches every sample's first kPrefetched neighbours in parallel, into st.prefetched, which the
/// K(p) borrow (the first pass needs them all; each list is touched by one thread only, so the
/// result does not depend on `threads`).
void prefetch_neighbours(ConnectState& st, unsigned threads);

/// Runs the visit loop until U is empty (or the pass cap / a stall stops it). `progress` (may be
/// empty) is called with the settled fraction now and then. With max_operations > 0, throws
/// LimitExceeded once Stats::operations passes it.
void run_visit_loop(ConnectState& st, const std::function<void(double)>& progress,
                    std::uint64_t max_operations = 0);

/// Check of the invariants of §5.2 (G1, state/degree, pending set; with `deep` also G3 =
/// Condition 4 with slot/side correspondence); throws InternalError naming the broken rule.
void check_invariants(const ConnectState& st, const char* where, bool deep = false);

}  // namespace fitconnect::detail
