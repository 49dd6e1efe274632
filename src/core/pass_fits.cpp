#include "core/pass_fits.h"

#include <algorithm>
#include <exception>

#include "core/connect.h"
#include "core/huge_pages.h"

namespace fitconnect::detail {
namespace {

/// A plan is worth a helper thread once it holds this many fitted points (about 0.1 ms of work).
constexpr std::size_t kWorthAThread = 4096;
/// Yields before the helper sleeps between plans: passes follow each other within microseconds,
/// but a helper that spins longer burns its core for little (a visit never waits for it to wake).
constexpr int kSpins = 64;

void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

PassFits::PassFits(const ConnectState& st, std::size_t min_size, Mode mode)
    : points_(st.points), min_size_(min_size), mode_(mode), samples_(st.size()) {}

PassFits::PassFits(const ConnectState& st) : PassFits(st, min_size_for(st.size())) {}

PassFits::~PassFits() {
  finish();
  if (helper_.joinable()) {
    stop_.store(true);
    generation_.fetch_add(1);
    generation_.notify_one();
    helper_.join();
  }
}

void PassFits::make(Job& job) const {
  try {
    job.fit = make_fit(points_, job.p, {job.neighbours, job.size}, SideOrder::if_conforming);
    const auto l0 = job.fit.side[0], l1 = job.fit.side[1];
    job.n0 = static_cast<std::uint32_t>(l0.size());
    job.sides.assign(l0.begin(), l0.end());
    job.sides.insert(job.sides.end(), l1.begin(), l1.end());
    job.fit.side = SideLists();  // freed here, on the thread that allocated it
  } catch (...) {
    job.failed = true;  // the visit fits it itself (and meets the error there, if any)
  }
}

void PassFits::park() {
  int published = kPublished;
  if (plan_.compare_exchange_strong(published, kNoPlan))
    return;  // never taken: nothing to wait for
  abandon_.store(true);
  while (plan_.load() != kNoPlan) relax();  // at most the one fit the helper is making
}

void PassFits::finish() {
  park();
  for (std::size_t j = 0; j < job_count_; ++j) {
    job_of_[jobs_[j].p] = kNone;
    jobs_[j].fit = PointFit{};
  }
  job_count_ = 0;
}

void PassFits::start_pass(ConnectState& st) {
  finish();
  // K grows by one per visit, so no point's next fit can exceed the largest yet by more than one:
  // while that is below the threshold there is nothing to plan (and U need not be listed).
  if (largest_ + 2 < min_size_) return;
  // The map from samples to jobs is made with the first plan: most large inputs never plan one
  // (no fit reaches 256 points on a curve with little noise), and at 10^6 samples it is 4 MB.
  if (job_of_.empty()) job_of_ = large_vector<std::uint32_t>(samples_, kNone);
  st.pending->pending_in_order(order_);
  if (order_.size() > job_capacity_) {
    job_capacity_ = std::max(order_.size(), 2 * job_capacity_);
    jobs_ = std::make_unique<Job[]>(job_capacity_);
  }
  std::size_t work = 0;
  for (std::uint32_t q : order_) {
    // The size of K(q) after its visit in this pass (§5.4 C), if that visit refits.
    std::size_t size = 0;
    if (st.state[q] == State::unvisited)
      size = 2;
    else if (!st.knn[q].exhausted(st.index))
      size = st.knn[q].size() + 1;
    if (size + 1 < min_size_ || size == 0) continue;
    // The job reads q's neighbour cache, so it must hold the whole neighbourhood now: the visit
    // then grows K(q) inside it, and nothing else touches it until q's claim.
    st.knn[q].ensure_cached(st.index, q, size);
    Job& job = jobs_[job_count_];
    job.p = q;
    job.size = static_cast<std::uint32_t>(size);
    job.neighbours = st.knn[q].cached().data();
    job.failed = false;
    job.stage.store(kPlanned, std::memory_order_relaxed);
    job_of_[q] = static_cast<std::uint32_t>(job_count_++);
    work += size + 1;
  }
  if (job_count_ == 0) return;
  if (mode_ == Mode::synchronous) {
    for (std::size_t j = 0; j < job_count_; ++j) {
      make(jobs_[j]);
      jobs_[j].stage.store(kReady, std::memory_order_relaxed);
    }
    return;
  }
  if (!helper_.joinable()) {
    if (work < kWorthAThread) return;  // the visits fit them; jobs stay planned
    try {
      helper_ = std::thread([this] { run(); });
    } catch (const std::exception&) {
      mode_ = Mode::synchronous;  // no thread to be had: plans are only bookkeeping now
      min_size_ = static_cast<std::size_t>(-1);
      return;
    }
  }
  // Publish: the helper walks jobs_[0, job_count_) from the start.
  abandon_.store(false);
  plan_.store(kPublished);
  generation_.fetch_add(1);
  if (sleeping_.load()) generation_.notify_one();
}

std::optional<PointFit> PassFits::claim(std::uint32_t p, std::size_t size) {
  largest_ = std::max(largest_, size);
  if (job_count_ == 0) return std::nullopt;  // no plan: no look at job_of_ (a cache miss per visit)
  const std::uint32_t j = job_of_[p];
  if (j == kNone) return std::nullopt;
  job_of_[p] = kNone;
  Job& job = jobs_[j];
  int expected = kPlanned;
  if (job.stage.compare_exchange_strong(expected, kWithdrawn)) return std::nullopt;
  while (job.stage.load(std::memory_order_acquire) == kFitting) relax();
  std::optional<PointFit> out;
  if (job.size == size && !job.failed) {
    out = std::move(job.fit);
    const std::span<const std::uint32_t> sides(job.sides);
    out->side = SideLists(sides.first(job.n0), sides.subspan(job.n0));
    ++used_;
  }
  job.fit = PointFit{};
  return out;
}

void PassFits::run() {
  std::uint64_t seen = 0;
  while (true) {
    // Wait for a new plan: spin briefly (passes follow each other within microseconds), then
    // sleep.
    for (int spin = 0; generation_.load() == seen && spin < kSpins; ++spin)
      std::this_thread::yield();
    if (generation_.load() == seen) {
      sleeping_.store(true);
      generation_.wait(seen);
      sleeping_.store(false);
    }
    if (stop_.load()) return;
    seen = generation_.load();
    int published = kPublished;
    if (!plan_.compare_exchange_strong(published, kTaken)) continue;  // retracted already
    for (std::size_t j = 0; j < job_count_ && !abandon_.load(std::memory_order_relaxed); ++j) {
      Job& job = jobs_[j];
      int expected = kPlanned;
      if (!job.stage.compare_exchange_strong(expected, kFitting, std::memory_order_acq_rel))
        continue;
      make(job);
      job.stage.store(kReady, std::memory_order_release);
    }
    plan_.store(kNoPlan);
  }
}

}  // namespace fitconnect::detail
