// Hyper circle fit (ALGORITHM.md §3): exact recovery, agreement with a geometric least-squares fit
// (Levenberg-Marquardt, written here as the oracle), the line mode, degenerate input, scale
// invariance, residual statistics, and the conventions of CircleFit's geometric helpers.
#include "core/circle_fit.h"

#include <gtest/gtest.h>

// GCC 12 warns of uninitialised vectors inside Eigen's AVX-512 kernels (the SVD and the
// eigen-solver of the oracle below) with -march=native: a false positive in the compiler's own
// headers, silenced as in src/core/circle_fit.cpp.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "shapes.h"

namespace fitconnect::detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

double deg(double d) { return d * kPi / 180.0; }

/// Sum of squared geometric residuals of a circle.
double geometric_cost(Point c, double r, const std::vector<Point>& pts) {
  double s = 0;
  for (const Point& q : pts) s += (distance(q, c) - r) * (distance(q, c) - r);
  return s;
}

struct Circle {
  Point center;
  double radius = 0;
};

Point centroid(const std::vector<Point>& pts) {
  Point mean{0, 0};
  for (const Point& q : pts) mean = mean + q;
  return (1.0 / static_cast<double>(pts.size())) * mean;
}

/// Oracle: the geometric least-squares circle (minimises sum (|q - c| - r)^2) by Levenberg-
/// Marquardt from `start`, on centred, normalised coordinates.
Circle geometric_fit(const std::vector<Point>& pts, Circle start) {
  const Point mean = centroid(pts);
  double s = 0;
  for (const Point& q : pts) s += squared_distance(q, mean);
  s = std::sqrt(s / static_cast<double>(pts.size()));
  std::vector<Point> u;
  for (const Point& q : pts) u.push_back((1.0 / s) * (q - mean));
  Eigen::Vector3d x((start.center.x - mean.x) / s, (start.center.y - mean.y) / s, start.radius / s);
  auto cost = [&](const Eigen::Vector3d& v) { return geometric_cost({v[0], v[1]}, v[2], u); };
  double lambda = 1e-3, f = cost(x);
  for (int iter = 0; iter < 500; ++iter) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const Point& q : u) {
      const double dx = q.x - x[0], dy = q.y - x[1], d = std::hypot(dx, dy);
      const Eigen::Vector3d j(-dx / d, -dy / d, -1.0);
      jtj += j * j.transpose();
      jtr += j * (d - x[2]);
    }
    bool improved = false;
    for (int tries = 0; tries < 60 && !improved; ++tries) {
      Eigen::Matrix3d a = jtj;
      a.diagonal() *= 1.0 + lambda;
      const Eigen::Vector3d step = a.ldlt().solve(-jtr);
      const double g = cost(x + step);
      if (g <= f) {
        const bool tiny = step.norm() <= 1e-15 * (1.0 + x.norm());
        x += step;
        f = g;
        lambda = std::max(lambda * 0.3, 1e-12);
        improved = true;
        if (tiny) iter = 1000;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return {{x[0] * s + mean.x, x[1] * s + mean.y}, x[2] * s};
}

std::vector<std::uint32_t> iota(std::size_t n) {
  std::vector<std::uint32_t> v(n);
  std::iota(v.begin(), v.end(), 0u);
  return v;
}

/// Samples of an arc of `span` radians (a full circle without the repeated end for 2 pi).
std::vector<Point> arc_samples(std::size_t n, double r, double span, Point c, double phase) {
  if (span >= 2 * kPi - 1e-12) return test::circle(n, r, c, phase);
  return test::arc(n, r, phase, phase + span, c);
}

TEST(CircleFit, ExactCirclesAreRecovered) {
  // Conditioning: the coordinates carry an absolute error of about eps * |coordinate|, and the
  // curvature of an arc shows only through its sagitta r (1 - cos(span / 2)); the recovered
  // centre and radius are accurate to (that error / sagitta) times a modest constant.
  double worst_ratio = 0;
  int cases = 0;
  for (double r : {1e-3, 0.1, 1.0, 37.0, 1e3})
    for (Point c : {Point{0, 0}, Point{1e4, -3e4}, Point{-2.5, 7.0}})
      for (double span_deg : {5.0, 10.0, 30.0, 90.0, 180.0, 270.0, 359.0, 360.0})
        for (std::size_t n : {3u, 4u, 5u, 10u, 50u, 500u}) {
          const double span = deg(span_deg);
          const auto pts = arc_samples(n, r, span, c, 0.3);
          const CircleFit fit = fit_circle(pts);
          const std::string what = "r=" + std::to_string(r) + " c=(" + std::to_string(c.x) + "," +
                                   std::to_string(c.y) + ") span=" + std::to_string(span_deg) +
                                   " n=" + std::to_string(n);
          ASSERT_TRUE(fit.valid) << what;
          ASSERT_FALSE(fit.is_line) << what;
          const double magnitude = std::max(std::abs(c.x), std::abs(c.y)) + r;
          // With three points the fit is the circumcircle, which is also ill-conditioned when
          // two of them are close (the 359 degree arc): its shortest side counts too.
          double sagitta = r * (1.0 - std::cos(std::min(span, kPi) / 2.0));
          if (n == 3) sagitta = std::min({sagitta, distance(pts[0], pts[1]), distance(pts[1], pts[2]),
                                          distance(pts[0], pts[2])});
          const double bound = 1e-12 * r + 400.0 * kEps * magnitude * r / sagitta;
          const double err = std::max(distance(fit.center, c), std::abs(fit.radius - r));
          EXPECT_LE(err, bound) << what;
          worst_ratio = std::max(worst_ratio, err / (kEps * magnitude * r / sagitta));
          const FitResiduals res = residuals(fit, pts, iota(n));
          EXPECT_LE(res.max_abs, bound) << what;
          ++cases;
        }
  RecordProperty("worst_error_over_conditioning", std::to_string(worst_ratio));
  EXPECT_EQ(cases, 5 * 3 * 8 * 6);
}

/// Oracle: the Hyper fit by ALGORITHM.md §3.2, the generalised eigenproblem M w = eta N_H w solved
/// with an SVD and a symmetric eigen-solver, independent of the root finder fit_circle() uses.
/// Returns false for a line (A = 0, or a radius over 1e7 in normalised units).
bool hyper_by_eigensolver(const std::vector<Point>& pts, Circle& out) {
  const std::size_t n = pts.size();
  const Point mean = centroid(pts);
  double s = 0;
  for (const Point& q : pts) s += squared_distance(q, mean);
  s = std::sqrt(s / static_cast<double>(n));
  Eigen::Matrix<double, Eigen::Dynamic, 4> z = Eigen::Matrix<double, Eigen::Dynamic, 4>::Zero(
      static_cast<Eigen::Index>(std::max<std::size_t>(n, 4)), 4);
  for (std::size_t i = 0; i < n; ++i) {
    const Point u = (1.0 / s) * (pts[i] - mean);
    z.row(static_cast<Eigen::Index>(i)) << u.x * u.x + u.y * u.y, u.x, u.y, 1.0;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 4>> svd(z, Eigen::ComputeFullV);
  const Eigen::Vector4d sigma = svd.singularValues();
  const Eigen::Matrix4d v = svd.matrixV();
  Eigen::Vector4d w;
  if (sigma[3] <= 1e-12 * sigma[0]) {
    w = v.col(3);
  } else {
    const Eigen::Matrix4d y = v * sigma.asDiagonal() * v.transpose();
    Eigen::Matrix4d n_inv;
    n_inv << 0, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0, 0, -2.0;  // mean z = 1 here
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(y * n_inv * y);
    int best = -1;
    for (int i = 0; i < 4; ++i)
      if (eig.eigenvalues()[i] > 0 && (best < 0 || eig.eigenvalues()[i] < eig.eigenvalues()[best]))
        best = i;
    if (best < 0) return false;
    w = v * sigma.cwiseInverse().asDiagonal() * v.transpose() * eig.eigenvectors().col(best);
  }
  const double a = w[0], b = w[1], c = w[2], d = w[3];
  if (a == 0.0) return false;
  const double r = std::sqrt(b * b + c * c - 4 * a * d) / (2 * std::abs(a));
  if (!(r <= 1e7)) return false;
  out = {{-b / (2 * a) * s + mean.x, -c / (2 * a) * s + mean.y}, r * s};
  return true;
}

TEST(CircleFit, MatchesTheGeneralisedEigenproblem) {
  // The root finder must pick the Hyper root (the smallest positive eigenvalue, §3.1) on every
  // kind of neighbourhood the visits fit: noisy arcs up to noise of half the radius, and
  // structureless clusters, where the roots lie closest together. Compared where the circle is
  // well defined (radius within 100 times the spread of the points), the two agree to rounding
  // amplified by that conditioning.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0;
  double worst = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(unit(rng) * 120);
    std::vector<Point> pts;
    if (trial % 4 == 3) {
      for (std::size_t i = 0; i < n; ++i) pts.push_back({unit(rng) * 2 - 1, unit(rng) * 2 - 1});
    } else {
      const double span = deg(20 + 340 * unit(rng));
      pts = arc_samples(n, 1.0, span, {3.0, -2.0}, 6.0 * unit(rng));
      const double noise[] = {0.0, 0.01, 0.1, 0.3, 0.5};
      test::add_noise(pts, noise[trial % 5], static_cast<std::uint64_t>(trial));
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    const CircleFit fit = fit_circle(pts);
    Circle oracle;
    ASSERT_TRUE(fit.valid);
    if (!hyper_by_eigensolver(pts, oracle) || fit.is_line) continue;
    const Point mean = centroid(pts);
    double spread = 0;
    for (const Point& q : pts) spread = std::max(spread, distance(q, mean));
    if (oracle.radius > 100 * spread) continue;
    const double err =
        std::max(distance(fit.center, oracle.center), std::abs(fit.radius - oracle.radius));
    worst = std::max(worst, err / oracle.radius);
    EXPECT_LE(err, 1e-9 * oracle.radius) << "trial " << trial << " n=" << n;
    ++compared;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_relative_difference", text);
  RecordProperty("compared", std::to_string(compared));
  EXPECT_GT(compared, 3000) << compared;
}

TEST(CircleFit, GatherFormEqualsCopyForm) {
  auto pts = test::arc(40, 3.0, 0.0, 2.0, {5, 5});
  test::add_noise(pts, 0.05, 1);
  const std::vector<std::uint32_t> idx = {3, 17, 5, 39, 0, 22, 11, 30};
  std::vector<Point> subset;
  for (auto i : idx) subset.push_back(pts[i]);
  const CircleFit a = fit_circle(subset), b = fit_circle(pts, idx);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_EQ(a.center, b.center);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.is_line, b.is_line);
}

TEST(CircleFit, AgreesWithGeometricFitOnNoisyArcs) {
  int cases = 0;
  for (double span_deg : {60.0, 90.0, 180.0, 270.0, 360.0})
    for (std::size_t n : {10u, 30u, 100u, 300u})
      for (double delta : {0.002, 0.01, 0.05})
        for (std::uint64_t seed : {1u, 2u, 3u}) {
          const double r = 2.0;
          const Point c{-40.0, 15.0};
          auto pts = arc_samples(n, r, deg(span_deg), c, 1.0);
          test::add_noise(pts, delta * r, seed);
          const CircleFit fit = fit_circle(pts);
          const std::string what = "span=" + std::to_string(span_deg) + " n=" +
                                   std::to_string(n) + " delta=" + std::to_string(delta) +
                                   " seed=" + std::to_string(seed);
          ASSERT_TRUE(fit.valid && !fit.is_line) << what;
          const Circle geo = geometric_fit(pts, {c, r});
          const double geo_cost = geometric_cost(geo.center, geo.radius, pts);
          const double hyper_cost = geometric_cost(fit.center, fit.radius, pts);
          // The oracle really is the minimum, and Hyper comes within a few per cent of it.
          EXPECT_LE(geo_cost, hyper_cost * (1 + 1e-9)) << what;
          EXPECT_LE(hyper_cost, geo_cost * 1.05) << what;
          // Hyper and geometric fits differ only at second order in the noise (Al-Sharadqah &
          // Chernov 2009): far below the noise level itself, more on short arcs.
          const double noise = delta * r;
          const double tol = span_deg >= 180 ? 0.1 * noise : 0.5 * noise;
          EXPECT_LE(distance(fit.center, geo.center), tol) << what;
          EXPECT_LE(std::abs(fit.radius - geo.radius), tol) << what;
          ++cases;
        }
  EXPECT_EQ(cases, 5 * 4 * 3 * 3);
}

/// The helpers agree with each other: q = project(q) + residual(q) * normal_at(q), and the
/// coordinate of q equals that of its projection.
void check_helpers(const CircleFit& fit, const std::vector<Point>& probes, double tol,
                   const std::string& what) {
  for (const Point& p : probes)
    for (const Point& q : probes) {
      const Point back = fit.project(q) + fit.residual(q) * fit.normal_at(q);
      EXPECT_NEAR(back.x, q.x, tol) << what;
      EXPECT_NEAR(back.y, q.y, tol) << what;
      EXPECT_NEAR(norm(fit.normal_at(q)), 1.0, 1e-12) << what;
      EXPECT_NEAR(fit.residual(fit.project(q)), 0.0, tol) << what;
      EXPECT_NEAR(fit.coordinate(fit.project(p), fit.project(q)), fit.coordinate(p, q), 1e-9)
          << what;
      EXPECT_EQ(fit.coordinate(p, p), 0.0) << what;
      const double u = fit.coordinate(p, q);
      EXPECT_LE(u, fit.is_line ? std::numeric_limits<double>::infinity() : kPi) << what;
      EXPECT_GT(u, fit.is_line ? -std::numeric_limits<double>::infinity() : -kPi) << what;
      // Moving a little from p along perp(normal) increases the coordinate, on circles and lines.
      const Point ahead = fit.project(p) + 1e-3 * perp(fit.normal_at(p));
      EXPECT_GT(fit.coordinate(p, ahead), 0.0) << what;
    }
}

TEST(CircleFit, ExactlyCollinearGivesALine) {
  for (double angle_deg : {0.0, 30.0, 90.0, 135.0, 180.0 - 1e-9, -60.0})
    for (std::size_t n : {3u, 4u, 10u, 100u})
      for (Point origin : {Point{0, 0}, Point{1e4, -3e4}}) {
        const Point d{std::cos(deg(angle_deg)), std::sin(deg(angle_deg))};
        std::vector<Point> pts;
        std::mt19937_64 rng(n);
        for (std::size_t i = 0; i < n; ++i) pts.push_back(origin + (10.0 * test::uniform01(rng) - 5.0) * d);
        const std::string what = "angle=" + std::to_string(angle_deg) + " n=" + std::to_string(n);
        const CircleFit fit = fit_circle(pts);
        ASSERT_TRUE(fit.valid) << what;
        ASSERT_TRUE(fit.is_line) << what;
        EXPECT_NEAR(norm(fit.direction), 1.0, 1e-15) << what;
        EXPECT_LE(std::abs(cross(fit.direction, d)), 1e-12) << what;
        const double tol = 1e-12 * (1.0 + norm(origin));
        for (const Point& q : pts) EXPECT_LE(std::abs(fit.residual(q)), tol) << what;
        const FitResiduals res = residuals(fit, pts, iota(n));
        EXPECT_LE(res.max_abs, tol) << what;
        // On a line, coordinate() is the signed arclength along `direction`.
        EXPECT_NEAR(fit.coordinate(pts[0], pts[0] + 2.5 * fit.direction), 2.5, 1e-9) << what;
        EXPECT_NEAR(std::abs(fit.coordinate(pts[0], pts[1])), distance(pts[0], pts[1]), 1e-9) << what;
        check_helpers(fit, {pts[0], pts[1], pts[2], origin + 3.0 * perp(d), origin - d}, tol * 10, what);
      }
}

TEST(CircleFit, NearlyCollinearGivesALine) {
  // An arc of radius 1e9 times its length (built in a local frame, so that its sagitta is not lost
  // in the rounding of large coordinates): the normalised radius exceeds the line threshold.
  const double len = 4.0;
  for (Point origin : {Point{0, 0}, Point{3e4, -7}})
    for (double sign : {1.0, -1.0}) {
      const double big = 1e9 * len;
      const Point t{0.6, 0.8};
      std::vector<Point> pts;
      for (int i = 0; i < 25; ++i) {
        const double x = len * (i / 24.0 - 0.5);
        const double y = x * x / (big + std::sqrt(big * big - x * x));  // big - sqrt(big^2 - x^2)
        pts.push_back(origin + x * t + (sign * y) * perp(t));
      }
      const CircleFit fit = fit_circle(pts);
      ASSERT_TRUE(fit.valid);
      EXPECT_TRUE(fit.is_line) << "radius " << fit.radius;
      EXPECT_LE(std::abs(cross(fit.direction, t)), 1e-9);
      check_helpers(fit, {pts[0], pts[12], pts[24]}, 1e-9, "near-collinear arc");
    }
  // Tiny perpendicular noise (1e-13 of the extent) on a line.
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937_64 rng(seed);
    const Point d{0.28, 0.96};
    std::vector<Point> pts;
    for (int i = 0; i < 30; ++i)
      pts.push_back(Point{7, -3} + (i * 0.1) * d + (1e-13 * (test::uniform01(rng) - 0.5)) * perp(d));
    const CircleFit fit = fit_circle(pts);
    ASSERT_TRUE(fit.valid);
    EXPECT_TRUE(fit.is_line) << "seed " << seed << " radius " << fit.radius;
    EXPECT_LE(std::abs(cross(fit.direction, d)), 1e-9);
    check_helpers(fit, {pts[0], pts[5], pts[29], Point{0, 0}}, 1e-10, "noisy line");
  }
  // But a large yet moderate radius (1e3 and 1e5 times the extent) is still a circle.
  for (double ratio : {1e3, 1e5}) {
    const double r = ratio * len;
    const auto pts = test::arc(50, r, 1.0, 1.0 + len / r, {-5, 2});
    const CircleFit fit = fit_circle(pts);
    ASSERT_TRUE(fit.valid);
    ASSERT_FALSE(fit.is_line) << ratio;
    EXPECT_NEAR(fit.radius / r, 1.0, 1e-4 * ratio / 1e3) << ratio;
  }
}

TEST(CircleFit, TwoPointsGiveTheirLine) {
  for (const auto& [a, b] : {std::pair{Point{0, 0}, Point{1, 0}}, std::pair{Point{1, 2}, Point{-3, 5}},
                             std::pair{Point{1e6, 1e6}, Point{1e6 + 1, 1e6 + 1}}}) {
    const std::vector<Point> pts{a, b};
    const CircleFit fit = fit_circle(pts);
    ASSERT_TRUE(fit.valid);
    ASSERT_TRUE(fit.is_line);
    const Point d = (1.0 / distance(a, b)) * (b - a);
    EXPECT_LE(std::abs(cross(fit.direction, d)), 1e-9);
    EXPECT_LE(std::abs(fit.residual(a)), 1e-9);
    EXPECT_LE(std::abs(fit.residual(b)), 1e-9);
    EXPECT_NEAR(std::abs(fit.coordinate(a, b)), distance(a, b), 1e-9);
  }
}

TEST(CircleFit, ThreePoints) {
  // The circumcircle, including very obtuse triangles.
  std::mt19937_64 rng(5);
  for (int i = 0; i < 200; ++i) {
    const double r = std::exp(10 * test::uniform01(rng) - 5);
    const Point c{100 * test::uniform01(rng) - 50, 100 * test::uniform01(rng) - 50};
    std::vector<Point> pts;
    for (int j = 0; j < 3; ++j) {
      const double t = 2 * kPi * test::uniform01(rng);
      pts.push_back(c + r * Point{std::cos(t), std::sin(t)});
    }
    // Skip near-degenerate triangles, whose circumcircle is ill-conditioned by nature.
    const double area = std::abs(cross(pts[1] - pts[0], pts[2] - pts[0]));
    if (area < 1e-3 * r * r) continue;
    const CircleFit fit = fit_circle(pts);
    ASSERT_TRUE(fit.valid && !fit.is_line);
    const double tol = 1e-9 * (r + norm(c)) * r * r / area;
    EXPECT_NEAR(fit.center.x, c.x, tol);
    EXPECT_NEAR(fit.center.y, c.y, tol);
    EXPECT_NEAR(fit.radius, r, tol);
  }
  // Three collinear points: a line; and a repeated point plus one other: the line through both.
  const CircleFit line = fit_circle(std::vector<Point>{{0, 0}, {1, 1}, {3, 3}});
  ASSERT_TRUE(line.valid);
  EXPECT_TRUE(line.is_line);
  const CircleFit two = fit_circle(std::vector<Point>{{2, 1}, {2, 1}, {5, 5}});
  ASSERT_TRUE(two.valid);
  EXPECT_TRUE(two.is_line);
  EXPECT_LE(std::abs(two.residual({2, 1})), 1e-12);
  EXPECT_LE(std::abs(two.residual({5, 5})), 1e-12);
}

TEST(CircleFit, CoincidentPointsAreInvalid) {
  EXPECT_FALSE(fit_circle(std::vector<Point>{}).valid);
  EXPECT_FALSE(fit_circle(std::vector<Point>{{1, 2}}).valid);
  for (Point p : {Point{0, 0}, Point{1, 2}, Point{1e6, -1e6}, Point{1e-6, 3e-6}})
    for (std::size_t n : {2u, 3u, 10u}) {
      const std::vector<Point> pts(n, p);
      EXPECT_FALSE(fit_circle(pts).valid) << p.x << " " << n;
      EXPECT_FALSE(fit_circle(pts, iota(n)).valid);
    }
  const std::vector<Point> pts{{1, 1}, {2, 2}};
  EXPECT_FALSE(fit_circle(pts, std::vector<std::uint32_t>{1, 1, 1}).valid);
  const FitResiduals none = residuals(fit_circle(std::vector<Point>{{1, 1}, {1, 1}}), pts, iota(2));
  EXPECT_EQ(none.max_abs, 0.0);
  EXPECT_EQ(none.rms, 0.0);
}

TEST(CircleFit, HugeAndTinyCoordinates) {
  // Circles at 1e6 and 1e-6 magnitudes (the fit normalises, so both behave like unit data).
  const auto big = test::arc(20, 3.0, 0.0, 1.5, {1e6, -1e6});
  const CircleFit fb = fit_circle(big);
  ASSERT_TRUE(fb.valid && !fb.is_line);
  EXPECT_NEAR(fb.center.x, 1e6, 1e-6);
  EXPECT_NEAR(fb.center.y, -1e6, 1e-6);
  EXPECT_NEAR(fb.radius, 3.0, 1e-6);
  const auto small = test::arc(20, 3e-6, 0.0, 1.5, {1e-6, 2e-6});
  const CircleFit fs = fit_circle(small);
  ASSERT_TRUE(fs.valid && !fs.is_line);
  EXPECT_NEAR(fs.center.x, 1e-6, 1e-18);
  EXPECT_NEAR(fs.center.y, 2e-6, 1e-18);
  EXPECT_NEAR(fs.radius, 3e-6, 1e-18);
  // A radius of 1e6 around a centre at 1e6.
  const auto huge = test::arc(50, 1e6, 0.2, 1.2, {2e6, 1e6});
  const CircleFit fh = fit_circle(huge);
  ASSERT_TRUE(fh.valid && !fh.is_line);
  EXPECT_NEAR(fh.radius, 1e6, 1e-3);
}

TEST(CircleFit, ExtremeScalesGiveTheSameCircleAsUnitData) {
  // Fourth powers of coordinates near 1e-150 underflow and near 1e150 overflow: the fit must not
  // depend on them. Each arc is the unit arc scaled by a power of two, so the exact answer is the
  // unit fit scaled.
  const auto unit = test::arc(25, 1.0, 0.3, 1.9, {0.25, -0.5});
  const CircleFit f1 = fit_circle(unit);
  ASSERT_TRUE(f1.valid && !f1.is_line);
  for (int e : {-600, -500, -300, 300, 500, 600}) {
    std::vector<Point> scaled;
    for (Point q : unit) scaled.push_back({std::ldexp(q.x, e), std::ldexp(q.y, e)});
    const CircleFit f = fit_circle(scaled);
    ASSERT_TRUE(f.valid && !f.is_line) << "2^" << e;
    EXPECT_NEAR(std::ldexp(f.radius, -e), f1.radius, 1e-12) << "2^" << e;
    EXPECT_NEAR(std::ldexp(f.center.x, -e), f1.center.x, 1e-12) << "2^" << e;
    EXPECT_NEAR(std::ldexp(f.center.y, -e), f1.center.y, 1e-12) << "2^" << e;
  }
}

TEST(CircleFit, ScaleAndTranslationInvariance) {
  auto pts = test::arc(30, 1.0, 0.5, 2.5, {0.3, -0.2});
  test::add_noise(pts, 0.05, 9);
  const CircleFit ref = fit_circle(pts);
  ASSERT_TRUE(ref.valid && !ref.is_line);
  for (double s : {1e-6, 1e-3, 0.5, 3.0, 1e3, 1e6})
    for (Point t : {Point{0, 0}, Point{5, -5}}) {
      std::vector<Point> q;
      for (const Point& p : pts) q.push_back(s * p + s * t);
      const CircleFit fit = fit_circle(q);
      ASSERT_TRUE(fit.valid && !fit.is_line) << s;
      EXPECT_NEAR(fit.center.x, s * (ref.center.x + t.x), 1e-11 * s) << s;
      EXPECT_NEAR(fit.center.y, s * (ref.center.y + t.y), 1e-11 * s) << s;
      EXPECT_NEAR(fit.radius, s * ref.radius, 1e-11 * s) << s;
      const FitResiduals a = residuals(ref, pts, iota(pts.size()));
      const FitResiduals b = residuals(fit, q, iota(q.size()));
      EXPECT_NEAR(b.max_abs, s * a.max_abs, 1e-10 * s);
      EXPECT_NEAR(b.rms, s * a.rms, 1e-10 * s);
    }
  // The line mode is scale-invariant too.
  for (double s : {1e-6, 1.0, 1e6}) {
    std::vector<Point> q;
    for (int i = 0; i < 10; ++i) q.push_back(s * Point{1.0 + i, 2.0 + 0.5 * i});
    const CircleFit fit = fit_circle(q);
    ASSERT_TRUE(fit.valid);
    EXPECT_TRUE(fit.is_line) << s;
    EXPECT_LE(std::abs(cross(fit.direction, Point{2 / std::sqrt(5.0), 1 / std::sqrt(5.0)})), 1e-12);
  }
}

TEST(CircleFit, ResidualStatistics) {
  // A hand-made fit: the residuals are known exactly.
  CircleFit unit;
  unit.valid = true;
  unit.center = {1, 1};
  unit.radius = 2;
  const std::vector<Point> pts{{4, 1}, {1, 2}, {1, -1}, {-1.5, 1}};  // residuals 1, -1, 0, 0.5
  const FitResiduals r = residuals(unit, pts, iota(4));
  EXPECT_DOUBLE_EQ(r.max_abs, 1.0);
  EXPECT_DOUBLE_EQ(r.rms, std::sqrt((1 + 1 + 0 + 0.25) / 4));
  const FitResiduals sub = residuals(unit, pts, std::vector<std::uint32_t>{2, 3});
  EXPECT_DOUBLE_EQ(sub.max_abs, 0.5);
  EXPECT_DOUBLE_EQ(sub.rms, std::sqrt(0.25 / 2));
  EXPECT_EQ(residuals(unit, pts, {}).max_abs, 0.0);

  // Fitted: points alternately at radius r(1 + d) and r(1 - d) at equal angles. By symmetry the
  // centre is exact and the radius is r up to O(d^2), so max and RMS residual are r d.
  for (double d : {1e-4, 1e-3, 1e-2})
    for (std::size_t n : {12u, 100u}) {
      const double rad = 5.0;
      auto pts2 = test::circle(n, rad, {3, -4});
      for (std::size_t i = 0; i < n; ++i) {
        const Point off = pts2[i] - Point{3, -4};
        pts2[i] = Point{3, -4} + (i % 2 == 0 ? 1 + d : 1 - d) * off;
      }
      const CircleFit fit = fit_circle(pts2);
      ASSERT_TRUE(fit.valid && !fit.is_line);
      EXPECT_NEAR(fit.center.x, 3, 1e-12);
      EXPECT_NEAR(fit.center.y, -4, 1e-12);
      EXPECT_NEAR(fit.radius, rad, 2 * rad * d * d);
      const FitResiduals res = residuals(fit, pts2, iota(n));
      EXPECT_NEAR(res.max_abs, rad * d, 2 * rad * d * d);
      EXPECT_NEAR(res.rms, rad * d, 2 * rad * d * d);
    }

  // A line fit: the residual is the signed distance; max and RMS over known offsets.
  const std::vector<Point> lp{{0, 0.1}, {1, -0.1}, {2, 0.1}, {3, -0.1}};
  const CircleFit line = fit_circle(std::vector<Point>{{0, 0}, {1, 0}, {2, 0}});
  ASSERT_TRUE(line.is_line);
  const FitResiduals lr = residuals(line, lp, iota(4));
  EXPECT_NEAR(lr.max_abs, 0.1, 1e-15);
  EXPECT_NEAR(lr.rms, 0.1, 1e-15);
}

TEST(CircleFit, CoordinateConventionOnCircles) {
  // Counter-clockwise positive around the centre, from the ray centre->p, in (-pi, pi].
  CircleFit fit;
  fit.valid = true;
  const Point c{10, -20};
  fit.center = c;
  fit.radius = 2;
  const Point p = c + Point{2, 0};
  EXPECT_NEAR(fit.coordinate(p, c + Point{0, 2}), kPi / 2, 1e-15);
  EXPECT_NEAR(fit.coordinate(p, c + Point{0, -2}), -kPi / 2, 1e-15);
  EXPECT_NEAR(fit.coordinate(p, c + Point{0, 7}), kPi / 2, 1e-15);  // radius does not matter
  EXPECT_NEAR(fit.coordinate(p, c + Point{1, 1}), kPi / 4, 1e-15);
  EXPECT_NEAR(fit.coordinate(c + Point{0, 2}, p), -kPi / 2, 1e-15);
  // The antipode is +pi, never -pi, whatever the signs of the zero products.
  fit.center = {0, 0};
  EXPECT_EQ(fit.coordinate({1, 0}, {-1, 0}), kPi);
  EXPECT_EQ(fit.coordinate({-1, 0}, {1, 0}), kPi);
  EXPECT_EQ(fit.coordinate({0, 1}, {0, -1}), kPi);
  EXPECT_EQ(fit.coordinate({0, -1}, {0, 1}), kPi);
  EXPECT_EQ(fit.coordinate({-1, 0}, {3, 0}), kPi);
  // Sweep around a fitted circle: angles match the generating angles.
  const auto pts = test::circle(36, 3.0, {1, 1});
  const CircleFit f = fit_circle(pts);
  ASSERT_TRUE(f.valid && !f.is_line);
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j) {
      long steps = static_cast<long>(j) - static_cast<long>(i);
      if (steps > 18) steps -= 36;
      if (steps < -17) steps += 36;
      const double u = f.coordinate(pts[i], pts[j]);
      // Antipodes are +pi up to rounding, which may land on either side of the cut.
      if (steps == 18) EXPECT_NEAR(std::abs(u), kPi, 1e-9);
      else EXPECT_NEAR(u, 2 * kPi * static_cast<double>(steps) / 36.0, 1e-9);
    }
  // A clockwise sample order does not change the convention (it is the centre's, not the order's).
  auto reversed = pts;
  std::reverse(reversed.begin(), reversed.end());
  const CircleFit g = fit_circle(reversed);
  EXPECT_NEAR(g.coordinate(pts[0], pts[1]), 2 * kPi / 36, 1e-9);
  check_helpers(f, {pts[0], pts[7], pts[20], Point{1, 1.5}, Point{8, -3}}, 1e-12, "circle");
}

