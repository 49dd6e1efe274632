// FitConnect on point sets built in code: agreement with HNN-Crust on clean samples, noisy closed
// curves, open arcs, order dependence, and the guarantees on random and adversarial inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <random>
#include <set>
#include <utility>

#include "fitconnect/fitconnect.h"
#include "fitconnect/metrics.h"
#include "fitconnect/sample.h"
#include "manifold_check.h"
#include "moved_copies.h"
#include "shapes.h"

using namespace fitconnect;
using namespace fitconnect::test;

namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;

/// The undirected edge set of a result, in input indices.
std::set<Edge> edges(const Result& r) {
  std::set<Edge> out;
  for (const Curve& c : r.curves) {
    const std::size_t m = c.indices.size();
    for (std::size_t k = 0; k + (c.closed ? 0 : 1) < m; ++k) {
      const std::uint32_t a = c.indices[k], b = c.indices[(k + 1) % m];
      out.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return out;
}

Result run(const std::vector<Point>& pts, Method m = Method::fitconnect) {
  Options o;
  o.method = m;
  return reconstruct(pts, o);
}

TEST(FitConnect, CleanDenseCurvesGiveTheSameCurvesAsHnnCrust) {
  const std::vector<std::vector<Point>> cases = {
      shuffled(circle(500, 1.0), 1),
      shuffled(ellipse(600, 3.0, 1.0, {10, -4}), 2),
      shuffled(concat(circle(300, 1.0), circle(200, 0.5, {3.0, 0.5})), 3),
  };
  for (const auto& pts : cases) {
    const Result fc = run(pts), hnn = run(pts, Method::hnn_crust);
    EXPECT_EQ(check_manifold(fc, pts.size()), "");
    EXPECT_EQ(fc.curves.size(), hnn.curves.size());
    EXPECT_EQ(edges(fc), edges(hnn));
    for (const Curve& c : fc.curves) EXPECT_TRUE(c.closed);
  }
}

TEST(FitConnect, NoisyCircleStaysOneClosedCurve) {
  for (double delta : {0.1, 0.25, 0.5}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      auto pts = circle(100, 1.0);
      add_noise(pts, delta, seed);
      pts = shuffled(pts, seed + 100);
      const Result r = run(pts);
      ASSERT_EQ(check_manifold(r, pts.size()), "");
      ASSERT_EQ(r.curves.size(), 1u) << "delta " << delta << " seed " << seed;
      EXPECT_TRUE(r.curves[0].closed) << "delta " << delta << " seed " << seed;
      EXPECT_GE(r.curves[0].indices.size(), 6u);
    }
  }
}

// The decisions are not made at the rounding of the fits: moving every sample by up to 1e-9 (a
// sixty-millionth of the sample spacing) leaves every edge where it was, even at δ = 0.5, where
// moves of a thousandth of the spacing already change the curves (`paper_tables --only
// stability`: the paper's noisy circles). A rule that compares fitted values too finely would
// fail this.
TEST(FitConnect, MovesFarBelowTheSpacingLeaveEveryEdgeAsItWas) {
  for (double delta : {0.1, 0.25, 0.5}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      auto pts = circle(100, 1.0);
      add_noise(pts, delta, seed);
      const std::set<Edge> base = edges(run(pts));
      for (std::uint64_t copy = 1; copy <= 3; ++copy)
        EXPECT_EQ(edges(run(moved_copy(pts, 1e-9, 10 * seed + copy))), base)
            << "delta " << delta << " seed " << seed << " copy " << copy;
    }
  }
}

// A dense noisy circle (δ = 3h) where REF's rule lets one open end grow for thousands of passes:
// a 4-8 point loop of noise on its free side, or a terminus whose fit does not reach it, keeps
// it from linking. The bound on open ends stops it at 1,024 neighbours and clears the blocker
// (features.h, unblock_open_end), and the curve still closes within the noise of the truth.
TEST(FitConnect, BlockedOpenEndsStopGrowingAndTheCircleStillCloses) {
  const std::size_t n = 20000;
  const double h = 2 * std::numbers::pi / n;
  const auto pts = noisy_circle_at_random_angles(n, 3 * h, 5);
  Options bounded, ref;
  ref.bound_open_ends = false;
  const Result r = reconstruct(pts, bounded), r_ref = reconstruct(pts, ref);
  for (const Result* x : {&r, &r_ref}) {
    ASSERT_EQ(check_manifold(*x, n), "");
    ASSERT_EQ(x->curves.size(), 1u);
    EXPECT_TRUE(x->curves[0].closed);
    EXPECT_GT(x->curves[0].indices.size(), n / 3);
    double worst = 0;  // the output vertices' distance to the true circle
    for (const Point& q : x->curves[0].points) worst = std::max(worst, std::abs(std::hypot(q.x, q.y) - 1));
    EXPECT_LT(worst, 6 * h);
  }
  // Passes ~ the largest neighbourhood reached: REF's rule grows an end to ~9,000 neighbours.
  EXPECT_GT(r_ref.stats.passes, 5000u);
  EXPECT_LE(r.stats.passes, 1024u + 100u);
  EXPECT_LE(r.stats.largest_neighbourhood, 2048u);
  EXPECT_GT(r_ref.stats.largest_neighbourhood, 5000u);
}

// An open spiral (two turns) with 1 % outliers, against its ground truth (the sample's index along
// the spiral): REF's rule grows the open ends and the outliers that cannot settle to the whole
// input (about one pass per sample); bounded, nothing grows much past 1,024 neighbours, and over
// six seeds the curves keep at least as many spiral samples, with no more edges that skip along
// the spiral or touch an outlier. (Seed by seed the two rules differ either way: a bounded
// outlier settles earlier, which changes what its neighbours see.)
TEST(FitConnect, OpenEndsAndOutliersStopGrowingWithCurvesAsGoodAsREFs) {
  const std::size_t n = 5000;
  struct Score {
    std::size_t on_curve = 0, bad_edges = 0;
  };
  Score bounded_total, ref_total;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<Point> pts;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = 1.0 + 4.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      pts.push_back({t * std::cos(t), t * std::sin(t)});
    }
    for (std::size_t i = 0; i < n / 100; ++i)
      pts.push_back({-14 + 28 * uniform01(rng), -14 + 28 * uniform01(rng)});
    std::vector<std::size_t> truth(pts.size());  // position along the spiral; >= n: an outlier
    std::iota(truth.begin(), truth.end(), std::size_t{0});
    std::vector<std::size_t> order(pts.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<Point> shuffled(pts.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      shuffled[i] = pts[order[i]];
      truth[i] = order[i];
    }
    auto score = [&](const Result& r) {
      Score s;
      for (const Curve& c : r.curves) {
        const std::size_t m = c.indices.size();
        for (std::size_t j = 0; j < m; ++j) {
          if (truth[c.indices[j]] < n) ++s.on_curve;
          if (j + 1 == m && !c.closed) break;
          const std::size_t a = truth[c.indices[j]], b = truth[c.indices[(j + 1) % m]];
          if (a >= n || b >= n || std::max(a, b) - std::min(a, b) > 3) ++s.bad_edges;
        }
      }
      return s;
    };
    Options bounded, ref;
    bounded.denoise = ref.denoise = false;
    ref.bound_open_ends = false;
    ref.spare_clean_curves = false;  // REF settles the spiral's ends only once K holds every sample
    const Result r = reconstruct(shuffled, bounded), r_ref = reconstruct(shuffled, ref);
    ASSERT_EQ(check_manifold(r, shuffled.size()), "") << "seed " << seed;
    ASSERT_EQ(check_manifold(r_ref, shuffled.size()), "") << "seed " << seed;
    ASSERT_FALSE(r.curves.empty()) << "seed " << seed;
    for (const Curve& c : r.curves) EXPECT_FALSE(c.closed) << "seed " << seed;
    EXPECT_GT(r_ref.stats.passes, n) << "seed " << seed;
    EXPECT_LT(r.stats.passes, n / 2) << "seed " << seed;
    EXPECT_LE(r.stats.largest_neighbourhood, 2048u) << "seed " << seed;
    EXPECT_GT(r_ref.stats.largest_neighbourhood, n / 2) << "seed " << seed;
    const Score s = score(r), s_ref = score(r_ref);
    EXPECT_GE(s.on_curve, s_ref.on_curve * 9 / 10) << "seed " << seed;
    bounded_total.on_curve += s.on_curve;
    bounded_total.bad_edges += s.bad_edges;
    ref_total.on_curve += s_ref.on_curve;
    ref_total.bad_edges += s_ref.bad_edges;
  }
  EXPECT_GE(bounded_total.on_curve, ref_total.on_curve);
  EXPECT_LE(bounded_total.bad_edges, ref_total.bad_edges);
}

