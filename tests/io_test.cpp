// The I/O module: text and PLY readers (every format detail and every bad-input case), the result
// writers (each parsed back by an independent reader here), and the all-or-nothing file write.
#include "fitconnect/io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "curve_order.h"
#include "fitconnect/fitconnect.h"

namespace fitconnect {
namespace {

namespace fs = std::filesystem;

std::vector<Point> read_text(const std::string& text, const std::string& name = "mem.xy") {
  std::istringstream in(text);
  return read_points(in, name);
}

/// The message of the InvalidInput that reading `text` throws ("" if it does not throw).
std::string read_error(const std::string& text, const std::string& name = "mem.xy") {
  try {
    read_text(text, name);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

/// A fresh folder under the system temp directory, removed afterwards.
class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() /
           ("fitconnect_io_test_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write_file(const std::string& name, const std::string& bytes) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

// ------------------------------------------------------------------ text reader

TEST(TextReader, SeparatorsSpacesTabsAndCommas) {
  const auto p = read_text("1 2\n3\t4\n5,6\n7 , 8\n  9 \t 10  \n11,\t12\n");
  ASSERT_EQ(p.size(), 6u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].x, 2.0 * static_cast<double>(i) + 1);
    EXPECT_EQ(p[i].y, 2.0 * static_cast<double>(i) + 2);
  }
}

TEST(TextReader, CommentsAndBlankLinesAreSkipped) {
  const auto p = read_text("# a comment\n\n   \n1 2 # trailing comment\n\t\n# 3 4\n5 6\n");
  EXPECT_EQ(p, (std::vector<Point>{{1, 2}, {5, 6}}));
}

TEST(TextReader, OneHeaderLineAtTheTopIsSkipped) {
  EXPECT_EQ(read_text("x,y\n1,2\n3,4\n"), (std::vector<Point>{{1, 2}, {3, 4}}));
  EXPECT_EQ(read_text("# comment first\n\nx y z\n1 2 3\n"), (std::vector<Point>{{1, 2}}));
}

TEST(TextReader, ASecondHeaderOrALateHeaderIsAnError) {
  EXPECT_NE(read_error("x,y\nlon,lat\n1,2\n").find("mem.xy:2: not a number: 'lon'"),
            std::string::npos);
  EXPECT_NE(read_error("1 2\nx y\n").find("mem.xy:2: not a number: 'x'"), std::string::npos);
}

TEST(TextReader, ExtraColumnsAreIgnored) {
  EXPECT_EQ(read_text("1 2 3 4\n5,6,seven,8\n"), (std::vector<Point>{{1, 2}, {5, 6}}));
}

TEST(TextReader, NumberSyntaxAndFullPrecision) {
  const auto p = read_text("+1.5 -2.25e-3\n1E3 .5\n0.1 1e-310\n-0 5.\n");
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], (Point{1.5, -2.25e-3}));
  EXPECT_EQ(p[1], (Point{1000, 0.5}));
  EXPECT_EQ(p[2].x, 0.1);  // exactly the double nearest 0.1
  EXPECT_EQ(p[2].y, 1e-310);
  EXPECT_EQ(p[3], (Point{0, 5}));
}

TEST(TextReader, WindowsLineEndingsAndByteOrderMark) {
  EXPECT_EQ(read_text("\xEF\xBB\xBFx,y\r\n1,2\r\n3,4\r\n"), (std::vector<Point>{{1, 2}, {3, 4}}));
  EXPECT_EQ(read_text("1 2"), (std::vector<Point>{{1, 2}}));  // no final newline
}

TEST(TextReader, NonNumberNamesFileLineAndText) {
  EXPECT_EQ(read_error("1 2\n# c\n3 abc\n", "pts.xy"), "pts.xy:3: not a number: 'abc'");
  EXPECT_EQ(read_error("1 2\n3x 4\n", "pts.xy"), "pts.xy:2: not a number: '3x'");
  EXPECT_EQ(read_error("1 2\n,4\n", "pts.xy"), "pts.xy:2: not a number: ',4'");
}

TEST(TextReader, OneColumnIsAnError) {
  EXPECT_EQ(read_error("1 2\n3\n"), "mem.xy:2: expected two coordinates 'x y', found one: '3'");
}

TEST(TextReader, NaNAndInfinityAreRejected) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "Infinity"}) {
    EXPECT_EQ(read_error(std::string("1 2\n3 ") + bad + "\n"),
              std::string("mem.xy:2: coordinate is NaN or infinite: '") + bad + "'")
        << bad;
    // Not even as the first line, where a header would be allowed.
    EXPECT_NE(read_error(std::string(bad) + " 1\n").find("NaN or infinite"), std::string::npos)
        << bad;
  }
}

