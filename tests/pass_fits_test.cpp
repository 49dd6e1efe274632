// Fits made ahead for a pass (pass_fits.h) must not change the visit loop at all. Oracle: the loop
// without them. The synchronous mode makes every planned fit at once, so the hand-over (sizes,
// points visited twice in a pass, plans gone stale) is exercised deterministically; the helper
// thread must agree too, bit for bit.
#include "core/pass_fits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include "core/connect.h"
#include "core/neighbors.h"
#include "core/schedule.h"
#include "fitconnect/fitconnect.h"
#include "shapes.h"

using namespace fitconnect;
using namespace fitconnect::detail;

namespace {

struct LoopResult {
  Links links;
  std::vector<State> state;
  std::vector<std::vector<std::uint32_t>> sides;  // L0 then L1 of each fit
  std::vector<CircleFit> circles;
  ConnectCounters counters;
  std::uint64_t passes = 0;
  std::uint64_t used = 0;     // fits the visits took from PassFits
  std::uint64_t carried = 0;  // of those, made in the pass before as a guess
  std::uint64_t adopted = 0;  // neighbour fetches made ahead and taken
};

enum class Ahead { none, synchronous, helper_thread };

LoopResult run(const std::vector<Point>& pts, Ahead ahead, std::size_t min_size) {
  const NeighborIndex index(pts);
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 99999));
  std::optional<PassFits> fits;
  if (ahead != Ahead::none)
    st.ahead = &fits.emplace(
        st, min_size,
        ahead == Ahead::synchronous ? PassFits::Mode::synchronous : PassFits::Mode::helper_thread);
  run_visit_loop(st, {});
  if (fits) fits->finish();
  LoopResult r{
      st.links, st.state,    {}, {}, st.counters, st.pending->passes(), fits ? fits->used() : 0,
      fits ? fits->carried() : 0, fits ? fits->adopted() : 0};
  for (const PointFit& f : st.fit) {
    r.sides.emplace_back(f.side.all().begin(), f.side.all().end());
    r.sides.back().push_back(static_cast<std::uint32_t>(f.side[0].size()));  // where L1 starts
    r.circles.push_back(f.circle);
  }
  return r;
}

void expect_same(const LoopResult& a, const LoopResult& b) {
  EXPECT_EQ(a.links, b.links);
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.sides, b.sides);
  ASSERT_EQ(a.circles.size(), b.circles.size());
  for (std::size_t i = 0; i < a.circles.size(); ++i) {  // bit for bit
    ASSERT_EQ(a.circles[i].center.x, b.circles[i].center.x) << i;
    ASSERT_EQ(a.circles[i].center.y, b.circles[i].center.y) << i;
    ASSERT_EQ(a.circles[i].radius, b.circles[i].radius) << i;
  }
  EXPECT_EQ(a.counters.visits, b.counters.visits);
  EXPECT_EQ(a.counters.fits, b.counters.fits);
  EXPECT_EQ(a.counters.operations, b.counters.operations);
  EXPECT_EQ(a.passes, b.passes);
}

/// An open spiral with a few outliers: its ends and the outliers grow large neighbourhoods, few
/// points per pass (the case the helper is for).
std::vector<Point> spiral_with_outliers(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Point> p;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 1.0 + 4.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    p.push_back({t * std::cos(t), t * std::sin(t)});
  }
  for (int i = 0; i < 5; ++i)
    p.push_back({-14 + 28 * test::uniform01(rng), -14 + 28 * test::uniform01(rng)});
  std::shuffle(p.begin(), p.end(), rng);
  return p;
}


}  // namespace

TEST(PassFits, SynchronousHandOverLeavesTheLoopUnchanged) {
  const std::vector<std::vector<Point>> inputs = {
      test::noisy_circle_at_random_angles(2000, 0.03, 1),
      test::noisy_circle_at_random_angles(1500, 0.1, 2), spiral_with_outliers(400, 3),
      test::shuffled_grid(9, 11)};
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    SCOPED_TRACE(i);
    const LoopResult plain = run(inputs[i], Ahead::none, 0);
    const LoopResult ahead = run(inputs[i], Ahead::synchronous, 0);  // every fit planned
    expect_same(plain, ahead);
    // Nearly every visit of a pass is to a point pending at its start, with the size planned;
    // this fails if the planned sizes are wrong (e.g. for a point's first visit).
    EXPECT_GT(ahead.used, plain.counters.fits * 9 / 10) << "of " << plain.counters.fits << " fits";
    // Every fit after a point's first pass was also guessed a pass earlier (synchronously: all
    // guesses are made), and most guesses hold; this fails if the guessed sizes are off by one.
    std::uint64_t first_visits = 0;
    for (State s : plain.state) first_visits += s != State::unvisited;
    EXPECT_GT(ahead.carried, (ahead.used - std::min(ahead.used, first_visits)) * 8 / 10)
        << "of " << ahead.used << " fits taken";
    // Neighbourhoods that outgrow their cache get the fetch made with the guess (the caches
    // double: a few per point; over 1,000 on the noisy circles, 4 on the spiral, whose ends
    // settle at once since settle_smooth_end(), 23 before).
    EXPECT_GE(ahead.adopted, 3u);
  }
}

TEST(PassFits, HelperThreadLeavesTheLoopUnchanged) {
  for (const auto& pts :
       {test::noisy_circle_at_random_angles(3000, 0.05, 4), spiral_with_outliers(600, 5)}) {
    const LoopResult plain = run(pts, Ahead::none, 0);
    expect_same(plain, run(pts, Ahead::helper_thread, 0));
    expect_same(plain, run(pts, Ahead::helper_thread, 64));
  }
}

TEST(PassFits, ReconstructIsIdenticalOnOneAndTwoThreads) {
  // Through the public API with the default threshold: the spiral's ends grow past it.
  const auto pts = spiral_with_outliers(3000, 6);
  Options one, two;
  one.threads = 1;
  two.threads = 2;
  const Result a = reconstruct(pts, one), b = reconstruct(pts, two);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t c = 0; c < a.curves.size(); ++c) {
    EXPECT_EQ(a.curves[c].indices, b.curves[c].indices);
    EXPECT_EQ(a.curves[c].closed, b.curves[c].closed);
    EXPECT_EQ(a.curves[c].points, b.curves[c].points);  // bitwise
  }
  EXPECT_EQ(a.stats.operations, b.stats.operations);
  EXPECT_EQ(a.stats.visits, b.stats.visits);
}
