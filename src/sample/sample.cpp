// Shapes, local feature size, sampling and noise (ALGORITHM.md §8).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/geometry.h"
#include "fitconnect/sample.h"
#include "metrics/segment_index.h"

namespace fitconnect {
namespace {

using detail::distance;
using detail::dot;
using detail::norm;
using detail::operator+;
using detail::operator-;
using detail::operator*;
constexpr double kPi = std::numbers::pi;
constexpr std::size_t kDense = 4096;  // points per smooth analytic curve

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void require(bool ok, const std::string& why) {
  if (!ok) throw InvalidInput("sample: " + why);
}

Polyline parametric(std::size_t n, bool closed, auto&& f) {
  Polyline p;
  p.closed = closed;
  const std::size_t m = closed ? n : n + 1;
  for (std::size_t i = 0; i < m; ++i) p.points.push_back(f(static_cast<double>(i) / static_cast<double>(n)));
  return p;
}

/// A closed polygon through `corners`, each side split into pieces of about `h`, corners kept.
Polyline polygon(const std::vector<Point>& corners, double h) {
  Polyline p;
  p.closed = true;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Point a = corners[i], b = corners[(i + 1) % corners.size()];
    const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(distance(a, b) / h)));
    for (std::size_t j = 0; j < n; ++j) p.points.push_back(a + (static_cast<double>(j) / static_cast<double>(n)) * (b - a));
  }
  return p;
}

/// Cumulative arc length at each vertex; the last entry (one past for closed) is the length.
std::vector<double> arc_lengths(const Polyline& l) {
  std::vector<double> s{0.0};
  const std::size_t n = l.points.size();
  const std::size_t m = l.closed ? n : n - 1;
  for (std::size_t e = 0; e < m; ++e) s.push_back(s.back() + distance(l.points[e], l.points[(e + 1) % n]));
  return s;
}

/// A polyline evaluated by arc length.
struct ArcParam {
  const Polyline* line;
  std::vector<double> s;
  explicit ArcParam(const Polyline& l) : line(&l), s(arc_lengths(l)) {}
  [[nodiscard]] double length() const { return s.back(); }
  /// Edge index and fraction at arc length t (wrapped for closed curves, clamped for open).
  [[nodiscard]] std::pair<std::size_t, double> locate(double t) const {
    const double len = length();
    if (line->closed) t = std::fmod(std::fmod(t, len) + len, len);
    else t = std::clamp(t, 0.0, len);
    std::size_t e = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), t) - s.begin());
    e = std::clamp<std::size_t>(e, 1, s.size() - 1) - 1;
    const double el = s[e + 1] - s[e];
    return {e, el > 0 ? (t - s[e]) / el : 0.0};
  }
  [[nodiscard]] Point at(double t) const {
    const auto [e, f] = locate(t);
    const auto& p = line->points;
    return p[e] + f * (p[(e + 1) % p.size()] - p[e]);
  }
  /// Linear interpolation of per-vertex values.
  [[nodiscard]] double value(const std::vector<double>& v, double t) const {
    const auto [e, f] = locate(t);
    return v[e] + f * (v[(e + 1) % v.size()] - v[e]);
  }
};

struct Box {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  void add(Point p) { xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y); }
  [[nodiscard]] double diag() const { return std::hypot(xmax - xmin, ymax - ymin); }
};
Box bounds(std::span<const Polyline> curves) {
  Box b;
  for (const auto& c : curves)
    for (Point p : c.points) b.add(p);
  return b;
}

}  // namespace

std::string to_string(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::circle: return "circle";
    case ShapeKind::ellipse: return "ellipse";
    case ShapeKind::rectangle: return "rectangle";
    case ShapeKind::rhombus: return "rhombus";
    case ShapeKind::sine: return "sine";
    case ShapeKind::spiral: return "spiral";
    case ShapeKind::svg: return "svg";
    case ShapeKind::polyline: return "polyline";
  }
  return "unknown";
}

ShapeKind parse_shape(const std::string& name) {
  for (ShapeKind k : {ShapeKind::circle, ShapeKind::ellipse, ShapeKind::rectangle, ShapeKind::rhombus,
                      ShapeKind::sine, ShapeKind::spiral, ShapeKind::svg, ShapeKind::polyline})
    if (to_string(k) == name) return k;
  throw InvalidInput("unknown shape '" + name +
                     "' (expected circle, ellipse, rectangle, rhombus, sine, spiral, svg or polyline)");
}

