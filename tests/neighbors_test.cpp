// NeighborIndex and GrowingNeighbors against a brute-force oracle ordered by (squared distance,
// index), on random sets, integer grids (massive ties), duplicates and all-identical points.
#include "core/neighbors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/connect.h"  // kPrefetched
#include "shapes.h"

namespace fitconnect::detail {
namespace {

double sq_dist(Point a, Point b) {
  return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

/// Every sample (except `skip`, if given) sorted by (squared distance to q, index).
std::vector<std::uint32_t> oracle(const std::vector<Point>& pts, Point q,
                                  std::uint32_t skip = UINT32_MAX) {
  std::vector<std::pair<double, std::uint32_t>> all;
  for (std::uint32_t i = 0; i < pts.size(); ++i)
    if (i != skip) all.emplace_back(sq_dist(pts[i], q), i);
  std::sort(all.begin(), all.end());
  std::vector<std::uint32_t> out;
  for (const auto& e : all) out.push_back(e.second);
  return out;
}

std::vector<std::uint32_t> prefix(const std::vector<std::uint32_t>& v, std::size_t k) {
  return {v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(k, v.size()))};
}

std::vector<Point> random_points(std::size_t n, std::uint64_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::vector<Point> p(n);
  for (Point& q : p) q = {scale * test::uniform01(rng), scale * test::uniform01(rng)};
  return p;
}

/// A w x h integer grid (every interior point has 4 equidistant nearest neighbours).
std::vector<Point> grid(int w, int h) {
  std::vector<Point> p;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) p.push_back({static_cast<double>(x), static_cast<double>(y)});
  return p;
}

/// Random points of which many are repeated several times, in scattered index positions.
std::vector<Point> with_duplicates(std::size_t distinct, std::size_t copies, std::uint64_t seed) {
  std::vector<Point> base = random_points(distinct, seed);
  std::vector<Point> p;
  for (std::size_t c = 0; c < copies; ++c) p.insert(p.end(), base.begin(), base.end());
  return test::shuffled(p, seed + 1);
}

/// Checks nearest() and nearest_others() for the given k on every sample (or a stride of them).
void check_queries(const std::vector<Point>& pts, const NeighborIndex& index,
                   const std::vector<std::size_t>& ks, std::size_t stride, const std::string& what) {
  for (std::uint32_t s = 0; s < pts.size(); s += static_cast<std::uint32_t>(stride)) {
    const auto full = oracle(pts, pts[s]);
    const auto others = oracle(pts, pts[s], s);
    for (std::size_t k : ks) {
      ASSERT_EQ(index.nearest(pts[s], k), prefix(full, k)) << what << " sample " << s << " k " << k;
      ASSERT_EQ(index.nearest_others(s, k), prefix(others, k))
          << what << " sample " << s << " k " << k;
      if (k < NeighborIndex::kSmallQuery) {
        // The allocation-free form, into a buffer with room to spare (a sentinel must survive).
        std::vector<std::uint32_t> buffer(k + 1, 0xdeadbeef);
        const std::size_t written =
            index.nearest_others(s, k, std::span<std::uint32_t>(buffer).first(k));
        EXPECT_EQ(buffer.back(), 0xdeadbeefu) << what << " sample " << s << " k " << k;
        buffer.resize(written);
        ASSERT_EQ(buffer, prefix(others, k)) << what << " (buffer) sample " << s << " k " << k;
      }
    }
  }
}

/// Every k from 0 to N+2 on every sample: for small sets only.
void check_all_k(const std::vector<Point>& pts, const std::string& what) {
  const NeighborIndex index(pts);
  ASSERT_EQ(index.size(), pts.size());
  std::vector<std::size_t> ks;
  for (std::size_t k = 0; k <= pts.size() + 2; ++k) ks.push_back(k);
  check_queries(pts, index, ks, 1, what);
}

/// grow() one at a time and grow_to() jumps, both equal to the oracle prefix; exhausted() exact.
void check_growing(const std::vector<Point>& pts, std::size_t stride, const std::string& what) {
  const NeighborIndex index(pts);
  const std::size_t n = pts.size();
  for (std::uint32_t s = 0; s < n; s += static_cast<std::uint32_t>(stride)) {
    const auto others = oracle(pts, pts[s], s);
    GrowingNeighbors g;
    EXPECT_EQ(g.size(), 0u);
    EXPECT_EQ(g.exhausted(index), n <= 1) << what;
    for (std::size_t k = 1; k + 1 <= n; ++k) {
      ASSERT_TRUE(g.grow(index, s)) << what << " sample " << s << " k " << k;
      ASSERT_EQ(g.size(), k);
      const auto list = g.list();
      ASSERT_EQ(std::vector<std::uint32_t>(list.begin(), list.end()), prefix(others, k))
          << what << " sample " << s << " k " << k;
      ASSERT_EQ(g[k - 1], others[k - 1]);
      ASSERT_EQ(g.exhausted(index), k == n - 1) << what << " sample " << s << " k " << k;
    }
    EXPECT_TRUE(g.exhausted(index));
    EXPECT_FALSE(g.grow(index, s)) << what;
    EXPECT_EQ(g.size(), n > 0 ? n - 1 : 0);

    // grow_to in uneven jumps (and past the end, and backwards, which must not shrink).
    GrowingNeighbors h;
    std::size_t k = 0;
    for (std::size_t step = 1; k + 1 < n; step = step * 3 + 1) {
      k = std::min(k + step, n + 5);
      h.grow_to(index, s, k);
      const std::size_t expect = std::min(k, n - 1);
      ASSERT_EQ(h.size(), expect) << what;
      const auto list = h.list();
      ASSERT_EQ(std::vector<std::uint32_t>(list.begin(), list.end()), prefix(others, expect))
          << what << " sample " << s << " k " << k;
      const std::size_t before = h.size();
      h.grow_to(index, s, before / 2);
      ASSERT_EQ(h.size(), before) << what << ": K(p) never shrinks";
    }

    // Grown one at a time from a borrowed prefetch (as prefetch_neighbours() makes them), past
    // the borrowed entries into its own cache; the borrowed buffer is left as it was.
    std::vector<std::uint32_t> prefetch(kPrefetched);
    const std::size_t got =
        index.nearest_others(s, kPrefetched, std::span<std::uint32_t>(prefetch));
    prefetch.resize(got);
    const std::vector<std::uint32_t> kept = prefetch;
    GrowingNeighbors b;
    b.borrow(prefetch);
    if (got > 0) {
      EXPECT_THROW(b.borrow(prefetch), std::logic_error) << what << ": only an empty list borrows";
    }
    EXPECT_EQ(b.cached().size(), got);
    for (std::size_t size = 1; size + 1 <= n; ++size) {
      ASSERT_TRUE(b.grow(index, s)) << what << " sample " << s << " k " << size;
      const auto list = b.list();
      ASSERT_EQ(std::vector<std::uint32_t>(list.begin(), list.end()), prefix(others, size))
          << what << " (borrowed) sample " << s << " k " << size;
    }
    EXPECT_FALSE(b.grow(index, s)) << what;
    EXPECT_EQ(prefetch, kept) << what;

    // A fetch made elsewhere (GrowingNeighbors::fetch from a copy of the cache, as PassFits'
    // helper makes it) and adopted is the cache ensure_cached() would have made.
    GrowingNeighbors c, d;
    for (std::size_t size = 1; size + 1 <= n; size = size * 2 + 1) {
      c.grow_to(index, s, size);
      d.grow_to(index, s, size);
      const std::size_t want = size + 1;
      ASSERT_EQ(c.needs_fetch(index, want), d.needs_fetch(index, want));
      if (!c.needs_fetch(index, want)) continue;
      std::vector<std::uint32_t> made = GrowingNeighbors::fetch(index, s, want, c.cached());
      // PassFits reserves the buffer for a fetch by this count before the helper makes it.
      ASSERT_EQ(made.size(), GrowingNeighbors::fetch_count(index, want, c.cached().size()))
          << what << " sample " << s << " k " << want;
      c.adopt(std::move(made));
      d.ensure_cached(index, s, want);
      ASSERT_FALSE(c.needs_fetch(index, want)) << what;
      ASSERT_EQ(std::vector<std::uint32_t>(c.cached().begin(), c.cached().end()),
                std::vector<std::uint32_t>(d.cached().begin(), d.cached().end()))
          << what << " sample " << s << " k " << want;
      ASSERT_EQ(c.size(), size) << what << ": adopting leaves K(p) as it was";
    }
    if (n >= 4) {
      // Only a longer list with the same start is taken.
      GrowingNeighbors e;
      e.grow_to(index, s, 2);
      std::vector<std::uint32_t> wrong(e.cached().begin(), e.cached().end());
      wrong.push_back(wrong.front());
      std::swap(wrong[0], wrong[1]);
      EXPECT_THROW(e.adopt(std::move(wrong)), std::logic_error) << what;
      std::vector<std::uint32_t> same(e.cached().begin(), e.cached().end());
      EXPECT_THROW(e.adopt(std::move(same)), std::logic_error) << what << ": not longer";
    }
  }
}

TEST(NeighborIndex, EmptySet) {
  const std::vector<Point> none;
  const NeighborIndex index(none);
  EXPECT_EQ(index.size(), 0u);
  EXPECT_TRUE(index.nearest({0, 0}, 0).empty());
  EXPECT_TRUE(index.nearest({0, 0}, 5).empty());
  GrowingNeighbors g;
  EXPECT_TRUE(g.exhausted(index));
}

TEST(NeighborIndex, TinySetsEveryK) {
  check_all_k({{3, 4}}, "one point");
  check_all_k({{0, 0}, {1, 1}}, "two points");
  check_all_k({{0, 0}, {1, 0}, {0, 1}}, "three points");
  check_all_k({{0, 0}, {1, 0}, {-1, 0}}, "three points with a tie");
  check_all_k(random_points(10, 7), "ten random points");
  check_all_k(grid(3, 3), "3x3 grid");
}

TEST(NeighborIndex, RandomSetsOfManySizes) {
  for (std::size_t n : {0u, 1u, 2u, 3u, 10u, 100u, 1000u, 5000u}) {
    const auto pts = random_points(n, 1000 + n);
    const NeighborIndex index(pts);
    const std::size_t stride = n <= 100 ? 1 : n / 50;
    check_queries(pts, index, {0, 1, 2, 3, 5, 15, 64, n > 0 ? n - 1 : 0, n, n + 1}, stride,
                  "random n=" + std::to_string(n));
  }
}

TEST(NeighborIndex, QueriesAwayFromTheSamples) {
  const auto pts = random_points(1000, 3);
  const NeighborIndex index(pts);
  const auto queries = random_points(100, 4, 3.0);  // some inside, most outside the unit square
  for (const Point& q : queries)
    for (std::size_t k : {1u, 7u, 100u})
      ASSERT_EQ(index.nearest({q.x - 1.0, q.y - 1.0}, k), prefix(oracle(pts, {q.x - 1.0, q.y - 1.0}), k));
}

TEST(NeighborIndex, IntegerGridTies) {
  for (const auto& [w, h] : {std::pair{4, 4}, std::pair{10, 7}, std::pair{40, 40}, std::pair{100, 50}}) {
    auto pts = grid(w, h);
    const NeighborIndex index(pts);
    const std::size_t n = pts.size();
    const std::size_t stride = n <= 100 ? 1 : n / 97;
    check_queries(pts, index, {1, 2, 3, 4, 5, 8, 9, 12, 13, 20, 21, 24, 25, 50}, stride,
                  "grid " + std::to_string(w) + "x" + std::to_string(h));
    // The same grid in scrambled index order: ties must follow the new indices.
    pts = test::shuffled(pts, 11);
    const NeighborIndex shuffled_index(pts);
    check_queries(pts, shuffled_index, {1, 2, 3, 4, 5, 8, 9, 12, 13, 20, 21, 24, 25, 50}, stride,
                  "shuffled grid " + std::to_string(w) + "x" + std::to_string(h));
  }
  // Grid queries at cell centres and half-integer points: 2 or 4 equidistant samples.
  const auto pts = grid(20, 20);
  const NeighborIndex index(pts);
  for (double x = -0.5; x < 20.0; x += 0.5)
    for (double y : {-1.0, 0.5, 7.0, 9.5})
      for (std::size_t k : {1u, 2u, 3u, 4u, 5u, 6u})
        ASSERT_EQ(index.nearest({x, y}, k), prefix(oracle(pts, {x, y}), k)) << x << " " << y;
}

TEST(NeighborIndex, Duplicates) {
  check_all_k(with_duplicates(4, 3, 21), "4 points x3");
  check_all_k(with_duplicates(5, 2, 22), "5 points x2");
  for (std::size_t copies : {2u, 5u, 20u}) {
    const auto pts = with_duplicates(1000 / copies, copies, 30 + copies);
    const NeighborIndex index(pts);
    check_queries(pts, index, {1, 2, copies - 1, copies, copies + 1, 3 * copies, 100}, 7,
                  "duplicates x" + std::to_string(copies));
  }
}

TEST(NeighborIndex, AllIdentical) {
  for (std::size_t n : {2u, 3u, 10u, 100u}) {
    const std::vector<Point> pts(n, Point{0.25, -7.0});
    check_all_k(pts, "identical n=" + std::to_string(n));
  }
  const std::vector<Point> pts(1000, Point{1e6, 1e6});
  const NeighborIndex index(pts);
  check_queries(pts, index, {1, 2, 10, 999, 1000}, 111, "1000 identical");
}

TEST(GrowingNeighbors, SmallSetsEveryK) {
  check_growing({}, 1, "empty");
  check_growing({{1, 2}}, 1, "one point");
  check_growing({{1, 2}, {2, 3}}, 1, "two points");
  check_growing({{0, 0}, {1, 0}, {2, 0}}, 1, "three points");
  check_growing(random_points(10, 5), 1, "ten random");
  check_growing(grid(5, 5), 1, "5x5 grid");
  check_growing(with_duplicates(6, 3, 8), 1, "duplicates");
  check_growing(std::vector<Point>(7, Point{2, 2}), 1, "identical");
}

TEST(GrowingNeighbors, LargerSets) {
  check_growing(random_points(100, 9), 3, "100 random");
  check_growing(random_points(1000, 10), 97, "1000 random");
  check_growing(grid(30, 30), 61, "30x30 grid");
  check_growing(with_duplicates(150, 4, 12), 41, "duplicates x4");
}

TEST(NeighborIndex, RadiusHintNeverChangesTheList) {
  // The hint only picks where the radius searches start: far too small, about right, far too
  // large, zero and not finite all give the oracle's list (large k, so the radius path runs).
  const auto pts = random_points(3000, 21);
  const NeighborIndex index(pts);
  for (std::uint32_t self : {0u, 17u, 1234u, 2999u})
    for (std::size_t k : {65u, 200u, 1500u, 2999u}) {
      const auto all = oracle(pts, pts[self], self);
      const std::vector<std::uint32_t> expected(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k));
      const double right = sq_dist(pts[self], pts[expected.back()]);
      for (double hint : {0.0, 1e-300, right * 1e-6, right, right * 1.5, right * 1e6, 1e300,
                          std::numeric_limits<double>::infinity()})
        ASSERT_EQ(index.nearest_others(self, k, hint), expected)
            << "self " << self << " k " << k << " hint " << hint;
    }
}