TEST(TextReader, OutOfRangeNumberIsRejected) {
  EXPECT_EQ(read_error("1e400 2\n"), "mem.xy:1: number out of range: '1e400'");
}

TEST(TextReader, EmptyInputIsAClearError) {
  EXPECT_EQ(read_error(""), "mem.xy: no points (the file is empty)");
  EXPECT_EQ(read_error("\n  \n"), "mem.xy: no points (the file is empty)");
  EXPECT_EQ(read_error("# only a comment\nx y\n"),
            "mem.xy: no points (only comments, blank lines or a header)");
}

TEST(TextReader, LongOffendingTextIsShortenedAndControlCharactersMasked) {
  const std::string msg = read_error("1 2\n" + std::string(500, 'a') + "\x01 3\n");
  EXPECT_LT(msg.size(), 120u);
  EXPECT_EQ(msg.find('\x01'), std::string::npos);
}

TEST_F(TempDir, ReadPointsFromAFile) {
  const fs::path p = write_file("pts.csv", "x,y\n1,2\n3,4\n");
  EXPECT_EQ(read_points(p), (std::vector<Point>{{1, 2}, {3, 4}}));
  try {
    read_points(write_file("bad.xy", "1 2\nfoo bar\n"));
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "bad.xy").string() + ":2: not a number: 'foo'");
  }
}

TEST_F(TempDir, MissingFileOrFolderIsAnIoError) {
  EXPECT_THROW(read_points(dir_ / "missing.xy"), IoError);
  EXPECT_THROW(read_points(dir_), IoError);
  try {
    read_points(dir_ / "missing.xy");
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.xy"), std::string::npos);
  }
}

TEST_F(TempDir, EmptyFileIsInvalidInput) {
  EXPECT_THROW(read_points(write_file("empty.xy", "")), InvalidInput);
}

// ------------------------------------------------------------------ PLY

/// A little-endian binary PLY body builder.
struct Bytes {
  std::string data;
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    data.append(b, sizeof(T));
    return *this;
  }
};

TEST(PlyReader, AsciiWithOtherPropertiesAndElements) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nobj_info test\n"
      "element camera 1\nproperty float fov\nproperty list uchar int ids\n"
      "element vertex 3\nproperty float z\nproperty double x\nproperty uchar red\n"
      "property float y\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "60 3 7 8 9\n"
      "9 1.5 255 -2\n9 3 0 4.25\n9 -1e3 1 0\n"
      "3 0 1 2\n";
  EXPECT_EQ(read_text(ply, "m.ply"), (std::vector<Point>{{1.5, -2}, {3, 4.25}, {-1000, 0}}));
}

TEST(PlyReader, AsciiValuesMayWrapAcrossLines) {
  EXPECT_EQ(read_text("ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty float x\r\n"
                      "property float y\r\nend_header\r\n1 2 3\r\n4\r\n"),
            (std::vector<Point>{{1, 2}, {3, 4}}));
}

TEST(PlyReader, BinaryLittleEndianFloatAndDouble) {
  Bytes body;
  body.put<std::uint8_t>(2).put<std::int32_t>(7).put<std::int32_t>(8);  // element "meta": a list
  body.put<float>(1.5f).put<std::int16_t>(-1).put<float>(-2.25f).put<double>(9.0);
  body.put<float>(3.0f).put<std::int16_t>(5).put<float>(4.0f).put<double>(0.1);
  body.put<std::uint8_t>(3).put<std::uint32_t>(0).put<std::uint32_t>(1).put<std::uint32_t>(0);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\n"
      "element meta 1\nproperty list uchar int values\n"
      "element vertex 2\nproperty float x\nproperty short s\nproperty float y\nproperty double w\n"
      "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  EXPECT_EQ(read_text(header + body.data, "b.ply"), (std::vector<Point>{{1.5, -2.25}, {3, 4}}));

  Bytes d;
  d.put<double>(0.1).put<double>(1e-300).put<double>(-7.0).put<double>(1e300);
  EXPECT_EQ(read_text("ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
                      "property double y\nend_header\n" +
                      d.data),
            (std::vector<Point>{{0.1, 1e-300}, {-7, 1e300}}));
}

