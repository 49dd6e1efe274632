// The internal spatial renumbering (spatial_order.h) is a memory layout only: with the permutation
// passed to the k-d tree, the schedule and Q, the visit loop must produce exactly the links, states
// and fits it produces on the work set's own numbering. Oracle: the loop run without a permutation.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/connect.h"
#include "core/hnn_crust.h"
#include "core/neighbors.h"
#include "core/schedule.h"
#include "core/spatial_order.h"
#include "shapes.h"

using namespace fitconnect;
using namespace fitconnect::detail;

namespace {

struct LoopResult {
  Links links;
  std::vector<State> state;
  std::vector<std::array<std::vector<std::uint32_t>, 2>> sides;
  ConnectCounters counters;
  std::uint64_t passes = 0;
};

/// The samples renumbered as reconstruct() does it, with the k-d tree over them.
struct Permuted {
  explicit Permuted(const std::vector<Point>& pts)
      : order(make_spatial_order(pts)),
        local(permute_points(pts, order)),
        index(local, order.rank, order.unrank) {}
  Permuted(const Permuted&) = delete;  // index points into order and local
  Permuted& operator=(const Permuted&) = delete;
  SpatialOrder order;
  std::vector<Point> local;
  NeighborIndex index;
};

LoopResult run_identity(const std::vector<Point>& pts) {
  const NeighborIndex index(pts);
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 99999));
  run_visit_loop(st, {});
  LoopResult r{st.links, st.state, {}, st.counters, st.pending->passes()};
  for (const PointFit& f : st.fit)
    r.sides.push_back({std::vector<std::uint32_t>(f.side[0].begin(), f.side[0].end()),
                       std::vector<std::uint32_t>(f.side[1].begin(), f.side[1].end())});
  return r;
}

LoopResult run_permuted(const std::vector<Point>& pts) {
  const Permuted permuted(pts);
  const SpatialOrder& order = permuted.order;
  ConnectState st(permuted.index, make_schedule(Schedule::reference, pts.size(), 99999, order.rank, order.unrank),
                  order.rank, order.unrank);
  run_visit_loop(st, {});
  LoopResult r{links_to_work(st.links, order), std::vector<State>(pts.size()), {}, st.counters,
               st.pending->passes()};
  r.sides.resize(pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    r.state[order.rank[i]] = st.state[i];
    for (int s = 0; s < 2; ++s)
      for (std::uint32_t x : st.fit[i].side[static_cast<std::size_t>(s)])
        r.sides[order.rank[i]][s].push_back(order.rank[x]);
  }
  return r;
}

TEST(SpatialOrder, IsAPermutationThatKeepsNearPointsNear) {
  const auto pts = test::noisy_circle_at_random_angles(5000, 0.01, 3);
  const SpatialOrder order = make_spatial_order(pts);
  std::vector<std::uint32_t> sorted = order.rank;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  for (std::uint32_t i = 0; i < pts.size(); ++i) ASSERT_EQ(order.unrank[order.rank[i]], i);
  // Locality: consecutive internal indices are, on average, far closer than random pairs.
  double consecutive = 0, input_order = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Point a = pts[order.rank[i - 1]], b = pts[order.rank[i]];
    consecutive += std::hypot(a.x - b.x, a.y - b.y);
    input_order += std::hypot(pts[i - 1].x - pts[i].x, pts[i - 1].y - pts[i].y);
  }
  EXPECT_LT(consecutive, 0.05 * input_order);
}

/// The Morton code make_spatial_order() gives p in the box [x0, x1] x [y0, y1], written
/// independently: the two 32-bit cell numbers interleaved bit by bit, y's bits the odd ones.
std::uint64_t morton_code(Point p, double x0, double x1, double y0, double y1) {
  const double extent = std::max(0.5 * x1 - 0.5 * x0, 0.5 * y1 - 0.5 * y0);
  const double to_cell = extent > 0.0 ? 2147483647.0 / extent : 0.0;
  auto cell = [&](double v, double lo) {
    return static_cast<std::uint32_t>(std::clamp((0.5 * v - 0.5 * lo) * to_cell, 0.0, 4294967295.0));
  };
  const std::uint32_t cx = cell(p.x, x0), cy = cell(p.y, y0);
  std::uint64_t code = 0;
  for (int b = 0; b < 32; ++b)
    code |= (std::uint64_t{(cx >> b) & 1u} << (2 * b)) | (std::uint64_t{(cy >> b) & 1u} << (2 * b + 1));
  return code;
}

