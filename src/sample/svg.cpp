// SVG paths to polylines: a small XML scanner (elements, attributes, comments, CDATA), the
// transform attribute, and the path data grammar (SVG 1.1 §8.3) with arcs (§F.6.5).
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/geometry.h"
#include "fitconnect/sample.h"

namespace fitconnect {
namespace {

using detail::distance;
using detail::operator+;
using detail::operator-;
using detail::operator*;

/// 2D affine map x' = a x + c y + e, y' = b x + d y + f (SVG matrix order).
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;
  [[nodiscard]] Point operator()(Point p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  /// this ∘ o: apply o first.
  [[nodiscard]] Affine then(const Affine& o) const {
    return {a * o.a + c * o.b, b * o.a + d * o.b, a * o.c + c * o.d, b * o.c + d * o.d,
            a * o.e + c * o.f + e, b * o.e + d * o.f + f};
  }
};

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& why) {
  throw InvalidInput(name + ":" + std::to_string(line) + ": " + why);
}

/// Number scanner shared by transforms and path data: SVG numbers may run together ("1.5.5",
/// "-1-2", "1e-3").
class NumberReader {
 public:
  NumberReader(std::string_view s, const std::string& name, std::size_t line) : s_(s), name_(name), line_(line) {}
  void skip_separators() {
    while (pos_ < s_.size() && (std::isspace(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == ',')) ++pos_;
  }
  [[nodiscard]] bool at_end() {
    skip_separators();
    return pos_ >= s_.size();
  }
  [[nodiscard]] char peek() {
    skip_separators();
    return pos_ < s_.size() ? s_[pos_] : '\0';
  }
  [[nodiscard]] bool number_next() {
    const char c = peek();
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
  }
  char take() { return s_[pos_++]; }
  double number(const char* what) {
    skip_separators();
    const std::size_t start = pos_;
    if (pos_ < s_.size() && (s_[pos_] == '-' || s_[pos_] == '+')) ++pos_;
    bool digits = false, dot = false;
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (std::isdigit(static_cast<unsigned char>(c))) digits = true, ++pos_;
      else if (c == '.' && !dot) dot = true, ++pos_;
      else break;
    }
    if (digits && pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      std::size_t p = pos_ + 1;
      if (p < s_.size() && (s_[p] == '-' || s_[p] == '+')) ++p;
      if (p < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p]))) {
        pos_ = p;
        while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      }
    }
    if (!digits) fail(name_, line_, std::string("expected a number for ") + what + " at '" + context(start) + "'");
    const double v = std::strtod(std::string(s_.substr(start, pos_ - start)).c_str(), nullptr);
    if (!std::isfinite(v)) fail(name_, line_, std::string("number out of range for ") + what);
    return v;
  }
  /// An arc flag: a single '0' or '1', which may be followed directly by the next number.
  bool flag() {
    skip_separators();
    if (pos_ < s_.size() && (s_[pos_] == '0' || s_[pos_] == '1')) return s_[pos_++] == '1';
    fail(name_, line_, "expected an arc flag (0 or 1) at '" + context(pos_) + "'");
  }
  [[nodiscard]] std::string context(std::size_t at) const { return std::string(s_.substr(at, 20)); }
  [[nodiscard]] std::size_t pos() const { return pos_; }

 private:
  std::string_view s_;
  const std::string& name_;
  std::size_t line_;
  std::size_t pos_ = 0;
};