std::string binary_header(std::uint64_t n) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
         "\nproperty float x\nproperty float y\nend_header\n";
}

TEST(PlyReader, LyingCountIsRejectedBeforeAllocating) {
  Bytes body;
  for (int i = 0; i < 3; ++i) body.put<float>(1.0f).put<float>(2.0f);
  // 10^18 vertices would be 8 EB: the reader must compare with the bytes present, not reserve.
  const std::string msg =
      read_error(binary_header(1'000'000'000'000'000'000ull) + body.data, "l.ply");
  EXPECT_NE(msg.find("l.ply:3: PLY header declares 1000000000000000000 'vertex' elements, but only "
                     "24 bytes follow"),
            std::string::npos)
      << msg;
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\n"
                       "property float y\nend_header\n1 2\n")
                .find("declares 99999999999"),
            std::string::npos);
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\n"
                       "property float x\nproperty float y\nend_header\n1 2\n")
                .find("element count is not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex -3\nproperty float x\n"
                       "property float y\nend_header\n1 2\n")
                .find("element count is not a non-negative integer: '-3'"),
            std::string::npos);
}

TEST(PlyReader, TruncatedFilesGiveClearErrors) {
  Bytes body;
  for (int i = 0; i < 4; ++i) body.put<float>(1.0f).put<float>(2.0f);
  const std::string full = binary_header(4) + body.data;
  EXPECT_EQ(read_text(full).size(), 4u);
  for (std::size_t cut = 1; cut <= body.data.size(); ++cut) {
    const std::string msg = read_error(full.substr(0, full.size() - cut));
    EXPECT_NE(msg.find("truncated file or wrong count"), std::string::npos) << cut << ": " << msg;
  }
  // A list element whose lengths run past the end of the file.
  Bytes lists;
  lists.put<std::uint8_t>(200).put<std::int32_t>(1);
  EXPECT_NE(
      read_error("ply\nformat binary_little_endian 1.0\nelement meta 1\n"
                 "property list uchar int v\nelement vertex 1\nproperty float x\nproperty float y\n"
                 "end_header\n" +
                 lists.data)
          .find("ends inside 'meta' element 0"),
      std::string::npos);
  // ascii: fewer values than the header promises.
  EXPECT_NE(
      read_error("ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                 "end_header\n1.5 2.5\n1.5 2.5\n1.5 2.5\n")
          .find("ends inside 'vertex' element 3 of 5"),
      std::string::npos);
  // Header cut off.
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex 5\n").find("no 'end_header'"),
            std::string::npos);
}

TEST(PlyReader, BadHeadersAreRejected) {
  const std::string tail = "property float x\nproperty float y\nend_header\n1 2\n";
  EXPECT_NE(read_error("ply\nformat binary_big_endian 1.0\nelement vertex 1\n" + tail)
                .find("unsupported PLY format"),
            std::string::npos);
  EXPECT_NE(read_error("ply\nelement vertex 1\n" + tail).find("no 'format' line"),
            std::string::npos);
  EXPECT_NE(
      read_error("ply\nformat ascii 1.0\nelement point 1\n" + tail).find("no 'element vertex'"),
      std::string::npos);
  EXPECT_NE(
      read_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float z\n"
                 "end_header\n1 2\n")
          .find("needs properties x and y"),
      std::string::npos);
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\n"
                       "end_header\n1 2\n")
                .find("'x' must be float or double"),
            std::string::npos);
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nproperty float x\n" + tail)
                .find("property before any element"),
            std::string::npos);
  EXPECT_NE(read_error("ply\nformat ascii 1.0\nelement vertex 0\n" + tail).find("no points"),
            std::string::npos);
}

TEST(PlyReader, HeaderErrorsNameTheLine) {
  EXPECT_EQ(
      read_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nproperty float y\n"
                 "end_header\n1 2\n",
                 "m.ply"),
      "m.ply:4: unknown PLY property type: 'quad'");
}

