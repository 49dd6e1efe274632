// The FitConnect stages on their own: fit state and Condition 3 (fit_state), the visit order
// (schedule), link primitives and Condition 4 (connect), segment crossing (features).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "core/connect.h"
#include "core/features.h"
#include "core/fit_state.h"
#include "core/geometry.h"
#include "core/schedule.h"
#include "fitconnect/errors.h"
#include "shapes.h"

using namespace fitconnect;
using namespace fitconnect::detail;

namespace {

/// Side list s of a fit, as a vector (to compare and print).
std::vector<std::uint32_t> list(const PointFit& f, std::size_t s) {
  return {f.side[s].begin(), f.side[s].end()};
}

std::vector<std::uint32_t> all_but(std::uint32_t p, std::size_t n) {
  std::vector<std::uint32_t> v;
  for (std::uint32_t i = 0; i < n; ++i)
    if (i != p) v.push_back(i);
  return v;
}

TEST(FitState, SideListsRunOutwardFromPAlongTheArc) {
  // Points at angles -30, -20, -10, 0, 10, 20 degrees on the unit circle; p at 0.
  std::vector<Point> pts;
  for (int a : {0, -10, 10, -20, 20, -30})
    pts.push_back({std::cos(a * std::numbers::pi / 180), std::sin(a * std::numbers::pi / 180)});
  const PointFit f = make_fit(pts, 0, all_but(0, pts.size()));
  ASSERT_TRUE(f.circle.valid);
  EXPECT_EQ(list(f, 0), (std::vector<std::uint32_t>{1, 3, 5}));  // -10, -20, -30
  EXPECT_EQ(list(f, 1), (std::vector<std::uint32_t>{2, 4}));     // 10, 20
  EXPECT_TRUE(f.conforming);
  EXPECT_EQ(f.side_of(3), 0);
  EXPECT_EQ(f.side_of(4), 1);
  EXPECT_EQ(f.side_of(0), -1);
  EXPECT_EQ(f.rank_in(0, 5), 2);
  EXPECT_EQ(f.size(), 6u);
}

// SideLists keeps lists of up to kInline entries in the object and longer ones on the heap:
// every copy, move and assignment between the two kinds (both directions, and onto itself) must
// give the same lists, and a moved-from object must be empty (ASan checks the heap blocks).
TEST(FitState, SideListsKeepTheirListsThroughEveryCopyAndMove) {
  auto make = [](std::uint32_t n0, std::uint32_t n1, std::uint32_t base) {
    std::vector<std::uint32_t> l0, l1;
    for (std::uint32_t i = 0; i < n0; ++i) l0.push_back(base + i);
    for (std::uint32_t i = 0; i < n1; ++i) l1.push_back(base + 100 + i);
    return std::pair{SideLists(l0, l1), std::pair{l0, l1}};
  };
  auto lists = [](const SideLists& s) {
    return std::pair{std::vector<std::uint32_t>(s[0].begin(), s[0].end()),
                     std::vector<std::uint32_t>(s[1].begin(), s[1].end())};
  };
  const std::uint32_t k = SideLists::kInline;
  // Sizes on both sides of the inline limit, and empty lists.
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> sizes{
      {0, 0}, {1, 0}, {0, 2}, {k / 2, k - k / 2}, {k, 1}, {0, k + 1}, {40, 37}};
  for (auto [a0, a1] : sizes) {
    for (auto [b0, b1] : sizes) {
      auto [a, want_a] = make(a0, a1, 1000);
      auto [b, want_b] = make(b0, b1, 5000);
      ASSERT_EQ(lists(a), want_a);
      ASSERT_EQ(static_cast<std::size_t>(a.all().size()), a0 + a1);
      SideLists copy(a);
      EXPECT_EQ(lists(copy), want_a);
      copy = b;  // copy-assign over the other kind
      EXPECT_EQ(lists(copy), want_b);
      EXPECT_EQ(lists(b), want_b);
      SideLists moved(std::move(copy));
      EXPECT_EQ(lists(moved), want_b);
      EXPECT_TRUE(copy.all().empty());  // NOLINT(bugprone-use-after-move): documented state
      moved = std::move(a);  // move-assign over the other kind
      EXPECT_EQ(lists(moved), want_a);
      EXPECT_TRUE(a.all().empty());  // NOLINT(bugprone-use-after-move)
      SideLists& same = moved;
      moved = same;  // self-assignment keeps the lists
      EXPECT_EQ(lists(moved), want_a);
      if (a0 + a1 > 0) {
        moved[a0 > 0 ? 0 : 1][0] = 7;  // writes go to this object's storage only
        EXPECT_EQ(moved.all()[0], 7u);
        EXPECT_EQ(lists(b), want_b);
      }
    }
  }
}

/// K(p) by brute force: every other sample by (squared distance, index).
std::vector<std::uint32_t> by_distance(const std::vector<Point>& pts, std::uint32_t p) {
  std::vector<std::uint32_t> v = all_but(p, pts.size());
  std::stable_sort(v.begin(), v.end(), [&](std::uint32_t a, std::uint32_t b) {
    return squared_distance(pts[a], pts[p]) < squared_distance(pts[b], pts[p]);
  });
  return v;
}

// An outlier of its own fit: p beside the middle of a long arc projects inside it (Condition 3
// holds) but lies far off the circle its neighbours sit on. Flagged on fits of
// kFitOutlierMinSize points or more, conforming or not, never for a point of the arc itself
// (noise-free: residuals of rounding size) nor for a point inside the noise band of a noisy arc.
TEST(FitState, APointFarOutsideItsOwnFitIsAnOutlierOfIt) {
  auto arc_with = [](std::size_t m, Point p, double noise, std::uint64_t seed) {
    std::vector<Point> pts{p};
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < m; ++i) {
      const double a = -0.5 + static_cast<double>(i) / static_cast<double>(m - 1);
      const double r = 1.0 + noise * u(rng);
      pts.push_back({r * std::cos(a), r * std::sin(a)});
    }
    return pts;
  };
  {  // 40 arc samples, p 0.2 outside the middle: conforming, and an outlier of that fit
    const auto pts = arc_with(40, {1.2, 0.001}, 0.0, 1);
    const PointFit f = make_fit(pts, 0, by_distance(pts, 0));
    EXPECT_TRUE(f.conforming);
    EXPECT_TRUE(f.p_is_outlier);
    EXPECT_TRUE(is_fit_outlier(f.circle, pts, 0, by_distance(pts, 0)));
  }
  {  // the same with 20 arc samples: too small a fit to judge (kFitOutlierMinSize)
    const auto pts = arc_with(20, {1.2, 0.001}, 0.0, 1);
    const PointFit f = make_fit(pts, 0, by_distance(pts, 0));
    ASSERT_LT(f.size(), kFitOutlierMinSize);
    EXPECT_TRUE(f.conforming);
    EXPECT_FALSE(f.p_is_outlier);
  }
  {  // p on the noise-free arc: its residual is a rounding
    auto pts = arc_with(40, {1.0, 0.0}, 0.0, 1);
    pts[0] = {std::cos(0.013), std::sin(0.013)};
    const PointFit f = make_fit(pts, 0, by_distance(pts, 0));
    EXPECT_TRUE(f.conforming);
    EXPECT_FALSE(f.p_is_outlier);
  }
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {  // p at the edge of a noise band of +-0.05
    const auto pts = arc_with(40, {1.05, 0.001}, 0.05, seed);
    const PointFit f = make_fit(pts, 0, by_distance(pts, 0));
    EXPECT_FALSE(f.p_is_outlier) << "seed " << seed;
  }
  {  // a non-conforming fit is judged too: p off the arc beyond its end (the open end of a chain
     // of outliers beside a curve)
    const auto pts = arc_with(40, {1.1 * std::cos(0.6), 1.1 * std::sin(0.6)}, 0.0, 1);
    const PointFit f = make_fit(pts, 0, by_distance(pts, 0));
    EXPECT_FALSE(f.conforming);
    EXPECT_TRUE(f.p_is_outlier);
  }
  {  // ... but not the end sample of the arc itself
    auto pts = arc_with(40, {1.0, 0.0}, 0.0, 1);
    pts[0] = {std::cos(0.52), std::sin(0.52)};
    const PointFit f = make_fit(pts, 0, by_distance(pts, 0));
    EXPECT_FALSE(f.conforming);
    EXPECT_FALSE(f.p_is_outlier);
  }
}

