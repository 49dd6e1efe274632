// Metrics: Table 2 measures against circles, exact distances to polylines (grid against brute
// force), two-sided distances and eval scoring.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "fitconnect/metrics.h"
#include "metrics/segment_index.h"
#include "shapes.h"

namespace fitconnect {
namespace {

Curve make_curve(std::vector<Point> p, bool closed) {
  Curve c;
  c.closed = closed;
  c.points = std::move(p);
  for (std::uint32_t i = 0; i < c.points.size(); ++i) c.indices.push_back(i);
  return c;
}

Polyline dense_circle(std::size_t n, double r = 1.0) { return {test::circle(n, r), true}; }

TEST(SegmentIndex, MatchesBruteForce) {
  for (std::size_t n : {0u, 1u, 2u, 7u, 100u, 2000u}) {
    std::mt19937_64 rng(n + 3);
    std::vector<Point> a, b;
    for (std::size_t i = 0; i < n; ++i) {
      Point p{test::uniform01(rng) * 10, test::uniform01(rng) * 3};
      a.push_back(p);
      // mostly short segments, a few long ones
      const double len = i % 17 == 0 ? 4.0 : 0.1;
      b.push_back({p.x + len * (test::uniform01(rng) - 0.5), p.y + len * (test::uniform01(rng) - 0.5)});
    }
    const detail::SegmentIndex grid(a, b);
    for (int q = 0; q < 300; ++q) {
      const Point x{test::uniform01(rng) * 30 - 10, test::uniform01(rng) * 20 - 8};
      double brute = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n; ++i) brute = std::min(brute, detail::point_segment(x, a[i], b[i]).distance);
      EXPECT_EQ(grid.nearest(x).distance, brute) << "n=" << n;
    }
  }
}

TEST(SegmentIndex, FarQueriesOnADenseCurveMatchBruteForceIncludingTies) {
  // A dense circle gives a fine grid of many levels; queries from on the curve to far outside
  // settle at ever coarser levels, and must still give the exact nearest, ties to the smaller
  // index (the centre is equally far from every segment's middle, but not from the segments).
  const std::vector<Point> ring = test::circle(20000, 1.0);
  std::vector<Point> a(ring), b(ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i) b[i] = ring[(i + 1) % ring.size()];
  a.push_back({0.5, 0.5}), b.push_back({0.5, 0.5});  // a point segment, duplicated below
  a.push_back({0.5, 0.5}), b.push_back({0.5, 0.5});
  const detail::SegmentIndex grid(a, b);
  std::mt19937_64 rng(11);
  for (int q = 0; q < 400; ++q) {
    const double r = q < 100 ? 1.0 + 0.01 * (test::uniform01(rng) - 0.5)
                             : std::pow(10.0, 3 * test::uniform01(rng) - 1.5);
    const double t = 2 * std::numbers::pi * test::uniform01(rng);
    const Point x = q == 0 ? Point{0.5, 0.5} : Point{r * std::cos(t), r * std::sin(t)};
    detail::NearestSegment brute;
    for (std::uint32_t i = 0; i < a.size(); ++i) {
      const double d = detail::point_segment(x, a[i], b[i]).distance;
      if (d < brute.distance) brute.distance = d, brute.segment = i;
    }
    const detail::NearestSegment got = grid.nearest(x);
    EXPECT_EQ(got.distance, brute.distance) << "query " << q << " at radius " << r;
    EXPECT_EQ(got.segment, brute.segment) << "query " << q;
  }
}

TEST(CircleError, InputMeasure) {
  const std::vector<Point> s{{2, 0}, {0, 0.5}, {0, -1}};
  const ErrorStats e = circle_error(s, {0, 0}, 1.0);
  EXPECT_DOUBLE_EQ(e.max, 1.0);
  EXPECT_DOUBLE_EQ(e.mean, 0.5);
  EXPECT_DOUBLE_EQ(e.rms, std::sqrt((1.0 + 0.25) / 3));
  EXPECT_EQ(e.count, 3u);
}

TEST(CircleError, Table2SamplingRule) {
  // An edge of length 0.035 from (1,0) outwards gets samples at 0, 0.01, 0.02 (3 = floor(3.5));
  // the far end (error 0.035) is excluded.
  const std::vector<Curve> c{make_curve({{1, 0}, {1.035, 0}}, false)};
  const ErrorStats e = curve_circle_error(c, {0, 0}, 1.0);
  EXPECT_EQ(e.count, 3u);
  EXPECT_NEAR(e.max, 0.02, 1e-12);
  EXPECT_NEAR(e.mean, 0.01, 1e-12);
  // An edge shorter than the step contributes nothing.
  const std::vector<Curve> tiny{make_curve({{1, 0}, {1.005, 0}}, false)};
  EXPECT_EQ(curve_circle_error(tiny, {0, 0}, 1.0).count, 0u);
  EXPECT_THROW(curve_circle_error(c, {0, 0}, 1.0, 0.0), InvalidInput);
}

TEST(CircleError, PolygonOfCircle) {
  // Inscribed regular 100-gon: max error at edge middles is 1 - cos(pi/100); exact max agrees.
  const std::vector<Curve> c{make_curve(test::circle(100), true)};
  const double sag = 1 - std::cos(std::numbers::pi / 100);
  EXPECT_NEAR(curve_circle_exact_max(c, {0, 0}, 1), sag, 1e-12);
  const ErrorStats e = curve_circle_error(c, {0, 0}, 1);
  EXPECT_LE(e.max, sag + 1e-12);
  EXPECT_GT(e.max, 0.9 * sag);
  EXPECT_NEAR(circle_to_curves_max(c, {0, 0}, 1), sag, 1e-4);
  // Half the polygon: the reverse direction sees the missing half.
  std::vector<Point> half = test::circle(100);
  half.resize(51);
  const std::vector<Curve> h{make_curve(half, false)};
  EXPECT_NEAR(circle_to_curves_max(h, {0, 0}, 1), 2 * std::sin(std::numbers::pi / 4) * 1.0, 0.02);
}

TEST(PolylineError, AgreesWithCircleOnDenseTruth) {
  const std::vector<Polyline> truth{dense_circle(20000)};
  std::vector<Point> s = test::circle(50, 1.0, {0, 0}, 0.1);
  test::add_noise(s, 0.2, 5);
  const ErrorStats a = circle_error(s, {0, 0}, 1), b = polyline_error(s, truth);
  EXPECT_NEAR(a.max, b.max, 1e-6);
  EXPECT_NEAR(a.mean, b.mean, 1e-6);
  EXPECT_NEAR(a.rms, b.rms, 1e-6);
  const std::vector<Curve> c{make_curve(s, true)};
  const ErrorStats ca = curve_circle_error(c, {0, 0}, 1), cb = curve_polyline_error(c, truth);
  EXPECT_EQ(ca.count, cb.count);
  EXPECT_NEAR(ca.max, cb.max, 1e-6);
  EXPECT_NEAR(ca.rms, cb.rms, 1e-6);
}

TEST(TwoSided, MissingPieceShows) {
  const std::vector<Polyline> truth{{{{0, 0}, {1, 0}}, false}};
  const std::vector<Curve> part{make_curve({{0, 0}, {0.5, 0}}, false)};
  const TwoSidedError e = two_sided_error(part, truth, 0.01);
  EXPECT_NEAR(e.output_to_truth.max, 0.0, 1e-15);
  EXPECT_NEAR(e.truth_to_output_max, 0.5, 1e-12);
  EXPECT_NEAR(e.hausdorff, 0.5, 1e-12);
}

// Reads "x y" lines (the shared synthetic files).
std::vector<Point> read_xy(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Point> p;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    Point q;
    if (s >> q.x >> q.y) p.push_back(q);
  }
  return p;
}

