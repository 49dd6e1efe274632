// The fits of a pass, made ahead on a helper thread (issue 8: "parallel per-point fits where
// results cannot depend on order").
//
// The visit loop is sequential: REF's order decides the curves (ALGORITHM.md §5.3). But the fit a
// visit makes depends on nothing the loop changes: it is make_fit() of {p} ∪ K(p), and K(p) grows
// only when p itself is visited, by one (§5.4 C; by grown_size() past 640 neighbours). At the start of a pass, U is known, and nearly
// every point in it is visited once in that pass (on the paper's data and the noisy benchmarks,
// visits per pass are within 3 % of |U| at its start). So a helper thread walks U in visit order
// and fits each point with its next neighbourhood size, while the main thread visits; a visit
// takes the helper's fit if it was made for exactly the K(p) it fits, and otherwise (not made yet,
// or a guess gone stale) fits itself. Either way the fit is the same function of the same input:
// results are identical, bit for bit, with or without the helper.
//
// A pass ahead: each plan also holds the next pass's fits, guessing that each point is visited
// once in this pass and stays pending (its K then grown once more), and the helper makes those
// first, then what the visits have not reached of this pass's. The next pass takes the guesses
// that hold. Without them the helper started every pass together with the visits and, on the
// paper's files, where a pass is 40-200 visits, mostly ran just behind them: the visit waited for
// the fit it was making (docs/performance.md, 12th round).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "core/curves.h"  // kNone
#include "core/fit_state.h"
#include "core/neighbors.h"
#include "core/spatial_order.h"

namespace fitconnect::detail {

struct ConnectState;

class PassFits {
 public:
  /// How planned fits get made: by the helper thread, or all at once by start_pass() itself (a
  /// deterministic mode for tests of the hand-over; no thread, no speed-up).
  enum class Mode { helper_thread, synchronous };
  /// Fits smaller than `min_size` points are left to the visit.
  PassFits(const ConnectState& st, std::size_t min_size, Mode mode = Mode::helper_thread);
  /// With the measured threshold for st's size, min_size_for() (docs/performance.md, third,
  /// eighth, tenth and twentieth rounds).
  explicit PassFits(const ConnectState& st);
  /// On inputs of one tile (the paper's files) fits from 16 points (BUNNY 0.89×, fig10c 0.86× the
  /// time of 256; from 4 or 8 the paper's files gain a few % more but noisy circles of 1,000 to
  /// 8,000 samples lose up to 40 %). On larger ones from 32: the open ends and outliers gain
  /// (spiral with outliers 10^4-10^6 0.88-0.97× the time of 256, which was 0.56× that of 1,024 at
  /// 10^5), and the circles do not move; from 8 or fewer the noise-free circle of 10^6 plans its
  /// many small fits for more than they save (1.08×, 4: 1.32× and twice the memory).
  static std::size_t min_size_for(std::size_t samples) {
    return samples <= kTileSize ? 16 : 32;
  }
  ~PassFits();
  PassFits(const PassFits&) = delete;
  PassFits& operator=(const PassFits&) = delete;

  /// At the start of a pass, before its first visit (main thread): plans a fit for every point
  /// of U with its next neighbourhood size (taking those the previous pass guessed right), and a
  /// guess at the next pass's, grown once more (grown_size()). May extend neighbour caches (never K(p) itself).
  void start_pass(ConnectState& st);
  /// At the start of visit(p), before K(p) changes: p's planned fit if it was made for the first
  /// `size` entries of K(p) (the size after this visit's growth). Either way p's plan is
  /// withdrawn (waiting for the helper if it is fitting p right now), and so is p's guess for
  /// the next pass once this visit reaches its size (the guess would be stale, and past it the
  /// visit may move the neighbour cache the guess reads).
  std::optional<PointFit> claim(std::uint32_t p, std::size_t size);
  /// Memory hints for the visit of p a few visits from now (no effect on results): with
  /// `ahead` = 2 the lines of p's job that the helper writes (its stage and record), with 1, if
  /// the fit is made, its side lists. claim() reads these lines right after the other core wrote
  /// them; fetched a visit ahead, the transfers overlap the visits before.
  void prefetch(std::uint32_t p, int ahead) const;
  /// True while this pass has a plan (prefetch() has something to fetch).
  [[nodiscard]] bool planned() const { return now_.count() > 0; }
  /// Stops planning: waits until the helper no longer reads the state (call before the state
  /// changes other than through visits, and before it is destroyed).
  void finish();

  /// Fits made ahead and taken by a visit (a measure, not a decision).
  [[nodiscard]] std::uint64_t used() const { return used_; }
  /// Of those, the ones made during the previous pass, as a guess at this pass's K(p).
  [[nodiscard]] std::uint64_t carried() const { return carried_; }
  /// Neighbour fetches the helper made ahead and a neighbour cache took (GrowingNeighbors::adopt).
  [[nodiscard]] std::uint64_t adopted() const { return adopted_; }