TEST(PlyReader, NonFiniteAndNonNumericValuesAreRejected) {
  EXPECT_NE(
      read_error("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                 "end_header\n1 2\nnan 3\n")
          .find("mem.xy:8: vertex 1 has a NaN or infinite coordinate"),
      std::string::npos);
  EXPECT_EQ(
      read_error("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                 "end_header\n1 2\nabc 3\n",
                 "m.ply"),
      "m.ply:8: not a number: 'abc'");
  Bytes body;
  body.put<float>(1.0f).put<float>(std::numeric_limits<float>::infinity());
  EXPECT_NE(
      read_error(binary_header(1) + body.data).find("vertex 0 has a NaN or infinite coordinate"),
      std::string::npos);
}

TEST(PlyReader, AsciiNaNNamesTheLine) {
  EXPECT_EQ(
      read_error("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                 "end_header\n1 2\nnan 3\n",
                 "m.ply"),
      "m.ply:8: vertex 1 has a NaN or infinite coordinate");
}

TEST_F(TempDir, PlyFromAFile) {
  Bytes body;
  body.put<float>(0.5f).put<float>(0.25f);
  EXPECT_EQ(read_points(write_file("one.ply", binary_header(1) + body.data)),
            (std::vector<Point>{{0.5, 0.25}}));
}

// ------------------------------------------------------------------ writers

/// A result exercising every field: a closed curve, an open one with a corner, a removed outlier
/// and a merged duplicate.
Result sample_result() {
  Result r;
  const std::vector<Point> in{{0, 0},   {1, 0}, {1, 1},        {0, 1}, {5, 5},
                              {6, 5.5}, {7, 5}, {0.1, 1e-300}, {0, 0}};
  r.samples.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) r.samples[i].position = in[i];
  Curve a{true, {0, 1, 2, 3}, {}, {0.5, 0.25, 1.0 / 3.0}};
  Curve b{false, {4, 5, 6}, {}, {0, 0, 0}};
  for (auto i : a.indices) a.points.push_back({in[i].x + 0.1, in[i].y - 1e-17});
  for (auto i : b.indices) b.points.push_back(in[i]);
  r.curves = {a, b};
  for (std::uint32_t c = 0; c < 2; ++c)
    for (std::size_t k = 0; k < r.curves[c].indices.size(); ++k) {
      Sample& s = r.samples[r.curves[c].indices[k]];
      s.curve = c;
      s.position = r.curves[c].points[k];
      s.kind = SampleClass::curve;
    }
  r.samples[4].kind = r.samples[6].kind = SampleClass::terminus;
  r.samples[5].kind = SampleClass::corner;
  r.samples[8].duplicate_of = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    Sample& s = r.samples[i];
    s.has_fit = true;
    s.fit_center = {0.5, 0.5};
    s.fit_radius = std::sqrt(0.5);
    s.normal = {std::sqrt(0.5), -std::sqrt(0.5)};
    s.noise = 0.01 * static_cast<double>(i);
    s.rms_residual = 0.001 * static_cast<double>(i);
  }
  r.samples[5].has_fit = true;
  r.samples[5].fit_is_line = true;
  r.samples[5].fit_center = {6, 5.5};
  r.stats = {"fitconnect", 0.125, 3, 40, 55, 1234, 17, 5, true, 1, 2, {0.0625, 0.5, 0.25, 1e-7, 3.0}};
  return r;
}

std::vector<Point> sample_input() {
  return {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {5, 5}, {6, 5.5}, {7, 5}, {0.1, 1e-300}, {0, 0}};
}

void expect_same_curves(const Result& a, const Result& b) {
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t c = 0; c < a.curves.size(); ++c) {
    EXPECT_EQ(a.curves[c].closed, b.curves[c].closed);
    EXPECT_EQ(a.curves[c].indices, b.curves[c].indices);
    EXPECT_EQ(a.curves[c].points, b.curves[c].points);  // bit-exact: doubles round-trip
    EXPECT_EQ(a.curves[c].noise.max, b.curves[c].noise.max);
    EXPECT_EQ(a.curves[c].noise.mean, b.curves[c].noise.mean);
    EXPECT_EQ(a.curves[c].noise.rms, b.curves[c].noise.rms);
  }
  EXPECT_EQ(a.removed(), b.removed());
  EXPECT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.stats.method, b.stats.method);
  EXPECT_EQ(a.stats.seconds, b.stats.seconds);
  EXPECT_EQ(a.stats.passes, b.stats.passes);
  EXPECT_EQ(a.stats.visits, b.stats.visits);
  EXPECT_EQ(a.stats.fits, b.stats.fits);
  EXPECT_EQ(a.stats.operations, b.stats.operations);
  EXPECT_EQ(a.stats.largest_neighbourhood, b.stats.largest_neighbourhood);
  EXPECT_EQ(a.stats.tiles, b.stats.tiles);
  EXPECT_EQ(a.stats.pass_cap_hit, b.stats.pass_cap_hit);
  EXPECT_EQ(a.stats.duplicates, b.stats.duplicates);
  EXPECT_EQ(a.stats.threads, b.stats.threads);
  EXPECT_EQ(a.stats.phases.prepare, b.stats.phases.prepare);
  EXPECT_EQ(a.stats.phases.neighbours, b.stats.phases.neighbours);
  EXPECT_EQ(a.stats.phases.connect, b.stats.phases.connect);
  EXPECT_EQ(a.stats.phases.denoise, b.stats.phases.denoise);
  EXPECT_EQ(a.stats.phases.output, b.stats.phases.output);
}