// The tiled schedule (the default) makes REF's passes tile by tile. An input of at most 8,192
// samples is one tile: the very visits of REF's schedule. A larger one is cut into tiles; the
// visits then differ, so the check is against the truth: the noisy circle (δ = 3h, random order)
// stays one closed curve as close to the circle as under REF's order.
TEST(FitConnect, TiledScheduleIsREFsOnOneTileAndAsCloseToTheTruthOnMany) {
  {
    const std::size_t n = 6000;
    const auto pts = noisy_circle_at_random_angles(n, 3 * 2 * std::numbers::pi / n, 3);
    Options tiled, ref;
    ref.schedule = Schedule::reference;
    const Result a = reconstruct(pts, tiled), b = reconstruct(pts, ref);
    EXPECT_EQ(a.stats.tiles, 1u);
    EXPECT_EQ(b.stats.tiles, 0u);
    EXPECT_EQ(a.stats.visits, b.stats.visits);
    EXPECT_EQ(a.stats.operations, b.stats.operations);
    ASSERT_EQ(a.curves.size(), b.curves.size());
    for (std::size_t c = 0; c < a.curves.size(); ++c) {
      EXPECT_EQ(a.curves[c].indices, b.curves[c].indices);
      EXPECT_EQ(a.curves[c].points, b.curves[c].points);  // bitwise
    }
  }
  const std::size_t n = 40000;
  const double h = 2 * std::numbers::pi / n;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const auto pts = noisy_circle_at_random_angles(n, 3 * h, seed);
    Options tiled, ref;
    ref.schedule = Schedule::reference;
    const Result a = reconstruct(pts, tiled), b = reconstruct(pts, ref);
    EXPECT_GE(a.stats.tiles, 5u);
    double mean[2] = {0, 0}, worst[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const Result& r = k == 0 ? a : b;
      ASSERT_EQ(check_manifold(r, n), "") << "seed " << seed;
      ASSERT_EQ(r.curves.size(), 1u) << "seed " << seed;
      EXPECT_TRUE(r.curves[0].closed) << "seed " << seed;
      for (const Point& q : r.curves[0].points) {
        const double d = std::abs(std::hypot(q.x, q.y) - 1) / h;
        mean[k] += d / static_cast<double>(r.curves[0].points.size());
        worst[k] = std::max(worst[k], d);
      }
    }
    const double va = static_cast<double>(a.curves[0].indices.size());
    const double vb = static_cast<double>(b.curves[0].indices.size());
    EXPECT_NEAR(va / vb, 1.0, 0.02) << "seed " << seed;
    EXPECT_LT(mean[0], 1.02 * mean[1]) << "seed " << seed;
    EXPECT_LT(worst[0], 6.0) << "seed " << seed;
  }
}

// A clean circle with two small groups of outliers inside (a ring of six, and six along a
// parabola): the outliers of each group are each other's only pending neighbours. Under REF's rule
// each waits for the others until they all have grown far (728 passes here), and meanwhile their
// fits keep cutting the circle's links (2,320 of its 3,000 samples end on it). A point at its
// growth bound that waits only for such neighbours no longer holds them up. (The growth rule in
// isolation: removing outliers of their own fit, Options::remove_fit_outliers, also shortens
// REF's run here, to 465 passes, and so does not taking much noisier fits of open ends,
// Options::reject_noisier_end_fits, to 466, and sparing the clean circle from the groups' fits,
// Options::spare_clean_curves: all three are off in both runs.)
TEST(FitConnect, OutlierGroupsDoNotHoldEachOtherUp) {
  const std::size_t n = 3000;
  std::vector<Point> pts = circle(n, 1.0);
  for (int j = 0; j < 6; ++j) {
    const double a = 2 * std::numbers::pi * j / 6;
    pts.push_back({0.3 + 0.01 * std::cos(a) + 0.001 * j, 0.2 + 0.01 * std::sin(a)});
  }
  for (int j = 0; j < 6; ++j) pts.push_back({-0.4 + 0.003 * j, -0.1 + 0.002 * j * j});
  Options bounded, ref;
  bounded.remove_fit_outliers = ref.remove_fit_outliers = false;
  bounded.reject_noisier_end_fits = ref.reject_noisier_end_fits = false;
  bounded.spare_clean_curves = ref.spare_clean_curves = false;
  ref.bound_open_ends = false;
  const Result r = reconstruct(pts, bounded), r_ref = reconstruct(pts, ref);
  ASSERT_EQ(check_manifold(r, pts.size()), "");
  auto on_circle = [&](const Result& res) {
    std::size_t most = 0;
    for (const Curve& c : res.curves) {
      const auto k = static_cast<std::size_t>(
          std::count_if(c.indices.begin(), c.indices.end(), [&](std::uint32_t i) { return i < n; }));
      if (c.closed) most = std::max(most, k);
    }
    return most;
  };
  EXPECT_GE(on_circle(r), on_circle(r_ref));
  EXPECT_GE(on_circle(r), n * 98 / 100);
  EXPECT_LT(2 * r.stats.passes, r_ref.stats.passes);
}