// make_fit() counts the neighbours near the circle in its one pass over the fitted points; the
// oracle is is_fit_outlier() on the finished fit. Noisy arcs with a point at a random offset,
// fits of 20-90 points (below kFitOutlierMinSize nothing is flagged), both answers occurring.
TEST(FitState, TheOutlierFlagOfMakeFitIsIsFitOutlier) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t flagged = 0, tested = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const std::size_t m = 20 + static_cast<std::size_t>(trial % 71);
    const double noise = (trial % 5) * 0.01, offset = 0.3 * u(rng) * u(rng);
    std::vector<Point> pts{{(1.0 + offset) * std::cos(0.05 * u(rng)), 0.05 * u(rng)}};
    for (std::size_t i = 0; i < m; ++i) {
      const double a = 0.6 * u(rng), r = 1.0 + noise * u(rng);
      pts.push_back({r * std::cos(a), r * std::sin(a)});
    }
    const auto k = by_distance(pts, 0);
    const PointFit f = make_fit(pts, 0, k, SideOrder::if_conforming);
    if (!f.circle.valid) continue;
    const bool oracle = f.size() >= kFitOutlierMinSize && is_fit_outlier(f.circle, pts, 0, k);
    EXPECT_EQ(f.p_is_outlier, oracle) << "trial " << trial;
    tested += f.size() >= kFitOutlierMinSize ? 1 : 0;
    flagged += oracle ? 1 : 0;
  }
  EXPECT_GT(tested, 300u);
  EXPECT_GT(flagged, 50u);
  EXPECT_LT(flagged, tested - 50);
}

// is_clean_fit() (Options::spare_clean_curves): kCleanFitMinSize points or more, none farther
// from the fit than kCleanFitResidual of the reach. Oracle: the residuals of the finished fit.
// Arcs and straight runs (line fits) of 3-40 points with noise from 1e-6 to 1e-1 of the reach,
// so that both answers occur near the threshold; the answer is the oracle's but for rounding at
// the band's edge (skipped within 1e-9 of it).
TEST(FitState, ACleanFitIsOneWhoseResidualsStayWithinAThousandthOfItsReach) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t clean = 0, tested = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    const std::size_t m = 2 + static_cast<std::size_t>(trial % 39);
    const bool straight = trial % 4 == 0;
    const double noise = 0.3 * std::pow(10.0, -1.0 - 5.0 * (0.5 + 0.5 * u(rng)));
    std::vector<Point> pts;
    for (std::size_t i = 0; i <= m; ++i) {
      const double t = 0.3 * u(rng), off = noise * u(rng);
      pts.push_back(straight ? Point{t, off} : Point{(1.0 + off) * std::cos(t), (1.0 + off) * std::sin(t)});
    }
    const auto k = by_distance(pts, 0);
    const PointFit f = make_fit(pts, 0, k, SideOrder::if_conforming);
    if (!f.circle.valid) continue;
    const double reach = distance(pts[0], pts[k.back()]);
    double largest = std::abs(f.circle.residual(pts[0]));
    for (std::uint32_t q : k) largest = std::max(largest, std::abs(f.circle.residual(pts[q])));
    const double band = kCleanFitResidual * reach;
    if (std::abs(largest - band) < 1e-9 * reach) continue;
    const bool oracle = f.size() >= kCleanFitMinSize && largest <= band;
    EXPECT_EQ(is_clean_fit(f, pts, 0), oracle) << "trial " << trial << (straight ? " (line)" : " (arc)")
                               << ": " << f.size() << " points, largest residual "
                               << largest / reach << " of the reach";
    ++tested;
    clean += oracle ? 1 : 0;
  }
  EXPECT_GT(tested, 1000u);
  EXPECT_GT(clean, 200u);
  EXPECT_LT(clean, tested - 200);
  // Exact samples: a circle arc and a straight run of 6 are clean, of 5 not (three points always
  // lie on a circle; a fourth and fifth can by chance, in noisy samples).
  for (std::size_t m : {5u, 6u, 12u}) {
    std::vector<Point> arc, run;
    for (std::size_t i = 0; i < m; ++i) {
      const double t = 0.1 * static_cast<double>(i);
      arc.push_back({std::cos(t), std::sin(t)});
      run.push_back({t, 2.0 * t});
    }
    EXPECT_EQ(is_clean_fit(make_fit(arc, 2, by_distance(arc, 2)), arc, 2), m >= kCleanFitMinSize) << m;
    EXPECT_EQ(is_clean_fit(make_fit(run, 2, by_distance(run, 2)), run, 2), m >= kCleanFitMinSize) << m;
  }
}