TEST_F(TempDir, JsonRoundTripWithDetailsKeepsEverySampleField) {
  const Result r = sample_result();
  const fs::path p = dir_ / "r.json";
  write_result(p, r, sample_input(), Format::json, {.details = true});
  const Result back = read_result_json(p);
  expect_same_curves(r, back);
  ASSERT_EQ(back.samples.size(), r.samples.size());
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const Sample &s = r.samples[i], &t = back.samples[i];
    EXPECT_EQ(s.kind, t.kind) << i;
    EXPECT_EQ(s.curve, t.curve) << i;
    EXPECT_EQ(s.duplicate_of, t.duplicate_of) << i;
    EXPECT_EQ(s.position, t.position) << i;
    EXPECT_EQ(s.has_fit, t.has_fit) << i;
    EXPECT_EQ(s.fit_is_line, t.fit_is_line) << i;
    EXPECT_EQ(s.fit_center, t.fit_center) << i;
    EXPECT_EQ(s.fit_radius, t.fit_radius) << i;
    EXPECT_EQ(s.normal, t.normal) << i;
    EXPECT_EQ(s.noise, t.noise) << i;
    EXPECT_EQ(s.rms_residual, t.rms_residual) << i;
  }
  // Same result, same bytes.
  std::ostringstream again;
  write_result(again, back, sample_input(), Format::json, {.details = true});
  EXPECT_EQ(again.str(), to_json(r, {.details = true}));
}

TEST_F(TempDir, JsonRoundTripWithoutDetailsDerivesClassesFromCurves) {
  const Result r = sample_result();
  const fs::path p = dir_ / "r.json";
  write_result(p, r, sample_input(), Format::json);
  const Result back = read_result_json(p);
  expect_same_curves(r, back);
  const SampleClass expected[] = {
      SampleClass::curve,    SampleClass::curve,    SampleClass::curve,
      SampleClass::curve,    SampleClass::terminus,
      SampleClass::curve,  // a corner reads back as a curve vertex
      SampleClass::terminus, SampleClass::removed,  SampleClass::removed};
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].kind, expected[i]) << i;
    EXPECT_EQ(back.samples[i].curve, r.samples[i].curve) << i;
  }
}

