// The renderer: picture sizes, pixels where the geometry says they are, well-formed SVG and PDF,
// and every layer switch visible. Results are built by hand so the geometry is known exactly.
#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "fitconnect/render.h"

namespace fitconnect {
namespace {

namespace fs = std::filesystem;

// ---- helpers --------------------------------------------------------------------------------

/// A decoded PNG: width, height and 0xRRGGBB per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> rgb;
  [[nodiscard]] std::uint32_t at(int x, int y) const { return rgb[static_cast<std::size_t>(y) * width + x]; }
  /// The pixel containing image point q.
  [[nodiscard]] std::uint32_t at(Point q) const {
    return at(static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y)));
  }
  friend bool operator==(const Image&, const Image&) = default;
};

struct Reader {
  const std::string* bytes;
  std::size_t pos = 0;
};

cairo_status_t read_chunk(void* closure, unsigned char* data, unsigned int length) {
  auto* r = static_cast<Reader*>(closure);
  if (r->pos + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
  std::copy_n(r->bytes->data() + r->pos, length, data);
  r->pos += length;
  return CAIRO_STATUS_SUCCESS;
}

Image decode_png(const std::string& bytes) {
  Reader reader{&bytes};
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read_chunk, &reader);
  Image img;
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    ADD_FAILURE() << "not a PNG";
    return img;
  }
  cairo_surface_flush(s);
  img.width = cairo_image_surface_get_width(s);
  img.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::uint32_t v;
      std::memcpy(&v, data + static_cast<std::size_t>(y) * stride + 4 * x, 4);
      img.rgb.push_back(v & 0xFFFFFFu);
    }
  cairo_surface_destroy(s);
  return img;
}

std::uint32_t pack(Rgb c) {
  auto b = [](double v) { return static_cast<std::uint32_t>(std::lround(v * 255)); };
  return b(c.r) << 16 | b(c.g) << 8 | b(c.b);
}

/// Largest channel difference of two packed colours.
int distance(std::uint32_t a, std::uint32_t b) {
  int d = 0;
  for (int shift : {0, 8, 16})
    d = std::max(d, std::abs(static_cast<int>((a >> shift) & 255) - static_cast<int>((b >> shift) & 255)));
  return d;
}

const std::uint32_t kWhite = pack(kRenderBackground);

/// A curve sample of a hand-made result.
Sample on_curve(std::uint32_t curve, Point p, SampleClass kind = SampleClass::curve) {
  Sample s;
  s.kind = kind;
  s.curve = curve;
  s.position = p;
  return s;
}

/// The unit square [0,1]^2 as one closed curve through its four corners.
struct SquareCase {
  std::vector<Point> input{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Result result;
  SquareCase() {
    Curve c;
    c.closed = true;
    c.indices = {0, 1, 2, 3};
    c.points = input;
    result.curves.push_back(c);
    for (Point p : input) result.samples.push_back(on_curve(0, p));
  }
};

/// Everything every layer can show: a closed square with circle fits and a corner, an open
/// segment with line fits and two termini, an outlier, and ground truth.
struct RichCase {
  std::vector<Point> input{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 1.5}, {0.5, 1.52}, {1, 1.5}, {1.4, 0.2}};
  Result result;
  RenderOptions options;
  RichCase() {
    Curve sq;
    sq.closed = true;
    sq.indices = {0, 1, 2, 3};
    for (std::uint32_t i = 0; i < 4; ++i) {
      Sample s = on_curve(0, {input[i].x * 0.98 + 0.01, input[i].y * 0.98 + 0.01},
                          i == 2 ? SampleClass::corner : SampleClass::curve);
      s.has_fit = true;
      s.fit_center = {0.5, 0.5};
      s.fit_radius = std::sqrt(0.5);
      s.noise = 0.06;
      sq.points.push_back(s.position);
      result.samples.push_back(s);
    }
    Curve open;
    open.indices = {4, 5, 6};
    for (std::uint32_t i = 4; i < 7; ++i) {
      Sample s = on_curve(1, {input[i].x, 1.5}, i == 5 ? SampleClass::curve : SampleClass::terminus);
      s.has_fit = true;
      s.fit_is_line = true;
      s.fit_center = s.position;
      s.normal = {0, 1};
      s.noise = 0.04;
      open.points.push_back(s.position);
      result.samples.push_back(s);
    }
    result.samples.push_back(Sample{});  // the outlier: removed
    result.curves = {sq, open};
    result.stats.method = "fitconnect";
    result.stats.seconds = 0.0123;
    options.size = 400;
    options.caption = "rich.xy";
    options.layers = parse_layers("all");
    options.truth = {{{-0.05, -0.05}, {1.05, -0.05}, {1.05, 1.05}, {-0.05, 1.05}}, {{0, 1.6}, {1, 1.6}}};
    options.truth_closed = {true, false};
  }
};

