// Algebraic "Hyper" circle fit (Al-Sharadqah & Chernov 2009) with a straight-line fallback.
// ALGORITHM.md §3; paper §4.1 ("AlgebraicCircularFit").
#pragma once

#include <cstdint>
#include <span>

#include "core/geometry.h"
#include "fitconnect/types.h"

namespace fitconnect::detail {

/// A fitted circle, or a straight line when the points are (nearly) collinear (ALGORITHM.md §3.4).
struct CircleFit {
  bool valid = false;    ///< false when all points coincide (no fit defined)
  bool is_line = false;  ///< the fit is a line: `center` is a point on it, `direction` its unit tangent
  Point center;          ///< circle centre (or a point on the line)
  double radius = 0.0;   ///< circle radius (0 for a line)
  Point direction;       ///< unit tangent of a line fit (unused for circles)

  /// Orthogonal projection of q onto the fit. For q at the centre, returns the centre. Inline:
  /// Condition 3 projects three points per fit, and blending one per sample.
  [[nodiscard]] Point project(Point q) const {
    if (is_line) return center + dot(q - center, direction) * direction;
    const Point d = q - center;
    const double len = norm(d);
    if (len == 0.0) return center;
    return center + (radius / len) * d;
  }
  /// Unit normal of the fit at (the projection of) q; pointing away from the centre for circles,
  /// `direction` turned clockwise for lines. On both, coordinate() grows along perp(normal).
  [[nodiscard]] Point normal_at(Point q) const;
  /// Signed position of q along the fit relative to p: for a circle the angle of q around the
  /// centre measured from the ray centre->p, in (-pi, pi]; for a line the arclength t·(q - p).
  [[nodiscard]] double coordinate(Point p, Point q) const;
  /// |q - c| - r for a circle, the signed distance to the line (along normal_at) otherwise, so
  /// that q = project(q) + residual(q) * normal_at(q).
  [[nodiscard]] double residual(Point q) const;
};

/// Residual statistics of a fit over a point set.
struct FitResiduals {
  double max_abs = 0.0;  ///< max |residual| (the noise extent e(p), ALGORITHM.md §6.5)
  double rms = 0.0;      ///< sqrt(mean residual^2)
};

/// \brief Hyper fit of the points (#P >= 1; fewer than 2 distinct points give an invalid fit).
/// Scale- and translation-invariant: computed on centred, normalised coordinates.
CircleFit fit_circle(std::span<const Point> points);

/// \brief Hyper fit of points[indices[0..]] (a gather form of fit_circle, no copy of the inputs).
CircleFit fit_circle(std::span<const Point> points, std::span<const std::uint32_t> indices);

/// Max and RMS residual of points[indices] with respect to fit.
FitResiduals residuals(const CircleFit& fit, std::span<const Point> points,
                       std::span<const std::uint32_t> indices);

}  // namespace fitconnect::detail