// A noise-free open spiral (two turns, 0.5 apart) with 1 % outliers spread over its box, in
// random order. An outlier's neighbourhood soon is a long arc of the spiral beside it, whose fit
// puts the outlier's projection inside the arc: Condition 3 holds although the outlier lies far
// off the circle. Under REF's Condition 3 alone such outliers link (to each other or to a loose
// end), and their large fits cut every piece of the spiral they hold that is not their own chain
// (F6); the pieces relink across the gaps and lose samples as redundant (F5): a quarter of the
// spiral on average. Removing outliers of their own fit keeps nearly all of it.
TEST(FitConnect, OutliersBesideACurveAreRemovedInsteadOfCuttingIt) {
  const std::size_t n = 5000, outliers = n / 100;
  std::size_t kept_total = 0, kept_ref_total = 0, outliers_on_curves = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::vector<Point> pts;
    for (std::size_t i = 0; i < n; ++i) {
      const double tau = 0.1 + 0.9 * static_cast<double>(i) / static_cast<double>(n - 1);
      pts.push_back({tau * std::cos(4 * std::numbers::pi * tau), tau * std::sin(4 * std::numbers::pi * tau)});
    }
    std::mt19937_64 rng(seed);
    for (std::size_t i = 0; i < outliers; ++i)
      pts.push_back({-1 + 2 * uniform01(rng), -1 + 2 * uniform01(rng)});
    const auto order = shuffle_order(pts.size(), seed);
    const auto input = shuffled(pts, seed);
    Options ref;
    ref.remove_fit_outliers = false;
    // REF's rules: sparing the clean spiral from the outliers' fits (Options::spare_clean_curves)
    // would keep it whole too.
    ref.spare_clean_curves = false;
    const Result r = reconstruct(input, Options{}), r_ref = reconstruct(input, ref);
    ASSERT_EQ(check_manifold(r, input.size()), "") << "seed " << seed;
    ASSERT_EQ(check_manifold(r_ref, input.size()), "") << "seed " << seed;
    auto spiral_on_curves = [&](const Result& res, std::size_t* stray) {
      std::size_t on = 0;
      for (const Curve& c : res.curves)
        for (std::uint32_t i : c.indices) {
          if (order[i] < n) ++on;
          else if (stray) ++*stray;
        }
      return on;
    };
    const std::size_t kept = spiral_on_curves(r, &outliers_on_curves);
    const std::size_t kept_ref = spiral_on_curves(r_ref, nullptr);
    EXPECT_GE(kept, n * 9 / 10) << "seed " << seed;
    EXPECT_GE(kept, kept_ref) << "seed " << seed;
    kept_total += kept;
    kept_ref_total += kept_ref;
  }
  EXPECT_GE(kept_total, 4 * n * 95 / 100);
  EXPECT_GE(kept_total, kept_ref_total + 4 * n / 10);  // a tenth of the spiral more, at least
  EXPECT_LE(outliers_on_curves, 4 * outliers / 10);
}

/// A noisy five-petal flower (r = 1 + 0.25 cos 5t; 400 samples at random angles, as in the Python
/// example) and a noisy open arc of radius `arc_radius` around (0, -0.4) over its top (120
/// samples from 36 to 144 degrees), each sample moved by up to 0.05 (1 % of the size); flower
/// first, then the arc (shuffle them to use them).
std::vector<Point> flower_and_arc(double arc_radius, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Point> pts;
  for (int i = 0; i < 400; ++i) {
    const double t = 2 * std::numbers::pi * uniform01(rng), r = 1 + 0.25 * std::cos(5 * t);
    pts.push_back({r * std::cos(t), r * std::sin(t)});
  }
  for (int i = 0; i < 120; ++i) {
    const double t = std::numbers::pi * (0.2 + 0.6 * uniform01(rng));
    pts.push_back({arc_radius * std::cos(t), arc_radius * std::sin(t) - 0.4});
  }
  add_noise(pts, 0.05, seed + 1);
  return pts;
}

/// The flower is one closed curve of flower samples only (200 or more of its 400) and the arc
/// one open curve of arc samples only (50 or more of its 120); no other curve has 20 samples.
/// `order[i]` is the sample input index i came from (flower: below 400).
bool flower_and_arc_apart(const Result& r, const std::vector<std::size_t>& order) {
  int flowers = 0, arcs = 0;
  for (const Curve& c : r.curves) {
    std::size_t on_flower = 0;
    for (std::uint32_t i : c.indices) on_flower += order[i] < 400;
    const std::size_t m = c.indices.size();
    if (m < 20) continue;
    if (on_flower == m && c.closed && m >= 200) ++flowers;
    else if (on_flower == 0 && !c.closed && m >= 50) ++arcs;
    else return false;
  }
  return flowers == 1 && arcs == 1;
}

// An open arc's end grows until its fit conforms across a noisy closed curve nearby, and REF's
// rule F6 then cuts that curve (docs/algorithm.md "Noisier fits of open ends"). With the arc of
// radius 2.1, about 0.5 from the petals' tips, REF's rule (Options::reject_noisier_end_fits =
// false) keeps the two apart on 1 of these 20 seeds; not taking a fit three times noisier than
// the end's last conforming one, on 17. At radius 2.6, where no end reaches across, both rules
// give the same curves.
TEST(FitConnect, AnOpenArcBesideANoisyClosedCurveIsNotJoinedIntoIt) {
  Options ref;
  ref.reject_noisier_end_fits = false;
  int apart = 0, apart_ref = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto pts = flower_and_arc(2.1, seed);
    const auto order = shuffle_order(pts.size(), seed);
    const auto input = shuffled(pts, seed);
    const Result r = reconstruct(input, Options{}), r_ref = reconstruct(input, ref);
    ASSERT_EQ(check_manifold(r, input.size()), "") << "seed " << seed;
    apart += flower_and_arc_apart(r, order);
    apart_ref += flower_and_arc_apart(r_ref, order);
  }
  EXPECT_GE(apart, 15) << apart << " of 20 apart, " << apart_ref << " with REF's rule";
  EXPECT_LE(apart_ref, 4) << apart << " of 20 apart, " << apart_ref << " with REF's rule";
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto input = shuffled(flower_and_arc(2.6, seed), seed);
    const Result r = reconstruct(input, Options{}), r_ref = reconstruct(input, ref);
    EXPECT_TRUE(flower_and_arc_apart(r, shuffle_order(input.size(), seed))) << "seed " << seed;
    EXPECT_EQ(edges(r), edges(r_ref)) << "seed " << seed;
  }
}