// Oracle for the side lists: a stable sort of K(p) by CircleFit::coordinate() (atan2), p first
// among ties, read outward. Noisy arcs, scattered clusters and exact ties (repeated positions);
// one trial in nine has 100-470 points, whose noisy sides are sorted by the radix sort.
TEST(FitState, SideOrderMatchesAStableSortByAngleAndLazyOrderingAgrees) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t n = trial % 9 == 4 ? 100 + 37 * (trial % 11) : 3 + trial % 60;
    const double noise = (trial % 4) * 0.15;
    std::vector<Point> pts;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = 2.0 * u(rng);
      pts.push_back({std::cos(t) + noise * u(rng), std::sin(t) + noise * u(rng)});
      if (i > 0 && trial % 5 == 0 && i % 4 == 0) pts.back() = pts[i - 1];  // exact ties
    }
    std::vector<std::uint32_t> knn = all_but(0, n);
    std::stable_sort(knn.begin(), knn.end(), [&](std::uint32_t a, std::uint32_t b) {
      return squared_distance(pts[a], pts[0]) < squared_distance(pts[b], pts[0]);
    });
    const PointFit eager = make_fit(pts, 0, knn);
    if (!eager.circle.valid) continue;
    std::vector<std::pair<double, std::uint32_t>> oracle{{0.0, 0}};
    for (std::uint32_t j = 0; j < knn.size(); ++j)
      oracle.emplace_back(eager.circle.coordinate(pts[0], pts[knn[j]]), j + 1);
    std::stable_sort(oracle.begin(), oracle.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t self = 0;
    while (oracle[self].second != 0) ++self;
    std::vector<std::uint32_t> l0, l1;
    for (std::size_t j = self; j-- > 0;) l0.push_back(knn[oracle[j].second - 1]);
    for (std::size_t j = self + 1; j < oracle.size(); ++j) l1.push_back(knn[oracle[j].second - 1]);
    ASSERT_EQ(list(eager, 0), l0) << "trial " << trial;
    ASSERT_EQ(list(eager, 1), l1) << "trial " << trial;

    PointFit lazy = make_fit(pts, 0, knn, SideOrder::if_conforming);
    ASSERT_EQ(lazy.conforming, eager.conforming) << "trial " << trial;
    ASSERT_EQ(lazy.ordered, eager.conforming);
    for (int s = 0; s < 2; ++s) {
      // first_outward on the unordered lists picks what a scan of the ordered ones finds.
      for (std::uint32_t mod : {2u, 3u, 5u}) {
        auto pred = [&](std::uint32_t q) { return q % mod == 1; };
        const auto ordered = eager.side[static_cast<std::size_t>(s)];
        const auto it = std::find_if(ordered.begin(), ordered.end(), pred);
        const std::uint32_t expected = it == ordered.end() ? kNone : *it;
        EXPECT_EQ(first_outward(lazy, pts, 0, s, pred), expected) << "trial " << trial;
      }
    }
    order_sides(lazy, pts, 0);
    EXPECT_TRUE(lazy.ordered);
    EXPECT_EQ(list(lazy, 0), list(eager, 0)) << "trial " << trial;
    EXPECT_EQ(list(lazy, 1), list(eager, 1)) << "trial " << trial;
  }
}

// The radix sort of a noisy side orders by the top 32 bits of the key and leaves the rest to an
// insertion sort, which gives up past a budget of moves (then std::sort): a dense cluster whose
// keys agree in those bits, in scrambled k-NN order, takes that way. Oracle as above.
TEST(FitState, SideOrderHoldsForAClusterWhoseKeysAgreeInTheirLeadingBits) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Point> pts{{1.0, 0.0}};
    for (int i = 0; i < 40; ++i) {  // the arc that fixes the circle, on both sides of p
      const double t = 1.2 * u(rng);
      pts.push_back({std::cos(t), std::sin(t)});
    }
    const std::size_t cluster = 100 + 20 * static_cast<std::size_t>(trial);
    const double at = 0.3 + 0.2 * u(rng);
    for (std::size_t i = 0; i < cluster; ++i) {  // within 1e-9 rad, radii apart by up to 1e-4
      const double t = at + 1e-9 * u(rng), r = 1.0 + 1e-4 * u(rng);
      pts.push_back({r * std::cos(t), r * std::sin(t)});
    }
    std::vector<std::uint32_t> knn = all_but(0, pts.size());
    std::stable_sort(knn.begin(), knn.end(), [&](std::uint32_t a, std::uint32_t b) {
      return squared_distance(pts[a], pts[0]) < squared_distance(pts[b], pts[0]);
    });
    const PointFit fit = make_fit(pts, 0, knn);
    ASSERT_TRUE(fit.circle.valid);
    std::vector<std::pair<double, std::uint32_t>> oracle;
    for (std::uint32_t j = 0; j < knn.size(); ++j)
      oracle.emplace_back(fit.circle.coordinate(pts[0], pts[knn[j]]), j);
    std::stable_sort(oracle.begin(), oracle.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::uint32_t> l0, l1;
    for (auto it = oracle.rbegin(); it != oracle.rend(); ++it)
      if (it->first < 0.0) l0.push_back(knn[it->second]);
    for (const auto& [angle, j] : oracle)
      if (angle >= 0.0) l1.push_back(knn[j]);
    ASSERT_GT(l1.size(), cluster);
    EXPECT_EQ(list(fit, 0), l0) << "trial " << trial;
    EXPECT_EQ(list(fit, 1), l1) << "trial " << trial;
  }
}

// Condition 3 on an exact circle equals the angular form 2a + b < 2pi and a + 2b < 2pi
// (ALGORITHM.md §4.3), with a, b the angular extents of the two sides.
TEST(FitState, ConditionThreeMatchesItsAngularForm) {
  for (int a = 5; a < 180; a += 7) {
    for (int b = 5; b < 180; b += 11) {
      const double ra = a * std::numbers::pi / 180, rb = b * std::numbers::pi / 180;
      const std::vector<Point> pts = {{1, 0}, {std::cos(-ra), std::sin(-ra)}, {std::cos(rb), std::sin(rb)}};
      const PointFit f = make_fit(pts, 0, std::vector<std::uint32_t>{1, 2});
      const bool expected = 2 * ra + rb < 2 * std::numbers::pi - 1e-9 && ra + 2 * rb < 2 * std::numbers::pi - 1e-9;
      const bool boundary = std::abs(2 * ra + rb - 2 * std::numbers::pi) < 1e-6 ||
                            std::abs(ra + 2 * rb - 2 * std::numbers::pi) < 1e-6;
      if (!boundary) {
        EXPECT_EQ(f.conforming, expected) << "a " << a << " b " << b;
      }
    }
  }
}

TEST(FitState, OneSidedAndCollinearNeighbourhoods) {
  // Both neighbours on one side: not conforming.
  const std::vector<Point> arc_pts = {{1, 0}, {std::cos(0.1), std::sin(0.1)}, {std::cos(0.2), std::sin(0.2)}};
  EXPECT_FALSE(make_fit(arc_pts, 0, std::vector<std::uint32_t>{1, 2}).conforming);
  // Three collinear points: the middle one conforms, the ends do not (§3.4).
  const std::vector<Point> line = {{0, 0}, {1, 1}, {2, 2}};
  const PointFit mid = make_fit(line, 1, std::vector<std::uint32_t>{0, 2});
  EXPECT_TRUE(mid.circle.is_line);
  EXPECT_TRUE(mid.conforming);
  EXPECT_FALSE(make_fit(line, 0, std::vector<std::uint32_t>{1, 2}).conforming);
  EXPECT_FALSE(make_fit(line, 2, std::vector<std::uint32_t>{1, 0}).conforming);
}

/// The fit of points[p] and its nearest `k` among `candidates` (sorted by distance, as K(p) is).
PointFit fit_of_nearest(const std::vector<Point>& points, std::uint32_t p,
                        std::vector<std::uint32_t> candidates, std::size_t k) {
  std::stable_sort(candidates.begin(), candidates.end(), [&](std::uint32_t a, std::uint32_t b) {
    return norm(points[a] - points[p]) < norm(points[b] - points[p]);
  });
  candidates.resize(k);
  return make_fit(points, p, candidates);
}