Affine parse_transform(std::string_view text, const std::string& name, std::size_t line) {
  Affine m;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ',')) ++i;
    if (i >= text.size()) break;
    std::size_t j = i;
    while (j < text.size() && std::isalpha(static_cast<unsigned char>(text[j]))) ++j;
    const std::string op(text.substr(i, j - i));
    const std::size_t open = text.find('(', j), close = text.find(')', j);
    if (op.empty() || open == std::string_view::npos || close == std::string_view::npos || close < open)
      fail(name, line, "malformed transform '" + std::string(text) + "'");
    NumberReader r(text.substr(open + 1, close - open - 1), name, line);
    std::vector<double> v;
    while (!r.at_end()) v.push_back(r.number("a transform argument"));
    auto need = [&](std::initializer_list<std::size_t> counts) {
      if (std::find(counts.begin(), counts.end(), v.size()) == counts.end())
        fail(name, line, "transform " + op + " has " + std::to_string(v.size()) + " arguments");
    };
    const double deg = std::numbers::pi / 180;
    Affine t;
    if (op == "matrix") {
      need({6});
      t = {v[0], v[1], v[2], v[3], v[4], v[5]};
    } else if (op == "translate") {
      need({1, 2});
      t.e = v[0], t.f = v.size() > 1 ? v[1] : 0.0;
    } else if (op == "scale") {
      need({1, 2});
      t.a = v[0], t.d = v.size() > 1 ? v[1] : v[0];
    } else if (op == "rotate") {
      need({1, 3});
      const double cs = std::cos(v[0] * deg), sn = std::sin(v[0] * deg);
      const Affine rot{cs, sn, -sn, cs, 0, 0};
      if (v.size() == 3)
        t = Affine{1, 0, 0, 1, v[1], v[2]}.then(rot).then(Affine{1, 0, 0, 1, -v[1], -v[2]});
      else
        t = rot;
    } else if (op == "skewX") {
      need({1});
      t.c = std::tan(v[0] * deg);
    } else if (op == "skewY") {
      need({1});
      t.b = std::tan(v[0] * deg);
    } else {
      fail(name, line, "unknown transform '" + op + "'");
    }
    m = m.then(t);
    i = close + 1;
  }
  return m;
}

/// One drawing primitive of a subpath, in the path's local coordinates.
struct Segment {
  enum Kind { line, quad, cubic, arc } kind = line;
  std::array<Point, 4> p{};  // line: p0 p1; quad: p0 c p1; cubic: p0 c0 c1 p1
  // arc (centre parametrisation): centre, radii, x-axis rotation, start angle, sweep
  Point c{};
  double rx = 0, ry = 0, phi = 0, theta = 0, dtheta = 0;
  [[nodiscard]] Point at(double t) const {
    const double s = 1 - t;
    switch (kind) {
      case line: return s * p[0] + t * p[1];
      case quad: return (s * s) * p[0] + (2 * s * t) * p[1] + (t * t) * p[2];
      case cubic: return (s * s * s) * p[0] + (3 * s * s * t) * p[1] + (3 * s * t * t) * p[2] + (t * t * t) * p[3];
      case arc: {
        const double a = theta + t * dtheta, cp = std::cos(phi), sp = std::sin(phi);
        const double x = rx * std::cos(a), y = ry * std::sin(a);
        return {c.x + cp * x - sp * y, c.y + sp * x + cp * y};
      }
    }
    return p[0];
  }
};

/// SVG F.6.5: endpoint to centre parametrisation; a degenerate arc becomes a line.
Segment make_arc(Point p0, double rx, double ry, double phi_deg, bool large, bool sweep, Point p1) {
  Segment s;
  rx = std::abs(rx), ry = std::abs(ry);
  if (p0 == p1 || rx == 0 || ry == 0) {
    s.kind = Segment::line;
    s.p[0] = p0, s.p[1] = p1;
    return s;
  }
  const double phi = phi_deg * std::numbers::pi / 180, cp = std::cos(phi), sp = std::sin(phi);
  const double dx = (p0.x - p1.x) / 2, dy = (p0.y - p1.y) / 2;
  const double x1 = cp * dx + sp * dy, y1 = -sp * dx + cp * dy;
  const double lambda = x1 * x1 / (rx * rx) + y1 * y1 / (ry * ry);
  if (lambda > 1) rx *= std::sqrt(lambda), ry *= std::sqrt(lambda);
  const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
  const double den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
  double k = std::sqrt(std::max(0.0, num / den));
  if (large == sweep) k = -k;
  const double cx1 = k * rx * y1 / ry, cy1 = -k * ry * x1 / rx;
  s.kind = Segment::arc;
  s.c = {cp * cx1 - sp * cy1 + (p0.x + p1.x) / 2, sp * cx1 + cp * cy1 + (p0.y + p1.y) / 2};
  s.rx = rx, s.ry = ry, s.phi = phi;
  auto angle = [](double ux, double uy, double vx, double vy) {
    return std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
  };
  s.theta = angle(1, 0, (x1 - cx1) / rx, (y1 - cy1) / ry);
  double dt = angle((x1 - cx1) / rx, (y1 - cy1) / ry, (-x1 - cx1) / rx, (-y1 - cy1) / ry);
  if (!sweep && dt > 0) dt -= 2 * std::numbers::pi;
  if (sweep && dt < 0) dt += 2 * std::numbers::pi;
  s.dtheta = dt;
  s.p[0] = p0, s.p[1] = p1;
  return s;
}

