// Hostile inputs (issue 9): degenerate point sets (a million identical points, collinear runs,
// grids), extreme and mixed magnitudes, and malformed files (NUL bytes, invalid UTF-8, a 10 MB
// line, PLY headers lying about counts, truncated binary PLY, inputs over the point limit). Each
// must give a result that keeps the output guarantees (check_manifold) or a clear InvalidInput.
//
// Sizes are chosen so the suite stays fast under AddressSanitizer too; FitConnect itself is
// super-linear on grids and lines today, so those cases use a few hundred points for it, and the
// full 1000 x 1000 grid runs (Release only) under a work limit, which ends it with a clear error
// (the 10^4-point line is measured in docs/robustness.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "fitconnect/fitconnect.h"
#include "curve_order.h"
#include "fitconnect/io.h"
#include "manifold_check.h"
#include "shapes.h"

using namespace fitconnect;
using namespace fitconnect::test;

namespace {

Result run(const std::vector<Point>& pts, Method m) {
  Options o;
  o.method = m;
  return reconstruct(pts, o);
}

std::vector<Point> read_string(const std::string& bytes, const std::string& name = "hostile",
                               const ReadOptions& options = {}) {
  std::istringstream in(bytes);
  return read_points(in, name, options);
}

/// The InvalidInput message read_string() throws for `bytes` ("" if it does not throw).
std::string read_error(const std::string& bytes, const ReadOptions& options = {}) {
  try {
    read_string(bytes, "hostile", options);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

constexpr Method kMethods[] = {Method::fitconnect, Method::hnn_crust};

// ---------------------------------------------------------------- degenerate point sets

TEST(Hostile, MillionIdenticalPointsAreOneDuplicateCluster) {
  const std::vector<Point> pts(1'000'000, Point{3.0, -4.0});
  for (Method m : kMethods) {
    const Result r = run(pts, m);
    ASSERT_EQ(check_manifold(r, pts.size()), "") << to_string(m);
    EXPECT_TRUE(r.curves.empty()) << to_string(m);
    EXPECT_EQ(r.stats.duplicates, pts.size() - 1) << to_string(m);
    EXPECT_EQ(r.samples[0].kind, SampleClass::removed);
  }
}

/// `n` points on one line, shuffled; label = position along the line.
std::vector<Point> line_points(std::size_t n, std::vector<std::size_t>& position) {
  std::vector<Point> pts;
  for (std::size_t i = 0; i < n; ++i)
    pts.push_back({0.5 * static_cast<double>(i) - 7.0, 0.25 * static_cast<double>(i) + 3.0});
  const auto order = shuffle_order(n, 7);
  std::vector<Point> out(n);
  position.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) out[k] = pts[order[k]], position[k] = order[k];
  return out;
}

/// "" if r is one open curve through every point in line order.
std::string check_line(const Result& r, const std::vector<std::size_t>& position) {
  if (r.curves.size() != 1) return std::to_string(r.curves.size()) + " curves";
  const Curve& c = r.curves[0];
  if (c.closed) return "closed";
  if (c.indices.size() != position.size()) return std::to_string(c.indices.size()) + " vertices";
  const bool up = position[c.indices[0]] < position[c.indices[1]];
  for (std::size_t k = 0; k + 1 < c.indices.size(); ++k) {
    const std::size_t a = position[c.indices[k]], b = position[c.indices[k + 1]];
    if ((up ? b : a) != (up ? a : b) + 1) return "vertex " + std::to_string(k) + " out of order";
  }
  return "";
}

TEST(Hostile, CollinearPointsGiveOneOpenCurveInOrder) {
  std::vector<std::size_t> position;
  const auto big = line_points(10'000, position);
  const Result hnn = run(big, Method::hnn_crust);
  ASSERT_EQ(check_manifold(hnn, big.size()), "");
  EXPECT_EQ(check_line(hnn, position), "");

  const auto small = line_points(300, position);
  const Result fc = run(small, Method::fitconnect);
  ASSERT_EQ(check_manifold(fc, small.size()), "");
  EXPECT_EQ(check_line(fc, position), "");
}

TEST(Hostile, GridKeepsTheGuarantees) {
  auto grid = [](int n) { return shuffled_grid(n, 5); };
  const auto big = grid(300);
  const Result hnn = run(big, Method::hnn_crust);
  EXPECT_EQ(check_manifold(hnn, big.size()), "");
  const auto small = grid(12);
  const Result fc = run(small, Method::fitconnect);
  EXPECT_EQ(check_manifold(fc, small.size()), "");
  EXPECT_FALSE(fc.stats.pass_cap_hit);
}

/// reconstruct() under a work limit: the LimitExceeded message, or "" when it did not throw.
std::string work_limit_error(const std::vector<Point>& pts, std::uint64_t limit) {
  Options o;
  o.max_operations = limit;
  try {
    (void)reconstruct(pts, o);
  } catch (const LimitExceeded& e) {
    return e.what();
  }
  return "";
}

// A grid is not a set of curve samples: FitConnect's neighbourhoods grow for a long time there
// (docs/robustness.md). Options::max_operations bounds that deterministically with a clear error.
TEST(Hostile, WorkLimitStopsAGridWithAClearError) {
  const std::string what = work_limit_error(shuffled_grid(100, 3), 200'000);
  ASSERT_FALSE(what.empty()) << "expected LimitExceeded";
  EXPECT_NE(what.find("over the work limit of 200000"), std::string::npos) << what;
  // 10^4 samples are two tiles: the limit is passed in the tile phase (tile_phase.h).
  EXPECT_NE(what.find("the 10000 samples were being reconstructed tile by tile"), std::string::npos)
      << what;
}

// The issue's 1000 x 1000 grid with FitConnect: a clear error within a bounded time (about 5 s in
// Release on the project machine). Too slow under the sanitizers, where the 100 x 100 case above
// covers the same code.
TEST(Hostile, MillionPointGridStopsAtTheWorkLimit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "10^6 points: Release build only (the 100 x 100 grid covers this under ASan)";
#else
  const std::string what = work_limit_error(shuffled_grid(1000, 5), 10'000'000);
  ASSERT_FALSE(what.empty()) << "expected LimitExceeded";
  EXPECT_NE(what.find("samples were being reconstructed tile by tile"), std::string::npos) << what;
#endif
}

TEST(Hostile, WorkLimitIsExactAndOffByDefault) {
  const auto pts = shuffled(circle(300, 1.0), 4);
  const Result free_run = reconstruct(pts, Options{});  // default: no limit
  Options at_limit;
  at_limit.max_operations = free_run.stats.operations;  // reaching the limit is allowed
  const Result limited = reconstruct(pts, at_limit);
  EXPECT_EQ(limited.stats.operations, free_run.stats.operations);
  ASSERT_EQ(limited.curves.size(), free_run.curves.size());
  EXPECT_EQ(limited.curves[0].indices, free_run.curves[0].indices);
  Options below = at_limit;
  below.max_operations = free_run.stats.operations - 1;
  EXPECT_THROW((void)reconstruct(pts, below), LimitExceeded);
}

// ---------------------------------------------------------------- magnitudes

/// The edge set of a result as index pairs (a < b).
std::vector<std::pair<std::uint32_t, std::uint32_t>> edges(const Result& r) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const Curve& c : r.curves)
    for (std::size_t k = 0; k + (c.closed ? 0 : 1) < c.indices.size(); ++k) {
      const std::uint32_t a = c.indices[k], b = c.indices[(k + 1) % c.indices.size()];
      out.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Hostile, ScalingBy1e15Or1eMinus15GivesTheSameCurves) {
  auto pts = concat(circle(200, 1.0), arc(80, 0.5, 0.2, 2.0, {3, 0}));
  add_noise(pts, 0.01, 3);
  pts = shuffled(pts, 4);
  for (Method m : kMethods) {
    const Result unit = run(pts, m);
    ASSERT_EQ(check_manifold(unit, pts.size()), "");
    for (double s : {1e15, 1e-15}) {
      std::vector<Point> scaled = pts;
      for (Point& p : scaled) p = {p.x * s, p.y * s};
      const Result r = run(scaled, m);
      ASSERT_EQ(check_manifold(r, scaled.size()), "") << to_string(m) << " scale " << s;
      EXPECT_EQ(edges(r), edges(unit)) << to_string(m) << " scale " << s;
      // Denoised positions scale with the input.
      for (std::size_t c = 0; c < std::min(r.curves.size(), unit.curves.size()); ++c)
        for (std::size_t k = 0; k < std::min(r.curves[c].points.size(), unit.curves[c].points.size()); ++k)
          EXPECT_NEAR(r.curves[c].points[k].x / s, unit.curves[c].points[k].x, 1e-9);
    }
  }
}

TEST(Hostile, MixedMagnitudesKeepEachCurve) {
  // A unit circle, one a thousand times smaller beside it and one a thousand times larger far
  // away (sizes spanning 1e-3..1e4): three closed curves, each found whole.
  const auto pts = labelled_shapes(
      {circle(200, 1.0), circle(200, 1e-3, {5, 5}), circle(200, 1e3, {1e4, -1e4})}, 9);
  for (Method m : kMethods) {
    const Result r = run(pts.points, m);
    ASSERT_EQ(check_manifold(r, pts.points.size()), "") << to_string(m);
    EXPECT_EQ(check_curve_order(r, pts), "") << to_string(m);
  }
  // Spans of 1e13 and more (a 1e-6 circle next to one at 1e12): the work frame only scales by a
  // power of two (exact) and does not translate, so the tiny circle keeps all its bits.
  for (const auto& shapes : {std::vector<std::vector<Point>>{circle(200, 1.0), circle(200, 1e-6, {5, 5}),
                                                             circle(200, 1e3, {1e12, -1e12})},
                             std::vector<std::vector<Point>>{circle(200, 1.0), circle(200, 1e-6, {5, 5}),
                                                             circle(200, 1e6, {1e7, -1e7})}}) {
    const auto extreme = labelled_shapes(shapes, 10);
    for (Method m : kMethods) {
      const Result r = run(extreme.points, m);
      EXPECT_EQ(check_manifold(r, extreme.points.size()), "") << to_string(m);
      EXPECT_EQ(check_curve_order(r, extreme), "") << to_string(m);
    }
  }
}

TEST(Hostile, HugeAndTinyCoordinatesKeepTheGuaranteesOrAreRefused) {
  // Near the ends of the double range, squared distances overflow or underflow: the result must
  // still keep the guarantees (or the input be refused as InvalidInput), never crash or hang.
  const std::vector<double> scales = {1e300, 1e-300, 1e154, 1e-160, 4.9e-324 * 1e10};
  for (double s : scales) {
    std::vector<Point> pts = concat(circle(60, s), {{0, 0}, {s, -s}, {-s, s}});
    pts.push_back({1e300, -1e300});
    pts.push_back({-1e300, 1e-300});
    for (Method m : kMethods) {
      try {
        const Result r = run(pts, m);
        EXPECT_EQ(check_manifold(r, pts.size()), "") << to_string(m) << " scale " << s;
      } catch (const InvalidInput&) {
      }
    }
  }
}

// ---------------------------------------------------------------- malformed text

TEST(Hostile, NulBytesAndInvalidUtf8AreClearErrors) {
  const std::string nul = std::string("0 0\n1 2\n3\0 4\n", 13);
  const std::string e1 = read_error(nul);
  EXPECT_NE(e1.find("hostile:3: not a number: '3?'"), std::string::npos) << e1;
  EXPECT_EQ(e1.find('\0'), std::string::npos);

  // A first line of NULs is taken for the one header line; nothing is left.
  EXPECT_NE(read_error(std::string(4096, '\0')).find("hostile: no points"), std::string::npos);
  EXPECT_NE(read_error("1 1\n" + std::string(4096, '\0')).find("hostile:2: expected two coordinates"),
            std::string::npos);
  const std::string e2 = read_error("0 0\n\xff\xfe 1\n2 \xc3\x28\n");
  EXPECT_NE(e2.find("hostile:2: not a number: '?\?'"), std::string::npos) << e2;
  // Only the first content line may be a header; bytes that are not text end there.
  EXPECT_NE(read_error("\x80\x81\x82\n\xff 1\n").find("hostile:2: not a number"), std::string::npos);
}

TEST(Hostile, TenMegabyteLinesAreReadOrRefusedWithAShortMessage) {
  const std::size_t mb10 = 10u << 20;
  // A 10 MB comment and a 10 MB run of extra columns are skipped.
  const std::string comment = "# " + std::string(mb10, 'c') + "\n1 2\n";
  EXPECT_EQ(read_string(comment), (std::vector<Point>{{1, 2}}));
  std::string columns = "5 6";
  while (columns.size() < mb10) columns += " 7";
  EXPECT_EQ(read_string(columns + "\n"), (std::vector<Point>{{5, 6}}));
  // A 10 MB number is refused, quoting at most 60 characters of it.
  const std::string e = read_error("1 2\n" + std::string(mb10, '9') + " 3\n");
  EXPECT_NE(e.find("hostile:2: number out of range: '999"), std::string::npos) << e.substr(0, 200);
  EXPECT_LT(e.size(), 200u);
  const std::string junk = read_error("1 2\n" + std::string(mb10, 'z') + "\n");
  EXPECT_NE(junk.find("hostile:2: expected two coordinates 'x y', found one: 'zzz"), std::string::npos);
  EXPECT_LT(junk.size(), 200u);
}

// ---------------------------------------------------------------- PLY

std::string ply_header(const std::string& format, const std::string& count,
                       const std::string& props = "property float x\nproperty float y\n") {
  return "ply\nformat " + format + " 1.0\nelement vertex " + count + "\n" + props + "end_header\n";
}

std::string binary_floats(const std::vector<float>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

TEST(Hostile, PlyHeadersLyingAboutCountsAreRefusedBeforeAllocating) {
  const std::string body = binary_floats({0, 0, 1, 0, 0, 1});
  for (const char* count : {"4", "4000000000", "18446744073709551615"}) {
    const std::string e = read_error(ply_header("binary_little_endian", count) + body);
    EXPECT_NE(e.find("PLY header declares " + std::string(count)), std::string::npos) << e;
  }
  EXPECT_NE(read_error(ply_header("binary_little_endian", "18446744073709551616") + body)
                .find("element count is not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(read_error(ply_header("binary_little_endian", "-3") + body).find("non-negative"),
            std::string::npos);
  // ascii: more vertices declared than the text can hold, or than it holds.
  EXPECT_NE(read_error(ply_header("ascii", "5") + "0 0\n1 0\n0 1\n").find("PLY header declares 5"),
            std::string::npos);
  EXPECT_NE(read_error(ply_header("ascii", "3") + "0      0\n1      0\n")
                .find("PLY file ends inside 'vertex' element 2 of 3"),
            std::string::npos);
  // A face element before the vertices claiming billions of faces, or a list of 4e9 items.
  const std::string faces_first =
      "ply\nformat binary_little_endian 1.0\nelement face 3000000000\n"
      "property list uchar int vertex_indices\nelement vertex 3\nproperty float x\n"
      "property float y\nend_header\n";
  EXPECT_NE(read_error(faces_first + body).find("PLY header declares 3000000000 'face'"),
            std::string::npos);
  const std::string big_list =
      ply_header("binary_little_endian", "2",
                 "property list uint float junk\nproperty float x\nproperty float y\n");
  std::string list_body("\xff\xff\xff\xff", 4);
  EXPECT_NE(read_error(big_list + list_body + body).find("ends inside 'vertex' element 0"),
            std::string::npos);
  // Fewer declared than present: exactly the declared ones are read.
  EXPECT_EQ(read_string(ply_header("binary_little_endian", "2") + body),
            (std::vector<Point>{{0, 0}, {1, 0}}));
}

TEST(Hostile, EveryTruncationOfABinaryPlyIsAClearError) {
  const std::string full =
      ply_header("binary_little_endian", "4",
                 "property float x\nproperty double y\nproperty list uchar int idx\n") +
      [] {
        std::string b;
        for (int i = 0; i < 4; ++i) {
          const float x = static_cast<float>(i);
          const double y = 2.0 * i;
          const unsigned char n = 2;
          const int idx[2] = {i, i + 1};
          b.append(reinterpret_cast<const char*>(&x), 4);
          b.append(reinterpret_cast<const char*>(&y), 8);
          b.append(reinterpret_cast<const char*>(&n), 1);
          b.append(reinterpret_cast<const char*>(idx), 8);
        }
        return b;
      }();
  ASSERT_EQ(read_string(full).size(), 4u);
  for (std::size_t n = 0; n < full.size(); ++n) {
    const std::string e = read_error(full.substr(0, n));
    EXPECT_NE(e, "") << "prefix of " << n << " bytes was accepted";
    if (n > full.find("end_header\n") + 11) {
      EXPECT_NE(e.find("truncated file or wrong count"), std::string::npos) << n << ": " << e;
    }
  }
}

// ---------------------------------------------------------------- limits

TEST(Hostile, ReadersStopAtMaxPoints) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += std::to_string(i) + " " + std::to_string(i * i) + "\n";
  EXPECT_EQ(read_string(text, "t", ReadOptions{.max_points = 100}).size(), 100u);
  EXPECT_NE(read_error("# header comment\n" + text, ReadOptions{.max_points = 10})
                .find("hostile:12: more than the limit of 10 points"),
            std::string::npos);
  // PLY: the header's count is compared with the limit before anything is allocated.
  std::vector<float> v(200, 1.0f);
  const std::string ply = ply_header("binary_little_endian", "100") + binary_floats(v);
  EXPECT_EQ(read_string(ply, "p", ReadOptions{.max_points = 100}).size(), 100u);
  EXPECT_NE(read_error(ply, ReadOptions{.max_points = 99})
                .find("hostile:3: more than the limit of 99 points"),
            std::string::npos);
  // reconstruct() has its own limit (Options::max_points).
  Options o;
  o.max_points = 5;
  EXPECT_THROW(reconstruct(circle(6), o), InvalidInput);
}

}  // namespace

namespace {

// ---------------------------------------------------------------- result JSON (fuzz findings)

std::string json_error(const std::string& text) {
  std::istringstream in(text);
  try {
    read_result_json(in, "r.json");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

const std::string kStats =
    R"("stats":{"method":"fitconnect","seconds":0,"passes":1,"visits":1,"fits":1,"operations":1,)"
    R"("pass_cap_hit":false,"duplicates":0,"threads":1})";

// Found by fuzz_read_result_json: a number too large for a double escaped as
// nlohmann::json::out_of_range instead of InvalidInput.
TEST(Hostile, ResultJsonNumberOverflowIsInvalidInput) {
  const std::string e = json_error(R"({"format":"fitconnect","version":1,"input_count":1,)"
                                   R"("curves":[],"removed":[0],"stats":{"seconds":9e5554}})");
  EXPECT_NE(e.find("r.json: not valid JSON"), std::string::npos) << e;
}

// An input_count of billions in a short document is refused before the samples are allocated.
TEST(Hostile, ResultJsonLyingInputCountIsRefusedBeforeAllocating) {
  const std::string e = json_error(R"({"format":"fitconnect","version":1,"input_count":4000000000,)"
                                   R"("curves":[],"removed":[0],)" + kStats + "}");
  EXPECT_NE(e.find("\"input_count\""), std::string::npos) << e;
  EXPECT_NE(e.find("more than the document can list"), std::string::npos) << e;
  const std::string ok = R"({"format":"fitconnect","version":1,"input_count":2,)"
                         R"("curves":[],"removed":[0,1],)" + kStats + "}";
  std::istringstream in(ok);
  EXPECT_EQ(read_result_json(in, "ok.json").samples.size(), 2u);
}

}  // namespace

namespace {

TEST(Hostile, ErrorMessagesArePrintableAscii) {
  const std::string e = read_error(std::string("0 0\n\xff\xfe\x01\x7f\xc3\xa9 1\n"));
  EXPECT_NE(e.find("hostile:2: not a number: '" + std::string(6, '?') + "'"), std::string::npos) << e;
  for (char c : e) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << static_cast<int>(c);
}

}  // namespace