/// A minimal XML well-formedness check: tags nest and close, attributes are quoted, one root.
/// Returns the root element's name, or "" on an error (reported through `error`).
std::string check_xml(const std::string& x, std::string& error) {
  std::vector<std::string> stack;
  std::string root;
  std::size_t i = 0;
  auto fail = [&](const std::string& why) {
    error = why + " at byte " + std::to_string(i);
    return std::string();
  };
  auto name_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '-' || c == '_' || c == '.'; };
  while (i < x.size()) {
    if (x[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(x[i]))) return fail("text outside the root");
      ++i;
      continue;
    }
    if (x.compare(i, 4, "<!--") == 0) {
      const auto e = x.find("-->", i);
      if (e == std::string::npos) return fail("unclosed comment");
      i = e + 3;
      continue;
    }
    if (x.compare(i, 2, "<?") == 0 || x.compare(i, 2, "<!") == 0) {
      const auto e = x.find('>', i);
      if (e == std::string::npos) return fail("unclosed declaration");
      i = e + 1;
      continue;
    }
    const bool closing = x[i + 1] == '/';
    i += closing ? 2 : 1;
    const std::size_t n0 = i;
    while (i < x.size() && name_char(x[i])) ++i;
    const std::string name = x.substr(n0, i - n0);
    if (name.empty()) return fail("empty tag name");
    if (closing) {
      while (i < x.size() && std::isspace(static_cast<unsigned char>(x[i]))) ++i;
      if (i >= x.size() || x[i] != '>') return fail("bad closing tag");
      ++i;
      if (stack.empty() || stack.back() != name) return fail("mismatched </" + name + ">");
      stack.pop_back();
      continue;
    }
    // attributes: name="value" or name='value'
    bool self_closing = false;
    for (;;) {
      while (i < x.size() && std::isspace(static_cast<unsigned char>(x[i]))) ++i;
      if (i >= x.size()) return fail("unterminated tag");
      if (x[i] == '>') { ++i; break; }
      if (x.compare(i, 2, "/>") == 0) { i += 2; self_closing = true; break; }
      const std::size_t a0 = i;
      while (i < x.size() && name_char(x[i])) ++i;
      if (i == a0 || i >= x.size() || x[i] != '=') return fail("bad attribute in <" + name + ">");
      ++i;
      if (i >= x.size() || (x[i] != '"' && x[i] != '\'')) return fail("unquoted attribute");
      const auto e = x.find(x[i], i + 1);
      if (e == std::string::npos) return fail("unterminated attribute");
      if (x.find('<', i) < e) return fail("'<' inside an attribute");
      i = e + 1;
    }
    if (stack.empty()) {
      if (!root.empty()) return fail("a second root element");
      root = name;
    }
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) return fail("unclosed <" + stack.back() + ">");
  return root;
}

fs::path fresh_temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fitconnect_render_test_" + name + "_" +
                                                  std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  fs::create_directories(d);
  return d;
}

// ---- tests --------------------------------------------------------------------------------

TEST(RenderFrame, KeepsAspectRatioAndLongerSideIsSize) {
  const std::vector<Point> wide{{0, 0}, {2, 1}};
  RenderOptions o;
  o.size = 600;
  o.layers.caption = false;
  const RenderFrame f = render_frame(wide, Result{}, o);
  EXPECT_EQ(f.width, 600);
  // (600 - 2 * 30) / 2 = 270 px per unit; height = 270 + 2 * 30
  EXPECT_DOUBLE_EQ(f.scale, 270.0);
  EXPECT_EQ(f.height, 330);
  // y up: the higher point is nearer the top
  EXPECT_LT(f.to_image({0, 1}).y, f.to_image({0, 0}).y);
  EXPECT_NEAR(f.to_image({0, 0}).x, 30.0, 1e-9);
  EXPECT_NEAR(f.to_image({2, 1}).y, 30.0, 1e-9);
}

