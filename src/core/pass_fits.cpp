#include "core/pass_fits.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#include "core/connect.h"
#include "core/huge_pages.h"
#include "core/parallel.h"

namespace fitconnect::detail {
namespace {

/// A plan is worth a helper thread once it holds this many fitted points (about 0.1 ms of work).
constexpr std::size_t kWorthAThread = 4096;
/// How long the helper yields before it sleeps between plans: passes follow each other within
/// microseconds to a few milliseconds, and every sleep is a chance for the scheduler to wake the
/// helper on the main thread's CPU, where it shares that core until a balancer moves it.
constexpr auto kSpinFor = std::chrono::microseconds(1000);

void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

PassFits::PassFits(const ConnectState& st, std::size_t min_size, Mode mode)
    : index_(st.index), points_(st.points), min_size_(min_size), mode_(mode), samples_(st.size()) {}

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

void PassFits::make(const Job& job) {
  Made& out = *made_[job.made];
  out.more_for = 0;
  try {
    out.failed = false;
    out.fit = make_fit(points_, job.p, {job.neighbours, job.size}, SideOrder::if_conforming);
    const auto l0 = out.fit.side[0], l1 = out.fit.side[1];
    out.n0 = static_cast<std::uint32_t>(l0.size());
    out.sides.assign(l0.begin(), l0.end());
    out.sides.insert(out.sides.end(), l1.begin(), l1.end());
    out.fit.side = SideLists();  // freed here, on the thread that allocated it
    if (job.fetch_for > 0) {
      // Into the buffer the main thread reserved for it: assign() within its capacity.
      const std::vector<std::uint32_t> list =
          GrowingNeighbors::fetch(index_, job.p, job.fetch_for, {job.neighbours, job.cached});
      out.more.assign(list.begin(), list.end());
      out.more_for = job.fetch_for;
    }
  } catch (...) {
    out.failed = true;  // the visit fits it itself (and meets the error there, if any)
  }
}

std::uint32_t PassFits::add(Plan& plan, std::uint32_t p, std::uint32_t size,
                            std::span<const std::uint32_t> cache, std::uint32_t made) {
  if (made == kNone) {
    if (free_made_.empty()) {
      made = static_cast<std::uint32_t>(made_.size());
      made_.push_back(std::make_unique<Made>());
      reserved_.push_back(0);
    } else {
      made = free_made_.back();
      free_made_.pop_back();
    }
    // The side lists' storage, sized here on the main thread, so that the helper fills it
    // within its capacity: grown by the helper, these buffers (one per record, each as large as
    // the largest fit it held) lay in the helper's own malloc arena, on fresh 4 KB pages, about
    // 120 page faults on the helper's first Monitor run (docs/performance.md, 26th round). The
    // size reserved is kept here too: the vector itself is on a line the helper writes.
    // With room to grow: a point's fit grows by one a pass, so a buffer of the exact size is
    // soon outgrown and made anew (Monitor: 3,800 of a run's 26,000 allocations; 1.02-1.03x on
    // the large paper files, docs/performance.md, twenty-eighth round).
    if (reserved_[made] < size) {
      const std::uint32_t room = size + size / 2 + 16;
      made_[made]->sides.reserve(room);
      reserved_[made] = room;
    }
  }
  const auto j = static_cast<std::uint32_t>(plan.jobs.size());
  if (j == plan.capacity) {
    // Grows between passes only (the helper is parked): the stages move over.
    const std::size_t grown = std::max<std::size_t>(64, 2 * plan.capacity);
    auto larger = std::make_unique<std::atomic<int>[]>(grown);
    for (std::size_t i = 0; i < j; ++i)
      larger[i].store(plan.stage[i].load(std::memory_order_relaxed), std::memory_order_relaxed);
    plan.stage = std::move(larger);
    plan.capacity = grown;
  }
  plan.jobs.push_back({p, size, cache.data(), static_cast<std::uint32_t>(cache.size()), made, 0});
  plan.stage[j].store(kPlanned, std::memory_order_relaxed);
  plan.of[p] = j;
  return j;
}

bool PassFits::withdraw(Plan& plan, std::uint32_t j) {
  plan.of[plan.jobs[j].p] = kNone;
  // A made fit (nine in ten) is left as it is: the helper never touches a job again once it is
  // ready, and nothing reads the stage of a job no map leads to. So the line the helper wrote is
  // only read here (a compare-and-swap would take it over, a second transfer between cores).
  int expected = plan.stage[j].load(std::memory_order_acquire);
  if (expected == kReady) return true;
  if (expected == kPlanned && plan.stage[j].compare_exchange_strong(expected, kWithdrawn))
    return false;
  while (expected == kFitting) {
    relax();
    expected = plan.stage[j].load(std::memory_order_acquire);
  }
  return expected == kReady;
}

void PassFits::clear(Plan& plan) {
  for (std::size_t j = 0; j < plan.jobs.size(); ++j) {
    const Job& job = plan.jobs[j];
    plan.of[job.p] = kNone;
    if (job.made == kNone) continue;  // taken by a visit or into another plan
    free_made_.push_back(job.made);
    // A fetch not taken: its buffer goes (the next job reserves what it needs).
    if (job.fetch_for > 0) std::vector<std::uint32_t>().swap(made_[job.made]->more);
  }
  plan.jobs.clear();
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
  clear(now_);
  clear(next_);
  // The records stay (with their buffers) for the next plan, or go with this object.
}

void PassFits::start_pass(ConnectState& st) {
  park();
  clear(now_);
  std::swap(last_, next_);  // the previous pass's guesses: taken below where they hold
  // K grows by one per visit (below kStepGrowthFrom, far above the threshold), so no point's fit
  // in the next pass can exceed the largest yet by more than two: while that is below the
  // threshold there is nothing to plan.
  if (largest_ + 3 < min_size_) {
    clear(last_);
    return;
  }
  // The maps from samples to jobs are made with the first plan: most large inputs never plan one
  // (no fit of the noise-free circle reaches 32 points), and at 10^6 samples each is 4 MB.
  for (Plan* plan : {&now_, &next_, &last_})
    if (plan->of.empty()) plan->of = large_vector<std::uint32_t>(samples_, kNone);
  st.pending->pending_in_order(order_);
  const std::size_t n = st.size();
  // The size K(q) grows to in a visit (grown_size(), clamped at the others there are); after its
  // visit in this pass (§5.4 C), if that visit refits (0 if not); after its visit in the next
  // pass, if it is visited once in this one and stays pending, after(that).
  auto after = [&](std::size_t k) { return std::min(grown_size(k, st.bound_open_ends), n - 1); };
  auto size_now = [&](std::uint32_t q) -> std::size_t {
    if (st.state[q] == State::unvisited) return 2;
    return st.knn[q].exhausted(st.index) ? 0 : after(st.knn[q].size());
  };
  if (mode_ == Mode::helper_thread && !helper_.joinable()) {
    // No helper yet: plan only once there is enough work for one (small inputs never start it,
    // and their visits should not pay for plans nobody makes).
    std::size_t work = 0;
    for (std::uint32_t q : order_)
      if (const std::size_t size = size_now(q); size + 2 >= min_size_) work += 2 * size + 3;
    if (work < kWorthAThread) {
      clear(last_);
      return;
    }
  }
  for (std::uint32_t q : order_) {
    const std::size_t size = size_now(q);
    if (size == 0) continue;
    const bool exhausted_then = size + 1 >= n;  // K(q) holds every other sample after this pass
    const std::size_t size_next = exhausted_then ? 0 : after(size);
    const bool now = size + 1 >= min_size_;
    const bool next = !exhausted_then && size_next + 1 >= min_size_;
    if (!now && !next) continue;
    // Last pass's guess for q, if it was made: its fetch of more neighbours, if it made one for
    // what is needed now, and its fit, if made for this size.
    const std::uint32_t g = last_.of[q];
    // Its record is not read here (a failed fit is caught by claim()): the helper wrote it, so
    // each read was a transfer from the other core, more than half of this loop's time on fish
    // (docs/performance.md, 26th round).
    Job* guess = g != kNone && last_.stage[g].load(std::memory_order_relaxed) == kReady
                     ? &last_.jobs[g]
                     : nullptr;
    const std::size_t need = next ? size_next : size;
    if (guess && st.knn[q].needs_fetch(st.index, need)) {
      Made& m = *made_[guess->made];
      if (m.more_for == need) {
        st.knn[q].adopt(std::move(m.more));
        ++adopted_;
      }
      m.more_for = 0;
    }
    // A job reads q's neighbour cache, so it must hold the whole neighbourhood now: the visits
    // then grow K(q) inside it, and nothing else touches it while the job is planned.
    st.knn[q].ensure_cached(st.index, q, need);
    const std::span<const std::uint32_t> cache = st.knn[q].cached();
    if (now) {
      std::uint32_t made = kNone;
      if (guess && guess->size == size) {
        made = guess->made;
        guess->made = kNone;
      }
      const std::uint32_t j = add(now_, q, static_cast<std::uint32_t>(size), cache, made);
      if (made != kNone) {
        now_.stage[j].store(kReady, std::memory_order_relaxed);
        ++carried_;
      }
    }
    if (next) {
      const std::uint32_t j = add(next_, q, static_cast<std::uint32_t>(size_next), cache);
      // If the guess holds, the next plan asks for more neighbours than the guess fits (above):
      // when the cache cannot give them, the helper fetches them after the fit.
      const std::size_t then = size_next + 1 < n ? after(size_next) : 0;
      if (then > 0 && then + 1 >= min_size_ && st.knn[q].needs_fetch(st.index, then)) {
        Job& job = next_.jobs[j];
        job.fetch_for = static_cast<std::uint32_t>(then);
        made_[job.made]->more.reserve(GrowingNeighbors::fetch_count(st.index, then, cache.size()));
      }
    }
  }
  clear(last_);
  if (now_.count() == 0 && next_.count() == 0) return;
  if (mode_ == Mode::synchronous) {
    for (Plan* plan : {&now_, &next_})
      for (std::size_t j = 0; j < plan->count(); ++j) {
        if (plan->stage[j].load(std::memory_order_relaxed) != kPlanned) continue;
        make(plan->jobs[j]);
        plan->stage[j].store(kReady, std::memory_order_relaxed);
      }
    return;
  }
  if (!helper_.joinable()) {
    try {
      helper_ = std::thread([this, cpu = current_cpu()] {
        leave_cpu(cpu);
        run();
      });
    } catch (const std::exception&) {
      mode_ = Mode::synchronous;  // no thread to be had: plans are only bookkeeping now
      min_size_ = static_cast<std::size_t>(-1);
      return;
    }
  }
  // Publish: the helper makes next_'s jobs, then what is left of now_'s (see run()).
  abandon_.store(false);
  plan_.store(kPublished);
  generation_.fetch_add(1);
  if (sleeping_.load()) generation_.notify_one();
}

void PassFits::prefetch(std::uint32_t p, int ahead) const {
  if (!planned()) return;
  const std::uint32_t j = now_.of[p];
  if (j == kNone) return;
  const Job& job = now_.jobs[j];
  if (ahead >= 2) {
    __builtin_prefetch(&now_.stage[j]);
    const auto* record = reinterpret_cast<const char*>(made_[job.made].get());
    for (std::size_t line = 0; line < sizeof(Made); line += 64) __builtin_prefetch(record + line);
    return;
  }
  // The side lists only once the fit is made (acquire: the helper no longer writes the record).
  if (now_.stage[j].load(std::memory_order_acquire) != kReady) return;
  const Made& m = *made_[job.made];
  const auto* data = reinterpret_cast<const char*>(m.sides.data());
  const std::size_t bytes = m.sides.size() * sizeof(std::uint32_t);
  for (std::size_t at = 0; at < bytes; at += 64) __builtin_prefetch(data + at);
}

std::optional<PointFit> PassFits::claim(std::uint32_t p, std::size_t size) {
  largest_ = std::max(largest_, size);
  if (next_.count() > 0) {
    // p's guess for the next pass: stale once this visit reaches its size (p visited twice in
    // this pass), and past it the visit may move the cache the guess reads.
    if (const std::uint32_t g = next_.of[p]; g != kNone && size >= next_.jobs[g].size) {
      withdraw(next_, g);
      free_made_.push_back(next_.jobs[g].made);
      next_.jobs[g].made = kNone;
    }
  }
  if (now_.count() == 0) return std::nullopt;  // no plan: no look at the map (a cache miss per visit)
  const std::uint32_t j = now_.of[p];
  if (j == kNone) return std::nullopt;
  Job& job = now_.jobs[j];
  const bool made = withdraw(now_, j);
  std::optional<PointFit> out;
  if (made && job.size == size && !made_[job.made]->failed) {
    Made& m = *made_[job.made];
    out = std::move(m.fit);
    const std::span<const std::uint32_t> sides(m.sides);
    out->side = SideLists(sides.first(m.n0), sides.subspan(m.n0));
    ++used_;
  }
  free_made_.push_back(job.made);
  job.made = kNone;
  return out;
}

void PassFits::run() {
  std::uint64_t seen = 0;
  while (true) {
    // Wait for a new plan: yield for a while (kSpinFor), then sleep.
    const auto until = std::chrono::steady_clock::now() + kSpinFor;
    for (unsigned spin = 1; generation_.load() == seen; ++spin) {
      std::this_thread::yield();
      if (spin % 32 == 0 && std::chrono::steady_clock::now() > until) break;
    }
    if (generation_.load() == seen) {
      sleeping_.store(true);
      generation_.wait(seen);
      sleeping_.store(false);
    }
    if (stop_.load()) return;
    seen = generation_.load();
    int published = kPublished;
    if (!plan_.compare_exchange_strong(published, kTaken)) continue;  // retracted already
    // The next pass's guesses first: the visits reach this pass's jobs soon after it starts, so
    // racing them there mostly ends with a visit waiting for the fit being made (the helper
    // then stays just behind the visits for the rest of the pass), while the guesses are needed
    // only when the next pass starts. What is left of this pass's plan comes after.
    for (Plan* plan : {&next_, &now_}) {
      for (std::size_t j = 0; j < plan->count() && !abandon_.load(std::memory_order_relaxed); ++j) {
        int expected = kPlanned;
        if (!plan->stage[j].compare_exchange_strong(expected, kFitting, std::memory_order_acq_rel))
          continue;
        make(plan->jobs[j]);
        plan->stage[j].store(kReady, std::memory_order_release);
      }
    }
    plan_.store(kNoPlan);
  }
}

}  // namespace fitconnect::detail