TEST(NoisierEndFit, AFitReachingOverAnotherCurveIsMuchNoisierTheSameCurveIsNot) {
  // p at the origin on a noisy line y = 0 (noise up to 0.01), a second line at y = 0.3.
  std::vector<Point> pts = {{0, 0}};
  std::mt19937_64 rng(7);
  std::vector<std::uint32_t> first, second;
  for (int i = -60; i <= 60; ++i) {
    if (i == 0) continue;
    first.push_back(static_cast<std::uint32_t>(pts.size()));
    pts.push_back({0.02 * i, 0.02 * (test::uniform01(rng) - 0.5)});
  }
  for (int i = -30; i <= 30; ++i) {
    second.push_back(static_cast<std::uint32_t>(pts.size()));
    pts.push_back({0.02 * i, 0.3 + 0.02 * (test::uniform01(rng) - 0.5)});
  }
  std::vector<std::uint32_t> both = first;
  both.insert(both.end(), second.begin(), second.end());
  const PointFit before = fit_of_nearest(pts, 0, first, 20);
  EXPECT_FALSE(much_noisier_fit(pts, 0, before, fit_of_nearest(pts, 0, first, 60)));
  EXPECT_FALSE(much_noisier_fit(pts, 0, before, fit_of_nearest(pts, 0, first, 119)));
  // 60 of both lines: 20 or more of the second line's points, 0.3 away.
  EXPECT_TRUE(much_noisier_fit(pts, 0, before, fit_of_nearest(pts, 0, both, 60)));
  // Too small to judge: a fit under kNoisierEndFitMinSize points, or a last fit under
  // kNoisierEndFitMinBefore (whose noise says little).
  std::vector<std::uint32_t> mixed(first.begin(), first.begin() + 10);
  mixed.insert(mixed.end(), second.begin(), second.begin() + 40);
  const PointFit noisy = fit_of_nearest(pts, 0, mixed, 50);
  EXPECT_TRUE(much_noisier_fit(pts, 0, before, noisy));
  EXPECT_FALSE(much_noisier_fit(pts, 0, before, fit_of_nearest(pts, 0, mixed, kNoisierEndFitMinSize - 2)));
  EXPECT_FALSE(much_noisier_fit(pts, 0, fit_of_nearest(pts, 0, first, kNoisierEndFitMinBefore - 2), noisy));
  // A few far samples are noise, not a curve: fewer than kNoisierEndFitMinOff of them count
  // for nothing, that many do.
  for (std::size_t far = 1; far <= kNoisierEndFitMinOff; ++far) {
    std::vector<Point> spiked = pts;
    for (std::size_t j = 0; j < far; ++j) spiked[first[30 + 2 * j]].y += 0.3;
    EXPECT_EQ(much_noisier_fit(spiked, 0, fit_of_nearest(spiked, 0, first, 20),
                               fit_of_nearest(spiked, 0, first, 60)),
              far == kNoisierEndFitMinOff)
        << far << " far samples";
  }
}

TEST(NoisierEndFit, OnNoiseFreeSamplesTheLastFitsReachIsTheScale) {
  // Exact samples of the unit circle: every fit's noise is a rounding error, so only the floor
  // (kNoisierEndFitFloor of the last fit's reach) keeps growth along the circle from counting.
  std::vector<Point> pts = test::circle(200);
  const std::vector<std::uint32_t> others = all_but(0, pts.size());
  const PointFit before = fit_of_nearest(pts, 0, others, 20);
  EXPECT_FALSE(much_noisier_fit(pts, 0, before, fit_of_nearest(pts, 0, others, 100)));
  // A bump of 0.2 (the last fit reaches about 0.31: a floor of 0.016) is far above it.
  std::vector<Point> bumped = pts;
  for (std::size_t i = 20; i < 40; ++i) bumped[i] = 1.2 * bumped[i];
  EXPECT_TRUE(much_noisier_fit(bumped, 0, fit_of_nearest(bumped, 0, others, 20),
                               fit_of_nearest(bumped, 0, others, 100)));
}

TEST(IndexSet, LowerBoundAgreesWithStdSet) {
  std::mt19937_64 rng(3);
  for (std::size_t n : {1u, 63u, 64u, 65u, 4095u, 4097u, 20000u}) {
    IndexSet set(n);
    std::set<std::uint32_t> oracle;
    for (int step = 0; step < 3000; ++step) {
      const auto i = static_cast<std::uint32_t>(rng() % n);
      if (rng() % 3) set.insert(i), oracle.insert(i);
      else set.erase(i), oracle.erase(i);
      const auto q = static_cast<std::uint32_t>(rng() % (n + 2));
      const auto it = oracle.lower_bound(q);
      EXPECT_EQ(set.lower_bound(q), it == oracle.end() ? kNone : *it);
      ASSERT_EQ(set.size(), oracle.size());
      EXPECT_EQ(set.contains(i), oracle.count(i) == 1);
    }
  }
}

TEST(ReferenceSchedule, SuccessorIsFixedBeforeTheVisit) {
  ReferenceSchedule s(6, 10);
  EXPECT_EQ(s.next(), 0u);  // pass 1: 0..5
  EXPECT_EQ(s.passes(), 1u);
  s.erase(0);
  EXPECT_EQ(s.next(), 1u);  // successor of 0 was fixed as 1
  s.erase(1);
  s.erase(2);  // the fixed successor 2 leaves U during the visit of 1: move on past it
  EXPECT_EQ(s.next(), 3u);
  s.insert(1);  // re-enters below the successor (4): waits for the next pass
  s.erase(3);
  EXPECT_EQ(s.next(), 4u);
  EXPECT_EQ(s.next(), 5u);
  EXPECT_EQ(s.next(), 1u);  // pass 2 starts at the smallest pending index
  EXPECT_EQ(s.passes(), 2u);
  s.insert(5);
  s.erase(1);
  EXPECT_EQ(s.next(), 4u);
}

TEST(ReferenceSchedule, PassCapStopsTheLoop) {
  ReferenceSchedule s(2, 2);
  EXPECT_EQ(s.next(), 0u);
  EXPECT_EQ(s.next(), 1u);
  EXPECT_EQ(s.next(), 0u);
  EXPECT_EQ(s.next(), 1u);
  EXPECT_EQ(s.next(), kNone);
  EXPECT_TRUE(s.cap_hit());
}

TEST(LinkPrimitives, UnlinkDemotesBothEndsAndKeepsLinksMutual) {
  const auto pts = test::circle(6);
  NeighborIndex index(pts);
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
  // A path 0-1-2 with 1 CURVE, 0 and 2 TERMINUS.
  st.link(0, 0, 1, 0);
  st.link(1, 1, 2, 0);
  st.set_state(1, State::curve);
  st.set_state(0, State::terminus);
  st.set_state(2, State::terminus);
  EXPECT_FALSE(st.pending->contains(1));
  unlink_one(st, 1, 1);
  EXPECT_EQ(st.links[1][1], kNone);
  EXPECT_EQ(st.links[2][0], kNone);
  EXPECT_EQ(st.state[1], State::conforming);
  EXPECT_EQ(st.state[2], State::conforming);
  EXPECT_TRUE(st.pending->contains(1));
  EXPECT_TRUE(st.affected.count(1));
  EXPECT_FALSE(st.affected.count(2));  // REF: former partners are not enqueued (§5.5)
  unlink_all(st, 0);
  EXPECT_EQ(st.degree(0), 0);
  EXPECT_EQ(st.degree(1), 0);
  EXPECT_EQ(st.state[0], State::conforming);
  EXPECT_THROW(st.link(3, 0, 3, 1), InternalError);
}