GroundTruth make_shape(const ShapeSpec& spec) {
  GroundTruth g;
  const Point c = spec.center;
  auto positive = [](double v, const char* what) { require(v > 0 && std::isfinite(v), std::string(what) + " must be positive"); };
  switch (spec.kind) {
    case ShapeKind::circle:
      positive(spec.radius, "radius");
      g.curves.push_back(parametric(kDense, true, [&](double t) {
        return Point{c.x + spec.radius * std::cos(2 * kPi * t), c.y + spec.radius * std::sin(2 * kPi * t)};
      }));
      g.is_circle = true, g.circle_center = c, g.circle_radius = spec.radius;
      break;
    case ShapeKind::ellipse:
      positive(spec.a, "ellipse semi-axis a"), positive(spec.b, "ellipse semi-axis b");
      g.curves.push_back(parametric(kDense, true, [&](double t) {
        return Point{c.x + spec.a * std::cos(2 * kPi * t), c.y + spec.b * std::sin(2 * kPi * t)};
      }));
      break;
    case ShapeKind::rectangle: {
      positive(spec.width, "width"), positive(spec.height, "height");
      const double w = spec.width / 2, h = spec.height / 2;
      g.curves.push_back(polygon({{c.x - w, c.y - h}, {c.x + w, c.y - h}, {c.x + w, c.y + h}, {c.x - w, c.y + h}},
                                 2 * (spec.width + spec.height) / kDense));
      break;
    }
    case ShapeKind::rhombus: {
      positive(spec.width, "width"), positive(spec.height, "height");
      const double w = spec.width / 2, h = spec.height / 2;
      g.curves.push_back(polygon({{c.x + w, c.y}, {c.x, c.y + h}, {c.x - w, c.y}, {c.x, c.y - h}},
                                 4 * std::hypot(w, h) / kDense));
      break;
    }
    case ShapeKind::sine:
      require(std::isfinite(spec.amplitude), "amplitude must be finite");
      positive(spec.periods, "periods");
      // Fig. 17: x in [-1, 1], amplitude growing linearly from 0 to `amplitude`.
      g.curves.push_back(parametric(4 * kDense, false, [&](double t) {
        return Point{c.x + 2 * t - 1, c.y + spec.amplitude * t * std::sin(2 * kPi * spec.periods * t)};
      }));
      break;
    case ShapeKind::spiral:
      positive(spec.radius, "radius"), positive(spec.turns, "turns");
      g.curves.push_back(parametric(4 * kDense, false, [&](double t) {
        const double tau = 0.1 + 0.9 * t, a = 2 * kPi * spec.turns * tau;
        return Point{c.x + spec.radius * tau * std::cos(a), c.y + spec.radius * tau * std::sin(a)};
      }));
      break;
    case ShapeKind::svg:
      g.curves = read_svg(spec.file);
      break;
    case ShapeKind::polyline:
      g = read_truth(spec.file).truth;
      break;
  }
  return g;
}

