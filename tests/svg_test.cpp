// SVG reader: path commands, transforms, XML scanning and errors, against hand-computed points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "fitconnect/sample.h"

namespace fitconnect {
namespace {

std::string svg(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<!-- test -->\n<svg xmlns=\"http://www.w3.org/2000/svg\">\n" + body + "\n</svg>\n";
}

double dist_to(const Polyline& l, Point p) {
  return polyline_error(std::span<const Point>(&p, 1), std::span<const Polyline>(&l, 1)).max;
}

bool has_vertex(const Polyline& l, Point p, double tol = 1e-9) {
  for (Point q : l.points)
    if (std::hypot(q.x - p.x, q.y - p.y) <= tol) return true;
  return false;
}

TEST(Svg, LinesAbsoluteAndRelativeWithImplicitRepeats) {
  const auto a = parse_svg(svg("<path d=\"M 0 0 L 1 0 L 1 1 Z\"/>"), "a");
  const auto b = parse_svg(svg("<path d='m0,0 1,0 0,1z'/>"), "b");  // implicit lineto after m
  for (const auto& c : {a, b}) {
    ASSERT_EQ(c.size(), 1u);
    EXPECT_TRUE(c[0].closed);
    ASSERT_EQ(c[0].points.size(), 3u);
    EXPECT_EQ(c[0].points[1], (Point{1, 0}));
    EXPECT_EQ(c[0].points[2], (Point{1, 1}));
  }
  const auto h = parse_svg(svg("<path d=\"M0,0H2V3h-1v-1\"/>"), "h");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_FALSE(h[0].closed);
  const std::vector<Point> want{{0, 0}, {2, 0}, {2, 3}, {1, 3}, {1, 2}};
  EXPECT_EQ(h[0].points, want);
  // Numbers run together; returning to the start closes without Z; two subpaths.
  const auto n = parse_svg(svg("<path d=\"M0-1L.5.5 1e0-1 0-1 M5 5l1 1\"/>"), "n");
  ASSERT_EQ(n.size(), 2u);
  EXPECT_TRUE(n[0].closed);
  EXPECT_EQ(n[0].points, (std::vector<Point>{{0, -1}, {0.5, 0.5}, {1, -1}}));
  EXPECT_FALSE(n[1].closed);
  EXPECT_EQ(n[1].points.back(), (Point{6, 6}));
}

TEST(Svg, CurvesPassThroughHandComputedPoints) {
  // Cubic B(1/2) = (P0 + 3 P1 + 3 P2 + P3) / 8; S reflects the previous second control point.
  const auto c = parse_svg(svg("<path d=\"M0 0 C 0 1 1 1 1 0 S 2 -1 2 0\"/>"), "c");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_LT(dist_to(c[0], {0.5, 0.75}), 1e-6);
  EXPECT_LT(dist_to(c[0], {1.5, -0.75}), 1e-6);  // controls (1,-1), (2,-1)
  EXPECT_TRUE(has_vertex(c[0], {1, 0}));
  EXPECT_TRUE(has_vertex(c[0], {2, 0}));
  // Relative cubic gives the same curve.
  const auto cr = parse_svg(svg("<path d=\"m0 0 c 0 1 1 1 1 0 s 1 -1 1 0\"/>"), "cr");
  EXPECT_LT(dist_to(cr[0], {1.5, -0.75}), 1e-6);
  // Quadratic B(1/2) = (P0 + 2 C + P2) / 4; T reflects the control point to (3, -1).
  const auto q = parse_svg(svg("<path d=\"M0 0 Q 1 1 2 0 T 4 0\"/>"), "q");
  EXPECT_LT(dist_to(q[0], {1, 0.5}), 1e-6);
  EXPECT_LT(dist_to(q[0], {3, -0.5}), 1e-6);
  const auto qr = parse_svg(svg("<path d=\"m0 0 q 1 1 2 0 t 2 0\"/>"), "qr");
  EXPECT_LT(dist_to(qr[0], {3, -0.5}), 1e-6);
}

TEST(Svg, Arcs) {
  // Half of the unit circle from (1,0) to (-1,0) with positive sweep goes through (0,1).
  const auto a = parse_svg(svg("<path d=\"M 1 0 A 1 1 0 0 1 -1 0\"/>"), "a");
  ASSERT_EQ(a.size(), 1u);
  for (Point p : a[0].points) EXPECT_NEAR(std::hypot(p.x, p.y), 1.0, 1e-12);
  EXPECT_LT(dist_to(a[0], {0, 1}), 1e-6);
  // Negative sweep goes through (0,-1); flags may run into the next number.
  const auto b = parse_svg(svg("<path d=\"M 1 0 a1 1 0 00-2 0\"/>"), "b");
  EXPECT_LT(dist_to(b[0], {0, -1}), 1e-6);
  // Radii too small are scaled up (SVG F.6.6): a semicircle of radius 1.
  const auto c = parse_svg(svg("<path d=\"M 1 0 A 0.1 0.1 0 0 1 -1 0\"/>"), "c");
  EXPECT_LT(dist_to(c[0], {0, 1}), 1e-6);
}

TEST(Svg, TransformsOnGroupsAndPaths) {
  const auto t = parse_svg(svg("<g transform=\"translate(10,0)\"><g><path transform=\"scale(2)\" d=\"M1 1 L2 1\"/></g></g>"
                               "<path transform='rotate(90)' d='M1 0 L2 0'/>"
                               "<path transform='matrix(1 0 0 1 5 6) translate(1)' d='M0 0 L1 0'/>"
                               "<path transform='rotate(180 1 1)' d='M0 0 L1 0'/>"),
                           "t");
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].points, (std::vector<Point>{{12, 2}, {14, 2}}));
  EXPECT_NEAR(t[1].points[0].x, 0, 1e-15);
  EXPECT_NEAR(t[1].points[0].y, 1, 1e-15);
  EXPECT_NEAR(t[1].points[1].y, 2, 1e-15);
  EXPECT_EQ(t[2].points, (std::vector<Point>{{6, 6}, {7, 6}}));
  EXPECT_NEAR(t[3].points[0].x, 2, 1e-12);
  EXPECT_NEAR(t[3].points[0].y, 2, 1e-12);
  EXPECT_NEAR(t[3].points[1].x, 1, 1e-12);
}