 private:
  enum Stage : int { kPlanned, kFitting, kReady, kWithdrawn };
  /// A fit made by the helper. It lives in a pool and moves from plan to plan by index, so that
  /// taking last pass's guess into this pass's plan copies nothing, and the main thread touches
  /// what the helper wrote only in the visit that takes it (each such cache line is a transfer
  /// between cores).
  struct Made {
    bool failed = false;
    PointFit fit;  // its side lists empty: they travel in `sides`, below
    // L0 then L1 (n0 entries of L0), in storage the record owns: memory the helper allocates and
    // the main thread later frees goes back to the helper's malloc arena under its lock, which
    // cost as much as the fits saved (docs/performance.md, tenth round). The visit copies them.
    std::vector<std::uint32_t> sides;
    std::uint32_t n0 = 0;
    // For a guess whose point will need more neighbours cached when the next pass is planned:
    // that fetch, made ahead (GrowingNeighbors::fetch()), in a buffer the main thread reserved
    // (so that the cache adopting it never frees a block of the helper's arena).
    std::vector<std::uint32_t> more;
    std::uint32_t more_for = 0;  // the k it was fetched for (0: none)
  };
  /// What to fit: written by the main thread only (the helper reads a job once it holds it).
  struct Job {
    std::uint32_t p = 0;
    std::uint32_t size = 0;
    const std::uint32_t* neighbours = nullptr;  // K(p)'s cache: stable while the job is planned
    std::uint32_t cached = 0;                   // the length of that cache
    std::uint32_t made = 0;                     // its record in the pool
    std::uint32_t fetch_for = 0;  // a guess: fetch for this k after fitting (0: no fetch)
  };
  /// Jobs in the order the helper makes them, their stages, and the map from samples to them.
  struct Plan {
    std::vector<Job> jobs;
    std::unique_ptr<std::atomic<int>[]> stage;  // one per job (the only part both threads write)
    std::size_t capacity = 0;                   // of `stage`
    std::vector<std::uint32_t> of;              // sample -> its job, or kNone (lazy)
    [[nodiscard]] std::size_t count() const { return jobs.size(); }
  };

  void run();
  void make(const Job& job);
  /// Adds a job for p to `plan` (stage planned), with a fresh record or the given one.
  std::uint32_t add(Plan& plan, std::uint32_t p, std::uint32_t size,
                    std::span<const std::uint32_t> cache, std::uint32_t made = kNone);
  /// Takes job j of `plan` from the helper (waits if it is making it right now) and unmaps it;
  /// true if its fit is made.
  static bool withdraw(Plan& plan, std::uint32_t j);
  /// Returns the records of every job still in `plan` (those not taken) and empties it.
  void clear(Plan& plan);
  void park();  // waits until the helper has stopped touching the plans

  const NeighborIndex& index_;
  std::span<const Point> points_;
  std::size_t min_size_;
  Mode mode_;
  std::size_t samples_;  // st.size()
  // This pass's plan, the guesses at the next pass's fits, and (within start_pass() only) the
  // guesses made during the previous pass.
  Plan now_, next_, last_;
  std::vector<std::unique_ptr<Made>> made_;  // the records (they never move; none until a plan)
  std::vector<std::uint32_t> free_made_;     // records no job holds
  std::vector<std::uint32_t> reserved_;      // per record: the side lists' capacity reserved
  std::vector<std::uint32_t> order_;  // scratch: U in visit order
  std::uint64_t used_ = 0, carried_ = 0, adopted_ = 0;
  std::size_t largest_ = 0;  // the largest fit size a visit has asked for

  // Hand-over between the main thread and the helper. A plan is published (main), then either
  // taken (helper: it walks next_'s jobs, then now_'s) or retracted (main, at the end of a pass
  // it was not taken in), and a taken plan is done when the helper has finished or abandoned the
  // walk.
  enum PlanStage : int { kNoPlan, kPublished, kTaken };
  // On a cache line of their own: the helper reads them all the time (abandon_ before every fit,
  // generation_ while it waits), and the counters above, which every visit that claims a fit
  // writes, shared their line (docs/performance.md, 22nd round).
  alignas(64) std::atomic<int> plan_{kNoPlan};
  std::atomic<std::uint64_t> generation_{0};  // bumped with every plan, and to stop the helper
  std::atomic<bool> abandon_{false};          // main asks the helper to stop walking
  std::atomic<bool> stop_{false};
  std::atomic<bool> sleeping_{false};
  alignas(64) std::thread helper_;
};

}  // namespace fitconnect::detail