TEST(LinkPrimitives, ACornerLosingALinkDissolves) {
  const auto pts = test::circle(6);
  NeighborIndex index(pts);
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
  st.link(1, 0, 0, 0);
  st.link(1, 1, 2, 0);
  st.set_state(1, State::corner);
  st.set_state(0, State::curve);
  st.set_state(2, State::curve);
  st.link(0, 1, 5, 0);
  st.link(2, 1, 3, 0);
  st.set_state(5, State::terminus);
  st.set_state(3, State::terminus);
  unlink_one(st, 0, 1);  // 0 loses its outer link; 0 becomes CONFORMING
  EXPECT_EQ(st.state[0], State::conforming);
  unlink_one(st, 2, 0);  // the corner loses a partner: it dissolves and frees its other link
  EXPECT_EQ(st.state[1], State::nonconforming);
  EXPECT_EQ(st.degree(1), 0);
  EXPECT_EQ(st.degree(0), 0);
  EXPECT_NO_THROW(check_links(st.links, "test"));
}

TEST(ChainWalk, StopsWhenLeavingTheSideList) {
  const auto pts = test::circle(8);
  NeighborIndex index(pts);
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
  for (std::uint32_t i = 0; i + 1 < 6; ++i) st.link(i, 1, i + 1, 0);
  const std::vector<std::uint32_t> side = {1, 2, 3};
  EXPECT_EQ(chain(st, 0, 1, side), (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(chain(st, 0, 1, std::vector<std::uint32_t>{1, 3}), (std::vector<std::uint32_t>{1}));
  EXPECT_TRUE(chain(st, 0, 0, side).empty());
}

// ends_smooth_chain() (features.h): the end of a chain of samples along an arc (a Bézier-like
// spiral, not a circle: r = 1 + 0.2 t) continues it; an end off the arc, an end whose link is
// much longer than the chain's, a zigzag chain and a chain too short to judge do not.
TEST(SmoothChainEnd, TheEndOfAnArcContinuesItAnOutlierOrAZigzagDoesNot) {
  auto arc = [](double t) { return Point{(1 + 0.2 * t) * std::cos(t), (1 + 0.2 * t) * std::sin(t)}; };
  const double h = 0.08;  // spacing: ε-like, 8 % of the radius
  std::vector<Point> pts;
  for (int i = 0; i < 7; ++i) pts.push_back(arc(h * i));  // 0 is the end; 1..6 its chain
  pts.push_back(arc(-h) + Point{0.3 * h, 0.0});            // 7: off the arc by 30 % of a link
  pts.push_back(arc(-5 * h));                              // 8: on the arc, 5 links away
  for (int i = 0; i < 7; ++i)                              // 9..15: a zigzag chain
    pts.push_back(Point{3.0 + h * i, (i % 2 ? 0.3 : -0.3) * h});
  NeighborIndex index(pts);
  auto chained = [&](std::vector<std::uint32_t> run) {
    ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
    for (std::size_t i = 0; i + 1 < run.size(); ++i) st.link(run[i], 1, run[i + 1], 0);
    return ends_smooth_chain(st, run[0]);
  };
  EXPECT_TRUE(chained({0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(chained({0, 1, 2, 3, 4, 5, 6}));
  EXPECT_FALSE(chained({7, 0, 1, 2, 3, 4}));  // off the arc
  EXPECT_FALSE(chained({8, 0, 1, 2, 3, 4}));  // on the arc, but its link is 5 of the chain's
  EXPECT_FALSE(chained({0, 1, 2, 3, 4}));     // four samples beyond the end: too short to judge
  EXPECT_FALSE(chained({9, 10, 11, 12, 13, 14, 15}));
  // The same chain judged from its middle: p has two links, it is no end.
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
  for (std::uint32_t i = 0; i + 1 < 7; ++i) st.link(i, 1, i + 1, 0);
  EXPECT_FALSE(ends_smooth_chain(st, 1));
}

// is_isolated_sample() (features.h): a sample many spacings off a curve is isolated; the curve's
// own samples are not, nor a sample alone in a gap of the curve, nor one with a duplicate; close
// pairs along the curve do not make the curve's spacing look smaller than it is.
TEST(IsolatedSample, AnOutlierBesideACurveIsIsolatedItsOwnSamplesAreNot) {
  auto line_with = [](bool paired) {
    std::vector<Point> pts;
    for (int i = 0; i < 40; ++i) {
      pts.push_back({static_cast<double>(i), 0.05 * std::sin(1.7 * i)});  // a noisy line, spacing 1
      if (paired) pts.push_back({i + 0.02, 0.05 * std::sin(1.7 * i) + 0.01});
    }
    return pts;
  };
  for (bool paired : {false, true}) {
    std::vector<Point> pts = line_with(paired);
    const auto line = static_cast<std::uint32_t>(pts.size());
    pts.push_back({20.5, 10.0});  // 10 spacings off: its 8 nearest have spacing 2 (1 with pairs)
    // 3 spacings off: within 4 times their spacing (2, or 1 with pairs; their nearest
    // neighbours' distance would be 0.02 with pairs, and this sample 150 times that).
    pts.push_back({10.5, 3.0});
    NeighborIndex index(pts);
    EXPECT_TRUE(is_isolated_sample(index, line)) << "paired " << paired;
    EXPECT_FALSE(is_isolated_sample(index, line + 1)) << "paired " << paired;
    for (std::uint32_t i = 0; i < line; ++i) EXPECT_FALSE(is_isolated_sample(index, i)) << i;
  }
  // A sample alone in the middle of a gap of 10 spacings lies 5 from either side, and its
  // neighbours' spacing (4 samples to one side) is 4: not isolated. Nor one with a duplicate.
  std::vector<Point> pts;
  for (int i = 0; i < 20; ++i) pts.push_back({static_cast<double>(i), 0.0});
  for (int i = 30; i < 50; ++i) pts.push_back({static_cast<double>(i), 0.0});
  const auto gap = static_cast<std::uint32_t>(pts.size());
  pts.push_back({24.0, 0.0});
  pts.push_back({20.5, 30.0});
  pts.push_back({20.5, 30.0});  // an outlier and its duplicate
  NeighborIndex index(pts);
  EXPECT_FALSE(is_isolated_sample(index, gap));
  EXPECT_FALSE(is_isolated_sample(index, gap + 1));
  EXPECT_FALSE(is_isolated_sample(index, gap + 2));
  // Fewer than 9 samples: too few to tell.
  const std::vector<Point> few = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {1.5, 20}};
  NeighborIndex small(few);
  EXPECT_FALSE(is_isolated_sample(small, 4));
}

// The form for the visit loop reads the neighbour lists cached in K (prefetch_neighbours()) and
// queries the tree only past them: the same answer for every sample, with or without the cache.
TEST(IsolatedSample, TheCachedListsGiveTheTreesAnswer) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> pts;
  for (int i = 0; i < 600; ++i) {
    const double t = 2 * std::numbers::pi * i / 600;
    pts.push_back({std::cos(t) + 0.02 * u(rng), 0.5 * std::sin(t) + 0.02 * u(rng)});
  }
  for (int i = 0; i < 30; ++i) pts.push_back({u(rng), u(rng)});
  pts.push_back(pts[5]);  // a duplicate
  NeighborIndex index(pts);
  ConnectState cold(index, make_schedule(Schedule::reference, pts.size(), 10));
  ConnectState warm(index, make_schedule(Schedule::reference, pts.size(), 10));
  prefetch_neighbours(warm, 1);
  std::size_t isolated = 0;
  for (std::uint32_t p = 0; p < pts.size(); ++p) {
    const bool oracle = is_isolated_sample(index, p);
    EXPECT_EQ(is_isolated_sample(cold, p), oracle) << p;
    EXPECT_EQ(is_isolated_sample(warm, p), oracle) << p;
    isolated += oracle ? 1 : 0;
  }
  EXPECT_GT(isolated, 0u);  // some of the 30 outliers
  EXPECT_LT(isolated, 31u);
}

// conforms_across_gap() (features.h) on fits made by hand: the end p (sample 39) of a noisy line
// of spacing 1, whose neighbourhood of 45 reaches a second stretch on its continuation beyond a
// gap. p's local spacing is 2 (its neighbours' 4th nearest), so beyond a gap of 30 (more than 12
// times that) its fit conforms only across the gap; beyond a gap of 10 the arc beside p is merely
// sparse. Nor does the fit of a sample in the middle of the line conform across a gap, nor the
// end's fit on noise-free samples (exact: such gaps are bridged, as REF and HNN-Crust do).
TEST(GapFits, AFitConformsAcrossAGapWhereTheArcBesideTheEndIsEmpty) {
  auto line = [](double gap, double noise) {
    std::vector<Point> pts;
    for (int i = 0; i < 40; ++i) pts.push_back({static_cast<double>(i), noise * std::sin(1.7 * i)});
    for (int i = 0; i < 20; ++i) pts.push_back({39 + gap + i, noise * std::sin(2.3 * i)});
    return pts;
  };
  auto across = [](const std::vector<Point>& pts, std::uint32_t p, std::size_t k) {
    NeighborIndex index(pts);
    ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
    st.knn[p].grow_to(index, p, k);
    st.fit[p] = make_fit(st.points, p, st.knn[p].list());
    EXPECT_TRUE(st.fit[p].conforming) << "p " << p << ", k " << k;
    return conforms_across_gap(st, p);
  };
  EXPECT_TRUE(across(line(30, 0.1), 39, 45));
  EXPECT_FALSE(across(line(10, 0.1), 39, 45));
  EXPECT_FALSE(across(line(30, 0.1), 20, 30));
  EXPECT_FALSE(across(line(30, 0.0), 39, 45));
}

// cut_edges_across_empty_space() (features.h) on a hand-made state: two noisy parallel strokes of
// 30 samples (spacing 1) 20 apart, linked into one closed loop by two edges across the empty
// space between their ends, as the loop leaves separate noisy strokes whose ends it joins; and a
// noisy circle of 40 samples at the spacing of 60, a gap of 21 spacings, linked around.
// The two joining edges are cut and the strokes' ends become termini; the circle's edge across
// its gap continues the fits of both its ends and stays, and so does every other edge.
TEST(EmptyEdges, EdgesJoiningSeparateStrokesAreCutBridgesOfAGapAreNot) {
  std::vector<Point> pts;
  for (int i = 0; i < 30; ++i) pts.push_back({static_cast<double>(i), 0.1 * std::sin(1.7 * i)});
  for (int i = 0; i < 30; ++i) pts.push_back({static_cast<double>(29 - i), 20 + 0.1 * std::sin(2.3 * i)});
  const auto strokes = static_cast<std::uint32_t>(pts.size());
  const double r = 60 / (2 * std::numbers::pi);  // spacing 1
  for (int i = 0; i < 40; ++i) {
    const double t = 2 * std::numbers::pi * i / 60, dr = 0.1 * std::sin(1.3 * i);
    pts.push_back({100 + (r + dr) * std::cos(t), (r + dr) * std::sin(t)});
  }
  NeighborIndex index(pts);
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
  auto loop = [&](std::uint32_t first, std::uint32_t count) {
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::uint32_t p = first + i, q = first + (i + 1) % count;
      st.link(p, st.free_slot(p), q, st.free_slot(q));
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::uint32_t p = first + i;
      st.knn[p].grow_to(index, p, 8);
      st.fit[p] = make_fit(st.points, p, st.knn[p].list());
      st.set_state(p, State::curve);
    }
  };
  loop(0, strokes);
  loop(strokes, static_cast<std::uint32_t>(pts.size()) - strokes);
  EXPECT_EQ(cut_edges_across_empty_space(st), 2u);
  for (std::uint32_t end : {0u, 29u, 30u, 59u}) {
    EXPECT_EQ(st.state[end], State::terminus) << end;
    EXPECT_EQ(st.degree(end), 1) << end;
  }
  EXPECT_LT(st.slot_of(29, 30), 0);  // the joining edges are gone
  EXPECT_LT(st.slot_of(59, 0), 0);
  EXPECT_GE(st.slot_of(strokes, static_cast<std::uint32_t>(pts.size()) - 1), 0);  // the bridge
  for (std::uint32_t p = strokes; p < pts.size(); ++p) EXPECT_EQ(st.degree(p), 2) << p;
  EXPECT_EQ(cut_edges_across_empty_space(st), 0u);  // nothing left to cut
  check_invariants(st, "the test");
}

// The same pass where the ends' spacing is astronomically smaller than the edge: two clusters of
// four near-duplicate samples (1e-200 apart) at distance 1, linked through the edge between
// them. The test of empty space along the edge would take 1e200 steps at half the spacing (a
// fuzzer's input, now in fuzz/corpus/reconstruct, asked 2e291, whose conversion to a count
// UBSan flagged); it takes at most kEmptyEdgeSteps, still finds the middle of the edge far from
// every sample, and cuts it.
TEST(EmptyEdges, AnEdgeBetweenTightClustersIsJudgedInBoundedSteps) {
  std::vector<Point> pts;
  for (double cx : {0.0, 1.0})
    for (int i = 0; i < 4; ++i) pts.push_back({cx + i * 1e-200, (i % 2) * 1e-200});
  NeighborIndex index(pts);
  ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
  for (std::uint32_t i = 0; i + 1 < pts.size(); ++i) st.link(i, st.free_slot(i), i + 1, st.free_slot(i + 1));
  for (std::uint32_t p = 0; p < pts.size(); ++p) {
    st.knn[p].grow_to(index, p, 3);
    st.fit[p] = make_fit(st.points, p, st.knn[p].list());
    st.set_state(p, st.degree(p) == 2 ? State::curve : State::terminus);
  }
  EXPECT_EQ(cut_edges_across_empty_space(st), 1u);
  EXPECT_LT(st.slot_of(3, 4), 0);
  EXPECT_EQ(st.state[3], State::terminus);
  EXPECT_EQ(st.state[4], State::terminus);
  check_invariants(st, "the test");
}

// drop_isolated_detours() (features.h) on a hand-made state: a noise-free line of 20 samples,
// linked in order, passes on a detour an isolated sample p 10 spacings off it (between samples 9
// and 10) and ends in another, q, 12 spacings beyond sample 19 on its continuation.
struct DetourLine {
  static constexpr std::uint32_t p = 20, q = 21;
  std::vector<Point> pts;
  NeighborIndex index;
  ConnectState st;
  static std::vector<Point> points() {
    std::vector<Point> pts;
    for (int i = 0; i < 20; ++i) pts.push_back({static_cast<double>(i), 0.0});
    pts.push_back({9.5, 10.0});  // p
    pts.push_back({31.0, 0.0});  // q
    return pts;
  }
  DetourLine()
      : pts(points()), index(pts), st(index, make_schedule(Schedule::reference, pts.size(), 10)) {
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      st.knn[i].grow_to(index, i, pts.size() - 1);
      st.fit[i] = make_fit(st.points, i, st.knn[i].list());
    }
    std::vector<std::uint32_t> chain;
    for (std::uint32_t i = 0; i < 10; ++i) chain.push_back(i);
    chain.push_back(p);
    for (std::uint32_t i = 10; i < 20; ++i) chain.push_back(i);
    chain.push_back(q);
    auto slot = [&](std::uint32_t at, std::uint32_t other) {
      const int s = st.side_in(at, other);
      return s >= 0 && st.links[at][s] == kNone ? s : st.free_slot(at);
    };
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      const std::uint32_t x = chain[k], y = chain[k + 1];
      st.link(x, slot(x, y), y, slot(y, x));
    }
    for (std::uint32_t x : chain) st.set_state(x, st.degree(x) == 2 ? State::curve : State::terminus);
  }
};

