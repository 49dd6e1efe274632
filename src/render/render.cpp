// The cairo renderer: one drawing routine (draw_scene) for every output format; the formats differ
// only in the cairo surface they draw on. The options and names without cairo: options.cpp.
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include "fitconnect/render.h"

namespace fitconnect {
namespace {

constexpr double kPi = std::numbers::pi;

// A palette without grey (grey means "removed"), in the spirit of matplotlib's tab10.
constexpr std::array<Rgb, 9> kPalette{{{0.122, 0.467, 0.706},
                                       {1.000, 0.498, 0.055},
                                       {0.173, 0.627, 0.173},
                                       {0.839, 0.153, 0.157},
                                       {0.580, 0.404, 0.741},
                                       {0.549, 0.337, 0.294},
                                       {0.890, 0.467, 0.761},
                                       {0.737, 0.741, 0.133},
                                       {0.090, 0.745, 0.812}}};
constexpr Rgb kClosed{0.122, 0.467, 0.706};
constexpr Rgb kOpen{1.000, 0.498, 0.055};
constexpr Rgb kSample{0.10, 0.10, 0.10};
constexpr Rgb kRemoved{0.68, 0.68, 0.68};
constexpr Rgb kFit{0.72, 0.16, 0.58};
constexpr Rgb kTerminus{0.85, 0.08, 0.08};
constexpr Rgb kCorner{0.05, 0.05, 0.05};
constexpr Rgb kTruth{0.20, 0.70, 0.30};
constexpr Rgb kText{0.10, 0.10, 0.10};

struct CairoDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using CairoPtr = std::unique_ptr<cairo_t, CairoDeleter>;
using SurfacePtr = std::unique_ptr<cairo_surface_t, CairoDeleter>;

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InternalError(std::string("cairo failed while ") + what + ": " +
                        cairo_status_to_string(status));
}

void set_color(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

Point sub(Point a, Point b) { return {a.x - b.x, a.y - b.y}; }
double dot(Point a, Point b) { return a.x * b.x + a.y * b.y; }

/// Angle difference wrapped into (-pi, pi].
double wrap_angle(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}

void validate_options(const RenderOptions& o) {
  if (o.size < 16 || o.size > 20000)
    throw InvalidInput("render size " + std::to_string(o.size) + " is outside [16, 20000]");
  if (!(o.margin >= 0.0 && o.margin < 0.4))
    throw InvalidInput("render margin " + std::to_string(o.margin) + " is outside [0, 0.4)");
  if (!(o.fit_arc_extend >= 0.0 && o.fit_arc_extend <= 10.0))
    throw InvalidInput("fit_arc_extend must be in [0, 10]");
}

void validate_result(std::span<const Point> input, const Result& r) {
  if (!r.samples.empty() && r.samples.size() != input.size())
    throw InvalidInput("the result has " + std::to_string(r.samples.size()) +
                       " samples but the input has " + std::to_string(input.size()) +
                       " points: was it computed from this input?");
  for (std::size_t c = 0; c < r.curves.size(); ++c) {
    const Curve& curve = r.curves[c];
    for (std::uint32_t i : curve.indices)
      if (i >= input.size())
        throw InvalidInput("curve " + std::to_string(c) + " refers to sample " + std::to_string(i) +
                           " but the input has " + std::to_string(input.size()) + " points");
    if (!curve.points.empty() && curve.points.size() != curve.indices.size())
      throw InvalidInput("curve " + std::to_string(c) + " has " +
                         std::to_string(curve.points.size()) + " points for " +
                         std::to_string(curve.indices.size()) + " indices");
  }
}

/// Output position of vertex k of a curve: its own points when present, else the sample's.
Point vertex_position(std::span<const Point> input, const Result& r, const Curve& c, std::size_t k) {
  if (!c.points.empty()) return c.points[k];
  const std::uint32_t i = c.indices[k];
  return r.samples.empty() ? input[i] : r.samples[i].position;
}

/// Sizes that scale with the picture: 1 at the default 800.
double unit(const RenderOptions& o) { return std::max(0.6, o.size / 800.0); }
double font_size(const RenderOptions& o) { return std::clamp(o.size / 62.0, 7.0, 24.0); }
double caption_strip(const RenderOptions& o) {
  return o.layers.caption ? 2.0 * font_size(o) : 0.0;
}

std::string format_seconds(double s) {
  char buf[64];
  if (s < 1.0)
    std::snprintf(buf, sizeof buf, "%.2f ms", s * 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

std::string caption_text(std::span<const Point> input, const Result& r, const RenderOptions& o) {
  std::string t = o.caption;
  auto add = [&](const std::string& part) {
    if (!t.empty()) t += "  \u00b7  ";
    t += part;
  };
  add(std::to_string(input.size()) + " points");
  if (r.samples.empty() && r.curves.empty()) return t;
  std::size_t closed = 0, vertices = 0;
  for (const Curve& c : r.curves) closed += c.closed, vertices += c.indices.size();
  add(std::to_string(r.curves.size()) + (r.curves.size() == 1 ? " curve (" : " curves (") +
      std::to_string(closed) + " closed, " + std::to_string(r.curves.size() - closed) + " open)");
  add(std::to_string(vertices) + " vertices");
  if (!r.samples.empty()) add(std::to_string(r.removed().size()) + " removed");
  std::string run = r.stats.method;
  if (r.stats.seconds > 0) {
    if (!run.empty()) run += ' ';
    run += format_seconds(r.stats.seconds);
  }
  if (!run.empty()) add(run);
  return t;
}

// ---- the drawing ------------------------------------------------------------------------------

struct Scene;
using Symbol = void (*)(cairo_t*, const Scene&, Point, double);

/// One legend row: a symbol drawn at a point (with a width to use) and its label.
struct LegendEntry {
  std::string label;
  Symbol symbol;
};

/// Where everything goes: the data frame and the legend box (image coordinates).
struct Layout {
  RenderFrame frame;
  std::vector<LegendEntry> legend;  // empty: no legend
  Point legend_at;
  double legend_w = 0.0, legend_h = 0.0;
};

struct Scene {
  std::span<const Point> input;
  const Result& result;
  const RenderOptions& options;
  Layout layout;
  RenderFrame frame;
  double u = 1.0;  // line-width unit
};

void dot(cairo_t* cr, Point q, double radius) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, q.x, q.y, radius, 0, 2 * kPi);
}

void move_to(cairo_t* cr, Point q) { cairo_move_to(cr, q.x, q.y); }
void line_to(cairo_t* cr, Point q) { cairo_line_to(cr, q.x, q.y); }

void square_marker(cairo_t* cr, Point q, double h) { cairo_rectangle(cr, q.x - h, q.y - h, 2 * h, 2 * h); }
void diamond_marker(cairo_t* cr, Point q, double h) {
  cairo_move_to(cr, q.x, q.y - h);
  cairo_line_to(cr, q.x + h, q.y);
  cairo_line_to(cr, q.x, q.y + h);
  cairo_line_to(cr, q.x - h, q.y);
  cairo_close_path(cr);
}

/// The drawable extent of one vertex's fit (see render.h): an arc (angles in data space, around
/// the centre) or a segment of the fitted line.
struct FitShape {
  bool line = false;
  Point center;           // arc: circle centre; line: the foot point
  double radius = 0.0;    // arc only
  double lo = 0.0, hi = 0.0;  // arc: absolute angles; line: offsets along `tangent`
  Point tangent;          // line only
  Point normal;           // line only
  double noise = 0.0;
};

/// Relative extent [lo, hi] covering 0 (the vertex) and the neighbour offsets, extended.
std::pair<double, double> span_of(double self, const std::vector<double>& nbrs, double extend) {
  double lo = self, hi = self;
  if (nbrs.size() == 1) {  // a terminus: mirror the one neighbour to the other side
    const double d = std::abs(nbrs[0] - self);
    lo = self - d, hi = self + d;
  } else {
    for (double v : nbrs) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  const double e = (hi - lo) * extend;
  return {lo - e, hi + e};
}

std::optional<FitShape> fit_shape(const Scene& s, const Curve& curve, std::size_t k) {
  const Sample& smp = s.result.samples[curve.indices[k]];
  if (!smp.has_fit) return std::nullopt;
  const Point p = vertex_position(s.input, s.result, curve, k);
  std::vector<Point> nbrs;
  const std::size_t n = curve.indices.size();
  if (k > 0 || curve.closed) nbrs.push_back(vertex_position(s.input, s.result, curve, (k + n - 1) % n));
  if (k + 1 < n || curve.closed) nbrs.push_back(vertex_position(s.input, s.result, curve, (k + 1) % n));
  if (n < 2) nbrs.clear();
  if (curve.closed && n == 2) nbrs.pop_back();
  FitShape f;
  f.noise = std::isfinite(smp.noise) ? std::max(0.0, smp.noise) : 0.0;
  const double extend = s.options.fit_arc_extend;
  // Beyond ~1e5 px of radius an arc is indistinguishable from its tangent, and cairo's arc
  // approximation loses precision: draw such fits as lines.
  const bool huge = smp.fit_radius * s.frame.scale > 1e5;
  if (!smp.fit_is_line && smp.fit_radius > 0 && std::isfinite(smp.fit_radius) && !huge) {
    f.center = smp.fit_center;
    f.radius = smp.fit_radius;
    const Point d = sub(p, f.center);
    const double th = std::atan2(d.y, d.x);
    std::vector<double> rel;
    for (Point q : nbrs) {
      const Point e = sub(q, f.center);
      rel.push_back(wrap_angle(std::atan2(e.y, e.x) - th));
    }
    auto [lo, hi] = span_of(0.0, rel, extend);
    if (hi - lo <= 0) {  // no neighbour: a short arc of 12 px
      const double a = 6.0 * s.u / (f.radius * s.frame.scale);
      lo = -a, hi = a;
    }
    if (hi - lo > 2 * kPi) lo = -kPi, hi = kPi;
    f.lo = th + lo, f.hi = th + hi;
    return f;
  }
  f.line = true;
  Point nrm = smp.normal;
  double len = std::hypot(nrm.x, nrm.y);
  if (!(len > 0) && !nbrs.empty()) {  // no normal recorded: take the chord's perpendicular
    const Point c = sub(nbrs.back(), nbrs.front().x == p.x && nbrs.front().y == p.y ? p : nbrs.front());
    nrm = {-c.y, c.x}, len = std::hypot(nrm.x, nrm.y);
  }
  if (!(len > 0)) return std::nullopt;
  f.normal = {nrm.x / len, nrm.y / len};
  f.tangent = {-f.normal.y, f.normal.x};
  f.center = smp.fit_is_line ? smp.fit_center : p;
  std::vector<double> rel;
  for (Point q : nbrs) rel.push_back(dot(sub(q, f.center), f.tangent));
  auto [lo, hi] = span_of(dot(sub(p, f.center), f.tangent), rel, extend);
  if (hi - lo <= 0) lo -= 6.0 * s.u / s.frame.scale, hi += 6.0 * s.u / s.frame.scale;
  f.lo = lo, f.hi = hi;
  return f;
}

Point along(const FitShape& f, double t, double offset) {
  return {f.center.x + t * f.tangent.x + offset * f.normal.x,
          f.center.y + t * f.tangent.y + offset * f.normal.y};
}

/// Adds the fit's arc (or segment) to the path, at radius offset `offset` (data units).
void fit_path(cairo_t* cr, const Scene& s, const FitShape& f, double offset, bool reverse) {
  const RenderFrame& fr = s.frame;
  if (f.line) {
    const Point a = fr.to_image(along(f, reverse ? f.hi : f.lo, offset));
    const Point b = fr.to_image(along(f, reverse ? f.lo : f.hi, offset));
    if (reverse) line_to(cr, a); else move_to(cr, a);
    line_to(cr, b);
    return;
  }
  // y is flipped: data angle t is image angle -t, and cairo_arc runs with increasing image angle.
  const Point c = fr.to_image(f.center);
  const double r = std::max(0.0, f.radius + offset) * fr.scale;
  if (reverse)
    cairo_arc(cr, c.x, c.y, r, -f.hi, -f.lo);  // data angle hi -> lo
  else
    cairo_arc_negative(cr, c.x, c.y, r, -f.lo, -f.hi);  // data angle lo -> hi
}

template <class Fn>
void for_each_fit(const Scene& s, Fn&& fn) {
  if (s.result.samples.empty()) return;
  for (const Curve& curve : s.result.curves)
    for (std::size_t k = 0; k < curve.indices.size(); ++k)
      if (auto f = fit_shape(s, curve, k)) fn(*f);
}

void draw_truth(cairo_t* cr, const Scene& s) {
  const double dash[] = {6.0 * s.u, 4.0 * s.u};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_line_width(cr, 1.5 * s.u);
  set_color(cr, kTruth, 0.9);
  const auto& truth = s.options.truth;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const std::vector<Point>& pl = truth[t];
    if (pl.empty()) continue;
    move_to(cr, s.frame.to_image(pl[0]));
    for (std::size_t i = 1; i < pl.size(); ++i) line_to(cr, s.frame.to_image(pl[i]));
    if (t < s.options.truth_closed.size() && s.options.truth_closed[t]) cairo_close_path(cr);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
}

void draw_noise(cairo_t* cr, const Scene& s) {
  // One fill of all bands: every band runs counter-clockwise (in data space), so the nonzero
  // winding rule fills their union evenly instead of darkening where neighbours' bands overlap.
  set_color(cr, kFit, 0.18);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_new_path(cr);
  for_each_fit(s, [&](const FitShape& f) {
    if (!(f.noise > 0)) return;
    cairo_new_sub_path(cr);
    fit_path(cr, s, f, f.noise, false);
    fit_path(cr, s, f, -f.noise, true);
    cairo_close_path(cr);
  });
  cairo_fill(cr);
}

void draw_fits(cairo_t* cr, const Scene& s) {
  set_color(cr, kFit, 0.75);
  cairo_set_line_width(cr, 1.0 * s.u);
  for_each_fit(s, [&](const FitShape& f) {
    cairo_new_path(cr);
    fit_path(cr, s, f, 0.0, false);
    cairo_stroke(cr);
  });
}

void draw_curves(cairo_t* cr, const Scene& s) {
  cairo_set_line_width(cr, 2.0 * s.u);
  const auto& curves = s.result.curves;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Curve& curve = curves[c];
    if (curve.indices.size() < 2) continue;
    set_color(cr, curve_color(s.result, c, s.options.coloring));
    move_to(cr, s.frame.to_image(vertex_position(s.input, s.result, curve, 0)));
    for (std::size_t k = 1; k < curve.indices.size(); ++k)
      line_to(cr, s.frame.to_image(vertex_position(s.input, s.result, curve, k)));
    if (curve.closed) cairo_close_path(cr);
    cairo_stroke(cr);
  }
}

void draw_points(cairo_t* cr, const Scene& s) {
  const double r = 1.7 * s.u;
  const auto& smp = s.result.samples;
  auto removed = [&](std::size_t i) { return !smp.empty() && smp[i].kind == SampleClass::removed; };
  // Two batches (one fill each) keep the SVG and PDF small.
  for (int pass = 0; pass < 2; ++pass) {
    set_color(cr, pass == 0 ? kRemoved : kSample);
    for (std::size_t i = 0; i < s.input.size(); ++i)
      if (removed(i) == (pass == 0)) dot(cr, s.frame.to_image(s.input[i]), r);
    cairo_fill(cr);
  }
}

void draw_vertices(cairo_t* cr, const Scene& s) {
  const auto& curves = s.result.curves;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const Curve& curve = curves[c];
    for (std::size_t k = 0; k < curve.indices.size(); ++k)
      dot(cr, s.frame.to_image(vertex_position(s.input, s.result, curve, k)), 2.6 * s.u);
    set_color(cr, curve_color(s.result, c, s.options.coloring));
    cairo_fill_preserve(cr);
    set_color(cr, kSample);
    cairo_set_line_width(cr, 0.6 * s.u);
    cairo_stroke(cr);
  }
}

void draw_features(cairo_t* cr, const Scene& s) {
  if (s.result.samples.empty()) return;
  cairo_set_line_width(cr, 1.5 * s.u);
  for (SampleClass kind : {SampleClass::terminus, SampleClass::corner}) {
    for (const Curve& curve : s.result.curves)
      for (std::size_t k = 0; k < curve.indices.size(); ++k)
        if (s.result.samples[curve.indices[k]].kind == kind) {
          const Point q = s.frame.to_image(vertex_position(s.input, s.result, curve, k));
          if (kind == SampleClass::terminus)
            square_marker(cr, q, 4.5 * s.u);
          else
            diamond_marker(cr, q, 5.5 * s.u);
        }
    set_color(cr, kind == SampleClass::terminus ? kTerminus : kCorner);
    cairo_stroke(cr);
  }
}

bool has_kind(const Result& r, SampleClass kind) {
  return std::any_of(r.samples.begin(), r.samples.end(), [&](const Sample& x) { return x.kind == kind; });
}

bool has_fits(const Result& r) {
  return std::any_of(r.samples.begin(), r.samples.end(),
                     [](const Sample& x) { return x.has_fit && x.kind != SampleClass::removed; });
}

std::vector<LegendEntry> legend_entries(const Result& r, const RenderOptions& o) {
  const Layers& L = o.layers;
  std::vector<LegendEntry> entries;
  if (!L.legend) return entries;
  if (L.points) {
    entries.push_back({"input sample", [](cairo_t* g, const Scene& sc, Point q, double) {
                         set_color(g, kSample), dot(g, q, 1.7 * sc.u), cairo_fill(g);
                       }});
    if (has_kind(r, SampleClass::removed))
      entries.push_back({"removed sample", [](cairo_t* g, const Scene& sc, Point q, double) {
                           set_color(g, kRemoved), dot(g, q, 1.7 * sc.u), cairo_fill(g);
                         }});
  }
  if (L.curves && !r.curves.empty()) {
    if (o.coloring == CurveColoring::by_closure) {
      entries.push_back({"closed curve", [](cairo_t* g, const Scene& sc, Point q, double w) {
                           cairo_set_line_width(g, 2 * sc.u), set_color(g, kClosed);
                           cairo_move_to(g, q.x - w / 2, q.y), cairo_line_to(g, q.x + w / 2, q.y);
                           cairo_stroke(g);
                         }});
      entries.push_back({"open curve", [](cairo_t* g, const Scene& sc, Point q, double w) {
                           cairo_set_line_width(g, 2 * sc.u), set_color(g, kOpen);
                           cairo_move_to(g, q.x - w / 2, q.y), cairo_line_to(g, q.x + w / 2, q.y);
                           cairo_stroke(g);
                         }});
    } else {
      entries.push_back({r.curves.size() == 1 ? "curve" : "curves (a colour each)",
                         [](cairo_t* g, const Scene& sc, Point q, double w) {
                           cairo_set_line_width(g, 2 * sc.u);
                           const int n = static_cast<int>(std::min<std::size_t>(3, sc.result.curves.size()));
                           for (int i = 0; i < n; ++i) {
                             set_color(g, kPalette[i]);
                             cairo_move_to(g, q.x - w / 2 + w * i / n, q.y);
                             cairo_line_to(g, q.x - w / 2 + w * (i + 1) / n, q.y);
                             cairo_stroke(g);
                           }
                         }});
    }
  }
  if (L.vertices && !r.curves.empty())
    entries.push_back({"output vertex", [](cairo_t* g, const Scene& sc, Point q, double) {
                         dot(g, q, 2.6 * sc.u), set_color(g, kPalette[0]), cairo_fill_preserve(g);
                         set_color(g, kSample), cairo_set_line_width(g, 0.6 * sc.u), cairo_stroke(g);
                       }});
  if (L.fits && has_fits(r))
    entries.push_back({"circle fit", [](cairo_t* g, const Scene& sc, Point q, double w) {
                         set_color(g, kFit, 0.75), cairo_set_line_width(g, sc.u);
                         cairo_arc(g, q.x, q.y + w, w * 1.1, -kPi / 2 - 0.45, -kPi / 2 + 0.45);
                         cairo_stroke(g);
                       }});
  if (L.noise && has_fits(r))
    entries.push_back({"noise extent", [](cairo_t* g, const Scene& sc, Point q, double w) {
                         set_color(g, kFit, 0.25);
                         cairo_rectangle(g, q.x - w / 2, q.y - 3 * sc.u, w, 6 * sc.u), cairo_fill(g);
                       }});
  if (L.features && has_kind(r, SampleClass::terminus))
    entries.push_back({"terminus", [](cairo_t* g, const Scene& sc, Point q, double) {
                         cairo_set_line_width(g, 1.5 * sc.u), square_marker(g, q, 4.5 * sc.u);
                         set_color(g, kTerminus), cairo_stroke(g);
                       }});
  if (L.features && has_kind(r, SampleClass::corner))
    entries.push_back({"sharp corner", [](cairo_t* g, const Scene& sc, Point q, double) {
                         cairo_set_line_width(g, 1.5 * sc.u), diamond_marker(g, q, 5.5 * sc.u);
                         set_color(g, kCorner), cairo_stroke(g);
                       }});
  if (L.truth && !o.truth.empty())
    entries.push_back({"ground truth", [](cairo_t* g, const Scene& sc, Point q, double w) {
                         const double dash[] = {6.0 * sc.u, 4.0 * sc.u};
                         cairo_set_dash(g, dash, 2, 0), cairo_set_line_width(g, 1.5 * sc.u);
                         set_color(g, kTruth), cairo_move_to(g, q.x - w / 2, q.y);
                         cairo_line_to(g, q.x + w / 2, q.y), cairo_stroke(g);
                         cairo_set_dash(g, nullptr, 0, 0);
                       }});
  return entries;
}

void draw_legend(cairo_t* cr, const Scene& s) {
  const Layout& lay = s.layout;
  if (lay.legend.empty()) return;
  const double fs = font_size(s.options), pad = 0.5 * fs, row = 1.35 * fs, sym_w = 2.0 * fs;
  const double x = lay.legend_at.x, y = lay.legend_at.y;
  cairo_rectangle(cr, x, y, lay.legend_w, lay.legend_h);
  set_color(cr, kRenderBackground, 0.85);
  cairo_fill_preserve(cr);
  set_color(cr, {0.75, 0.75, 0.75});
  cairo_set_line_width(cr, 0.8 * s.u);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, fs);
  for (std::size_t i = 0; i < lay.legend.size(); ++i) {
    const double cy = y + pad + row * (static_cast<double>(i) + 0.5);
    cairo_save(cr);
    lay.legend[i].symbol(cr, s, {x + pad + sym_w / 2, cy}, sym_w);
    cairo_restore(cr);
    set_color(cr, kText);
    cairo_move_to(cr, x + 2 * pad + sym_w, cy + 0.35 * fs);
    cairo_show_text(cr, lay.legend[i].label.c_str());
  }
}

