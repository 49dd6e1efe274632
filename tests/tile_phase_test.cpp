// The tile phase (tile_phase.h): on inputs of several tiles every tile is reconstructed on its
// own, in parallel, before the passes over all samples. Oracles: the whole input's neighbour lists
// (every K(p) the phase leaves must be the whole input's), the visit loop's invariants with
// Condition 4, the same state for any thread count, and the truth of the shapes.
#include "core/tile_phase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "core/connect.h"
#include "core/neighbors.h"
#include "core/schedule.h"
#include "core/spatial_order.h"
#include "fitconnect/fitconnect.h"
#include "fitconnect/metrics.h"
#include "shapes.h"

using namespace fitconnect;
using namespace fitconnect::detail;
using namespace fitconnect::test;

namespace {

/// The visit loop's state over `input` as reconstruct() sets it up for the tiled schedule.
struct Setup {
  SpatialOrder order;
  std::vector<Point> points;  // internal (spatial) numbering
  std::vector<std::uint32_t> key, unkey;
  std::unique_ptr<NeighborIndex> index;
  std::unique_ptr<ConnectState> st;
  TilePhaseCounters counters;
};

std::unique_ptr<Setup> tile_phase(const std::vector<Point>& input, unsigned threads) {
  auto s = std::make_unique<Setup>();
  s->order = make_spatial_order(input);
  s->points = permute_points(input, s->order);
  make_tiled_visit_order(s->order, s->key, s->unkey);
  s->index = std::make_unique<NeighborIndex>(s->points, s->order.rank, s->order.unrank);
  s->st = std::make_unique<ConnectState>(
      *s->index, make_schedule(Schedule::tiled, input.size(), 99999, s->key, s->unkey),
      s->order.rank, s->order.unrank);
  s->counters =
      run_tile_phase(*s->st, s->order, TiledOrder{s->key, s->unkey}, threads, 99999, 0, {});
  return s;
}

/// A noisy circle (δ = 3 h) and, beside it, an open arc with a few outliers: closed and open
/// curves, ends and outliers, cut by the tiles.
std::vector<Point> mixed_input() {
  auto pts = noisy_circle_at_random_angles(24000, 3 * 2 * std::numbers::pi / 24000, 3);
  auto a = arc(6000, 1.5, 0.2, 2.8);
  add_noise(a, 0.0005, 4);
  pts = concat(pts, a);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 60; ++i) pts.push_back({4 * uniform01(rng) - 2, 4 * uniform01(rng) - 2});
  return shuffled(pts, 6);
}

TEST(TilePhase, LeavesTheWholeInputsNeighbourListsAndAValidState) {
  const auto pts = mixed_input();
  const auto s = tile_phase(pts, 2);
  const ConnectState& st = *s->st;
  ASSERT_GT(s->order.tile_start.size(), 3u);
  // Every K(p) grew only by neighbours the whole input's K(p) has, in the same order.
  for (std::uint32_t p = 0; p < st.size(); ++p) {
    const auto list = st.knn[p].list();
    if (list.empty()) continue;
    const auto whole = s->index->nearest_others(p, list.size());
    ASSERT_TRUE(std::equal(list.begin(), list.end(), whole.begin(), whole.end())) << "sample " << p;
  }
  // The merged state is one the visit loop can go on from: degrees, states, U, Condition 4.
  EXPECT_NO_THROW(check_invariants(st, "the test's tile phase", true));
  // Work was done in every tile, and what waits is a thin seam, not the tiles.
  std::size_t pending = 0;
  for (std::size_t t = 0; t < s->order.tile_start.size(); ++t) {
    std::size_t settled = 0;
    for (std::uint32_t p = s->order.tile_start[t]; p < s->order.tile_end(t); ++p)
      settled += is_pending(st.state[p]) ? 0 : 1;
    EXPECT_GT(settled, (s->order.tile_end(t) - s->order.tile_start[t]) / 2) << "tile " << t;
  }
  for (std::uint32_t p = 0; p < st.size(); ++p) pending += is_pending(st.state[p]) ? 1 : 0;
  EXPECT_EQ(pending, s->counters.deferred);
  EXPECT_GT(pending, 0u);
  EXPECT_EQ(pending, st.pending->pending());
  EXPECT_GT(st.counters.visits, pts.size());
}