struct Subpath {
  std::vector<Segment> segments;
  bool closed = false;
};

std::vector<Subpath> parse_path_data(std::string_view d, const std::string& name, std::size_t line) {
  std::vector<Subpath> out;
  NumberReader r(d, name, line);
  Point cur{0, 0}, start{0, 0}, last_ctrl{0, 0};
  char prev = 0;  // previous command (upper case), for S/T reflection
  char cmd = 0;
  Subpath sub;
  auto flush = [&]() {
    if (!sub.segments.empty()) out.push_back(std::move(sub));
    sub = {};
  };
  auto add = [&](Segment s) {
    sub.segments.push_back(s);
  };
  while (!r.at_end()) {
    if (!r.number_next()) {
      cmd = r.take();
      if (!std::strchr("MmLlHhVvCcSsQqTtAaZz", cmd))
        fail(name, line, std::string("unknown path command '") + cmd + "'");
    } else if (cmd == 0) {
      fail(name, line, "path data must start with a command (M or m)");
    } else if (cmd == 'Z' || cmd == 'z') {
      fail(name, line, "number after Z in path data");
    }
    const bool rel = std::islower(static_cast<unsigned char>(cmd));
    const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(cmd)));
    if (prev == 0 && up != 'M') fail(name, line, "path data must start with a command (M or m)");
    const Point base = rel ? cur : Point{0, 0};
    auto pt = [&](const char* what) {
      const double x = r.number(what);
      const double y = r.number(what);
      return Point{base.x + x, base.y + y};
    };
    switch (up) {
      case 'M': {
        flush();
        cur = start = pt("moveto");
        // Implicit repeats of a moveto are linetos (SVG 1.1 §8.3.2).
        cmd = rel ? 'l' : 'L';
        break;
      }
      case 'L': {
        const Point p = pt("lineto");
        add({Segment::line, {cur, p}});
        cur = p;
        break;
      }
      case 'H': {
        const Point p{(rel ? cur.x : 0.0) + r.number("horizontal lineto"), cur.y};
        add({Segment::line, {cur, p}});
        cur = p;
        break;
      }
      case 'V': {
        const Point p{cur.x, (rel ? cur.y : 0.0) + r.number("vertical lineto")};
        add({Segment::line, {cur, p}});
        cur = p;
        break;
      }
      case 'C': {
        const Point c0 = pt("curveto"), c1 = pt("curveto"), p = pt("curveto");
        add({Segment::cubic, {cur, c0, c1, p}});
        last_ctrl = c1, cur = p;
        break;
      }
      case 'S': {
        const Point c0 = (prev == 'C' || prev == 'S') ? cur + (cur - last_ctrl) : cur;
        const Point c1 = pt("smooth curveto"), p = pt("smooth curveto");
        add({Segment::cubic, {cur, c0, c1, p}});
        last_ctrl = c1, cur = p;
        break;
      }
      case 'Q': {
        const Point c = pt("quadratic curveto"), p = pt("quadratic curveto");
        add({Segment::quad, {cur, c, p}});
        last_ctrl = c, cur = p;
        break;
      }
      case 'T': {
        const Point c = (prev == 'Q' || prev == 'T') ? cur + (cur - last_ctrl) : cur;
        const Point p = pt("smooth quadratic curveto");
        add({Segment::quad, {cur, c, p}});
        last_ctrl = c, cur = p;
        break;
      }
      case 'A': {
        const double rx = r.number("arc radius"), ry = r.number("arc radius");
        const double rot = r.number("arc rotation");
        const bool large = r.flag(), sweep = r.flag();
        const Point p = pt("arc end point");
        add(make_arc(cur, rx, ry, rot, large, sweep, p));
        cur = p;
        break;
      }
      case 'Z': {
        if (cur != start) add({Segment::line, {cur, start}});
        sub.closed = true;
        cur = start;
        flush();
        break;
      }
      default: break;
    }
    prev = up;
  }
  flush();
  return out;
}