TEST(IsolatedDetours, ACurveGivesUpADetourAndAnEndThroughIsolatedSamples) {
  DetourLine line;
  ConnectState& st = line.st;
  const std::uint32_t p = DetourLine::p, q = DetourLine::q;
  ASSERT_TRUE(is_isolated_sample(st, p));
  ASSERT_TRUE(is_isolated_sample(st, q));
  EXPECT_EQ(drop_isolated_detours(st), 2u);
  EXPECT_EQ(st.state[p], State::removed);
  EXPECT_EQ(st.state[q], State::removed);
  EXPECT_EQ(st.degree(p) + st.degree(q), 0);
  EXPECT_GE(st.slot_of(9, 10), 0);  // the line is whole again
  EXPECT_GE(st.slot_of(10, 9), 0);
  EXPECT_EQ(st.state[19], State::terminus);
  EXPECT_EQ(st.state[9], State::curve);
  for (std::uint32_t i = 0; i < 20; ++i) EXPECT_TRUE(is_consistent(st, i)) << i;
  EXPECT_EQ(drop_isolated_detours(st), 0u);  // nothing left to drop
  check_invariants(st, "the test");
}

// A corner keeps two CURVE partners: beside one, neither the detour nor the end is touched.
TEST(IsolatedDetours, NothingIsDroppedNextToACorner) {
  DetourLine line;
  ConnectState& st = line.st;
  st.set_state(10, State::corner);  // a partner of the detour point p
  st.set_state(18, State::corner);  // beyond 19, the partner of the end q
  EXPECT_EQ(drop_isolated_detours(st), 0u);
  EXPECT_EQ(st.state[DetourLine::p], State::curve);
  EXPECT_EQ(st.state[DetourLine::q], State::terminus);
  EXPECT_GE(st.slot_of(19, DetourLine::q), 0);
}