TEST(CircleError, ReproducesTable2InputColumns) {
  const std::filesystem::path dir = std::filesystem::path(FITCONNECT_DATA_DIR) / "synthetic";
  if (!std::filesystem::exists(dir / "tab1_circle_0.1r.txt"))
    GTEST_SKIP() << "shared data not found at " << dir;
  struct Row { const char* file; double max, mean, rms; };
  const Row rows[] = {{"tab1_circle_0.1r.txt", 0.076, 0.016, 0.023},
                      {"tab1_circle_0.25r.txt", 0.183, 0.039, 0.059},
                      {"tab1_circle_0.5r.txt", 0.367, 0.079, 0.117},
                      {"tab1_circle_0.75r.txt", 0.553, 0.118, 0.175},
                      {"tab1_circle_1r.txt", 0.741, 0.155, 0.230}};
  for (const Row& r : rows) {
    const std::vector<Point> p = read_xy(dir / r.file);
    ASSERT_EQ(p.size(), 100u) << r.file;
    const ErrorStats e = circle_error(p, {0, 0}, 1.0);
    EXPECT_NEAR(e.max, r.max, 0.002) << r.file;
    EXPECT_NEAR(e.mean, r.mean, 0.002) << r.file;
    EXPECT_NEAR(e.rms, r.rms, 0.002) << r.file;
  }
}