// Two separate noisy strokes: parallel arcs of 120 samples (spacing 1, radius 100), 20 or 40
// spacings apart, with noise of a third of the spacing. The loop joins their ends, by corners or
// by ends that link across, into one closed curve whose edges cross the empty space between the
// strokes (REF's rules, Options::reject_noisier_end_fits = false: on all 20 inputs); those edges
// are cut after the loop now (docs/algorithm.md "Edges across empty space"), and each stroke is an
// open curve of its own samples (19 of 20 inputs with 90 % of them or more; measured 19).
TEST(FitConnect, SeparateNoisyStrokesAreNotJoinedAcrossEmptySpace) {
  Options ref;
  ref.reject_noisier_end_fits = false;
  int apart = 0, joined_ref = 0;
  for (double separation : {20.0, 40.0}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      std::vector<Point> pts = arc(120, 100.0, -std::numbers::pi / 2 - 0.6, -std::numbers::pi / 2 + 0.6, {0, 100});
      const std::vector<Point> first = pts;
      for (const Point& q : first) pts.push_back({q.x, q.y + separation});
      add_noise(pts, 1.0 / 3.0, seed);
      const auto order = shuffle_order(pts.size(), seed);
      const auto input = shuffled(pts, seed);
      const Result r = reconstruct(input, Options{}), r_ref = reconstruct(input, ref);
      const std::string at = "separation " + std::to_string(separation) + ", seed " + std::to_string(seed);
      ASSERT_EQ(check_manifold(r, input.size()), "") << at;
      // Which stroke each curve's samples come from: no curve holds samples of both.
      auto strokes_of = [&](const Result& x, int& whole) {
        bool mixed = false;
        whole = 0;
        for (const Curve& c : x.curves) {
          std::set<bool> from;
          for (std::uint32_t i : c.indices) from.insert(order[i] < 120);
          mixed |= from.size() > 1;
          whole += from.size() == 1 && !c.closed && c.indices.size() >= 108;
        }
        return mixed;
      };
      int whole = 0, whole_ref = 0;
      EXPECT_FALSE(strokes_of(r, whole)) << at;
      apart += whole == 2;
      joined_ref += strokes_of(r_ref, whole_ref);
    }
  }
  EXPECT_GE(apart, 18) << apart << " of 20 with both strokes whole, " << joined_ref << " joined with REF's rules";
  EXPECT_GE(joined_ref, 16) << apart << " of 20 with both strokes whole, " << joined_ref << " joined with REF's rules";
}

// Options::spare_clean_curves on noise-free T-junctions (tests/shapes.h: a bar of two samples in
// three, a stem meeting its middle, random positions). Under REF's purges an open end near the
// junction grows its fit over the other branch, conforms and cuts it, new ends form, and the
// curve is eaten from its ends; sparing clean curves keeps the branches. Measured (600, 1,000
// and 1,800 samples, seeds 1-3): all 27 branches at least half on curves (REF's rule: 8).
// Also, no edge across the T: before the corner rule for clean curves, a bar's far end, whose
// neighbourhood had grown over most of the T, became a sharp corner linked to the foot of the
// stem by an edge as long as a branch. No edge may be much longer than the largest gap between
// samples along the T.
TEST(FitConnect, NoiseFreeTJunctionsKeepTheirBranches) {
  Options ref;  // REF's purges and REF's growth of open ends (clean ends are bounded otherwise)
  ref.spare_clean_curves = false;
  ref.bound_open_ends = false;
  int kept_branches = 0, kept_branches_ref = 0;
  std::uint64_t passes = 0, passes_ref = 0;
  std::size_t long_edges = 0, long_edges_ref = 0;
  auto count_long = [](const std::vector<Point>& pts, const Result& r) {
    std::vector<double> bar{-1.0, 1.0}, stem{0.0, 1.0};
    for (const Point q : pts) (q.y == 0.0 ? bar : stem).push_back(q.y == 0.0 ? q.x : q.y);
    std::sort(bar.begin(), bar.end());
    std::sort(stem.begin(), stem.end());
    double gap = 0.0;
    for (const auto* line : {&bar, &stem})
      for (std::size_t i = 0; i + 1 < line->size(); ++i) gap = std::max(gap, (*line)[i + 1] - (*line)[i]);
    std::size_t count = 0;
    for (const Curve& c : r.curves) {
      const std::size_t m = c.closed ? c.indices.size() : c.indices.size() - 1;
      for (std::size_t i = 0; i < m; ++i) {
        const Point a = pts[c.indices[i]], b = pts[c.indices[(i + 1) % c.indices.size()]];
        count += std::hypot(a.x - b.x, a.y - b.y) > 4.0 * gap ? 1 : 0;
      }
    }
    return count;
  };
  auto branches_kept = [](const std::vector<Point>& pts, const Result& r) {
    std::vector<char> on(pts.size(), 0);
    for (const Curve& c : r.curves)
      for (std::uint32_t i : c.indices) on[i] = 1;
    int half = 0;
    for (int b = 0; b < 3; ++b) {  // left bar, right bar, stem
      std::size_t in = 0, all = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Point q = pts[i];
        const int branch = q.x == 0.0 && q.y > 0.0 ? 2 : q.y == 0.0 && q.x < 0.0 ? 0 : q.y == 0.0 ? 1 : -1;
        if (branch != b) continue;
        ++all;
        in += on[i];
      }
      half += 2 * in >= all ? 1 : 0;
    }
    return half;
  };
  for (std::size_t n : {600u, 1000u, 1800u}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto pts = t_junction(n, seed);
      const Result r = reconstruct(pts, Options{}), r_ref = reconstruct(pts, ref);
      ASSERT_EQ(check_manifold(r, pts.size()), "") << n << " seed " << seed;
      ASSERT_EQ(check_manifold(r_ref, pts.size()), "") << n << " seed " << seed;
      kept_branches += branches_kept(pts, r);
      kept_branches_ref += branches_kept(pts, r_ref);
      passes += r.stats.passes;
      passes_ref += r_ref.stats.passes;
      long_edges += count_long(pts, r);
      long_edges_ref += count_long(pts, r_ref);
    }
  }
  EXPECT_EQ(long_edges, 0u) << long_edges_ref << " with REF's rules";
  EXPECT_GE(kept_branches, 24) << kept_branches_ref << " with REF's purges (passes " << passes
                                << " against " << passes_ref << ")";
  EXPECT_LE(kept_branches_ref, 14) << kept_branches << " sparing clean curves";
}

// The ends of a noise-free open curve have clean fits: they settle once their neighbourhood is 8
// times their neighbours' fits (plus 32), as unlinked points do, not at the 1,024 neighbours
// that noisy ends may need to close gaps, one neighbour a pass (before: 647 passes, and the arc
// closed across its missing quarter).
TEST(FitConnect, NoiseFreeOpenEndsSettleAtTheirFeatureBound) {
  const std::size_t n = 3000;
  const Result r = run(shuffled(arc(n, 1.0, 0.0, 1.5 * std::numbers::pi), 5));
  ASSERT_EQ(check_manifold(r, n), "");
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_FALSE(r.curves[0].closed);
  EXPECT_EQ(r.curves[0].indices.size(), n);
  EXPECT_EQ(r.samples[r.curves[0].indices.front()].kind, SampleClass::terminus);
  EXPECT_EQ(r.samples[r.curves[0].indices.back()].kind, SampleClass::terminus);
  EXPECT_LT(r.stats.passes, 200u) << r.stats.passes;
  // A noisy end is not clean and may grow to the floor.
  auto noisy = arc(n, 1.0, 0.0, 1.5 * std::numbers::pi);
  add_noise(noisy, 0.002, 9);
  const Result rn = run(shuffled(noisy, 5));
  ASSERT_EQ(check_manifold(rn, n), "");
  EXPECT_GT(rn.stats.passes, 600u);
}

