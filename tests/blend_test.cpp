// Denoising by blending (paper §4.4): the paper's Table 2 on the shared circles, no degradation of
// clean input, and never worse than the input on seeded noisy circles.
#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <cmath>
#include <random>
#include <numeric>

#include "core/blend.h"
#include "core/geometry.h"
#include "fitconnect/fitconnect.h"
#include "fitconnect/io.h"
#include "fitconnect/metrics.h"
#include "manifold_check.h"
#include "shapes.h"

namespace fs = std::filesystem;
using namespace fitconnect;
using namespace fitconnect::test;

namespace {

Result run(const std::vector<Point>& pts, bool denoise = true) {
  Options o;
  o.denoise = denoise;
  return reconstruct(pts, o);
}

struct Table2Row {
  const char* file;
  double in_max, in_mean, in_rms, out_max, out_mean, out_rms;  // REF (data README)
};

void PrintTo(const Table2Row& row, std::ostream* os) { *os << row.file; }

class Table2 : public testing::TestWithParam<Table2Row> {};

TEST_P(Table2, InputMatchesAndOutputIsWithinTenPercentOfRef) {
  const Table2Row& row = GetParam();
  const fs::path path = fs::path(FITCONNECT_DATA_DIR) / "synthetic" / row.file;
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not found at " << path.string();
  const auto pts = read_points(path);
  const ErrorStats in = circle_error(pts, {0, 0}, 1.0);
  EXPECT_NEAR(in.max, row.in_max, 0.002);
  EXPECT_NEAR(in.mean, row.in_mean, 0.002);
  EXPECT_NEAR(in.rms, row.in_rms, 0.002);
  const Result r = run(pts);
  ASSERT_EQ(r.curves.size(), 1u);
  const ErrorStats out = curve_circle_error(r.curves, {0, 0}, 1.0);
  EXPECT_LE(out.max, 1.1 * row.out_max) << row.file;
  EXPECT_LE(out.mean, 1.1 * row.out_mean) << row.file;
  EXPECT_LE(out.rms, 1.1 * row.out_rms) << row.file;
  std::printf("%-22s in %.3f %.3f %.3f | out %.3f %.3f %.3f | REF out %.3f %.3f %.3f\n", row.file,
              in.max, in.mean, in.rms, out.max, out.mean, out.rms, row.out_max, row.out_mean,
              row.out_rms);
}

INSTANTIATE_TEST_SUITE_P(
    SharedCircles, Table2,
    testing::Values(Table2Row{"tab1_circle_0.1r.txt", .076, .016, .023, .073, .013, .020},
                    Table2Row{"tab1_circle_0.25r.txt", .183, .039, .059, .109, .024, .034},
                    Table2Row{"tab1_circle_0.5r.txt", .367, .079, .117, .126, .041, .053},
                    Table2Row{"tab1_circle_0.75r.txt", .553, .118, .175, .188, .053, .069},
                    Table2Row{"tab1_circle_1r.txt", .741, .155, .230, .233, .079, .098}));

TEST(Blend, CleanSamplesAreNotDegraded) {
  for (std::size_t n : {50, 200, 1000}) {
    const auto pts = shuffled(circle(n, 1.0), n);
    const Result blended = run(pts), raw = run(pts, false);
    ASSERT_EQ(blended.curves.size(), 1u);
    const double b = curve_circle_exact_max(blended.curves, {0, 0}, 1.0);
    const double a = curve_circle_exact_max(raw.curves, {0, 0}, 1.0);
    EXPECT_LE(b, a + 1e-12) << n << " samples";
    // Noise-free 3-point fits pass through the samples: the vertices stay put.
    for (std::size_t k = 0; k < blended.curves[0].points.size(); ++k) {
      EXPECT_NEAR(blended.curves[0].points[k].x, raw.curves[0].points[k].x, 1e-9);
      EXPECT_NEAR(blended.curves[0].points[k].y, raw.curves[0].points[k].y, 1e-9);
    }
  }
}

TEST(Blend, NoisyCirclesAreNeverWorseThanTheInput) {
  // 100 samples, δ = 0.25 r, the paper's noise model; the paper reports a worst ratio of 1.002.
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    auto pts = circle(100, 1.0);
    add_noise(pts, 0.25, seed);
    const Result r = run(shuffled(pts, seed));
    ASSERT_EQ(r.curves.size(), 1u) << "seed " << seed;
    const double in = circle_error(pts, {0, 0}, 1.0).max;
    const double out = curve_circle_error(r.curves, {0, 0}, 1.0).max;
    EXPECT_LE(out / in, 1.0) << "seed " << seed;
    worst = std::max(worst, out / in);
  }
  std::printf("worst output/input max error ratio over 20 seeds: %.3f\n", worst);
}