Result result_of(std::vector<Curve> curves) {
  Result r;
  r.curves = std::move(curves);
  return r;
}

TEST(Evaluate, PerfectResult) {
  const std::vector<Polyline> truth{dense_circle(4096, 2.0), {{{5, 0}, {6, 1}, {7, 0}}, false}};
  // The truth resampled: a fine closed polygon on the circle and the open polyline itself.
  Curve open = make_curve({{5, 0}, {6, 1}, {7, 0}}, false);
  for (auto& i : open.indices) i += 400;
  const Result r = result_of({make_curve(test::circle(400, 2.0, {0, 0}, 0.003), true), open});
  const Evaluation ev = evaluate(r, truth);
  EXPECT_NEAR(ev.coverage, 1.0, 1e-12);
  EXPECT_NEAR(ev.precision, 1.0, 1e-12);
  EXPECT_LT(ev.distance.output_to_truth.max, 1e-4);
  EXPECT_LT(ev.distance.truth_to_output_max, 1e-4);
  EXPECT_EQ(ev.matched_truth, 2u);
  EXPECT_EQ(ev.closed_agreements, 2u);
  EXPECT_EQ(ev.unmatched_output, 0u);
  EXPECT_TRUE(ev.manifold);
  EXPECT_EQ(ev.matches[0].output, 0u);
  EXPECT_EQ(ev.matches[1].output, 1u);
  EXPECT_NEAR(ev.tolerance, 0.01 * std::hypot(9.0, 4.0), 1e-12);
}

TEST(Evaluate, HalfMissingAndSpurious) {
  const std::vector<Polyline> truth{dense_circle(4096)};
  std::vector<Point> half = test::circle(400);
  half.resize(201);  // angles 0 .. pi
  const Result r = result_of({make_curve(half, false), make_curve({{5, 5}, {6, 5}}, false)});
  EvalOptions o;
  o.tolerance = 0.01;
  const Evaluation ev = evaluate(r, truth, o);
  EXPECT_NEAR(ev.coverage, 0.5, 0.01);
  EXPECT_NEAR(ev.precision, std::numbers::pi / (std::numbers::pi + 1), 0.01);
  EXPECT_EQ(ev.output_curves, 2u);
  EXPECT_EQ(ev.matched_truth, 1u);
  EXPECT_EQ(ev.unmatched_output, 1u);
  EXPECT_EQ(ev.closed_agreements, 0u);  // open output for a closed truth
  EXPECT_FALSE(ev.matches[0].closed_agrees);
  EXPECT_NEAR(ev.distance.truth_to_output_max, std::sqrt(2.0), 0.01);  // (0,-1) to (+-1,0)
  EXPECT_GT(ev.distance.output_to_truth.max, 5.0);
  EXPECT_EQ(ev.output_match[1], CurveMatch::none);
}

TEST(Evaluate, ManifoldCheck) {
  const std::vector<Polyline> truth{dense_circle(100)};
  Curve a = make_curve(test::circle(10), true), b = make_curve(test::circle(10, 1, {0, 0}, 0.1), true);
  EXPECT_FALSE(evaluate(result_of({a, b}), truth).manifold);  // both use indices 0..9
  for (auto& i : b.indices) i += 10;
  EXPECT_TRUE(evaluate(result_of({a, b}), truth).manifold);
  a.indices[3] = a.indices[4];
  const Evaluation ev = evaluate(result_of({a, b}), truth);
  EXPECT_FALSE(ev.manifold);
  EXPECT_NE(ev.manifold_problem.find("twice"), std::string::npos);
  EXPECT_THROW(evaluate(result_of({a}), std::vector<Polyline>{}), InvalidInput);
}

TEST(Evaluate, JsonHasTheFigures) {
  const std::vector<Polyline> truth{dense_circle(100)};
  const std::string j = to_json(evaluate(result_of({}), truth));
  EXPECT_NE(j.find("\"coverage\": 0.0"), std::string::npos);
  EXPECT_NE(j.find("\"truth_to_output_max\": null"), std::string::npos);
  EXPECT_NE(to_text(evaluate(result_of({}), truth)).find("coverage"), std::string::npos);
}

}  // namespace
}  // namespace fitconnect
