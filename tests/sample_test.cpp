// Sampler: counts and spacings per shape, lfs on circles and ellipses, ε-sampling, noise bounds,
// determinism, outliers, truth file round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "fitconnect/sample.h"

namespace fitconnect {
namespace {

constexpr ShapeKind kAnalytic[] = {ShapeKind::circle, ShapeKind::ellipse, ShapeKind::rectangle,
                                   ShapeKind::rhombus, ShapeKind::sine, ShapeKind::spiral};

GroundTruth shape(ShapeKind k) {
  ShapeSpec s;
  s.kind = k;
  return make_shape(s);
}

double length(const Polyline& l) {
  double len = 0;
  const std::size_t n = l.points.size();
  for (std::size_t i = 0; i + (l.closed ? 0 : 1) < n; ++i)
    len += std::hypot(l.points[(i + 1) % n].x - l.points[i].x, l.points[(i + 1) % n].y - l.points[i].y);
  return len;
}

double gap(Point a, Point b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// A fresh folder under the system temp directory, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("fitconnect_sample_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

TEST(Sample, EveryShapeSamplesToTheRequestedCount) {
  for (ShapeKind k : kAnalytic) {
    const GroundTruth t = shape(k);
    for (std::size_t n : {3u, 50u, 1001u}) {
      SampleOptions o;
      o.count = n;
      const SampleSet s = sample_truth(t, o);
      EXPECT_EQ(s.points.size(), n) << to_string(k);
      EXPECT_EQ(s.outliers, 0u);
      // Noise-free samples lie on the truth.
      EXPECT_LT(polyline_error(s.points, t.curves).max, 1e-6) << to_string(k);
    }
  }
}

TEST(Sample, EveryShapeSamplesToTheRequestedSpacing) {
  for (ShapeKind k : kAnalytic) {
    const GroundTruth t = shape(k);
    const double h = 0.05;
    SampleOptions o;
    o.spacing.value = h;
    o.ordered = true;
    const SampleSet s = sample_truth(t, o);
    const double len = length(t.curves[0]);
    const bool closed = t.curves[0].closed;
    // As few samples as the spacing allows: ceil(len/h) pieces.
    const auto pieces = static_cast<std::size_t>(std::ceil(len / h - 1e-9));
    EXPECT_EQ(s.points.size(), closed ? pieces : pieces + 1) << to_string(k);
    for (std::size_t i = 0; i + 1 < s.points.size(); ++i) EXPECT_LE(gap(s.points[i], s.points[i + 1]), h + 1e-12);
    if (closed) {
      EXPECT_LE(gap(s.points.back(), s.points.front()), h + 1e-12);
    } else {
      EXPECT_EQ(s.points.front(), t.curves[0].points.front());
      EXPECT_LT(gap(s.points.back(), t.curves[0].points.back()), 1e-12);
    }
  }
}

TEST(Sample, CircleSamplesAreThePapersAngles) {
  SampleOptions o;
  o.count = 100;
  o.ordered = true;
  const SampleSet s = sample_truth(shape(ShapeKind::circle), o);
  for (std::size_t i = 0; i < 100; ++i) {
    const double phi = 2 * std::numbers::pi * static_cast<double>(i) / 100;
    EXPECT_NEAR(s.points[i].x, std::cos(phi), 1e-9);
    EXPECT_NEAR(s.points[i].y, std::sin(phi), 1e-9);
    EXPECT_NEAR(std::hypot(s.points[i].x, s.points[i].y), 1.0, 1e-15);
  }
}

TEST(LocalFeatureSize, CircleIsItsRadius) {
  for (double r : {0.5, 1.0, 7.0}) {
    ShapeSpec s;
    s.radius = r;
    const GroundTruth t = make_shape(s);
    const auto lfs = local_feature_size(t.curves);
    ASSERT_EQ(lfs.size(), 1u);
    ASSERT_EQ(lfs[0].size(), t.curves[0].points.size());
    for (double v : lfs[0]) EXPECT_NEAR(v, r, 0.01 * r);
  }
}

TEST(LocalFeatureSize, EllipseMinimumIsCurvatureRadiusAtMajorEnds) {
  for (auto [a, b] : {std::pair{1.0, 0.5}, std::pair{2.0, 1.5}, std::pair{1.0, 0.3}}) {
    ShapeSpec s;
    s.kind = ShapeKind::ellipse;
    s.a = a, s.b = b;
    const GroundTruth t = make_shape(s);
    const auto lfs = local_feature_size(t.curves);
    const double want = b * b / a;
    // Vertex 0 is (a, 0), the end of the major axis.
    EXPECT_NEAR(lfs[0][0], want, 0.03 * want) << a << " " << b;
    EXPECT_NEAR(*std::min_element(lfs[0].begin(), lfs[0].end()), want, 0.03 * want);
    // At the ends of the minor axis the medial axis (the segment between the centres of
    // curvature at the major ends) is b away.
    EXPECT_NEAR(lfs[0][t.curves[0].points.size() / 4], b, 0.03 * b);
  }
}

TEST(Sample, EpsSamplingKeepsSpacingBelowEpsLfs) {
  for (ShapeKind k : {ShapeKind::circle, ShapeKind::ellipse, ShapeKind::sine}) {
    const GroundTruth t = shape(k);
    const auto lfs = local_feature_size(t.curves);
    // lfs at a sample: that of the nearest truth vertex.
    auto lfs_at = [&](Point p) {
      std::size_t best = 0;
      for (std::size_t i = 0; i < t.curves[0].points.size(); ++i)
        if (gap(p, t.curves[0].points[i]) < gap(p, t.curves[0].points[best])) best = i;
      return lfs[0][best];
    };
    SampleOptions o;
    o.eps = 0.3;
    o.ordered = true;
    const SampleSet s = sample_truth(t, o);
    ASSERT_GE(s.points.size(), 3u);
    const std::size_t n = s.points.size();
    for (std::size_t i = 0; i + (t.curves[0].closed ? 0 : 1) < n; ++i) {
      const Point p = s.points[i], q = s.points[(i + 1) % n];
      EXPECT_LE(gap(p, q), 1.01 * o.eps * std::min(lfs_at(p), lfs_at(q))) << to_string(k) << " i=" << i;
    }
    if (k == ShapeKind::circle) {
      // Steps of eps r / (1 + eps): ceil(2 pi (1 + eps) / eps) samples.
      EXPECT_NEAR(static_cast<double>(n), std::ceil(2 * std::numbers::pi * 1.3 / 0.3), 1.0);
    }
  }
}

TEST(Sample, SameSeedSameOutputAndDifferentSeedDiffers) {
  SampleOptions o;
  o.count = 200;
  o.noise = parse_amount("0.1");
  o.jitter = 0.5;
  o.outliers = 0.1;
  const GroundTruth t = shape(ShapeKind::ellipse);
  const SampleSet a = sample_truth(t, o), b = sample_truth(t, o);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.curve, b.curve);
  o.seed = 2;
  EXPECT_NE(sample_truth(t, o).points, a.points);
  // Written files are byte-identical too.
  TempDir dir;
  write_points_xy(dir.path / "a.xy", a.points);
  write_points_xy(dir.path / "b.xy", b.points);
  std::ifstream fa(dir.path / "a.xy"), fb(dir.path / "b.xy");
  const std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(std::count(sa.begin(), sa.end(), '\n'), 220);
}

TEST(Sample, PaperNoiseWithinBounds) {
  SampleOptions o;
  o.count = 2000;
  o.noise = parse_amount("0.1");
  o.ordered = true;
  const SampleSet s = sample_truth(shape(ShapeKind::circle), o);
  double dmax = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const double phi = 2 * std::numbers::pi * static_cast<double>(i) / 2000;
    const double d = gap(s.points[i], {std::cos(phi), std::sin(phi)});
    EXPECT_LE(d, 0.1 + 1e-12);
    dmax = std::max(dmax, d);
  }
  EXPECT_GT(dmax, 0.099);
  // Relative to the diagonal: the unit circle's box has diagonal 2 sqrt 2.
  o.noise = parse_amount("0.01diag");
  const SampleSet r = sample_truth(shape(ShapeKind::circle), o);
  const ErrorStats e = circle_error(r.points, {0, 0}, 1);
  EXPECT_LE(e.max, 0.02 * std::sqrt(2.0) + 1e-12);
  EXPECT_GT(e.max, 0.9 * 0.02 * std::sqrt(2.0));
  // Relative to lfs (= r on a circle).
  ShapeSpec big;
  big.radius = 3;
  o.noise = parse_amount("1/3lfs");
  EXPECT_LE(circle_error(sample_truth(make_shape(big), o).points, {0, 0}, 3).max, 1.0 * 1.01);
}

TEST(Sample, VaryingProfileIsZeroAtTopAndBottom) {
  SampleOptions o;
  o.count = 100;
  o.noise = parse_amount("0.5");
  o.noise_profile = NoiseProfile::varying;
  o.ordered = true;
  const SampleSet s = sample_truth(shape(ShapeKind::circle), o);
  for (std::size_t i = 0; i < 100; ++i) {
    const double phi = 2 * std::numbers::pi * static_cast<double>(i) / 100;
    const double level = std::abs(1 - std::fmod(4.0 * static_cast<double>(i) / 100, 2.0));
    EXPECT_LE(gap(s.points[i], {std::cos(phi), std::sin(phi)}), 0.5 * level + 1e-12) << i;
  }
  EXPECT_NEAR(s.points[25].x, 0, 1e-12);  // top: no noise
  EXPECT_NEAR(s.points[75].y, -1, 1e-12);  // bottom
}

TEST(Sample, GaussNoiseHasTheRequestedDeviation) {
  SampleOptions o;
  o.count = 20000;
  o.noise = parse_amount("0.01");
  o.noise_model = NoiseModel::gauss;
  const ErrorStats e = circle_error(sample_truth(shape(ShapeKind::circle), o).points, {0, 0}, 1);
  // The radial component is a normal deviate of sigma 0.01.
  EXPECT_NEAR(e.rms, 0.01, 0.0005);
}

TEST(Sample, OutliersInTheBoundingBox) {
  SampleOptions o;
  o.count = 100;
  o.outliers = 0.25;
  const SampleSet s = sample_truth(shape(ShapeKind::rectangle), o);
  EXPECT_EQ(s.points.size(), 125u);
  EXPECT_EQ(s.outliers, 25u);
  EXPECT_EQ(std::count(s.curve.begin(), s.curve.end(), CurveMatch::none), 25);
  for (Point p : s.points) {
    EXPECT_LE(std::abs(p.x), 1.0);
    EXPECT_LE(std::abs(p.y), 0.5);
  }
}

TEST(Sample, ShuffledUnlessOrdered) {
  SampleOptions o;
  o.count = 50;
  const SampleSet a = sample_truth(shape(ShapeKind::circle), o);
  o.ordered = true;
  const SampleSet b = sample_truth(shape(ShapeKind::circle), o);
  EXPECT_NE(a.points, b.points);
  auto sorted = [](std::vector<Point> p) {
    std::sort(p.begin(), p.end(), [](Point u, Point v) { return u.x < v.x || (u.x == v.x && u.y < v.y); });
    return p;
  };
  EXPECT_EQ(sorted(a.points), sorted(b.points));
}

TEST(Sample, BadOptionsAreInvalidInput) {
  const GroundTruth t = shape(ShapeKind::circle);
  SampleOptions o;
  o.count = 10;
  o.eps = 0.1;
  EXPECT_THROW(sample_truth(t, o), InvalidInput);
  o = {};
  o.jitter = 2;
  EXPECT_THROW(sample_truth(t, o), InvalidInput);
  ShapeSpec s;
  s.radius = -1;
  EXPECT_THROW(make_shape(s), InvalidInput);
  EXPECT_THROW(parse_shape("blob"), InvalidInput);
  EXPECT_THROW(parse_amount("0.1cm"), InvalidInput);
  EXPECT_THROW(parse_amount("-1"), InvalidInput);
  EXPECT_DOUBLE_EQ(parse_amount("1/3lfs").value, 1.0 / 3);
  EXPECT_EQ(parse_amount("0.01diag").unit, Amount::Unit::diag);
  EXPECT_EQ(to_string(parse_amount("0.33lfs")), "0.33lfs");
}

TEST(TruthFile, RoundTripAndPolylineShape) {
  TempDir dir;
  TruthFile f;
  f.shape.kind = ShapeKind::sine;
  f.shape.amplitude = 0.2;
  f.sampling.count = 77;
  f.sampling.noise = parse_amount("0.02diag");
  f.sampling.noise_profile = NoiseProfile::varying;
  f.sampling.seed = 12345678901234ull;
  f.truth = make_shape(f.shape);
  f.points = 77;
  write_truth(dir.path / "t.json", f);
  const TruthFile g = read_truth(dir.path / "t.json");
  EXPECT_EQ(g.shape.kind, ShapeKind::sine);
  EXPECT_EQ(g.shape.amplitude, 0.2);
  EXPECT_EQ(g.sampling.count, 77u);
  EXPECT_EQ(to_string(g.sampling.noise), "0.02diag");
  EXPECT_EQ(g.sampling.noise_profile, NoiseProfile::varying);
  EXPECT_EQ(g.sampling.seed, 12345678901234ull);
  ASSERT_EQ(g.truth.curves.size(), 1u);
  EXPECT_EQ(g.truth.curves[0].points, f.truth.curves[0].points);
  EXPECT_FALSE(g.truth.curves[0].closed);
  // The polyline shape reads a truth file.
  ShapeSpec p;
  p.kind = ShapeKind::polyline;
  p.file = dir.path / "t.json";
  EXPECT_EQ(make_shape(p).curves[0].points, f.truth.curves[0].points);
  // A circle keeps its analytic form.
  f.truth = shape(ShapeKind::circle);
  write_truth(dir.path / "c.json", f);
  EXPECT_TRUE(read_truth(dir.path / "c.json").truth.is_circle);
  // Errors.
  EXPECT_THROW(read_truth(dir.path / "missing.json"), IoError);
  std::ofstream(dir.path / "bad.json") << "{\"format\": \"other\"}";
  EXPECT_THROW(read_truth(dir.path / "bad.json"), InvalidInput);
  std::ofstream(dir.path / "bad2.json") << "{\"format\": \"fitconnect-truth\", \"curves\": [{\"closed\": 1}]}";
  EXPECT_THROW(read_truth(dir.path / "bad2.json"), InvalidInput);
  EXPECT_THROW(write_truth(dir.path / "no" / "such" / "t.json", f), IoError);
}

TEST(Sample, SvgShapeWithSeveralCurves) {
  const std::filesystem::path file = std::filesystem::path(FITCONNECT_DATA_DIR) / "svg" / "f5.svg";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "shared data not found at " << file;
  ShapeSpec s;
  s.kind = ShapeKind::svg;
  s.file = file;
  const GroundTruth t = make_shape(s);
  SampleOptions o;
  o.count = 1000;
  const SampleSet p = sample_truth(t, o);
  EXPECT_EQ(p.points.size(), 1000u);
  for (std::uint32_t k = 0; k < t.curves.size(); ++k) EXPECT_GT(std::count(p.curve.begin(), p.curve.end(), k), 10);
  o = {};
  o.eps = 0.3;
  EXPECT_GT(sample_truth(t, o).points.size(), 100u);
}

}  // namespace
}  // namespace fitconnect