/// Turns a subpath into a polyline in document coordinates.
Polyline discretise(const Subpath& sp, const Affine& m, double target) {
  Polyline pl;
  pl.closed = sp.closed;
  for (const Segment& s : sp.segments) {
    std::size_t n = 1;
    if (s.kind != Segment::line) {
      // Length estimate from 16 mapped points; pieces of about `target`.
      double len = 0;
      Point q = m(s.at(0));
      for (int i = 1; i <= 16; ++i) {
        const Point r = m(s.at(i / 16.0));
        len += distance(q, r), q = r;
      }
      n = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(len / target)), 16, 4096);
    }
    if (pl.points.empty()) pl.points.push_back(m(s.at(0)));
    for (std::size_t i = 1; i <= n; ++i) {
      const Point p = m(s.at(static_cast<double>(i) / static_cast<double>(n)));
      if (p != pl.points.back()) pl.points.push_back(p);
    }
  }
  return pl;
}

/// XML scanner state: line counting for messages.
struct Scanner {
  std::string_view s;
  std::size_t pos = 0;
  const std::string& name;
  [[nodiscard]] std::size_t line_at(std::size_t at) const {
    return 1 + static_cast<std::size_t>(std::count(s.begin(), s.begin() + static_cast<long>(std::min(at, s.size())), '\n'));
  }
};

struct Element {
  std::string tag;
  std::vector<std::pair<std::string, std::string>> attributes;
  bool closing = false, self_closing = false;
  std::size_t line = 0;
  [[nodiscard]] std::optional<std::string> attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return v;
    return std::nullopt;
  }
};

std::string decode_entities(std::string v) {
  static const std::pair<const char*, const char*> table[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&#10;", " "}, {"&#9;", " "}, {"&amp;", "&"}};
  for (const auto& [from, to] : table)
    for (std::size_t p; (p = v.find(from)) != std::string::npos;) v.replace(p, std::strlen(from), to);
  return v;
}

/// The next element, skipping text, comments, processing instructions, CDATA and DOCTYPE.
std::optional<Element> next_element(Scanner& sc) {
  auto& s = sc.s;
  while (true) {
    const std::size_t lt = s.find('<', sc.pos);
    if (lt == std::string_view::npos) return std::nullopt;
    auto skip_to = [&](std::string_view end, const char* what) {
      const std::size_t e = s.find(end, lt);
      if (e == std::string_view::npos) fail(sc.name, sc.line_at(lt), std::string("unterminated ") + what);
      sc.pos = e + end.size();
    };
    if (s.substr(lt, 4) == "<!--") { skip_to("-->", "comment"); continue; }
    if (s.substr(lt, 9) == "<![CDATA[") { skip_to("]]>", "CDATA section"); continue; }
    if (s.substr(lt, 2) == "<?") { skip_to("?>", "processing instruction"); continue; }
    if (s.substr(lt, 2) == "<!") {
      // DOCTYPE, possibly with an internal subset in brackets.
      std::size_t i = lt + 2;
      int depth = 0;
      while (i < s.size() && !(s[i] == '>' && depth == 0)) {
        if (s[i] == '[') ++depth;
        if (s[i] == ']') --depth;
        ++i;
      }
      if (i >= s.size()) fail(sc.name, sc.line_at(lt), "unterminated declaration");
      sc.pos = i + 1;
      continue;
    }
    Element el;
    el.line = sc.line_at(lt);
    std::size_t i = lt + 1;
    if (i < s.size() && s[i] == '/') el.closing = true, ++i;
    const std::size_t t0 = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i])) && s[i] != '>' && s[i] != '/') ++i;
    el.tag = std::string(s.substr(t0, i - t0));
    if (el.tag.empty()) fail(sc.name, el.line, "malformed tag");
    while (true) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size()) fail(sc.name, el.line, "unterminated tag <" + el.tag + ">");
      if (s[i] == '>') { ++i; break; }
      if (s[i] == '/' && i + 1 < s.size() && s[i + 1] == '>') { el.self_closing = true, i += 2; break; }
      const std::size_t k0 = i;
      while (i < s.size() && s[i] != '=' && s[i] != '>' && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      const std::string key(s.substr(k0, i - k0));
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size() || s[i] != '=')
        fail(sc.name, sc.line_at(i), "attribute '" + key + "' of <" + el.tag + "> has no value");
      ++i;
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i >= s.size() || (s[i] != '"' && s[i] != '\''))
        fail(sc.name, sc.line_at(i), "attribute '" + key + "' of <" + el.tag + "> is not quoted");
      const char q = s[i];
      const std::size_t v0 = ++i, v1 = s.find(q, v0);
      if (v1 == std::string_view::npos) fail(sc.name, sc.line_at(v0), "unterminated attribute '" + key + "'");
      el.attributes.emplace_back(key, decode_entities(std::string(s.substr(v0, v1 - v0))));
      i = v1 + 1;
    }
    sc.pos = i;
    return el;
  }
}