void draw_caption(cairo_t* cr, const Scene& s) {
  const double fs = font_size(s.options);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, fs);
  const std::string text = caption_text(s.input, s.result, s.options);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  const double room = s.frame.width - 1.0 * fs;
  if (ext.x_advance > room) cairo_set_font_size(cr, fs * room / ext.x_advance);  // shrink to fit
  set_color(cr, kText);
  cairo_move_to(cr, 0.5 * fs, s.frame.height - 0.6 * fs);
  cairo_show_text(cr, text.c_str());
}

void draw_scene(cairo_t* cr, const Scene& s) {
  const Layers& L = s.options.layers;
  set_color(cr, kRenderBackground);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // Bottom to top: context first, then the result, then the markers that must stay visible.
  if (L.truth) draw_truth(cr, s);
  if (L.noise) draw_noise(cr, s);
  if (L.fits) draw_fits(cr, s);
  if (L.points) draw_points(cr, s);  // under the curves: dense samples would hide them
  if (L.curves) draw_curves(cr, s);
  if (L.vertices) draw_vertices(cr, s);
  if (L.features) draw_features(cr, s);
  if (L.legend) draw_legend(cr, s);
  if (L.caption) draw_caption(cr, s);
  check(cairo_status(cr), "drawing");
}

}  // namespace