TEST(RenderFrame, RejectsBadOptions) {
  const std::vector<Point> p{{0, 0}};
  RenderOptions o;
  o.size = 4;
  EXPECT_THROW(render_frame(p, Result{}, o), InvalidInput);
  o.size = 800;
  o.margin = 0.5;
  EXPECT_THROW(render_frame(p, Result{}, o), InvalidInput);
}

TEST(RenderPng, HasTheRequestedSizeAndIsNotBlank) {
  const SquareCase sq;
  for (int size : {200, 800}) {
    RenderOptions o;
    o.size = size;
    const Image img = decode_png(render_to_string(sq.input, sq.result, ImageFormat::png, o));
    const RenderFrame f = render_frame(sq.input, sq.result, o);
    EXPECT_EQ(img.width, f.width);
    EXPECT_EQ(img.height, f.height);
    EXPECT_EQ(std::max(img.width, img.height), size);
    std::size_t ink = 0;
    for (std::uint32_t v : img.rgb) ink += v != kWhite;
    EXPECT_GT(ink, static_cast<std::size_t>(size));  // four edges of ~0.8 * size px each, at least
    EXPECT_LT(ink, img.rgb.size() / 4);              // and mostly background
  }
}

TEST(RenderPng, CurveEdgeHasTheCurveColourAndEmptySpaceIsBackground) {
  const SquareCase sq;
  RenderOptions o;
  const Image img = decode_png(render_to_string(sq.input, sq.result, ImageFormat::png, o));
  const RenderFrame f = render_frame(sq.input, sq.result, o);
  const std::uint32_t colour = pack(curve_color(sq.result, 0, o.coloring));
  for (Point mid : {Point{0.5, 0}, Point{1, 0.5}, Point{0.5, 1}, Point{0, 0.5}})
    EXPECT_LE(distance(img.at(f.to_image(mid)), colour), 2) << mid.x << "," << mid.y;
  EXPECT_EQ(img.at(f.to_image({0.5, 0.5})), kWhite);   // centre of the square
  EXPECT_EQ(img.at(f.to_image({1.04, 0.5})), kWhite);  // in the right margin
}

TEST(RenderPng, ColoursByClosure) {
  SquareCase sq;
  sq.input.push_back({0, 1.5});
  sq.input.push_back({1, 1.5});
  Curve open;
  open.indices = {4, 5};
  open.points = {{0, 1.5}, {1, 1.5}};
  sq.result.curves.push_back(open);
  sq.result.samples.push_back(on_curve(1, {0, 1.5}, SampleClass::terminus));
  sq.result.samples.push_back(on_curve(1, {1, 1.5}, SampleClass::terminus));
  RenderOptions o;
  o.coloring = CurveColoring::by_closure;
  const Image img = decode_png(render_to_string(sq.input, sq.result, ImageFormat::png, o));
  const RenderFrame f = render_frame(sq.input, sq.result, o);
  EXPECT_NE(curve_color(sq.result, 0, o.coloring), curve_color(sq.result, 1, o.coloring));
  EXPECT_LE(distance(img.at(f.to_image({0.5, 0})), pack(curve_color(sq.result, 0, o.coloring))), 2);
  EXPECT_LE(distance(img.at(f.to_image({0.5, 1.5})), pack(curve_color(sq.result, 1, o.coloring))), 2);
}

// Five samples on the quarter arc 0..90 degrees of the unit circle, each with the exact fit. The
// documented fit extent (neighbours' angles, extended by a quarter of the span; mirrored at a
// terminus) reaches 22.5 * 1.25 = 28.1 degrees below the first sample, no further.
struct QuarterArc {
  std::vector<Point> input;
  Result result;
  RenderOptions options;
  static Point at(double deg, double r = 1.0) {
    const double t = deg * std::numbers::pi / 180;
    return {r * std::cos(t), r * std::sin(t)};
  }
  QuarterArc() {
    Curve c;
    for (std::uint32_t i = 0; i < 5; ++i) {
      input.push_back(at(22.5 * i));
      Sample s = on_curve(0, input.back(), i == 0 || i == 4 ? SampleClass::terminus : SampleClass::curve);
      s.has_fit = true;
      s.fit_radius = 1.0;
      s.noise = 0.1;
      result.samples.push_back(s);
      c.indices.push_back(i);
      c.points.push_back(input.back());
    }
    result.curves.push_back(c);
    options.truth = {{{-1, -1}, {1, 1}}};  // only widens the frame to [-1, 1]^2
  }
};