std::vector<std::vector<double>> local_feature_size(std::span<const Polyline> curves, std::size_t max_points) {
  std::vector<std::vector<double>> out;
  const Box box = bounds(curves);
  const double diag = box.diag();
  double total = 0;
  std::vector<ArcParam> params;
  for (const auto& c : curves) params.emplace_back(c), total += params.back().length();
  if (!(total > 0) || max_points < 8) {
    for (const auto& c : curves) out.emplace_back(c.points.size(), diag);
    return out;
  }
  // A subset of the curves' own vertices, spread by arc length (at most max_points in all, >= 8
  // per curve). Vertices lie on the true curve; points interpolated on chords would not, and the
  // chord sag would spoil the second-order (curvature) information the tangent circles rely on.
  std::vector<Point> pts, normals;
  std::vector<std::size_t> first;  // start of each curve's points in pts
  std::vector<std::vector<double>> at_s;  // arc length of each chosen point, per curve
  for (const ArcParam& ap : params) {
    first.push_back(pts.size());
    const std::size_t nv = ap.line->points.size();
    const bool closed = ap.line->closed;
    const double len = ap.length();
    const auto want = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::round(static_cast<double>(max_points) * len / total)), 8, nv);
    std::vector<std::size_t> pick;
    if (want >= nv) {
      for (std::size_t i = 0; i < nv; ++i) pick.push_back(i);
    } else {
      // The vertex at or after each target arc length; open curves keep both ends.
      const std::size_t m = closed ? want : want - 1;
      for (std::size_t i = 0; i <= m; ++i) {
        if (closed && i == m) break;
        const double target = len * static_cast<double>(i) / static_cast<double>(m);
        auto v = static_cast<std::size_t>(std::lower_bound(ap.s.begin(), ap.s.begin() + static_cast<long>(nv), target) - ap.s.begin());
        v = std::min(v, nv - 1);
        if (pick.empty() || v > pick.back()) pick.push_back(v);
      }
    }
    const std::size_t k0 = pts.size();
    at_s.emplace_back();
    for (std::size_t v : pick) pts.push_back(ap.line->points[v]), at_s.back().push_back(ap.s[v]);
    const std::size_t m = pick.size();
    // Normal at each point: that of the circle through it and its two neighbours, exact on a
    // circle whatever the spacing (a chord normal is off by O(spacing difference / radius), which
    // the tangent-circle radius amplifies). Open ends use the perpendicular of their edge.
    for (std::size_t i = 0; i < m; ++i) {
      const bool has_prev = i > 0 || closed, has_next = i + 1 < m || closed;
      Point n{0, 0};
      if (has_prev && has_next && m >= 3) {
        const Point u = pts[k0 + (i + m - 1) % m] - pts[k0 + i], w = pts[k0 + (i + 1) % m] - pts[k0 + i];
        const double uu = dot(u, u), ww = dot(w, w);
        // Proportional to the circumcentre (relative to the point); tends to the chord
        // perpendicular as the three points become collinear.
        n = {uu * w.y - ww * u.y, u.x * ww - w.x * uu};
      } else if (m >= 2) {
        n = detail::perp(has_next ? pts[k0 + i + 1] - pts[k0 + i] : pts[k0 + i] - pts[k0 + i - 1]);
      }
      const double l = norm(n);
      normals.push_back(l > 0 ? (1.0 / l) * n : Point{0, 0});
    }
  }
  first.push_back(pts.size());
  // Medial-axis samples: per point and side, the centre of the smallest tangent circle through
  // another point. Capped at the diagonal (straight parts have no finite circle).
  std::vector<Point> centres;
  const std::size_t np = pts.size();
  for (std::size_t i = 0; i < np; ++i) {
    const Point p = pts[i], n = normals[i];
    if (n == Point{0, 0}) continue;
    double best[2] = {diag, diag};
    for (std::size_t j = 0; j < np; ++j) {
      if (j == i) continue;
      const Point v = pts[j] - p;
      const double vn = dot(v, n);
      if (vn == 0) continue;
      const double r = dot(v, v) / (2 * std::abs(vn));
      double& b = best[vn > 0 ? 0 : 1];
      if (r < b) b = r;
    }
    if (best[0] < diag) centres.push_back(p + best[0] * n);
    if (best[1] < diag) centres.push_back(p - best[1] * n);
  }
  const detail::SegmentIndex grid(centres, centres);
  const double floor = 1e-4 * diag;
  std::vector<double> lfs(np);
  for (std::size_t i = 0; i < np; ++i) lfs[i] = std::clamp(grid.nearest(pts[i]).distance, floor, diag);
  for (std::size_t k = 0; k < curves.size(); ++k) {
    // Values at the chosen vertices, interpolated along arc length to all vertices.
    const ArcParam& ap = params[k];
    const std::size_t n0 = first[k], m = first[k + 1] - n0;
    const std::vector<double>& sk = at_s[k];
    const double len = ap.length();
    std::vector<double> v;
    for (std::size_t i = 0; i < ap.line->points.size(); ++i) {
      const double s = ap.s[i];
      auto j = static_cast<std::size_t>(std::upper_bound(sk.begin(), sk.end(), s) - sk.begin());
      j = std::max<std::size_t>(j, 1) - 1;
      const bool wrap = j + 1 >= m;
      const double s1 = wrap ? (ap.line->closed ? len + sk[0] : sk[j]) : sk[j + 1];
      const double l1 = wrap ? (ap.line->closed ? lfs[n0] : lfs[n0 + j]) : lfs[n0 + j + 1];
      const double f = s1 > sk[j] ? (s - sk[j]) / (s1 - sk[j]) : 0.0;
      v.push_back(lfs[n0 + j] + std::clamp(f, 0.0, 1.0) * (l1 - lfs[n0 + j]));
    }
    out.push_back(std::move(v));
  }
  return out;
}