// unblock_open_end() (features.h) on a hand-made state: an open end p on a noisy arc of radius 10,
// linked on its L0 side; on its free side a closed loop of four curve points and, beyond it, a
// terminus whose own fit does not reach p.
struct BlockedEnd {
  std::vector<Point> pts;
  std::uint32_t p = 0, a = 1, b = 2, t = 0, u = 0;
  std::vector<std::uint32_t> loop;
  explicit BlockedEnd(double loop_side) {
    auto at = [](double angle, double dr) {
      return Point{(10 + dr) * std::cos(angle), (10 + dr) * std::sin(angle)};
    };
    pts = {at(0, 0), at(-0.01, 0.05), at(-0.02, -0.05)};  // p, its partner a, a's partner b
    for (int i = 3; i < 8; ++i) pts.push_back(at(-0.01 * i, i % 2 ? 0.05 : -0.05));
    const Point c = at(0.025, 0);
    for (Point d : {Point{-1, -1}, Point{1, -1}, Point{1, 1}, Point{-1, 1}}) {
      loop.push_back(static_cast<std::uint32_t>(pts.size()));
      pts.push_back({c.x + d.x * loop_side / 2, c.y + d.y * loop_side / 2});
    }
    t = static_cast<std::uint32_t>(pts.size());
    pts.push_back(at(0.05, 0.02));
    u = t + 1;
    pts.push_back(at(0.06, -0.02));
    pts.push_back(at(0.07, 0.02));
  }
};

ConnectState blocked_state(const BlockedEnd& e, const NeighborIndex& index) {
  ConnectState st(index, make_schedule(Schedule::reference, e.pts.size(), 10));
  st.knn[e.p].grow_to(index, e.p, e.pts.size() - 1);
  st.fit[e.p] = make_fit(st.points, e.p, st.knn[e.p].list());
  st.link(e.p, 0, e.a, 1);
  st.link(e.a, 0, e.b, 1);
  st.set_state(e.p, State::conforming);
  st.set_state(e.a, State::curve);
  st.set_state(e.b, State::terminus);
  for (std::size_t i = 0; i < e.loop.size(); ++i)
    st.link(e.loop[i], 1, e.loop[(i + 1) % e.loop.size()], 0);
  for (std::uint32_t q : e.loop) st.set_state(q, State::curve);
  st.knn[e.t].grow_to(index, e.t, 2);  // the terminus sees only its far neighbours
  st.fit[e.t] = make_fit(st.points, e.t, st.knn[e.t].list());
  st.link(e.t, 1, e.u, 0);
  st.set_state(e.t, State::terminus);
  st.set_state(e.u, State::terminus);
  return st;
}

TEST(BlockedOpenEnd, ANoiseLoopIsUnlinkedAndAFarTerminusWoken) {
  const BlockedEnd e(0.02);  // the loop's diagonal, 0.028, is inside the arc's noise band
  NeighborIndex index(e.pts);
  ConnectState st = blocked_state(e, index);
  ASSERT_TRUE(st.fit[e.p].conforming);
  ASSERT_EQ(st.side_in(e.p, e.a), 0);
  for (std::uint32_t q : e.loop) ASSERT_EQ(st.side_in(e.p, q), 1);
  ASSERT_EQ(st.side_in(e.p, e.t), 1);
  ASSERT_LT(st.side_in(e.t, e.p), 0);
  EXPECT_TRUE(unblock_open_end(st, e.p));
  for (std::uint32_t q : e.loop) {
    EXPECT_EQ(st.degree(q), 0) << q;
    EXPECT_EQ(st.state[q], State::conforming) << q;
  }
  EXPECT_EQ(st.state[e.t], State::conforming);  // woken, keeps its link
  EXPECT_EQ(st.links[e.t][1], e.u);
  ASSERT_TRUE(st.woken_by.count(e.t));
  EXPECT_EQ(st.woken_by.at(e.t), e.p);
  // p itself is untouched: still one link, still pending.
  EXPECT_EQ(st.links[e.p][0], e.a);
  EXPECT_EQ(st.state[e.p], State::conforming);
  EXPECT_NO_THROW(check_links(st.links, "test"));
}