// A noise-free sine whose amplitude grows along x (the sampler's 'sine', paper Fig. 17): its
// end's fits are never clean (no circle fits several bends), but its neighbourhood is, so the
// end settles at its feature bound. REF's end grew on until its fit conformed over the bends
// (200 to 1,000 samples: 8 to 94 samples lost where it cut the curve), or to the whole input,
// and blending then pulled the vertices towards that fit (precision 0.71 at 1,000 samples).
// Two short noise-free strokes (12-20 samples over 144 degrees of a spiral arc, r = 0.12 + 0.05 t)
// inside a circle of 400 samples, 0.3 either side of its centre. The end of a stroke is
// NONCONFORMING (all its neighbours on one side) while its fit grows over the stroke; REF lets it
// conform as soon as the fit reaches across the gap to the other stroke or the circle, link there
// and cut its own stroke (F6), which F5 then removes: before settle_smooth_end() (features.h) the
// strokes lost up to all of their samples or were joined by a long edge, in 100-900 passes.
TEST(FitConnect, ShortNoiseFreeStrokesBesideOthersStayWholeAndApart) {
  struct Case {
    std::size_t n;
    double open_deg;
  };
  for (const Case c : {Case{16, 0}, Case{16, 90}, Case{16, 180}, Case{12, 45}, Case{20, 135}}) {
    std::vector<Point> pts = circle(400, 1.0);
    for (double side : {-1.0, 1.0}) {
      const double start = (c.open_deg + (side > 0 ? 90.0 : 0.0)) * std::numbers::pi / 180;
      for (std::size_t i = 0; i < c.n; ++i) {
        const double t = 0.8 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(c.n - 1);
        const double r = 0.12 + 0.05 * t;
        pts.push_back({0.3 * side + r * std::cos(start + t), r * std::sin(start + t)});
      }
    }
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto order = shuffle_order(pts.size(), seed);
      const Result r = run(shuffled(pts, seed));
      const std::string at = "stroke of " + std::to_string(c.n) + " at " + std::to_string(c.open_deg) + ", seed " + std::to_string(seed);
      ASSERT_EQ(check_manifold(r, pts.size()), "") << at;
      EXPECT_TRUE(r.removed().empty()) << at;
      ASSERT_EQ(r.curves.size(), 3u) << at;
      for (const Curve& curve : r.curves) {
        // Each curve is the circle or one stroke, whole.
        std::set<std::size_t> groups;
        for (std::uint32_t i : curve.indices)
          groups.insert(order[i] < 400 ? 0 : order[i] < 400 + c.n ? 1 : 2);
        ASSERT_EQ(groups.size(), 1u) << at;
        const bool is_circle = *groups.begin() == 0;
        EXPECT_EQ(curve.closed, is_circle) << at;
        EXPECT_EQ(curve.indices.size(), is_circle ? 400u : c.n) << at;
      }
      EXPECT_LT(r.stats.passes, 20u) << at;
    }
  }
}

// The other side of settle_smooth_end(): the sample beside a gap in a noise-free curve's sampling
// has all its nearest neighbours on one side too, but the curve goes on beyond the gap, on the
// continuation of its fit. A circle of 200 samples with 8, 14 or 25 of them left out in a row
// stays one closed curve. (A first version that asked only for nothing on the empty side within
// 3 times the fifth neighbour broke the noise-free circle of 20,000 samples at random angles into
// two open curves.)
TEST(FitConnect, AGapInTheSamplingOfANoiseFreeCurveIsNoEnd) {
  for (std::size_t gap : {8u, 14u, 25u}) {
    const std::vector<Point> full = circle(200, 1.0);
    const std::vector<Point> pts(full.begin() + static_cast<std::ptrdiff_t>(gap), full.end());
    const Result r = run(shuffled(pts, gap));
    ASSERT_EQ(check_manifold(r, pts.size()), "") << gap;
    ASSERT_EQ(r.curves.size(), 1u) << gap;
    EXPECT_TRUE(r.curves[0].closed) << gap;
    EXPECT_EQ(r.curves[0].indices.size(), pts.size()) << gap;
  }
}

// A noise-free line drawing of four strokes (SVG user units, y down): a bar, two strokes that
// leave it from one point, and a stroke whose end touches it. A fit of samples of two strokes
// conforms as soon as p lies between its farthest neighbours (Condition 3); F1 then linked p to
// the farthest neighbour that agreed, F5 removed the noise-free samples in between as redundant,
// and the removals ran up the touching stroke: at eps = 0.3 it lost most of its length (coverage
// 0.86-0.92). Such a fit does not conform now (fit_blends_smooth_curves(), features.h). Nor does
// the grown fit of the touching stroke's open end, or of a sample without links, where it would
// cut the bar (connect.cpp, holds_smooth_curve()): before, that stroke kept 0.92-0.93 of its
// length, and without the rule for linked ends its tip was joined to the bar's far end by an
// edge across the drawing (precision 0.85).
TEST(FitConnect, NoiseFreeStrokesMeetingAtJunctionsKeepTheirSamples) {
  GroundTruth truth;
  truth.curves = parse_svg(
      "<svg xmlns=\"http://www.w3.org/2000/svg\">"
      "<path d=\"M 0 100 C 60 90 140 90 200 100\"/>"
      "<path d=\"M 100 92.5 C 90 70 60 60 40 20\"/>"
      "<path d=\"M 100 92.5 C 110 70 140 60 160 20\"/>"
      "<path d=\"M 30 96 C 20 130 40 160 20 190\"/></svg>",
      "junctions");
  ASSERT_EQ(truth.curves.size(), 4u);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SampleOptions sampling;
    sampling.eps = 0.3;
    sampling.seed = seed;
    const auto pts = sample_truth(truth, sampling).points;
    const Result r = run(pts);
    const std::string at = "seed " + std::to_string(seed);
    ASSERT_EQ(check_manifold(r, pts.size()), "") << at;
    const Evaluation e = evaluate(r, truth.curves);
    EXPECT_GE(e.coverage, 0.995) << at;
    EXPECT_GE(e.precision, 0.99) << at;
    for (const CurveMatch& m : e.matches) EXPECT_GE(m.coverage, 0.99) << at;
  }
}

TEST(FitConnect, NoiseFreeSineKeepsEverySampleWhereItIs) {
  ShapeSpec spec;
  spec.kind = ShapeKind::sine;
  const GroundTruth truth = make_shape(spec);
  for (std::size_t n : {300, 500, 1000}) {
    SampleOptions sampling;
    sampling.count = n;
    const auto pts = sample_truth(truth, sampling).points;
    ASSERT_EQ(pts.size(), n);
    const Result r = run(pts);
    ASSERT_EQ(check_manifold(r, n), "") << n;
    ASSERT_EQ(r.curves.size(), 1u) << n;
    EXPECT_FALSE(r.curves[0].closed) << n;
    EXPECT_EQ(r.curves[0].indices.size(), n);
    EXPECT_LT(r.stats.passes, 200u) << n;
    // Noise-free: every vertex stays on its sample (the spacing is 0.0023 at 1,000 samples). The
    // two end samples settle at once with fits of their 5 nearest (settle_smooth_end()), which
    // blending projects them onto: up to 3.4e-6 at 300 samples, 0.03 % of the spacing.
    double moved = 0.0;
    for (std::size_t j = 0; j < r.curves[0].indices.size(); ++j) {
      const Point raw = pts[r.curves[0].indices[j]], out = r.curves[0].points[j];
      moved = std::max(moved, std::hypot(out.x - raw.x, out.y - raw.y));
    }
    EXPECT_LT(moved, 1e-5) << n;
  }
}