Amount parse_amount(const std::string& text) {
  Amount a;
  std::string num = text;
  for (const auto& [suffix, unit] : {std::pair{"diag", Amount::Unit::diag}, std::pair{"lfs", Amount::Unit::lfs}}) {
    const std::string s = suffix;
    if (num.size() > s.size() && num.compare(num.size() - s.size(), s.size(), s) == 0) {
      num.resize(num.size() - s.size());
      a.unit = unit;
      break;
    }
  }
  auto parse = [&](const std::string& t) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || t.empty() || !std::isfinite(v))
      throw InvalidInput("bad amount '" + text + "' (expected a number, optionally with suffix diag or lfs, e.g. 0.01diag, 1/3lfs)");
    return v;
  };
  const std::size_t slash = num.find('/');
  if (slash != std::string::npos) {
    const double d = parse(num.substr(slash + 1));
    if (d == 0) throw InvalidInput("bad amount '" + text + "' (division by zero)");
    a.value = parse(num.substr(0, slash)) / d;
  } else {
    a.value = parse(num);
  }
  if (a.value < 0) throw InvalidInput("bad amount '" + text + "' (negative)");
  return a;
}

std::string to_string(const Amount& amount) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", amount.value);
  std::string s = buf;
  // Shortest form that reads back to the same double.
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, amount.value);
    if (std::strtod(buf, nullptr) == amount.value) {
      s = buf;
      break;
    }
  }
  if (amount.unit == Amount::Unit::diag) s += "diag";
  if (amount.unit == Amount::Unit::lfs) s += "lfs";
  return s;
}