TEST(Blend, NoDenoiseKeepsTheRawSamples) {
  auto pts = circle(100, 1.0);
  add_noise(pts, 0.2, 4);
  const Result r = run(pts, false);
  for (const Curve& c : r.curves)
    for (std::size_t k = 0; k < c.indices.size(); ++k) EXPECT_EQ(c.points[k], pts[c.indices[k]]);
  const Result d = run(pts, true);
  ASSERT_EQ(d.curves.size(), r.curves.size());
  EXPECT_EQ(d.curves[0].indices, r.curves[0].indices);  // connectivity never depends on blending
  EXPECT_NE(d.curves[0].points, r.curves[0].points);
}

TEST(Blend, CornersAndTheirNeighboursAreNotMoved) {
  const fs::path path = fs::path(FITCONNECT_DATA_DIR) / "synthetic" / "fig15a_sharpcorner.txt";
  if (!fs::exists(path)) GTEST_SKIP() << "shared data not found at " << path.string();
  const auto pts = read_points(path);
  const Result r = run(pts);
  ASSERT_EQ(check_manifold(r, pts.size()), "");
  int corners = 0;
  for (const Curve& c : r.curves) {
    const std::size_t m = c.indices.size();
    for (std::size_t k = 0; k < m; ++k) {
      if (r.samples[c.indices[k]].kind != SampleClass::corner) continue;
      ++corners;
      for (std::size_t d : {m - 1, std::size_t{0}, std::size_t{1}}) {
        const std::size_t j = (k + d) % m;
        EXPECT_EQ(c.points[j], pts[c.indices[j]]) << "vertex " << c.indices[j];
      }
    }
  }
  EXPECT_GE(corners, 2);
}

TEST(Blend, StageOnAnExactCircleKeepsEveryVertex) {
  using namespace fitconnect::detail;
  const auto pts = circle(12, 1.0);
  std::vector<State> state(pts.size(), State::curve);
  Links links(pts.size());
  std::vector<PointFit> fit(pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    const std::uint32_t a = (i + 11) % 12, b = (i + 1) % 12;
    links[i] = {a, b};
    fit[i] = make_fit(pts, i, std::vector<std::uint32_t>{a, b, (i + 2) % 12, (i + 10) % 12});
  }
  const auto out = blend_positions(pts, state, links, fit);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(out[i].x, pts[i].x, 1e-12);
    EXPECT_NEAR(out[i].y, pts[i].y, 1e-12);
  }
}

// An open chain of n samples of y = 0.1 sin(frequency x), x in [-1, 1], linked in order, the ends
// TERMINUS: every fit made of a sample and its two chain neighbours (exact), but the sample
// `wide`'s of the whole chain (a fit grown over the bends, as an open end's that was then linked).
struct SineChain {
  std::vector<Point> pts;
  std::vector<fitconnect::detail::State> state;
  fitconnect::detail::Links links;
  std::vector<fitconnect::detail::PointFit> fit;
};