// A noisy sine (noise 0.002, a fifth of the final amplitude's curvature radius): its open ends
// grow over the bends and are then linked with fits of most of the curve. REF blends every vertex
// with those fits and flattens the sine; local blending leaves them out.
TEST(FitConnect, LocalBlendingKeepsANoisyOpenSineOnItsTruth) {
  ShapeSpec spec;
  spec.kind = ShapeKind::sine;
  const GroundTruth truth = make_shape(spec);
  for (std::uint64_t seed : {1, 2}) {
    SampleOptions sampling;
    sampling.count = 500;
    sampling.noise = Amount{0.002};
    sampling.seed = seed;
    const auto pts = sample_truth(truth, sampling).points;
    Options local, ref;
    ref.local_blend = false;
    const Result rl = reconstruct(pts, local), rr = reconstruct(pts, ref);
    ASSERT_EQ(check_manifold(rl, pts.size()), "");
    // The same curves: blending moves vertices, it decides nothing.
    ASSERT_EQ(rl.curves.size(), rr.curves.size());
    for (std::size_t c = 0; c < rl.curves.size(); ++c) EXPECT_EQ(rl.curves[c].indices, rr.curves[c].indices);
    const Evaluation el = evaluate(rl, truth.curves), er = evaluate(rr, truth.curves);
    EXPECT_LT(el.distance.output_to_truth.rms, 0.002) << "seed " << seed;
    EXPECT_GT(er.distance.output_to_truth.rms, 0.005) << "seed " << seed;
    EXPECT_GT(el.precision, 0.999) << "seed " << seed;
  }
}

TEST(FitConnect, OpenQuarterArcStaysOpenWithBothEndsFound) {
  const std::size_t n = 60;
  const auto arc_points = arc(n, 1.0, 0.0, std::numbers::pi / 2);
  const auto order = shuffle_order(n, 7);
  std::vector<Point> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i] = arc_points[order[i]];
  const Result r = run(pts);
  ASSERT_EQ(check_manifold(r, n), "");
  ASSERT_EQ(r.curves.size(), 1u);
  const Curve& c = r.curves[0];
  EXPECT_FALSE(c.closed);
  // The ends are within two sample spacings of the arc's true ends (0 and 90 degrees).
  auto angle = [&](std::uint32_t i) { return std::atan2(pts[i].y, pts[i].x); };
  const double a0 = angle(c.indices.front()), a1 = angle(c.indices.back());
  const double spacing = (std::numbers::pi / 2) / static_cast<double>(n - 1);
  EXPECT_LT(std::min(a0, a1), 2.5 * spacing);
  EXPECT_GT(std::max(a0, a1), std::numbers::pi / 2 - 2.5 * spacing);
  EXPECT_EQ(r.samples[c.indices.front()].kind, SampleClass::terminus);
  EXPECT_EQ(r.samples[c.indices.back()].kind, SampleClass::terminus);
}

TEST(FitConnect, CleanInputGivesTheSameCurvesInAnyOrder) {
  const auto base = concat(circle(400, 1.0), ellipse(300, 2.0, 0.7, {5, 0}));
  const auto reference = edges(run(base));
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto order = shuffle_order(base.size(), seed);
    std::vector<Point> pts(base.size());
    for (std::size_t i = 0; i < base.size(); ++i) pts[i] = base[order[i]];
    std::set<Edge> mapped;
    for (auto [a, b] : edges(run(pts))) {
      const auto oa = static_cast<std::uint32_t>(order[a]), ob = static_cast<std::uint32_t>(order[b]);
      mapped.insert({std::min(oa, ob), std::max(oa, ob)});
    }
    EXPECT_EQ(mapped, reference) << "seed " << seed;
  }
}

// FitConnect's visit order is the index order (ALGORITHM.md §7.4), so on noisy input a
// permutation can change which redundant samples go; it must not change the topology, and the
// number of output vertices stays close.
TEST(FitConnect, NoisyInputOrderChangesOnlyWhichSamplesAreKept) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    auto pts = circle(200, 1.0);
    add_noise(pts, 0.1, seed);
    const Result sorted_result = run(pts);
    const Result shuffled_result = run(shuffled(pts, seed));
    ASSERT_EQ(sorted_result.curves.size(), 1u);
    ASSERT_EQ(shuffled_result.curves.size(), 1u);
    EXPECT_TRUE(sorted_result.curves[0].closed && shuffled_result.curves[0].closed);
    const double a = static_cast<double>(sorted_result.curves[0].indices.size());
    const double b = static_cast<double>(shuffled_result.curves[0].indices.size());
    EXPECT_NEAR(a, b, 0.15 * std::max(a, b)) << "seed " << seed;
  }
}

TEST(FitConnect, SameInputGivesByteIdenticalResults) {
  auto pts = circle(300, 1.0);
  add_noise(pts, 0.2, 5);
  const Result a = run(pts), b = run(pts);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t c = 0; c < a.curves.size(); ++c) {
    EXPECT_EQ(a.curves[c].indices, b.curves[c].indices);
    EXPECT_EQ(a.curves[c].points, b.curves[c].points);
  }
  EXPECT_EQ(a.stats.visits, b.stats.visits);
  EXPECT_EQ(a.stats.operations, b.stats.operations);
}

TEST(FitConnect, ResultCarriesFitsClassesAndCounters) {
  auto pts = circle(120, 2.0, {5, 5});
  add_noise(pts, 0.05, 3);
  const Result r = run(pts);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_EQ(r.stats.method, "fitconnect");
  EXPECT_GT(r.stats.passes, 0u);
  EXPECT_GE(r.stats.visits, pts.size());
  EXPECT_GE(r.stats.fits, pts.size());
  EXPECT_GE(r.stats.operations, 3 * pts.size());
  for (std::uint32_t i : r.curves[0].indices) {
    const Sample& s = r.samples[i];
    ASSERT_TRUE(s.has_fit);
    ASSERT_FALSE(s.fit_is_line);
    // The vertex lies on its own fit to within the fit's noise extent (e(p) includes p).
    const double own = std::abs(std::hypot(pts[i].x - s.fit_center.x, pts[i].y - s.fit_center.y) -
                                s.fit_radius);
    EXPECT_LE(own, s.noise + 1e-12);
    EXPECT_GE(s.noise, s.rms_residual);
    EXPECT_NEAR(std::hypot(s.normal.x, s.normal.y), 1.0, 1e-9);
  }
  // On clean samples every fit is the true circle (centre (5, 5), radius 2), noise extent 0.
  const Result clean = run(circle(120, 2.0, {5, 5}));
  ASSERT_EQ(clean.curves.size(), 1u);
  for (const Sample& s : clean.samples) {
    ASSERT_TRUE(s.has_fit);
    EXPECT_NEAR(s.fit_radius, 2.0, 1e-9);
    EXPECT_NEAR(s.fit_center.x, 5.0, 1e-9);
    EXPECT_NEAR(s.fit_center.y, 5.0, 1e-9);
    EXPECT_LT(s.noise, 1e-9);
  }
  EXPECT_GT(r.curves[0].noise.max, 0.0);
  EXPECT_LE(r.curves[0].noise.mean, r.curves[0].noise.max);
}