Rgb curve_color(const Result& result, std::size_t curve, CurveColoring coloring) {
  if (coloring == CurveColoring::by_closure)
    return curve < result.curves.size() && result.curves[curve].closed ? kClosed : kOpen;
  return kPalette[curve % kPalette.size()];
}

namespace {

/// The frame before any room is made for the legend.
RenderFrame base_frame(std::span<const Point> input, const Result& result,
                       const RenderOptions& options) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  auto grow = [&](Point p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  };
  for (Point p : input) grow(p);
  for (const Curve& c : result.curves)
    for (Point p : c.points) grow(p);
  for (const std::vector<Point>& pl : options.truth)
    for (Point p : pl) grow(p);
  if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // nothing to draw: any frame
  double w = x1 - x0, h = y1 - y0;
  if (w == 0 && h == 0) x0 -= 0.5, x1 += 0.5, y0 -= 0.5, y1 += 0.5, w = h = 1;

  const double size = options.size, m = options.margin * size, strip = caption_strip(options);
  const double avail_w = size - 2 * m, avail_h = size - 2 * m - strip;
  double scale = std::min(w > 0 ? avail_w / w : INFINITY, h > 0 ? avail_h / h : INFINITY);
  // A floor on each side so that a thin shape still leaves room for the legend and caption.
  const double min_w = options.layers.caption ? 0.6 * size : 0.25 * size, min_h = 0.25 * size;
  RenderFrame f;
  f.scale = scale;
  f.width = static_cast<int>(std::min(size, std::max(min_w, std::round(w * scale + 2 * m))));
  f.height = static_cast<int>(std::min(size, std::max(min_h, std::round(h * scale + 2 * m + strip))));
  // Centre the data in the drawing area (the picture minus the caption strip).
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  f.x0 = 0.5 * f.width - scale * cx;
  f.y0 = 0.5 * (f.height - strip) + scale * cy;
  return f;
}