TEST(RenderPng, FitArcsSpanTheNeighbourhoodAsDocumented) {
  QuarterArc q;
  q.options.layers = parse_layers("fits");
  const Image img = decode_png(render_to_string(q.input, q.result, ImageFormat::png, q.options));
  const RenderFrame f = render_frame(q.input, q.result, q.options);
  for (double deg : {45.0, 11.0, -20.0, 110.0}) EXPECT_NE(img.at(f.to_image(QuarterArc::at(deg))), kWhite) << deg;
  for (double deg : {-40.0, 130.0, 180.0, 270.0}) EXPECT_EQ(img.at(f.to_image(QuarterArc::at(deg))), kWhite) << deg;
  EXPECT_EQ(img.at(f.to_image(QuarterArc::at(45, 1.05))), kWhite);  // the arc is thin
}

TEST(RenderPng, NoiseBandIsRadiusPlusMinusNoise) {
  QuarterArc q;
  q.options.layers = parse_layers("noise");
  const Image img = decode_png(render_to_string(q.input, q.result, ImageFormat::png, q.options));
  const RenderFrame f = render_frame(q.input, q.result, q.options);
  for (double r : {0.93, 1.0, 1.07}) EXPECT_NE(img.at(f.to_image(QuarterArc::at(45, r))), kWhite) << r;
  for (double r : {0.85, 1.15}) EXPECT_EQ(img.at(f.to_image(QuarterArc::at(45, r))), kWhite) << r;
  EXPECT_EQ(img.at(f.to_image(QuarterArc::at(-40))), kWhite);
}

TEST(RenderPng, EveryLayerSwitchChangesTheImage) {
  const RichCase rc;
  const Image all = decode_png(render_to_string(rc.input, rc.result, ImageFormat::png, rc.options));
  const std::vector<std::pair<const char*, bool Layers::*>> layers{
      {"points", &Layers::points},     {"curves", &Layers::curves}, {"vertices", &Layers::vertices},
      {"fits", &Layers::fits},         {"noise", &Layers::noise},   {"features", &Layers::features},
      {"truth", &Layers::truth},       {"legend", &Layers::legend}, {"caption", &Layers::caption}};
  for (const auto& [name, field] : layers) {
    RenderOptions o = rc.options;
    o.layers.*field = false;
    RenderOptions with = o;
    with.layers.*field = true;
    const Image off = decode_png(render_to_string(rc.input, rc.result, ImageFormat::png, o));
    const Image on = decode_png(render_to_string(rc.input, rc.result, ImageFormat::png, with));
    EXPECT_FALSE(on == off) << "layer " << name << " made no difference";
  }
  // and the coloring switch
  RenderOptions o = rc.options;
  o.coloring = CurveColoring::by_closure;
  EXPECT_FALSE(decode_png(render_to_string(rc.input, rc.result, ImageFormat::png, o)) == all);
}

TEST(RenderPng, TruthPolylinesCloseOnlyWhenFlagged) {
  const std::vector<Point> input{{0, 0}, {1, 1}};
  RenderOptions o;
  o.layers = parse_layers("truth");
  o.truth = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  // The closing edge x = 0 is dashed: look for ink over a 20 px run of it.
  auto ink_on_closing_edge = [&](const RenderOptions& opt) {
    const Image img = decode_png(render_to_string(input, Result{}, ImageFormat::png, opt));
    const RenderFrame f = render_frame(input, Result{}, opt);
    int ink = 0;
    for (int k = 0; k < 20; ++k) ink += img.at(f.to_image({0, 0.4 + k / f.scale})) != kWhite;
    return ink;
  };
  EXPECT_EQ(ink_on_closing_edge(o), 0);
  o.truth_closed = {true};
  EXPECT_GT(ink_on_closing_edge(o), 5);
}