TEST(JsonWriter, SchemaKeysAndValues) {
  const Result r = sample_result();
  const auto doc = nlohmann::ordered_json::parse(to_json(r));
  std::vector<std::string> keys;
  for (const auto& [k, v] : doc.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "input_count", "curves", "removed",
                                            "stats"}));
  EXPECT_EQ(doc["format"], "fitconnect");
  EXPECT_EQ(doc["version"], 1);
  EXPECT_EQ(doc["input_count"], 9);
  EXPECT_EQ(doc["removed"], nlohmann::json::parse("[7,8]"));
  ASSERT_EQ(doc["curves"].size(), 2u);
  EXPECT_EQ(doc["curves"][0]["closed"], true);
  EXPECT_EQ(doc["curves"][0]["indices"], nlohmann::json::parse("[0,1,2,3]"));
  EXPECT_EQ(doc["curves"][1]["points"][1], nlohmann::json::parse("[6,5.5]"));
  EXPECT_EQ(doc["curves"][0]["noise"]["rms"].get<double>(), 1.0 / 3.0);
  std::vector<std::string> stats;
  for (const auto& [k, v] : doc["stats"].items()) stats.push_back(k);
  EXPECT_EQ(stats,
            (std::vector<std::string>{"method", "seconds", "passes", "visits", "fits", "operations",
                                      "largest_neighbourhood", "tiles", "pass_cap_hit", "duplicates", "threads", "phases"}));
  EXPECT_EQ(doc["stats"]["operations"], 1234);
  EXPECT_EQ(doc["stats"]["phases"].dump(),
            R"({"prepare":0.0625,"neighbours":0.5,"connect":0.25,"denoise":1e-07,"output":3.0})");
  EXPECT_FALSE(doc.contains("samples"));

  const auto detailed = nlohmann::json::parse(to_json(r, {.details = true}));
  ASSERT_EQ(detailed["samples"].size(), 9u);
  const auto& s5 = detailed["samples"][5];
  EXPECT_EQ(s5["class"], "corner");
  EXPECT_EQ(s5["curve"], 1);
  EXPECT_EQ(s5["fit"]["line"], true);
  EXPECT_TRUE(detailed["samples"][7]["fit"].is_null());
  EXPECT_TRUE(detailed["samples"][7]["curve"].is_null());
  EXPECT_EQ(detailed["samples"][8]["duplicate_of"], 0);
  for (const char* k : {"class", "curve", "position", "fit", "noise", "rms", "duplicate_of"})
    EXPECT_TRUE(s5.contains(k)) << k;
}

TEST(JsonWriter, DoublesRoundTripExactly) {
  std::mt19937_64 rng(5);
  Result r;
  Curve c{false, {}, {}, {}};
  for (std::uint32_t i = 0; i < 200; ++i) {
    const double x = std::ldexp(test::uniform01(rng) - 0.5, static_cast<int>(rng() % 200) - 100);
    c.indices.push_back(i);
    c.points.push_back({x, -x / 3});
  }
  c.points.push_back(
      {std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max()});
  c.indices.push_back(200);
  r.samples.resize(201);
  for (Sample& s : r.samples) s.kind = SampleClass::curve, s.curve = 0;
  r.curves = {c};
  std::istringstream in(to_json(r));
  const Result back = read_result_json(in, "mem");
  ASSERT_EQ(back.curves.size(), 1u);
  EXPECT_EQ(back.curves[0].points, c.points);
}

TEST(JsonReader, MalformedDocumentsAreRejectedWithTheReason) {
  auto error = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      read_result_json(in, "r.json");
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "";
  };
  const std::string good = to_json(sample_result());
  EXPECT_EQ(error(good), "");
  EXPECT_NE(error("{not json").find("r.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error("[]").find("expected a JSON object"), std::string::npos);
  std::string s = good;
  s.replace(s.find("\"fitconnect\""), 12, "\"other\"");
  EXPECT_NE(error(s).find("\"format\""), std::string::npos);
  s = good;
  s.replace(s.find("[0,1,2,3]"), 9, "[0,1,2,99]");
  EXPECT_NE(error(s).find("curves[0].indices[3]: index 99 out of range"), std::string::npos);
  s = good;
  s.replace(s.find("[4,5,6]"), 7, "[4,5,0]");
  EXPECT_NE(error(s).find("is on two curves"), std::string::npos);
  s = good;
  s.replace(s.find("\"version\":1"), 11, "\"version\":2");
  EXPECT_NE(error(s).find("unsupported version"), std::string::npos);
  EXPECT_NE(error(R"({"format":"fitconnect","version":1,"input_count":0,"curves":[],"removed":[]})")
                .find("missing \"stats\""),
            std::string::npos);
}

TEST_F(TempDir, JsonReaderMissingFileIsAnIoError) {
  EXPECT_THROW(read_result_json(dir_ / "none.json"), IoError);
}

/// OBJ parsed back: the vertices and the polylines as vertex lists (1-based references resolved).
struct Obj {
  std::vector<Point> v;
  std::vector<std::vector<Point>> lines;
};

Obj parse_obj(const std::string& text) {
  Obj obj;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x, y, z;
      ls >> x >> y >> z;
      EXPECT_FALSE(ls.fail()) << line;
      EXPECT_EQ(z, 0.0);
      obj.v.push_back({x, y});
    } else if (tag == "l") {
      std::vector<Point> poly;
      std::size_t k;
      while (ls >> k) {
        EXPECT_GE(k, 1u);
        EXPECT_LE(k, obj.v.size());
        if (k >= 1 && k <= obj.v.size()) poly.push_back(obj.v[k - 1]);
      }
      obj.lines.push_back(poly);
    }
  }
  return obj;
}