/// The frame plus the legend box: in the corner that hides the fewest samples and vertices; when
/// every corner would hide some, in a strip added below (wide pictures) or to the right (tall
/// ones) as long as the longer side stays within `size`.
Layout make_layout(std::span<const Point> input, const Result& result, const RenderOptions& o) {
  validate_options(o);
  Layout lay;
  lay.frame = base_frame(input, result, o);
  lay.legend = legend_entries(result, o);
  if (lay.legend.empty()) return lay;
  // Text extents from a scratch surface: the toy font metrics do not depend on the output format.
  SurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1));
  CairoPtr cr(cairo_create(scratch.get()));
  const double fs = font_size(o), u = unit(o);
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr.get(), fs);
  double text_w = 0;
  for (const LegendEntry& e : lay.legend) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr.get(), e.label.c_str(), &ext);
    text_w = std::max(text_w, ext.x_advance);
  }
  const double pad = 0.5 * fs, row = 1.35 * fs, sym_w = 2.0 * fs;
  const double w = std::ceil(pad * 3 + sym_w + text_w);
  const double h = std::ceil(pad * 2 + row * static_cast<double>(lay.legend.size()));
  lay.legend_w = w, lay.legend_h = h;
  RenderFrame& f = lay.frame;
  const double gap = std::round(4 * u), strip = caption_strip(o);
  const double bottom = f.height - strip - gap - h, right = f.width - gap - w;
  const std::array<Point, 4> corners{{{gap, gap}, {right, gap}, {gap, bottom}, {right, bottom}}};
  std::array<std::size_t, 4> hidden{};
  auto count = [&](Point p) {
    const Point q = f.to_image(p);
    for (std::size_t c = 0; c < 4; ++c)
      hidden[c] += q.x >= corners[c].x - gap && q.x <= corners[c].x + w + gap &&
                   q.y >= corners[c].y - gap && q.y <= corners[c].y + h + gap;
  };
  for (Point p : input) count(p);
  for (const Curve& c : result.curves)
    for (std::size_t k = 0; k < c.indices.size(); ++k) count(vertex_position(input, result, c, k));
  const auto best = std::min_element(hidden.begin(), hidden.end()) - hidden.begin();
  lay.legend_at = corners[best];
  if (hidden[best] == 0) return lay;
  if (f.width >= f.height && f.height + h + gap <= o.size) {
    f.height += static_cast<int>(h + gap);  // data stays where it was: y0 is unchanged
    lay.legend_at = {gap, f.height - strip - gap - h};
  } else if (f.height > f.width && f.width + w + gap <= o.size) {
    f.width += static_cast<int>(w + gap);
    lay.legend_at = {f.width - gap - w, gap};
  }
  return lay;
}

}  // namespace