SampleSet sample_truth(const GroundTruth& truth, const SampleOptions& o) {
  require(!truth.curves.empty(), "the truth has no curve");
  const int modes = (o.count > 0) + (o.spacing.value > 0) + (o.eps > 0);
  require(modes <= 1, "give only one of count, spacing and eps");
  require(o.jitter >= 0 && o.jitter <= 1, "jitter must be in [0, 1]");
  require(o.outliers >= 0 && std::isfinite(o.outliers), "outliers must be a non-negative fraction");
  require(o.eps >= 0 && std::isfinite(o.eps), "eps must be non-negative");
  require(o.spacing.unit != Amount::Unit::lfs, "a spacing relative to lfs is ε-sampling: use eps");
  const std::span<const Polyline> curves(truth.curves);
  const Box box = bounds(curves);
  const double diag = box.diag();
  std::vector<ArcParam> params;
  double total = 0;
  for (const auto& c : curves) {
    require(c.points.size() >= 2, "a truth curve has fewer than 2 points");
    params.emplace_back(c), total += params.back().length();
  }
  require(total > 0, "the truth has no length");
  const bool need_lfs = o.eps > 0 || o.noise.unit == Amount::Unit::lfs;
  std::vector<std::vector<double>> lfs;
  if (need_lfs) lfs = local_feature_size(curves);

  // Arc-length positions of the samples on each curve.
  std::vector<std::vector<double>> pos(curves.size());
  constexpr std::size_t kMax = 50'000'000;
  auto even = [&](std::size_t k, std::size_t n) {
    const double len = params[k].length();
    const bool closed = curves[k].closed;
    if (n == 0) return;
    if (!closed && n == 1) {
      pos[k].push_back(len / 2);
      return;
    }
    const double step = closed ? len / static_cast<double>(n) : len / static_cast<double>(n - 1);
    for (std::size_t i = 0; i < n; ++i) pos[k].push_back(step * static_cast<double>(i));
  };
  if (o.eps > 0) {
    // lfs is 1-Lipschitz, so a step of eps*lfs(s)/(1+eps) keeps the gap <= eps*lfs at both ends.
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const double len = params[k].length();
      double s = 0;
      while (true) {
        pos[k].push_back(s);
        require(pos[k].size() < kMax, "eps-sampling needs more than 50 million points");
        const double step = o.eps * params[k].value(lfs[k], s) / (1 + o.eps);
        const double next = s + step;
        if (curves[k].closed ? len - s <= step : next >= len) {
          if (!curves[k].closed) pos[k].push_back(len);
          break;
        }
        s = next;
      }
    }
  } else if (o.spacing.value > 0) {
    const double h = o.spacing.unit == Amount::Unit::diag ? o.spacing.value * diag : o.spacing.value;
    require(total / h < static_cast<double>(kMax), "spacing too small: more than 50 million points");
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const auto pieces = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(params[k].length() / h - 1e-9)));
      even(k, curves[k].closed ? std::max<std::size_t>(3, pieces) : pieces + 1);
    }
  } else {
    const std::size_t count = o.count > 0 ? o.count : 100;
    require(count <= kMax, "count above 50 million");
    // Largest-remainder split of the count by length (ties to the earlier curve).
    std::vector<std::size_t> n(curves.size());
    std::vector<std::pair<double, std::size_t>> rem;
    std::size_t used = 0;
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const double share = static_cast<double>(count) * params[k].length() / total;
      n[k] = static_cast<std::size_t>(std::floor(share));
      used += n[k];
      rem.emplace_back(-(share - std::floor(share)), k);
    }
    std::sort(rem.begin(), rem.end());
    for (std::size_t i = 0; used < count; ++i, ++used) ++n[rem[i % rem.size()].second];
    for (std::size_t k = 0; k < curves.size(); ++k) even(k, n[k]);
  }

  std::mt19937_64 rng(o.seed);
  SampleSet out;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const ArcParam& ap = params[k];
    const std::size_t n = pos[k].size();
    for (std::size_t i = 0; i < n; ++i) {
      double s = pos[k][i];
      if (o.jitter > 0) {
        // Local spacing: the gap to the next sample (the previous at an open end).
        const double next = i + 1 < n ? pos[k][i + 1] : (curves[k].closed ? ap.length() + pos[k][0] : s);
        const double prev = i > 0 ? pos[k][i - 1] : s;
        const double gap = i + 1 < n || curves[k].closed ? next - s : s - prev;
        s += o.jitter * gap * (uniform01(rng) - 0.5);
      }
      Point p = ap.at(s);
      if (truth.is_circle) {
        // Exactly on the analytic circle, not on the chord of its discretisation.
        const Point d = p - truth.circle_center;
        const double l = norm(d);
        if (l > 0) p = truth.circle_center + (truth.circle_radius / l) * d;
      }
      out.points.push_back(p);
      out.curve.push_back(static_cast<std::uint32_t>(k));
    }
    // Noise, in sample order along the curve.
    for (std::size_t i = 0; i < n; ++i) {
      double delta = o.noise.value;
      if (delta <= 0) break;
      if (o.noise.unit == Amount::Unit::diag) delta *= diag;
      if (o.noise.unit == Amount::Unit::lfs) delta *= ap.value(lfs[k], pos[k][i]);
      if (o.noise_profile == NoiseProfile::varying)
        delta *= std::abs(1 - std::fmod(4.0 * static_cast<double>(i) / static_cast<double>(n), 2.0));
      Point& p = out.points[out.points.size() - n + i];
      if (o.noise_model == NoiseModel::paper) {
        const double m = delta * uniform01(rng);
        const double a = 2 * kPi * uniform01(rng);
        p = p + m * Point{std::cos(a), std::sin(a)};
      } else {
        // Box-Muller from two raw uniforms; 1 - u keeps the log argument in (0, 1].
        const double u1 = 1 - uniform01(rng), u2 = uniform01(rng);
        const double r = delta * std::sqrt(-2 * std::log(u1));
        p = p + Point{r * std::cos(2 * kPi * u2), r * std::sin(2 * kPi * u2)};
      }
    }
  }
  out.outliers = static_cast<std::size_t>(std::llround(o.outliers * static_cast<double>(out.points.size())));
  require(out.outliers <= kMax, "too many outliers");
  for (std::size_t i = 0; i < out.outliers; ++i) {
    const double x = box.xmin + (box.xmax - box.xmin) * uniform01(rng);
    const double y = box.ymin + (box.ymax - box.ymin) * uniform01(rng);
    out.points.push_back({x, y});
    out.curve.push_back(CurveMatch::none);
  }
  if (!o.ordered) {
    for (std::size_t i = out.points.size(); i > 1; --i) {
      const std::size_t j = static_cast<std::size_t>(rng() % i);
      std::swap(out.points[i - 1], out.points[j]);
      std::swap(out.curve[i - 1], out.curve[j]);
    }
  }
  return out;
}

}  // namespace fitconnect