TEST(Svg, SkipsHiddenContentCommentsAndNamespaces) {
  const auto s = parse_svg(svg("<defs><path d='M0 0 L9 9'/></defs><![CDATA[ <path d='M0 0 L8 8'/> ]]>"
                               "<!-- <path d='M0 0 L7 7'/> --><svg:path d='M0 0 L1 0' id=\"a&amp;b\"/>"),
                           "s");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].points.back(), (Point{1, 0}));
}

TEST(Svg, ErrorsNameFileAndReason) {
  auto message = [](const std::string& text) {
    try {
      parse_svg(text, "bad.svg");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(svg("<path d='M0 0 X 1 1'/>")).find("bad.svg:4: unknown path command 'X'"), std::string::npos);
  EXPECT_NE(message(svg("<path d='L 1 1'/>")).find("must start with"), std::string::npos);
  EXPECT_NE(message(svg("<path d='M0 0 L 1'/>")).find("expected a number"), std::string::npos);
  EXPECT_NE(message("<svg><path d='M0 0 L1 1'").find("unterminated"), std::string::npos);
  EXPECT_NE(message("<svg><g></svg>").find("does not match"), std::string::npos);
  EXPECT_NE(message("<html/>").find("not an SVG"), std::string::npos);
  EXPECT_NE(message(svg("<rect/>")).find("no path"), std::string::npos);
  EXPECT_NE(message(svg("<path transform='wobble(1)' d='M0 0 L1 1'/>")).find("unknown transform"), std::string::npos);
  EXPECT_THROW(read_svg("/nonexistent/x.svg"), IoError);
}

TEST(Svg, SharedFilesAgreeWithHandComputedPoints) {
  const std::filesystem::path dir = std::filesystem::path(FITCONNECT_DATA_DIR) / "svg";
  if (!std::filesystem::exists(dir / "simple.svg")) GTEST_SKIP() << "shared data not found at " << dir;
  // simple.svg: M 50.746749,65.99982 C 76.63,53.665104 103.76218,27.075691 106.82473,69.730392 ... Z
  const auto s = read_svg(dir / "simple.svg");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].closed);
  EXPECT_TRUE(has_vertex(s[0], {50.746749, 65.99982}));
  EXPECT_TRUE(has_vertex(s[0], {106.82473, 69.730392}));
  const Point mid{(50.746749 + 3 * 76.63 + 3 * 103.76218 + 106.82473) / 8,
                  (65.99982 + 3 * 53.665104 + 3 * 27.075691 + 69.730392) / 8};
  EXPECT_LT(dist_to(s[0], mid), 1e-4);
  // blob2.svg: m 106.6156,212.18947 c -16.656995,0.9131 -37.996015,-8.95686 -43.529124,-24.69452 (relative)
  const auto b = read_svg(dir / "blob2.svg");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_TRUE(b[0].closed);
  const Point p0{106.6156, 212.18947};
  EXPECT_TRUE(has_vertex(b[0], p0));
  EXPECT_TRUE(has_vertex(b[0], {p0.x - 43.529124, p0.y - 24.69452}, 1e-9));
  const Point bmid{p0.x + (3 * -16.656995 + 3 * -37.996015 - 43.529124) / 8,
                   p0.y + (3 * 0.9131 + 3 * -8.95686 - 24.69452) / 8};
  EXPECT_LT(dist_to(b[0], bmid), 1e-4);
  // The README's single closed curves, and the line drawings with several strokes.
  for (const char* f : {"complex.svg", "spiral.svg"}) {
    const auto c = read_svg(dir / f);
    ASSERT_EQ(c.size(), 1u) << f;
    EXPECT_TRUE(c[0].closed) << f;
  }
  EXPECT_EQ(read_svg(dir / "f1.svg").size(), 7u);
  EXPECT_EQ(read_svg(dir / "f3.svg").size(), 6u);
  const auto f5 = read_svg(dir / "f5.svg");
  EXPECT_EQ(f5.size(), 7u);
  EXPECT_EQ(std::count_if(f5.begin(), f5.end(), [](const Polyline& l) { return l.closed; }), 5);
}

}  // namespace
}  // namespace fitconnect