TEST(FitConnect, ClosedCurvesWindCounterClockwise) {
  const Result r = run(shuffled(ellipse(200, 2.0, 1.0), 9));
  ASSERT_EQ(r.curves.size(), 1u);
  double area = 0;
  const auto& p = r.curves[0].points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point a = p[i], b = p[(i + 1) % p.size()];
    area += a.x * b.y - a.y * b.x;
  }
  EXPECT_GT(area, 0.0);
}

TEST(FitConnect, TinyInputs) {
  EXPECT_TRUE(run({}).curves.empty());
  const Result one = run({{1, 2}});
  EXPECT_TRUE(one.curves.empty());
  EXPECT_EQ(one.samples[0].kind, SampleClass::removed);
  const Result two = run({{0, 0}, {1, 0}});
  ASSERT_EQ(two.curves.size(), 1u);
  EXPECT_FALSE(two.curves[0].closed);
  EXPECT_EQ(check_manifold(two, 2), "");
  const Result same = run({{1, 1}, {1, 1}, {1, 1}, {1, 1}});
  EXPECT_TRUE(same.curves.empty());
  EXPECT_EQ(same.stats.duplicates, 3u);
  const Result three = run({{0, 0}, {1, 0}, {0.5, 0.8}});
  EXPECT_EQ(check_manifold(three, 3), "");
}

TEST(FitConnect, RejectsNonFiniteCoordinates) {
  EXPECT_THROW(run({{0, 0}, {NAN, 1}, {1, 1}}), InvalidInput);
  EXPECT_THROW(run({{0, 0}, {INFINITY, 1}, {1, 1}}), InvalidInput);
  Options o;
  o.max_points = 2;
  EXPECT_THROW(reconstruct(std::vector<Point>{{0, 0}, {1, 1}, {2, 0}}, o), InvalidInput);
}

/// Seeded adversarial point sets: uniform, clustered, collinear, grid, duplicated, mixed.
std::vector<Point> adversarial(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::size_t n = 3 + rng() % 298;
  std::vector<Point> p;
  const int kind = static_cast<int>(seed % 6);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = uniform01(rng), v = uniform01(rng);
    switch (kind) {
      case 0: p.push_back({u, v}); break;
      case 1: {  // a few tight clusters
        const double cx = static_cast<double>(rng() % 4), cy = static_cast<double>(rng() % 3);
        p.push_back({cx + 0.01 * u, cy + 0.01 * v});
        break;
      }
      case 2: p.push_back({u, 2 * u + 1}); break;  // collinear
      case 3: p.push_back({std::floor(u * 12), std::floor(v * 12)}); break;  // grid with repeats
      case 4: p.push_back(i % 3 == 0 && i > 0 ? p[i - 1] : Point{std::cos(7 * u), std::sin(7 * u)});
        break;
      default: p.push_back({u < 0.5 ? u * 1e-9 : u * 1e6, v}); break;  // mixed magnitudes
    }
  }
  return p;
}

TEST(FitConnect, RandomAndAdversarialInputsKeepTheGuarantees) {
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    const auto pts = adversarial(seed);
    Result r;
    ASSERT_NO_THROW(r = run(pts)) << "seed " << seed;
    ASSERT_EQ(check_manifold(r, pts.size()), "") << "seed " << seed;
    ASSERT_FALSE(r.stats.pass_cap_hit) << "seed " << seed;
  }
}

}  // namespace

namespace {

TEST(FitConnect, ResultDoesNotDependOnTheThreadCount) {
  // Large enough that every parallel stage (neighbour prefetch, blending) really splits the work.
  auto pts = circle(12000, 1.0);
  add_noise(pts, 2 * std::numbers::pi / 12000, 11);
  pts = shuffled(pts, 12);
  Options one;
  one.threads = 1;
  const Result a = reconstruct(pts, one);
  EXPECT_GT(a.stats.tiles, 1u);  // the default tiled schedule really cuts this input
  for (unsigned t : {2u, 3u, 8u}) {
    Options many;
    many.threads = t;
    const Result b = reconstruct(pts, many);
    ASSERT_EQ(a.curves.size(), b.curves.size()) << t << " threads";
    for (std::size_t c = 0; c < a.curves.size(); ++c) {
      EXPECT_EQ(a.curves[c].indices, b.curves[c].indices) << t << " threads";
      EXPECT_EQ(a.curves[c].points, b.curves[c].points) << t << " threads";  // bitwise
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Sample &x = a.samples[i], &y = b.samples[i];
      ASSERT_EQ(x.position, y.position) << "sample " << i << ", " << t << " threads";
      ASSERT_EQ(x.noise, y.noise) << "sample " << i;
      ASSERT_EQ(x.kind, y.kind) << "sample " << i;
      ASSERT_EQ(x.curve, y.curve) << "sample " << i;
      ASSERT_EQ(x.has_fit, y.has_fit) << "sample " << i;
      ASSERT_EQ(x.fit_center, y.fit_center) << "sample " << i;
      ASSERT_EQ(x.fit_radius, y.fit_radius) << "sample " << i;
      ASSERT_EQ(x.normal, y.normal) << "sample " << i;
      ASSERT_EQ(x.rms_residual, y.rms_residual) << "sample " << i;
    }
    EXPECT_EQ(a.stats.operations, b.stats.operations);
    EXPECT_EQ(a.stats.visits, b.stats.visits);
    EXPECT_EQ(b.stats.threads, t);
  }
}

}  // namespace

namespace {

TEST(FitConnect, ExtremeMagnitudesGiveTheSameCurve) {
  // The work frame multiplies by a power of two, so the result is the same at any scale, up to
  // the ends of the double range (the half-diagonal is used so that it cannot overflow).
  const Result unit = reconstruct(circle(100, 1.0));
  for (double s : {1e307, 1e150, 1e-150, 1e-307}) {
    std::vector<Point> pts = circle(100, 1.0);
    for (Point& p : pts) p = {p.x * s, p.y * s};
    const Result r = reconstruct(pts);
    ASSERT_EQ(r.curves.size(), 1u) << s;
    EXPECT_TRUE(r.curves[0].closed) << s;
    EXPECT_EQ(r.curves[0].indices, unit.curves[0].indices) << s;
    EXPECT_NEAR(r.samples[0].fit_radius / s, 1.0, 1e-9) << s;
  }
}

}  // namespace