TEST(SpatialOrder, LargeInputsAreSortedByCodeWithTiesInIndexOrder) {
  // Past 65,536 samples the codes are radix-sorted: the order must be std::sort's of the
  // (code, index) pairs. A fifth of the samples repeat an earlier one (equal codes), some are
  // only a few cells apart (codes that differ in their lowest digits), and the box's corners.
  for (const std::size_t n : {65'535u, 65'536u, 150'000u}) {
    std::mt19937_64 rng(n);
    std::uniform_real_distribution<double> u(-3.0, 5.0), u01(0.0, 1.0);
    std::vector<Point> pts(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 10 && i % 5 == 0) pts[i] = pts[rng() % i];
      else if (i > 10 && i % 7 == 0)  // a few finest cells (about 2e-9 here) away
        pts[i] = {pts[i - 1].x + 5e-8 * u01(rng), pts[i - 1].y - 5e-8 * u01(rng)};
      else pts[i] = {u(rng), u(rng)};
    }
    pts[3] = {-3.0, -3.0};
    pts[4] = {5.0, 5.0};
    const SpatialOrder order = make_spatial_order(pts);
    double x0 = 9, x1 = -9, y0 = 9, y1 = -9;
    for (const Point& p : pts)
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> expected(n);
    for (std::uint32_t i = 0; i < n; ++i) expected[i] = {morton_code(pts[i], x0, x1, y0, y1), i};
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(order.size(), n);
    std::size_t ties = 0;
    for (std::uint32_t j = 0; j < n; ++j) {
      ASSERT_EQ(order.rank[j], expected[j].second) << "n " << n << ", position " << j;
      ASSERT_EQ(order.unrank[order.rank[j]], j);
      ties += j > 0 && expected[j].first == expected[j - 1].first;
    }
    EXPECT_GT(ties, n / 10) << "the input should hold many equal codes";
  }
}

TEST(SpatialOrder, DegenerateInputs) {
  EXPECT_EQ(make_spatial_order(std::vector<Point>{}).size(), 0u);
  const auto same = make_spatial_order(std::vector<Point>(4, Point{2, 2}));  // one cell: by index
  EXPECT_EQ(same.rank, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  const auto line = make_spatial_order(std::vector<Point>{{3, 0}, {1, 0}, {2, 0}, {0, 0}});
  EXPECT_EQ(line.rank, (std::vector<std::uint32_t>{3, 1, 2, 0}));
}

TEST(SpatialOrder, KnnTiesGoByRankNotByInternalIndex) {
  // A grid is full of exact distance ties; the permuted index must return, mapped back, exactly
  // the lists of the unpermuted one (ties by the work-set index).
  std::vector<Point> pts;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x) pts.push_back({double(x), double(y)});
  std::mt19937_64 rng(5);
  std::shuffle(pts.begin(), pts.end(), rng);
  const NeighborIndex plain(pts);
  const Permuted permuted(pts);
  for (std::uint32_t w = 0; w < pts.size(); ++w)
    for (std::size_t k : {1u, 4u, 9u, 70u, 143u}) {
      const auto expected = plain.nearest_others(w, k);
      auto got = permuted.index.nearest_others(permuted.order.unrank[w], k);
      for (auto& x : got) x = permuted.order.rank[x];
      ASSERT_EQ(got, expected) << "sample " << w << " k " << k;
    }
}

TEST(SpatialOrder, VisitLoopIsUnchangedByTheRenumbering) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const std::size_t n = 200 + 150 * seed;
    const double delta = static_cast<double>(seed % 4) * 3.0 * 2 * std::numbers::pi / double(n);
    const auto pts = test::noisy_circle_at_random_angles(n, delta, seed);
    const LoopResult a = run_identity(pts), b = run_permuted(pts);
    EXPECT_EQ(a.links, b.links) << "seed " << seed;
    EXPECT_EQ(a.state, b.state) << "seed " << seed;
    EXPECT_EQ(a.sides, b.sides) << "seed " << seed;
    EXPECT_EQ(a.counters.visits, b.counters.visits) << "seed " << seed;
    EXPECT_EQ(a.counters.operations, b.counters.operations) << "seed " << seed;
    EXPECT_EQ(a.passes, b.passes) << "seed " << seed;
  }
}