TEST(NeighborIndex, RadiusStepNeverChangesTheList) {
  // A query beside a dense curve, the case the step and the capped searches are for: every
  // neighbour lies at nearly the same distance, so a hint or step far too wide makes the search
  // stop at its cap and halve back. Steps from none to absurd, with hints from none to absurd,
  // all give the oracle's list.
  std::vector<Point> pts;
  for (int i = 0; i < 20000; ++i) pts.push_back({i / 20000.0, 0.0});  // a line, spacing 5e-5
  for (int i = 0; i < 40; ++i) pts.push_back({0.25 + 0.0125 * i, 0.3 + 0.001 * (i % 7)});
  const NeighborIndex index(pts);
  for (std::uint32_t self : {20000u, 20017u, 20039u, 5000u})
    for (std::size_t k : {65u, 300u, 2000u}) {
      const auto all = oracle(pts, pts[self], self);
      const std::vector<std::uint32_t> expected = prefix(all, k);
      const double right = std::sqrt(sq_dist(pts[self], pts[expected.back()]));
      for (double hint : {0.0, right * 0.5, right, right * 1.01, right * 3.0, 1e300})
        for (double step : {0.0, 1e-300, right * 1e-6, right * 0.01, right, 1e300,
                            std::numeric_limits<double>::infinity()})
          ASSERT_EQ(index.nearest_others(self, k, hint * hint, step), expected)
              << "self " << self << " k " << k << " hint " << hint << " step " << step;
    }
}