SineChain sine_chain(std::uint32_t n, double frequency, std::uint32_t wide) {
  using namespace fitconnect::detail;
  SineChain c{std::vector<Point>(n), std::vector<State>(n, State::curve), Links(n, {kNone, kNone}),
              std::vector<PointFit>(n)};
  for (std::uint32_t i = 0; i < n; ++i) {
    const double x = -1.0 + 2.0 * i / (n - 1);
    c.pts[i] = {x, 0.1 * std::sin(frequency * x)};
  }
  c.state[0] = c.state[n - 1] = State::terminus;
  for (std::uint32_t i = 0; i < n; ++i) {
    c.links[i] = {i > 0 ? i - 1 : kNone, i + 1 < n ? i + 1 : kNone};
    c.fit[i] = make_fit(c.pts, i, i == 0       ? std::vector<std::uint32_t>{1, 2}
                                  : i + 1 == n ? std::vector<std::uint32_t>{n - 2, n - 3}
                                               : std::vector<std::uint32_t>{i - 1, i + 1});
  }
  std::vector<std::uint32_t> all;  // K(wide): the whole chain by distance
  for (std::uint32_t i = 0; i < n; ++i)
    if (i != wide) all.push_back(i);
  std::sort(all.begin(), all.end(), [&](auto a, auto b) {
    return squared_distance(c.pts[a], c.pts[wide]) < squared_distance(c.pts[b], c.pts[wide]);
  });
  c.fit[wide] = make_fit(c.pts, wide, all);
  return c;
}

// Every blended position within 1e-12 of its sample, coordinate by coordinate.
void expect_on_samples(const std::vector<Point>& out, const std::vector<Point>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(out[i].x, pts[i].x, 1e-12) << "sample " << i;
    EXPECT_NEAR(out[i].y, pts[i].y, 1e-12) << "sample " << i;
  }
}

// The largest distance of a blended position from its sample.
double farthest_move(const std::vector<Point>& out, const std::vector<Point>& pts) {
  double d = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) d = std::max(d, fitconnect::detail::distance(out[i], pts[i]));
  return d;
}

// A noise-free open curve whose middle vertex holds a fit of all 35 samples, not a grown fit (8
// times its partners' 3 + 16 = 40): with the samples flagged clean, no vertex takes a projection
// onto that fit, which is not exact, and every vertex stays on its sample; unflagged (or all flags
// 0: noisy input), the blend is REF's and that fit pulls its neighbourhood.
TEST(Blend, CleanSamplesTakeNoProjectionOntoAFitThatIsNotExact) {
  using namespace fitconnect::detail;
  const std::uint32_t n = 35, middle = 17;
  const SineChain c = sine_chain(n, 5.0, middle);
  ASSERT_TRUE(c.fit[middle].conforming);
  ASSERT_FALSE(grown_fit(c.state, c.links, c.fit, middle));
  const auto plain = blend_positions(c.pts, c.state, c.links, c.fit);
  const std::vector<std::uint8_t> none(n, 0), every(n, 1);
  const auto unflagged = blend_positions(c.pts, c.state, c.links, c.fit, 1, {}, true, none);
  const auto flagged = blend_positions(c.pts, c.state, c.links, c.fit, 2, {}, true, every);
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_EQ(unflagged[i].x, plain[i].x) << "sample " << i;
    EXPECT_EQ(unflagged[i].y, plain[i].y) << "sample " << i;
  }
  expect_on_samples(flagged, c.pts);
  EXPECT_GT(farthest_move(plain, c.pts), 1e-3);  // REF's blend does move them
}

