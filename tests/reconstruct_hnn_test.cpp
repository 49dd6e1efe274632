// End-to-end HNN-Crust through the public API (issue 2 "Done when"): dense noise-free samples of
// closed curves become one closed curve each, visiting every sample once in order; and the
// documented behaviour on tiny and degenerate inputs.
#include <gtest/gtest.h>

#include "curve_order.h"
#include "fitconnect/fitconnect.h"

namespace fitconnect {
namespace {

Result run_hnn(std::span<const Point> points) {
  Options options;
  options.method = Method::hnn_crust;
  return reconstruct(points, options);
}

class HnnShapes : public ::testing::TestWithParam<const char*> {};

TEST_P(HnnShapes, EveryClosedCurveVisitsEverySampleOnceInOrder) {
  const test::LabelledShapes truth = test::named_shapes(GetParam());
  ASSERT_FALSE(truth.points.empty());
  const Result r = run_hnn(truth.points);
  EXPECT_EQ(test::check_curve_order(r, truth), "");
  EXPECT_TRUE(r.removed().empty());
  EXPECT_EQ(r.stats.method, "hnn-crust");
  for (std::size_t i = 0; i < r.samples.size(); ++i)
    EXPECT_EQ(r.samples[i].kind, SampleClass::curve) << i;
  // Output positions are the input positions for HNN-Crust.
  for (const Curve& c : r.curves)
    for (std::size_t k = 0; k < c.indices.size(); ++k)
      EXPECT_EQ(c.points[k], truth.points[c.indices[k]]);
}

INSTANTIATE_TEST_SUITE_P(Shapes, HnnShapes,
                         ::testing::Values("circle", "ellipse", "two_curves", "small_circle"));

TEST(HnnSmallInput, EmptyInputGivesEmptyResult) {
  const Result r = run_hnn({});
  EXPECT_TRUE(r.curves.empty());
  EXPECT_TRUE(r.samples.empty());
}

TEST(HnnSmallInput, OnePointIsRemoved) {
  const std::vector<Point> p{{1, 2}};
  const Result r = run_hnn(p);
  EXPECT_TRUE(r.curves.empty());
  ASSERT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples[0].kind, SampleClass::removed);
}

TEST(HnnSmallInput, TwoPointsGiveOneOpenCurve) {
  const std::vector<Point> p{{0, 0}, {3, 4}};
  const Result r = run_hnn(p);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_FALSE(r.curves[0].closed);
  EXPECT_EQ(r.curves[0].indices, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(r.samples[0].kind, SampleClass::terminus);
  EXPECT_EQ(r.samples[1].kind, SampleClass::terminus);
}

TEST(HnnSmallInput, AllPointsIdenticalAreMergedIntoOne) {
  const std::vector<Point> p(50, Point{7, -7});
  const Result r = run_hnn(p);
  EXPECT_TRUE(r.curves.empty());
  EXPECT_EQ(r.stats.duplicates, 49u);
  EXPECT_EQ(r.samples[0].duplicate_of, Sample::none);
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_EQ(r.samples[i].duplicate_of, 0u);
}

TEST(HnnSmallInput, DuplicatesAreMergedIntoTheFirstAndLeftOffTheCurve) {
  std::vector<Point> p = test::circle(100);
  const std::vector<Point> copy = p;
  p.insert(p.end(), copy.begin(), copy.begin() + 10);  // samples 100..109 repeat 0..9
  const Result r = run_hnn(p);
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_TRUE(r.curves[0].closed);
  EXPECT_EQ(r.curves[0].indices.size(), 100u);
  EXPECT_EQ(r.stats.duplicates, 10u);
  for (std::uint32_t i = 100; i < 110; ++i) {
    EXPECT_EQ(r.samples[i].kind, SampleClass::removed);
    EXPECT_EQ(r.samples[i].duplicate_of, i - 100);
  }
}

}  // namespace
}  // namespace fitconnect