TEST(NeighborIndex, TiesBeyondTheSearchCapStillGiveTheList) {
  // 3,000 copies of one point at distance 1 from the query, behind 100 nearer samples: no
  // distance holds more than k but fewer than 3,100 of them, so the capped searches can only
  // overflow or fall short, and the last, uncapped one must take the whole tie shell.
  std::vector<Point> pts = random_points(100, 31, 0.5);
  for (int i = 0; i < 3000; ++i) pts.push_back({1.0, 0.0});
  const NeighborIndex index(pts);
  const Point query{0.0, 0.0};
  const auto all = oracle(pts, query);
  for (std::size_t k : {101u, 150u, 1000u, 3099u})
    for (double hint : {0.0, 0.25, 1.0, 4.0})
      for (double step : {0.0, 1e-3, 0.1, 10.0})
        ASSERT_EQ(index.nearest(query, k, hint, step), prefix(all, k))
            << "k " << k << " hint " << hint << " step " << step;
}

TEST(GrowingNeighbors, AnOutlierBesideADenseCurveGrowsToTheOraclesList) {
  // grow() one at a time from an outlier whose neighbours are first a few other outliers, then a
  // dense line at a distance: each batch is fetched with the extrapolated step.
  std::vector<Point> pts;
  for (int i = 0; i < 30000; ++i) pts.push_back({i / 30000.0, 0.0});
  std::mt19937_64 rng(7);
  for (int i = 0; i < 30; ++i)
    pts.push_back({0.3 + 0.4 * test::uniform01(rng), 0.1 + 0.2 * test::uniform01(rng)});
  const NeighborIndex index(pts);
  for (std::uint32_t self : {30000u, 30011u, 30029u}) {
    const auto others = oracle(pts, pts[self], self);
    GrowingNeighbors g;
    for (std::size_t k = 1; k <= 3000; ++k) {
      ASSERT_TRUE(g.grow(index, self));
      if (k % 97 == 0 || k == 3000 || (k & (k - 1)) == 0) {
        const auto list = g.list();
        ASSERT_EQ(std::vector<std::uint32_t>(list.begin(), list.end()), prefix(others, k))
            << "self " << self << " k " << k;
      }
    }
  }
}