/// Brute force: p's nearest neighbour lies more than 4 times farther than the median, over its 8
/// nearest, of each one's distance to its own 4th nearest (is_isolated_sample(), features.h).
bool isolated_by_brute_force(const std::vector<Point>& pts, std::uint32_t p) {
  auto nearest = [&](std::uint32_t q, std::size_t k) {
    std::vector<std::pair<double, std::uint32_t>> d;
    for (std::uint32_t i = 0; i < pts.size(); ++i)
      if (i != q) d.push_back({std::hypot(pts[i].x - pts[q].x, pts[i].y - pts[q].y), i});
    std::sort(d.begin(), d.end());
    d.resize(k);
    return d;
  };
  const auto near = nearest(p, 8);
  std::vector<double> spacing;
  for (const auto& [dist, q] : near) spacing.push_back(nearest(q, 4).back().first);
  std::sort(spacing.begin(), spacing.end());
  return spacing[4] > 0 && near[0].first > 4 * spacing[4];
}

/// A shape sampled with 5 % outliers in its box, reconstructed by our rules and by REF's
/// (Options::remove_fit_outliers off), both checked for the manifold guarantees.
struct OutlierRun {
  SampleSet set;
  Result ours, ref;
};
OutlierRun run_with_outliers(ShapeKind kind, std::size_t count, const char* noise, std::uint64_t seed) {
  ShapeSpec spec;
  spec.kind = kind;
  SampleOptions sampling;
  sampling.count = count;
  sampling.noise = parse_amount(noise);
  sampling.outliers = 0.05;
  sampling.seed = seed;
  OutlierRun run;
  run.set = sample_truth(make_shape(spec), sampling);
  Options ref;
  ref.remove_fit_outliers = false;
  run.ours = reconstruct(run.set.points);
  run.ref = reconstruct(run.set.points, ref);
  const std::string at = to_string(kind) + " seed " + std::to_string(seed);
  EXPECT_EQ(check_manifold(run.ours, run.set.points.size()), "") << at;
  EXPECT_EQ(check_manifold(run.ref, run.set.points.size()), "") << at;
  return run;
}

// Outliers spread over the box of a noisy closed curve (5 %, the curve moved by up to 1 % of the
// box's diagonal). Where a gap opens in the curve, an outlier beyond it can take the two ends as
// the runs of a sharp corner (§4.3: they leave its neighbourhood disc less than 60 degrees
// apart) and join them by two long edges. An isolated sample is no corner (is_isolated_sample(),
// Options::remove_fit_outliers); REF's rules let outliers be corners.
TEST(FitConnect, IsolatedOutliersAreNotSharpCorners) {
  std::size_t corners = 0, isolated_corners = 0, outlier_corners = 0;
  std::size_t ref_isolated_corners = 0, ref_outlier_corners = 0, outliers_on_curves = 0,
              ref_outliers_on_curves = 0;
  for (ShapeKind kind : {ShapeKind::circle, ShapeKind::ellipse}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const OutlierRun run = run_with_outliers(kind, 2000, "0.01diag", seed);
      const SampleSet& set = run.set;
      const Result &r = run.ours, &r_ref = run.ref;
      auto count = [&](const Result& res, std::size_t& isolated, std::size_t& outlier, std::size_t& on) {
        for (std::uint32_t i = 0; i < set.points.size(); ++i) {
          const bool is_outlier = set.curve[i] == CurveMatch::none;
          if (res.samples[i].kind != SampleClass::removed && is_outlier) ++on;
          if (res.samples[i].kind != SampleClass::corner) continue;
          if (&res == &r) ++corners;
          isolated += isolated_by_brute_force(set.points, i) ? 1 : 0;
          outlier += is_outlier ? 1 : 0;
        }
      };
      count(r, isolated_corners, outlier_corners, outliers_on_curves);
      count(r_ref, ref_isolated_corners, ref_outlier_corners, ref_outliers_on_curves);
    }
  }
  std::printf("corners %zu, isolated %zu (REF's rules %zu), at outliers %zu (%zu); outliers on curves %zu (%zu)\n",
              corners, isolated_corners, ref_isolated_corners, outlier_corners, ref_outlier_corners,
              outliers_on_curves, ref_outliers_on_curves);
  EXPECT_EQ(isolated_corners, 0u);
  EXPECT_GE(ref_isolated_corners, 3u);
  EXPECT_LT(outlier_corners, ref_outlier_corners);
}

// Open curves with outliers in their box (5 %, the curves moved by up to 0.5 % and 0.3 % of the
// box's diagonal): an open end grows until its fit holds an outlier beyond it on its
// continuation, which then conforms and links as the new end, many spacings away. After the
// loop an isolated end is dropped (drop_isolated_detours(), Options::remove_fit_outliers): no
// output curve ends in an isolated sample (checked by brute force); under REF's rules some do.
TEST(FitConnect, OpenCurvesDoNotEndInIsolatedOutliers) {
  std::size_t ends = 0, isolated_ends = 0, ref_isolated_ends = 0, detours = 0;
  for (ShapeKind kind : {ShapeKind::sine, ShapeKind::spiral}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const bool sine = kind == ShapeKind::sine;
      const OutlierRun run = run_with_outliers(kind, sine ? 1000 : 3000, sine ? "0.005diag" : "0.003diag", seed);
      const SampleSet& set = run.set;
      const Result &r = run.ours, &r_ref = run.ref;
      auto count_ends = [&](const Result& res, std::size_t& isolated) {
        for (const Curve& c : res.curves) {
          if (c.closed) continue;
          for (std::uint32_t e : {c.indices.front(), c.indices.back()}) {
            if (&res == &r) ++ends;
            isolated += isolated_by_brute_force(set.points, e) ? 1 : 0;
          }
        }
      };
      count_ends(r, isolated_ends);
      count_ends(r_ref, ref_isolated_ends);
      // Nor does a curve pass an isolated sample on a detour (its partners closer to each other
      // than half its edges), unless Condition 4 forbade the bypass: rare, so counted.
      for (const Curve& c : r.curves)
        for (std::size_t k = 0; k < c.indices.size(); ++k) {
          if (!c.closed && (k == 0 || k + 1 == c.indices.size())) continue;
          const std::size_t m = c.indices.size();
          const Point p = set.points[c.indices[k]], a = set.points[c.indices[(k + m - 1) % m]],
                      b = set.points[c.indices[(k + 1) % m]];
          const double ab = std::hypot(a.x - b.x, a.y - b.y);
          if (ab < 0.5 * std::min(std::hypot(p.x - a.x, p.y - a.y), std::hypot(p.x - b.x, p.y - b.y)) &&
              isolated_by_brute_force(set.points, c.indices[k]))
            ++detours;
        }
    }
  }
  std::printf("open ends %zu, isolated %zu (REF's rules %zu); isolated detours %zu\n", ends,
              isolated_ends, ref_isolated_ends, detours);
  EXPECT_GE(ends, 32u);
  EXPECT_EQ(isolated_ends, 0u);
  EXPECT_GE(ref_isolated_ends, 3u);
  EXPECT_LE(detours, 1u);
}
