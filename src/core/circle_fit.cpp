// Hyper circle fit, ALGORITHM.md §3. We solve Chernov's characteristic polynomial on centred,
// normalised moments (so every threshold is dimensionless), with an eigen-solver fallback, and
// use a proper line mode for (near-)collinear input instead of REF's ad-hoc circle (§3.3, §11.5).
#include "core/circle_fit.h"

// GCC 12 warns of uninitialised vectors inside Eigen's AVX-512 kernels once they are inlined here
// (with -march=native on a CPU that has AVX-512): a false positive of those intrinsics' headers,
// which only these lines can silence (the warnings point into the compiler's own headers).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/geometry.h"

namespace fitconnect::detail {
namespace {

// A circle of normalised radius above this is treated as a line (ALGORITHM.md §3.2 step 5).
constexpr double kLineRadius = 1e7;
// Roots of the Hyper polynomial within this (dimensionless) distance below 0 are rounded zeros.
constexpr double kRootTolerance = 1e-10;

struct Moments {
  double mxx = 0, myy = 0, mxy = 0, mxz = 0, myz = 0, mzz = 0;
};

template <class Get>
CircleFit fit_impl(std::size_t n, Get get) {
  CircleFit fit;
  if (n == 0) return fit;
  double cx = 0, cy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point q = get(i);
    cx += q.x;
    cy += q.y;
  }
  cx /= static_cast<double>(n);
  cy /= static_cast<double>(n);
  // The centred moments in one pass; normalising them afterwards by powers of the RMS radius s is
  // the same as normalising the points first (x/s, y/s), without a second pass to find s. Their
  // fourth powers would underflow or overflow at extreme scales: there the points are first
  // brought to unit extent by a power of two, which is exact, so the result is the same.
  auto moments = [&](double unit) {
    Moments m;
    for (std::size_t i = 0; i < n; ++i) {
      const Point q = get(i);
      const double x = (q.x - cx) * unit, y = (q.y - cy) * unit, z = x * x + y * y;
      m.mxx += x * x;
      m.myy += y * y;
      m.mxy += x * y;
      m.mxz += x * z;
      m.myz += y * z;
      m.mzz += z * z;
    }
    return m;
  };
  const double inv = 1.0 / static_cast<double>(n);
  double unit = 1.0;
  Moments m = moments(unit);
  double s2 = (m.mxx + m.myy) * inv;  // mean squared distance to the centroid
  if (!(s2 > 1e-100 && s2 < 1e100)) {
    double extent = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Point q = get(i);
      extent = std::max(extent, std::max(std::abs(q.x - cx), std::abs(q.y - cy)));
    }
    int e = 0;
    std::frexp(extent, &e);
    unit = std::ldexp(1.0, -std::clamp(e, -1000, 1000));
    m = moments(unit);
    s2 = (m.mxx + m.myy) * inv;
  }
  const double unit_scale = std::sqrt(s2);
  const double scale = unit_scale / unit;  // in the caller's units (exact)
  // All points coincide (to the precision of their coordinates): no fit is defined.
  const double magnitude = std::max({std::abs(cx), std::abs(cy), std::numeric_limits<double>::min()});
  if (!(scale > 1e-14 * magnitude) || !std::isfinite(scale) || !(s2 > 0.0)) return fit;
  const double inv2 = inv / s2, inv3 = inv2 / unit_scale, inv4 = inv2 / s2;
  m.mxx *= inv2, m.myy *= inv2, m.mxy *= inv2, m.mxz *= inv3, m.myz *= inv3, m.mzz *= inv4;
  const double mz = m.mxx + m.myy;  // = 1 after normalisation
  const double cov_xy = m.mxx * m.myy - m.mxy * m.mxy;

  auto make_line = [&] {
    // Principal direction of the centred covariance.
    const double angle = 0.5 * std::atan2(2.0 * m.mxy, m.mxx - m.myy);
    fit.valid = true;
    fit.is_line = true;
    fit.center = {cx, cy};
    fit.radius = 0.0;
    fit.direction = {std::cos(angle), std::sin(angle)};
    return fit;
  };
  // Exactly collinear (the smaller covariance eigenvalue vanishes).
  if (cov_xy <= 1e-24) return make_line();