// A view of a range of the samples (the tile phase, tile_phase.h): each list is the whole input's
// list, renumbered, up to (not including) its first sample outside the range. Integer grids put
// many samples at one distance, so the cut falls inside tie shells too.
TEST(NeighborIndex, ViewListsArePrefixesOfTheWholeInputsLists) {
  for (const bool grid : {false, true}) {
    std::mt19937_64 rng(grid ? 5 : 6);
    std::vector<Point> pts(400);
    for (Point& p : pts) {
      const double x = test::uniform01(rng), y = test::uniform01(rng);
      p = grid ? Point{std::floor(x * 14), std::floor(y * 14)} : Point{x, y};
    }
    const NeighborIndex whole(pts);
    using Range = std::pair<std::uint32_t, std::size_t>;
    for (const auto& [begin, count] : {Range{0, 150}, Range{120, 200}, Range{300, 100}}) {
      const NeighborIndex view(whole, begin, count);
      ASSERT_EQ(view.size(), count);
      ASSERT_EQ(view.points().data(), pts.data() + begin);
      for (std::uint32_t s = 0; s < count; ++s) {
        const auto all = oracle(pts, pts[begin + s], begin + s);
        for (std::size_t k : {1u, 5u, 8u, 40u, 63u, 100u, 399u}) {
          std::vector<std::uint32_t> expected;
          for (std::size_t j = 0; j < std::min(k, all.size()); ++j) {
            if (all[j] < begin || all[j] >= begin + count) break;
            expected.push_back(all[j] - begin);
          }
          ASSERT_EQ(view.nearest_others(s, k), expected) << "sample " << s << ", k " << k;
          if (k < NeighborIndex::kSmallQuery) {
            std::vector<std::uint32_t> out(k);
            out.resize(view.nearest_others(s, k, out));
            ASSERT_EQ(out, expected) << "sample " << s << ", k " << k << " (buffer)";
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace fitconnect::detail