// The same with 101 samples: the middle vertex's fit of the whole chain is a grown fit (more
// than 8 times its CURVE partners' 3-point fits + 16), and local blending takes no projection
// from it even where no sample is flagged clean; REF's does, and moves the vertices it covers.
TEST(Blend, NoVertexTakesAProjectionOntoAGrownFit) {
  using namespace fitconnect::detail;
  const std::uint32_t n = 101, grown = 50;
  const SineChain c = sine_chain(n, 8.0, grown);
  ASSERT_TRUE(c.fit[grown].conforming);
  EXPECT_TRUE(grown_fit(c.state, c.links, c.fit, grown));
  EXPECT_FALSE(grown_fit(c.state, c.links, c.fit, grown + 1));
  const auto ref = blend_positions(c.pts, c.state, c.links, c.fit, 1);
  const auto local = blend_positions(c.pts, c.state, c.links, c.fit, 2, {}, true);
  expect_on_samples(local, c.pts);
  EXPECT_GT(farthest_move(ref, c.pts), 1e-3);  // REF's blend does move them
}

// reconstruct() blends in its spatial numbering and passes the work set's order as sum_order: the
// positions must be those of blending in the work set's numbering, bit for bit.
TEST(Blend, ARenumberingWithItsSumOrderGivesTheSamePositionsBitForBit) {
  using namespace fitconnect::detail;
  const auto pts = noisy_circle_at_random_angles(300, 0.02, 5);
  const auto n = static_cast<std::uint32_t>(pts.size());
  // Every sample a CURVE vertex fitted to its 8 nearest neighbours (brute force), linked to the
  // nearest on each side of its fit: overlapping fits, as in a real run.
  auto fits_of = [&](const std::vector<Point>& p, std::vector<PointFit>& fit, Links& links) {
    fit.assign(n, PointFit{});
    links.assign(n, {kNone, kNone});
    for (std::uint32_t i = 0; i < n; ++i) {
      std::vector<std::uint32_t> others;
      for (std::uint32_t j = 0; j < n; ++j)
        if (j != i) others.push_back(j);
      std::partial_sort(others.begin(), others.begin() + 8, others.end(), [&](auto a, auto b) {
        const double da = squared_distance(p[a], p[i]), db = squared_distance(p[b], p[i]);
        return da < db || (da == db && a < b);
      });
      others.resize(8);
      fit[i] = make_fit(p, i, others);
      for (int s = 0; s < 2; ++s)
        if (!fit[i].side[s].empty()) links[i][s] = fit[i].side[s][0];
    }
  };
  std::vector<PointFit> fit;
  Links links;
  fits_of(pts, fit, links);
  const std::vector<State> state(n, State::curve);
  const auto plain = blend_positions(pts, state, links, fit, 1);
  // The same samples renumbered at random: new index perm[i] for old index i.
  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(11));
  std::vector<Point> moved(n);
  for (std::uint32_t i = 0; i < n; ++i) moved[perm[i]] = pts[i];
  std::vector<PointFit> fit2(n);
  Links links2(n, {kNone, kNone});
  for (std::uint32_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> neighbours;
    for (std::uint32_t q : fit[i].side.all()) neighbours.push_back(perm[q]);
    // make_fit takes K(p) in distance order: recover it from the plain run's fit.
    std::sort(neighbours.begin(), neighbours.end(), [&](auto a, auto b) {
      const double da = squared_distance(moved[a], moved[perm[i]]),
                   db = squared_distance(moved[b], moved[perm[i]]);
      return da < db;
    });
    fit2[perm[i]] = make_fit(moved, perm[i], neighbours);
    for (int s = 0; s < 2; ++s)
      links2[perm[i]][s] = links[i][s] == kNone ? kNone : perm[links[i][s]];
  }
  // Owners summed in the old numbering's order: old index j is new index perm[j].
  const auto renumbered = blend_positions(moved, state, links2, fit2, 2, perm);
  std::size_t moved_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    EXPECT_EQ(renumbered[perm[i]].x, plain[i].x) << "sample " << i;
    EXPECT_EQ(renumbered[perm[i]].y, plain[i].y) << "sample " << i;
    moved_count += !(plain[i] == pts[i]);
  }
  EXPECT_GT(moved_count, n / 2);  // the blend did move the samples
}

}  // namespace