TEST(TilePhase, StateDoesNotDependOnTheThreadCount) {
  const auto pts = mixed_input();
  const auto a = tile_phase(pts, 1);
  for (unsigned threads : {2u, 3u}) {
    const auto b = tile_phase(pts, threads);
    const ConnectState &x = *a->st, &y = *b->st;
    ASSERT_EQ(x.state, y.state) << threads << " threads";
    ASSERT_EQ(x.links, y.links) << threads << " threads";
    for (std::uint32_t p = 0; p < x.size(); ++p) {
      const auto kx = x.knn[p].list(), ky = y.knn[p].list();
      ASSERT_TRUE(std::equal(kx.begin(), kx.end(), ky.begin(), ky.end())) << "sample " << p;
      const auto fx = x.fit[p].side.all(), fy = y.fit[p].side.all();
      ASSERT_TRUE(std::equal(fx.begin(), fx.end(), fy.begin(), fy.end())) << "sample " << p;
      ASSERT_EQ(x.fit[p].side[0].size(), y.fit[p].side[0].size()) << "sample " << p;
      ASSERT_EQ(x.fit[p].circle.center.x, y.fit[p].circle.center.x) << "sample " << p;
      ASSERT_EQ(x.fit[p].circle.radius, y.fit[p].circle.radius) << "sample " << p;
      // R(q), in its order (the propagation's order depends on it).
      std::vector<std::uint32_t> rx, ry;
      x.referrers.for_each(p, [&](std::uint32_t r) { rx.push_back(r); });
      y.referrers.for_each(p, [&](std::uint32_t r) { ry.push_back(r); });
      ASSERT_EQ(rx, ry) << "R of sample " << p;
    }
    EXPECT_EQ(x.counters.visits, y.counters.visits);
    EXPECT_EQ(x.counters.operations, y.counters.operations);
    EXPECT_EQ(a->counters.passes, b->counters.passes);
    EXPECT_EQ(a->counters.deferred, b->counters.deferred);
  }
}

TEST(TilePhase, ReconstructionsOfSeveralTilesStayCloseToTheTruth) {
  // The noisy circle of the data README's scaling case, 3·10^4 samples (four tiles or more).
  const std::size_t n = 30000;
  const double h = 2 * std::numbers::pi / n;
  for (std::uint64_t seed : {1u, 2u}) {
    const auto pts = noisy_circle_at_random_angles(n, 3 * h, seed);
    const Result r = reconstruct(pts);
    ASSERT_GT(r.stats.tiles, 3u);
    ASSERT_EQ(r.curves.size(), 1u) << "seed " << seed;
    EXPECT_TRUE(r.curves[0].closed) << "seed " << seed;
    // Both ways within the noise: no piece missing at a seam, none off the circle.
    EXPECT_LT(curve_circle_exact_max(r.curves, {0, 0}, 1.0), 6 * h) << "seed " << seed;
    EXPECT_LT(circle_to_curves_max(r.curves, {0, 0}, 1.0, h), 6 * h) << "seed " << seed;
  }
  // The arc beside the circle stays one open curve from end to end.
  const auto pts = mixed_input();
  const Result r = reconstruct(pts);
  std::size_t open = 0, closed = 0;
  for (const Curve& c : r.curves) (c.closed ? closed : open) += c.indices.size() > 100 ? 1 : 0;
  EXPECT_EQ(open, 1u);
  EXPECT_EQ(closed, 1u);
}

// Progress is reported from the calling thread while the tiles run, never falling, and a
// callback that throws (a caller cancelling the run) stops it with that exception, on one tile
// and on several, on one thread and on two (the other thread's tile is finished and joined).
TEST(TilePhase, ProgressRisesAndAThrowingCallbackStopsTheRun) {
  struct Cancelled {};
  const auto many = noisy_circle_at_random_angles(30000, 3 * 2 * std::numbers::pi / 30000, 7);
  const auto one_tile = noisy_circle_at_random_angles(3000, 3 * 2 * std::numbers::pi / 3000, 7);
  for (unsigned threads : {1u, 2u}) {
    std::vector<double> seen;
    Options o;
    o.threads = threads;
    o.progress = [&](double f) { seen.push_back(f); };
    const Result r = reconstruct(many, o);
    ASSERT_EQ(r.curves.size(), 1u);
    ASSERT_GT(seen.size(), 3u);
    for (std::size_t i = 0; i < seen.size(); ++i) {
      EXPECT_GE(seen[i], 0.0);
      EXPECT_LE(seen[i], 1.0);
      // The settled share can fall back a little when a purge demotes settled samples; what
      // the caller sees never does.
      if (i > 0) {
        EXPECT_GE(seen[i], seen[i - 1]) << "call " << i;
      }
    }
    EXPECT_GT(seen.back(), 0.9);
    for (const auto* pts : {&many, &one_tile}) {
      int calls = 0;
      o.progress = [&](double) {
        if (++calls == 2) throw Cancelled{};
      };
      EXPECT_THROW((void)reconstruct(*pts, o), Cancelled)
          << pts->size() << " samples, " << threads << " threads";
    }
  }
}

}  // namespace