RenderFrame render_frame(std::span<const Point> input, const Result& result,
                         const RenderOptions& options) {
  return make_layout(input, result, options).frame;
}

std::string render_to_string(std::span<const Point> input, const Result& result, ImageFormat format,
                             const RenderOptions& options) {
  validate_result(input, result);
  Layout layout = make_layout(input, result, options);
  const RenderFrame frame = layout.frame;
  Scene scene{input, result, options, std::move(layout), frame, unit(options)};
  const double w = scene.frame.width, h = scene.frame.height;
  std::string bytes;
  SurfacePtr surface;
  switch (format) {
    case ImageFormat::png:
      surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, scene.frame.width, scene.frame.height));
      break;
    case ImageFormat::svg:
      surface.reset(cairo_svg_surface_create_for_stream(append_to_string, &bytes, w, h));
      break;
    case ImageFormat::pdf:
      surface.reset(cairo_pdf_surface_create_for_stream(append_to_string, &bytes, w, h));
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "fitconnect");
      break;
  }
  check(cairo_surface_status(surface.get()), "creating the surface");
  {
    CairoPtr cr(cairo_create(surface.get()));
    draw_scene(cr.get(), scene);
  }
  if (format == ImageFormat::png)
    check(cairo_surface_write_to_png_stream(surface.get(), append_to_string, &bytes), "encoding PNG");
  cairo_surface_finish(surface.get());  // vector surfaces write their trailer here
  check(cairo_surface_status(surface.get()), "finishing the output");
  return bytes;
}

void render(const std::filesystem::path& path, std::span<const Point> input, const Result& result,
            const RenderOptions& options) {
  const std::string bytes = render_to_string(input, result, image_format_from_path(path), options);
  // Written completely or not at all: a temporary sibling, renamed over the target at the end.
  static std::atomic<unsigned> counter{0};
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  std::filesystem::path tmp = path;
  tmp += ".tmp" + std::to_string(stamp) + "_" + std::to_string(counter++) + "_" +
         std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()) % 100000);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path.string() + ": cannot create the file (does the folder exist?)");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw IoError(path.string() + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError(path.string() + ": cannot write the file: " + ec.message());
  }
}

}  // namespace fitconnect