/// Expected polyline of a curve: its points, closed ones repeating the first.
std::vector<Point> polyline(const Curve& c) {
  std::vector<Point> p = c.points;
  if (c.closed) p.push_back(p.front());
  return p;
}

TEST(ObjWriter, OneLinePerCurveClosedRepeatsFirstVertex) {
  const Result r = sample_result();
  std::ostringstream out;
  write_result(out, r, sample_input(), Format::obj);
  const Obj obj = parse_obj(out.str());
  EXPECT_EQ(obj.v.size(), 7u);
  ASSERT_EQ(obj.lines.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) EXPECT_EQ(obj.lines[c], polyline(r.curves[c]));
}

TEST(XyWriter, OneBlockPerCurveReadableAsPoints) {
  const Result r = sample_result();
  std::ostringstream out;
  write_result(out, r, sample_input(), Format::xy);
  // Split into blocks at blank lines.
  std::vector<std::vector<Point>> blocks(1);
  std::istringstream in(out.str());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) {
      blocks.emplace_back();
      continue;
    }
    if (line[0] == '#') continue;
    std::istringstream ls(line);
    Point p;
    ls >> p.x >> p.y;
    EXPECT_FALSE(ls.fail()) << line;
    blocks.back().push_back(p);
  }
  ASSERT_EQ(blocks.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) EXPECT_EQ(blocks[c], r.curves[c].points);
  // The whole file is also a valid point file (comments and blank lines skipped).
  EXPECT_EQ(read_text(out.str()).size(), 7u);
}

TEST(GeoJsonWriter, FeatureCollectionOfLineStrings) {
  const Result r = sample_result();
  std::ostringstream out;
  write_result(out, r, sample_input(), Format::geojson);
  const auto doc = nlohmann::json::parse(out.str());
  EXPECT_EQ(doc["type"], "FeatureCollection");
  ASSERT_EQ(doc["features"].size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const auto& f = doc["features"][c];
    EXPECT_EQ(f["type"], "Feature");
    EXPECT_EQ(f["properties"]["closed"], r.curves[c].closed);
    EXPECT_EQ(f["geometry"]["type"], "LineString");
    std::vector<Point> coords;
    for (const auto& xy : f["geometry"]["coordinates"])
      coords.push_back({xy[0].get<double>(), xy[1].get<double>()});
    EXPECT_EQ(coords, polyline(r.curves[c]));
  }
}

/// A minimal XML check: balanced, properly nested tags with quoted attributes; returns the
/// elements in document order as (name, attributes).
using Element = std::pair<std::string, std::map<std::string, std::string>>;
std::vector<Element> parse_xml(const std::string& text, std::string& error) {
  std::vector<Element> out;
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    const std::size_t end = text.find('>', i);
    if (end == std::string::npos) return error = "unclosed tag", out;
    std::string tag = text.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.starts_with("?")) continue;
    if (tag.starts_with("/")) {
      if (stack.empty() || stack.back() != tag.substr(1))
        return error = "mismatched </" + tag + ">", out;
      stack.pop_back();
      continue;
    }
    const bool self_closing = tag.ends_with("/");
    if (self_closing) tag.pop_back();
    std::istringstream ts(tag);
    Element e;
    ts >> e.first;
    std::string rest((std::istreambuf_iterator<char>(ts)), std::istreambuf_iterator<char>());
    std::size_t p = 0;
    while ((p = rest.find_first_not_of(" \t\n", p)) != std::string::npos) {
      const std::size_t eq = rest.find('=', p);
      if (eq == std::string::npos || eq + 1 >= rest.size() || rest[eq + 1] != '"')
        return error = "bad attribute in <" + tag + ">", out;
      const std::size_t close = rest.find('"', eq + 2);
      if (close == std::string::npos) return error = "unterminated attribute", out;
      e.second[rest.substr(p, eq - p)] = rest.substr(eq + 2, close - eq - 2);
      p = close + 1;
    }
    if (!self_closing) stack.push_back(e.first);
    out.push_back(std::move(e));
  }
  if (!stack.empty()) error = "unclosed <" + stack.back() + ">";
  return out;
}