TEST(BlockedOpenEnd, ALoopWiderThanTheNoiseBandStays) {
  const BlockedEnd e(0.3);  // diagonal 0.42: a curve of its own, not noise
  NeighborIndex index(e.pts);
  ConnectState st = blocked_state(e, index);
  st.link(e.t, 0, e.u + 1, 1);  // no terminus to wake either: t and u are curve points now
  st.set_state(e.t, State::curve);
  st.set_state(e.u, State::curve);
  EXPECT_FALSE(unblock_open_end(st, e.p));
  for (std::uint32_t q : e.loop) EXPECT_EQ(st.degree(q), 2) << q;
  EXPECT_TRUE(st.woken_by.empty());
}

// The growth bounds at the stage (with Options::bound_open_ends): an interior sample of a long
// arc whose fit holds nothing but removed points and one pending (UNVISITED) neighbour has no
// feature to measure against and is "not settled", so by the other rules it would grow on.
// Unlinked, it stops at the floor (kOpenEndGrowthFloor) and is settled by D; linked to one
// partner (an open end), it keeps growing past the floor while a neighbour is pending (that room
// is what unblock_open_end() works in) and stops at the cap (kGrowthCap). With REF's rule
// neither stops.
TEST(GrowthBounds, UnlinkedPointsStopAtTheFloorLinkedEndsAtTheCap) {
  const std::size_t n = kGrowthCap + 400;
  std::vector<Point> pts(n);
  for (std::size_t i = 0; i < n; ++i) {  // a half circle, p = sample n / 2 in its middle
    const double t = std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1);
    pts[i] = {std::cos(t), std::sin(t)};
  }
  const NeighborIndex index(pts);
  const auto p = static_cast<std::uint32_t>(n / 2);
  auto visit_at = [&](std::size_t k, bool bounded, bool linked) {
    ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
    st.bound_open_ends = bounded;
    st.knn[p].grow_to(index, p, k);
    st.fit[p] = make_fit(pts, p, st.knn[p].list());
    EXPECT_TRUE(st.fit[p].conforming);
    st.set_state(p, State::conforming);
    const std::uint32_t pending = st.knn[p][k / 2];  // stays UNVISITED
    const std::uint32_t partner = st.knn[p][0];
    for (std::uint32_t q = 0; q < pts.size(); ++q)
      if (q != p && q != pending) st.set_state(q, State::removed);
    if (linked) {
      st.set_state(partner, State::terminus);
      st.link(p, 0, partner, 0);
    }
    visit(st, p);
    return std::pair{st.knn[p].size(), is_pending(st.state[p])};
  };
  const std::size_t floor = kOpenEndGrowthFloor;
  EXPECT_EQ(visit_at(floor - 1, true, false), std::pair(floor, true));
  EXPECT_EQ(visit_at(floor, true, false), std::pair(floor, false));
  EXPECT_EQ(visit_at(floor, false, false), std::pair(floor + 1, true));
  // Past kStepGrowthFrom a bounded run grows in steps (grown_size(), tested below).
  EXPECT_EQ(visit_at(floor, true, true), std::pair(floor + floor / 16, true));
  EXPECT_EQ(visit_at(kGrowthCap - 1, true, true), std::pair(kGrowthCap, true));
  EXPECT_EQ(visit_at(kGrowthCap, true, true).first, kGrowthCap);
  EXPECT_FALSE(visit_at(kGrowthCap, true, true).second);
  EXPECT_EQ(visit_at(kGrowthCap, false, true).first, kGrowthCap + 1);
}

TEST(GrowthBounds, StepsAreOneUpToTheThresholdAndNeverJumpABound) {
  for (std::size_t k = 2; k < 3 * kGrowthCap; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(grown_size(k, false), k + 1);  // REF's rule, always
    const std::size_t next = grown_size(k, true);
    if (k < kStepGrowthFrom) {
      EXPECT_EQ(next, k + 1);
    }
    EXPECT_GT(next, k);
    EXPECT_LE(next, k + k / 16 + 1);
    // Never past a bound from below it, so growth meets each bound exactly on the way up.
    for (const std::size_t bound : {kOpenEndGrowthFloor, kGrowthCap}) {
      if (k < bound) {
        EXPECT_LE(next, bound);
      }
    }
  }
  // The shared data files never grow past 578 neighbours: their runs stay REF's step by step.
  EXPECT_GT(kStepGrowthFrom, 578u);
}

TEST(GrowthBounds, AVisitPastTheThresholdGrowsInOneStepAndFitsTheWholeNeighbourhood) {
  const std::size_t n = 3000;
  std::vector<Point> pts(n);
  for (std::size_t i = 0; i < n; ++i) {  // a half circle, p in its middle
    const double t = std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1);
    pts[i] = {std::cos(t), std::sin(t)};
  }
  const NeighborIndex index(pts);
  const auto p = static_cast<std::uint32_t>(n / 2);
  for (const std::size_t k : {kStepGrowthFrom - 1, kStepGrowthFrom, std::size_t{1000}}) {
    SCOPED_TRACE(k);
    ConnectState st(index, make_schedule(Schedule::reference, pts.size(), 10));
    st.knn[p].grow_to(index, p, k);
    st.fit[p] = make_fit(pts, p, st.knn[p].list());
    st.set_state(p, State::nonconforming);  // keeps growing: no link, nothing settled around
    for (std::uint32_t q = 0; q < n; ++q)
      if (q != p) st.set_state(q, State::unvisited);
    visit(st, p);
    const std::size_t want = grown_size(k, true);
    ASSERT_EQ(st.knn[p].size(), want);
    EXPECT_EQ(st.fit[p].size(), want + 1);  // the refit holds p and all of the new K(p)
    // K(p) is the whole input's want nearest, as a brute-force sort has them.
    std::vector<std::pair<double, std::uint32_t>> by_distance;
    for (std::uint32_t q = 0; q < n; ++q)
      if (q != p) by_distance.push_back({squared_distance(pts[p], pts[q]), q});
    std::sort(by_distance.begin(), by_distance.end());
    const double last = by_distance[want - 1].first;
    for (std::size_t j = 0; j < want; ++j)
      EXPECT_LE(squared_distance(pts[p], pts[st.knn[p][j]]), last);
  }
}

TEST(Segments, IntersectionIsAClosedSegmentTest) {
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));    // proper crossing
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {1, 5}));    // touching counts
  EXPECT_FALSE(segments_intersect({0, 0}, {2, 0}, {0, 1}, {2, 1}));   // parallel, apart (REF-BUG fixed)
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));    // collinear overlap
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));   // collinear, disjoint
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 1}, {2, 0}, {3, -5}));  // apart
}

}  // namespace