TEST(SpatialOrder, HnnCrustIsUnchangedByTheRenumbering) {
  auto pts = test::circle(300);
  std::mt19937_64 rng(2);
  std::shuffle(pts.begin(), pts.end(), rng);
  const NeighborIndex plain(pts);
  const Permuted permuted(pts);
  EXPECT_EQ(links_to_work(hnn_crust(permuted.index), permuted.order), hnn_crust(plain));
}

TEST(SpatialOrder, TilesAreCompactRunsOfAtMostTheTileSize) {
  const auto pts = test::noisy_circle_at_random_angles(5000, 0.01, 4);
  const std::size_t tile_size = 256;
  const SpatialOrder order = make_spatial_order(pts, tile_size);
  ASSERT_FALSE(order.tile_start.empty());
  EXPECT_EQ(order.tile_start.front(), 0u);
  EXPECT_TRUE(std::is_sorted(order.tile_start.begin(), order.tile_start.end()));
  EXPECT_GE(order.tile_start.size(), 5000 / tile_size);
  double diagonals = 0;
  for (std::size_t t = 0; t < order.tile_start.size(); ++t) {
    const std::uint32_t lo = order.tile_start[t], hi = order.tile_end(t);
    ASSERT_LT(lo, hi) << "tile " << t << " is empty";
    ASSERT_LE(hi - lo, tile_size) << "tile " << t;
    double x0 = 9, x1 = -9, y0 = 9, y1 = -9;
    for (std::uint32_t i = lo; i < hi; ++i) {
      const Point p = pts[order.rank[i]];
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    diagonals += std::hypot(x1 - x0, y1 - y0);
  }
  // Quadtree cells along the Morton curve: a tile is a short stretch of the circle (about 1/20 of
  // it here), not a scatter over it (a random cut would give the whole diagonal, 2.8).
  EXPECT_LT(diagonals / static_cast<double>(order.tile_start.size()), 0.6);
}

TEST(SpatialOrder, SmallInputsAndOneCellAreOneTile) {
  const auto pts = test::noisy_circle_at_random_angles(300, 0.01, 5);
  EXPECT_EQ(make_spatial_order(pts, 300).tile_start, (std::vector<std::uint32_t>{0}));
  EXPECT_GT(make_spatial_order(pts, 299).tile_start.size(), 1u);
  // Points that share the finest Morton cell cannot be split: one tile over the size.
  EXPECT_EQ(make_spatial_order(std::vector<Point>(10, Point{1, 1}), 4).tile_start,
            (std::vector<std::uint32_t>{0}));
  EXPECT_TRUE(make_spatial_order(std::vector<Point>{}).tile_start.empty());
}

TEST(SpatialOrder, TiledVisitOrderIsTheWorkSetOrderInsideEachTile) {
  const auto pts = test::noisy_circle_at_random_angles(4000, 0.01, 6);
  for (const std::size_t tile_size : {4000u, 500u, 37u}) {
    const SpatialOrder order = make_spatial_order(pts, tile_size);
    std::vector<std::uint32_t> key, unkey;
    make_tiled_visit_order(order, key, unkey);
    ASSERT_EQ(key.size(), pts.size());
    for (std::uint32_t i = 0; i < pts.size(); ++i) ASSERT_EQ(unkey[key[i]], i);
    for (std::size_t t = 0; t < order.tile_start.size(); ++t) {
      const std::uint32_t lo = order.tile_start[t], hi = order.tile_end(t);
      for (std::uint32_t k = lo; k < hi; ++k) {
        ASSERT_GE(unkey[k], lo) << "a key leaves its tile";
        ASSERT_LT(unkey[k], hi) << "a key leaves its tile";
        if (k > lo) {
          ASSERT_LT(order.rank[unkey[k - 1]], order.rank[unkey[k]]) << "tile " << t;
        }
      }
    }
    // One tile: exactly REF's order.
    if (order.tile_start.size() == 1) EXPECT_EQ(key, order.rank);
    else EXPECT_NE(key, order.rank);
  }
}

}  // namespace