TEST(SvgWriter, WellFormedScaledToTheBoxYUp) {
  const Result r = sample_result();
  const auto input = sample_input();
  std::ostringstream out;
  write_result(out, r, input, Format::svg);
  std::string error;
  const auto elements = parse_xml(out.str(), error);
  ASSERT_EQ(error, "");
  ASSERT_FALSE(elements.empty());
  EXPECT_EQ(elements[0].first, "svg");
  const double width = std::stod(elements[0].second.at("width"));
  const double height = std::stod(elements[0].second.at("height"));
  EXPECT_DOUBLE_EQ(std::max(width, height), 800.0);
  std::size_t polylines = 0, circles = 0;
  double cy_top = 1e9, cy_bottom = -1e9;
  for (const auto& [name, attr] : elements) {
    if (name == "polyline") {
      std::string pts = attr.at("points");
      std::replace(pts.begin(), pts.end(), ',', ' ');
      std::istringstream ps(pts);
      std::size_t n = 0;
      double x, y;
      while (ps >> x >> y) {
        EXPECT_GE(x, 0.0);
        EXPECT_LE(x, width);
        EXPECT_GE(y, 0.0);
        EXPECT_LE(y, height);
        ++n;
      }
      EXPECT_EQ(n, polyline(r.curves[polylines]).size());
      ++polylines;
    } else if (name == "circle") {
      const double cy = std::stod(attr.at("cy"));
      const Point& p = input[circles];
      if (p.y == 5.5) cy_top = cy;  // the highest input point
      if (p.y == 0 && p.x == 1) cy_bottom = cy;
      ++circles;
    }
  }
  EXPECT_EQ(polylines, r.curves.size());
  EXPECT_EQ(circles, input.size());
  EXPECT_LT(cy_top, cy_bottom);  // y up: higher points are nearer the top of the image
}

TEST(SvgWriter, DegenerateInputStillWellFormed) {
  Result r;
  r.samples.resize(3);
  const std::vector<Point> same(3, Point{2, 2});
  std::ostringstream out;
  write_result(out, r, same, Format::svg);
  std::string error;
  parse_xml(out.str(), error);
  EXPECT_EQ(error, "");
  EXPECT_EQ(out.str().find("nan"), std::string::npos);
}

TEST(Formats, FromPathAndName) {
  EXPECT_EQ(format_from_path("a/b.json"), Format::json);
  EXPECT_EQ(format_from_path("b.OBJ"), Format::obj);
  EXPECT_EQ(format_from_path("b.xy"), Format::xy);
  EXPECT_EQ(format_from_path("b.txt"), Format::xy);
  EXPECT_EQ(format_from_path("b.svg"), Format::svg);
  EXPECT_EQ(format_from_path("b.geojson"), Format::geojson);
  EXPECT_THROW(format_from_path("b.png"), InvalidInput);
  EXPECT_THROW(format_from_path("noext"), InvalidInput);
  EXPECT_EQ(parse_format("GeoJSON"), Format::geojson);
  EXPECT_THROW(parse_format("ply"), InvalidInput);
}

TEST_F(TempDir, WriteIsAllOrNothingAndLeavesNoTemporaryFile) {
  const Result r = sample_result();
  const fs::path target = dir_ / "out.obj";
  write_file("out.obj", "old contents");
  write_result(target, r, sample_input(), Format::obj);
  std::ifstream in(target);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ostringstream expected;
  write_result(expected, r, sample_input(), Format::obj);
  EXPECT_EQ(text, expected.str());
  EXPECT_EQ(listing(), (std::vector<std::string>{"out.obj"}));
}

TEST_F(TempDir, WriteIntoAMissingFolderNamesItAndCreatesNothing) {
  const fs::path target = dir_ / "no" / "such" / "out.json";
  try {
    write_result(target, sample_result(), sample_input(), Format::json);
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "no" / "such").string()), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(listing().empty());
  EXPECT_THROW(write_result(dir_, sample_result(), sample_input(), Format::json), IoError);
}

TEST(Writers, RealReconstructionRoundTripsThroughJson) {
  const auto truth = test::named_shapes("two_curves");
  Options options;
  options.method = Method::hnn_crust;
  const Result r = reconstruct(truth.points, options);
  std::istringstream in(to_json(r));
  const Result back = read_result_json(in, "mem");
  expect_same_curves(r, back);
  EXPECT_EQ(test::check_curve_order(back, truth), "");
}

}  // namespace
}  // namespace fitconnect