/// Strips an XML namespace prefix ("svg:path" -> "path").
std::string local_name(const std::string& tag) {
  const std::size_t colon = tag.find(':');
  return colon == std::string::npos ? tag : tag.substr(colon + 1);
}

}  // namespace

std::vector<Polyline> parse_svg(std::string_view text, const std::string& name) {
  Scanner sc{text, 0, name};
  struct Frame {
    std::string tag;
    Affine m;
    bool hidden;
  };
  std::vector<Frame> stack;
  struct Pending {
    std::vector<Subpath> subpaths;
    Affine m;
  };
  std::vector<Pending> paths;
  bool saw_svg = false;
  while (auto el = next_element(sc)) {
    const std::string tag = local_name(el->tag);
    if (el->closing) {
      if (stack.empty() || stack.back().tag != el->tag)
        fail(name, el->line, "closing </" + el->tag + "> does not match " +
                                 (stack.empty() ? std::string("any open element") : "<" + stack.back().tag + ">"));
      stack.pop_back();
      continue;
    }
    if (tag == "svg") saw_svg = true;
    const Affine parent = stack.empty() ? Affine{} : stack.back().m;
    const bool parent_hidden = !stack.empty() && stack.back().hidden;
    Affine m = parent;
    if (auto t = el->attribute("transform")) m = parent.then(parse_transform(*t, name, el->line));
    static const char* kHidden[] = {"defs", "clipPath", "mask", "marker", "pattern", "symbol"};
    const bool hidden = parent_hidden || std::any_of(std::begin(kHidden), std::end(kHidden),
                                                     [&](const char* h) { return tag == h; });
    if (tag == "path" && !hidden) {
      const auto d = el->attribute("d");
      if (d) paths.push_back({parse_path_data(*d, name, el->line), m});
    }
    if (!el->self_closing) stack.push_back({el->tag, m, hidden});
  }
  if (!stack.empty()) fail(name, sc.line_at(text.size()), "element <" + stack.back().tag + "> is not closed");
  if (!saw_svg) fail(name, 1, "not an SVG document (no <svg> element)");
  // Discretisation target: 1/4000 of the bounding-box diagonal of all control points.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Pending& p : paths)
    for (const Subpath& sp : p.subpaths)
      for (const Segment& s : sp.segments)
        for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
          const Point q = p.m(s.at(t));
          xmin = std::min(xmin, q.x), xmax = std::max(xmax, q.x), ymin = std::min(ymin, q.y), ymax = std::max(ymax, q.y);
        }
  const double target = std::max(std::hypot(xmax - xmin, ymax - ymin) / 4000, 1e-300);
  std::vector<Polyline> out;
  for (const Pending& p : paths)
    for (const Subpath& sp : p.subpaths) {
      Polyline pl = discretise(sp, p.m, target);
      if (pl.points.size() < 2) continue;
      // Returning to the start closes a subpath even without Z.
      if (pl.points.size() > 2 && distance(pl.points.front(), pl.points.back()) <= 1e-9 * target * 4000) {
        pl.points.pop_back();
        pl.closed = true;
      } else if (pl.closed && pl.points.size() > 1 && pl.points.back() == pl.points.front()) {
        pl.points.pop_back();
      }
      if (pl.points.size() < 2) continue;
      out.push_back(std::move(pl));
    }
  if (out.empty()) fail(name, 1, "no path with a visible segment");
  return out;
}

std::vector<Polyline> read_svg(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open SVG file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path.string() + ": read error");
  return parse_svg(ss.str(), path.string());
}

}  // namespace fitconnect