  // Chernov's polynomial P(eta) = 4 eta^4 + A2 eta^2 + A1 eta + A0 (ALGORITHM.md §3.3); its
  // smallest non-negative root is the Hyper eigenvalue. REF runs Newton from 0, which reaches it
  // monotonically in about seven steps; each is a division and the polynomial after it, so on
  // small fits the root finding was the fit's longest chain. Here it starts where the quadratic
  // part A0 + A1 eta + A2 eta^2 vanishes (the quartic term is of fourth order in the small root),
  // and takes Halley's steps (third order, one division each). The start is taken only where P
  // is increasing from 0 to it (then the root below it is the smallest); otherwise it is 0. The
  // root is the same up to rounding, which changes no decision on any shared file or bench case
  // (`bench/compare.sh A B --outputs`, docs/performance.md, twenty-ninth round), and
  // CircleFit.MatchesTheGeneralisedEigenproblem checks it against the eigen-solver.
  const double var_z = m.mzz - mz * mz;
  const double a2 = 4.0 * cov_xy - 3.0 * mz * mz - m.mzz;
  const double a1 = var_z * mz + 4.0 * cov_xy * mz - m.mxz * m.mxz - m.myz * m.myz;
  const double a0 = m.mxz * (m.mxz * m.myy - m.myz * m.mxy) +
                    m.myz * (m.myz * m.mxx - m.mxz * m.mxy) - var_z * cov_xy;
  auto poly = [&](double e) { return a0 + e * (a1 + e * (a2 + 4.0 * e * e)); };
  auto slope = [&](double e) { return a1 + e * (2.0 * a2 + 16.0 * e * e); };
  double eta = 0.0;
  if (a0 <= 0.0 && a1 > 0.0) {
    // The root of the quadratic nearer 0, in the form that does not cancel.
    const double disc = a1 * a1 - 4.0 * a2 * a0;
    const double start = disc >= 0.0 ? -2.0 * a0 / (a1 + std::sqrt(disc)) : -a0 / a1;
    // P' = a1 + 2 a2 e + 16 e^3 is positive on [0, start] if it is at start and P'' does not
    // turn positive before it (a2 >= 0: P' only grows; else P' falls until 24 e^2 = -a2).
    if (start > 0.0 && std::isfinite(start) && slope(start) > 0.0 &&
        (a2 >= 0.0 || 24.0 * start * start <= -a2))
      eta = start;
  }
  double value = poly(eta);
  bool ok = true;
  for (int iter = 0; iter < 99; ++iter) {
    const double deriv = slope(eta);
    if (deriv == 0.0) break;
    // Halley's step; Newton's where its denominator vanishes.
    const double curvature = 2.0 * a2 + 48.0 * eta * eta;
    const double denom = 2.0 * deriv * deriv - value * curvature;
    const double next = denom != 0.0 ? eta - 2.0 * value * deriv / denom : eta - value / deriv;
    if (!std::isfinite(next)) { ok = false; break; }
    const double next_value = poly(next);
    if (std::abs(next_value) >= std::abs(value) || next == eta) break;
    eta = next;
    value = next_value;
  }
  // For exact data the root is 0, and rounding in a0 can put it a hair below 0 (Newton then steps
  // left). That is still the root we want; only a clearly negative eta is the wrong root.
  if (!(eta >= -kRootTolerance) || std::abs(value) > 1e-9 * (1.0 + std::abs(a0) + std::abs(a1)))
    ok = false;
  if (!ok) {
    // Fallback: the generalised eigenproblem M w = eta N_H w, smallest positive eta (§3.1).
    Eigen::Matrix4d mm;
    mm << m.mzz, m.mxz, m.myz, mz, m.mxz, m.mxx, m.mxy, 0, m.myz, m.mxy, m.myy, 0, mz, 0, 0, 1;
    Eigen::Matrix4d n_inv;
    n_inv << 0, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0, 0, -2.0 * mz;
    // N_H has one negative eigenvalue, so exactly one eta is negative (order 1): the Hyper root is
    // the second-smallest real eigenvalue, whose computed value may be a rounding below 0.
    Eigen::EigenSolver<Eigen::Matrix4d> solver(n_inv * mm, false);
    std::vector<double> real;
    for (int i = 0; i < 4; ++i) {
      const auto ev = solver.eigenvalues()[i];
      if (std::abs(ev.imag()) <= 1e-9 * (1.0 + std::abs(ev.real()))) real.push_back(ev.real());
    }
    std::sort(real.begin(), real.end());
    if (real.size() < 2 || !std::isfinite(real[1])) return make_line();
    eta = std::max(real[1], 0.0);
  }
  const double det = eta * eta - eta * mz + cov_xy;
  if (std::abs(det) < 1e-14) return make_line();
  const double a = (m.mxz * (m.myy - eta) - m.myz * m.mxy) / (2.0 * det);
  const double b = (m.myz * (m.mxx - eta) - m.mxz * m.mxy) / (2.0 * det);
  const double r2 = a * a + b * b + mz - 2.0 * eta;
  if (!std::isfinite(r2) || r2 <= 0.0) return make_line();
  const double r = std::sqrt(r2);
  if (r > kLineRadius) return make_line();
  fit.valid = true;
  fit.is_line = false;
  fit.center = {cx + a * scale, cy + b * scale};
  fit.radius = r * scale;
  return fit;
}

}  // namespace

// A line's normal is `direction` turned clockwise, so that on lines as on circles the coordinate
// grows along perp(normal): a line behaves like the limit of a circle whose centre lies on the
// side opposite to the normal.
Point CircleFit::normal_at(Point q) const {
  if (is_line) return {direction.y, -direction.x};
  const Point d = q - center;
  const double len = norm(d);
  if (len == 0.0) return {0.0, 0.0};
  return (1.0 / len) * d;
}

double CircleFit::coordinate(Point p, Point q) const {
  if (is_line) return dot(direction, q - p);
  const Point a = p - center, b = q - center;
  const double angle = std::atan2(cross(a, b), dot(a, b));
  // atan2(-0, negative) is -pi; the range is (-pi, pi], so the antipode is always +pi.
  return angle == -std::numbers::pi ? std::numbers::pi : angle;
}

double CircleFit::residual(Point q) const {
  if (is_line) return dot(Point{direction.y, -direction.x}, q - center);
  return distance(q, center) - radius;
}

CircleFit fit_circle(std::span<const Point> points) {
  return fit_impl(points.size(), [&](std::size_t i) { return points[i]; });
}

CircleFit fit_circle(std::span<const Point> points, std::span<const std::uint32_t> indices) {
  return fit_impl(indices.size(), [&](std::size_t i) { return points[indices[i]]; });
}

FitResiduals residuals(const CircleFit& fit, std::span<const Point> points,
                       std::span<const std::uint32_t> indices) {
  FitResiduals out;
  if (!fit.valid || indices.empty()) return out;
  double sum = 0.0;
  for (std::uint32_t i : indices) {
    const double r = fit.residual(points[i]);
    out.max_abs = std::max(out.max_abs, std::abs(r));
    sum += r * r;
  }
  out.rms = std::sqrt(sum / static_cast<double>(indices.size()));
  return out;
}

}  // namespace fitconnect::detail
