// The work set (exact duplicates folded onto their smallest index) and the spatial numbering's
// tie order, against brute-force oracles.
#include "core/work_set.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/spatial_order.h"

using namespace fitconnect;
using namespace fitconnect::detail;

TEST(WorkSet, DuplicatesGoToTheSmallestIndexAsABruteForceSearchSays) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> coord(-20, 20);
  std::vector<Point> pts;
  for (int i = 0; i < 3000; ++i)
    pts.push_back({coord(rng) * 0.5, coord(rng) * 0.25});  // many repeats
  pts.push_back({-0.0, 0.0});  // -0.0 == 0.0: the same point as (0, 0) and (0, -0)
  pts.push_back({0.0, -0.0});
  const WorkSet w = make_work_set(pts);
  std::size_t distinct = 0;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    std::uint32_t first = i;
    for (std::uint32_t j = 0; j < i; ++j)
      if (pts[j] == pts[i]) {
        first = j;
        break;
      }
    if (first == i) ++distinct;
    ASSERT_EQ(w.original[w.unique_of[i]], first) << "point " << i;
  }
  EXPECT_EQ(w.points.size(), distinct);
  // Distinct samples keep the input order.
  for (std::size_t u = 1; u < w.original.size(); ++u) EXPECT_LT(w.original[u - 1], w.original[u]);
}

TEST(WorkSet, PowerOfTwoScalingIsBitForBitLdexp) {
  // The frame change multiplies by a precomputed 2^e instead of calling ldexp: the same correctly
  // rounded result wherever 2^e is a normal double, and ldexp itself elsewhere. Checked over the
  // whole exponent range, with subnormal and overflowing results, against std::ldexp.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mantissa(-2.0, 2.0);
  std::uniform_int_distribution<int> scale(-1074, 1023);
  std::uniform_int_distribution<int> shift(-1100, 1100);
  for (int trial = 0; trial < 200000; ++trial) {
    const double v = std::ldexp(mantissa(rng), scale(rng));
    const int e = trial % 50 == 0 ? (trial % 100 == 0 ? 1024 : -1030) : shift(rng);
    const double got = times_power_of_two(v, e, power_of_two_factor(e));
    const double want = std::ldexp(v, e);
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << v << " * 2^" << e;
  }
  // The frame round trip leaves every coordinate exactly as it was, at both ends of the range
  // (2^-exponent is not a normal double for the first set, 2^exponent not for the second).
  for (const std::vector<Point>& pts :
       {std::vector<Point>{{1e308, -3e307}, {-1e308, 5e307}, {1.5, -2.0}},
        std::vector<Point>{{3e-320, -1e-321}, {0.0, 2e-320}}}) {
    const WorkSet w = make_work_set(pts);
    for (std::uint32_t i = 0; i < pts.size(); ++i)
      EXPECT_EQ(w.to_original(w.points[w.unique_of[i]]), pts[i]) << "point " << i;
  }
}

TEST(SpatialOrder, EqualCellsKeepIndexOrderOnLargeInputs) {
  // Two tight clusters, interleaved in the input: within a cluster every key is equal, so the
  // numbering must list each cluster's samples by index (the sort is stable, as std::sort on
  // (key, index) pairs would be); large enough for the radix sort.
  std::vector<Point> pts;
  for (int i = 0; i < 6000; ++i) pts.push_back(i % 2 ? Point{1.0, 1.0} : Point{-1.0, -1.0});
  const SpatialOrder order = make_spatial_order(pts);
  std::vector<std::uint32_t> expected;
  for (std::uint32_t i = 0; i < 6000; i += 2) expected.push_back(i);  // (-1, -1): the smaller key
  for (std::uint32_t i = 1; i < 6000; i += 2) expected.push_back(i);
  EXPECT_EQ(order.rank, expected);
  const SpatialOrder same = make_spatial_order(std::vector<Point>(5000, Point{3, 4}));
  for (std::uint32_t i = 0; i < 5000; ++i) ASSERT_EQ(same.rank[i], i);
}