TEST(CircleFit, CoordinateConventionOnLines) {
  const std::vector<Point> pts{{0, 0}, {1, 1}, {2, 2}, {5, 5}};
  const CircleFit fit = fit_circle(pts);
  ASSERT_TRUE(fit.valid && fit.is_line);
  // Signed arclength along `direction`, antisymmetric and additive; the offset does not matter.
  const Point t = fit.direction;
  EXPECT_NEAR(fit.coordinate(pts[0], pts[0] + 3.0 * t), 3.0, 1e-12);
  EXPECT_NEAR(fit.coordinate(pts[0], pts[0] - 3.0 * t), -3.0, 1e-12);
  EXPECT_NEAR(fit.coordinate(pts[0], pts[0] + 3.0 * t + 4.0 * perp(t)), 3.0, 1e-12);
  for (const Point& a : pts)
    for (const Point& b : pts) {
      EXPECT_NEAR(fit.coordinate(a, b), -fit.coordinate(b, a), 1e-12);
      EXPECT_NEAR(fit.coordinate(a, b) + fit.coordinate(b, pts[3]), fit.coordinate(a, pts[3]), 1e-12);
    }
  // The same orientation rule as circles: the coordinate grows along perp(normal).
  EXPECT_NEAR(cross(fit.normal_at(pts[0]), t), 1.0, 1e-15);
  check_helpers(fit, {pts[0], pts[3], Point{0, 4}, Point{-2, 1}}, 1e-12, "line");
}

}  // namespace
}  // namespace fitconnect::detail