TEST(RenderSvg, IsWellFormedWithThePictureSize) {
  const RichCase rc;
  const std::string svg = render_to_string(rc.input, rc.result, ImageFormat::svg, rc.options);
  std::string error;
  EXPECT_EQ(check_xml(svg, error), "svg") << error;
  const RenderFrame f = render_frame(rc.input, rc.result, rc.options);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"(<svg[^>]*width="([0-9.]+)(pt|px)?\"[^>]*height="([0-9.]+))")));
  EXPECT_DOUBLE_EQ(std::stod(m[1]), f.width);
  EXPECT_DOUBLE_EQ(std::stod(m[3]), f.height);
  EXPECT_NE(svg.find("<path"), std::string::npos);
  // The checker itself rejects broken XML.
  EXPECT_EQ(check_xml("<svg><g></svg>", error), "");
  EXPECT_EQ(check_xml("<svg a=1></svg>", error), "");
}

TEST(RenderPdf, HasTheHeaderAndOnePage) {
  const RichCase rc;
  const std::string pdf = render_to_string(rc.input, rc.result, ImageFormat::pdf, rc.options);
  ASSERT_GT(pdf.size(), 100u);
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_NE(pdf.find("%%EOF", pdf.size() - 16), std::string::npos);
  const std::regex page(R"(/Type\s*/Page[^s])");
  EXPECT_EQ(std::distance(std::sregex_iterator(pdf.begin(), pdf.end(), page), std::sregex_iterator()), 1);
  EXPECT_NE(pdf.find("/Count 1"), std::string::npos);
}

TEST(RenderFile, FormatFromExtensionAndAtomicWrite) {
  const RichCase rc;
  const fs::path dir = fresh_temp_dir("file");
  for (const char* name : {"a.png", "b.SVG", "c.pdf"}) {
    render(dir / name, rc.input, rc.result, rc.options);
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  std::ifstream png(dir / "a.png", std::ios::binary);
  std::string head(8, '\0');
  png.read(head.data(), 8);
  EXPECT_EQ(head, "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);  // no leftovers
  EXPECT_THROW(render(dir / "d.jpg", rc.input, rc.result, rc.options), InvalidInput);
  EXPECT_THROW(render(dir / "missing" / "e.png", rc.input, rc.result, rc.options), IoError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
  fs::remove_all(dir);
}

TEST(RenderInput, RejectsAResultOfAnotherInput) {
  const SquareCase sq;
  const std::vector<Point> fewer{{0, 0}, {1, 0}};
  EXPECT_THROW(render_to_string(fewer, sq.result, ImageFormat::png), InvalidInput);
}

TEST(RenderInput, DrawsABarePointSetAndEmptyInput) {
  const std::vector<Point> pts{{0, 0}, {3, 1}, {1, 2}};
  const Image img = decode_png(render_to_string(pts, Result{}, ImageFormat::png));
  EXPECT_EQ(std::max(img.width, img.height), 800);
  const RenderFrame f = render_frame(pts, Result{});
  EXPECT_LE(distance(img.at(f.to_image({3, 1})), 0x1A1A1A), 8);  // a dark sample dot
  const Image empty = decode_png(render_to_string({}, Result{}, ImageFormat::png));
  EXPECT_EQ(std::max(empty.width, empty.height), 800);
}

TEST(Layers, ParseNamesAllAndErrors) {
  const Layers l = parse_layers("points, curves,fits,noise");
  EXPECT_TRUE(l.points && l.curves && l.fits && l.noise);
  EXPECT_FALSE(l.vertices || l.features || l.truth || l.legend || l.caption);
  const Layers a = parse_layers("all");
  EXPECT_TRUE(a.points && a.curves && a.vertices && a.fits && a.noise && a.features && a.truth &&
              a.legend && a.caption);
  EXPECT_EQ(parse_layers("default"), Layers{});
  Layers dv;
  dv.fits = true;
  EXPECT_EQ(parse_layers("default,fits"), dv);
  EXPECT_THROW(parse_layers("points,bogus"), InvalidInput);
  EXPECT_THROW(parse_layers(""), InvalidInput);
  EXPECT_NE(layer_names().find("noise"), std::string::npos);
}

}  // namespace
}  // namespace fitconnect
