// Small inline vector operations on fitconnect::Point (internal).
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "fitconnect/types.h"

namespace fitconnect::detail {

inline Point operator+(Point a, Point b) { return {a.x + b.x, a.y + b.y}; }
inline Point operator-(Point a, Point b) { return {a.x - b.x, a.y - b.y}; }
inline Point operator*(double s, Point a) { return {s * a.x, s * a.y}; }
inline Point operator*(Point a, double s) { return {s * a.x, s * a.y}; }
inline double dot(Point a, Point b) { return a.x * b.x + a.y * b.y; }
/// z-component of the 3D cross product: > 0 when b is counter-clockwise of a.
inline double cross(Point a, Point b) { return a.x * b.y - a.y * b.x; }
inline double squared_norm(Point a) { return dot(a, a); }
/// |a|: sqrt of the sum of squares where that can neither overflow nor underflow (within an ulp of
/// std::hypot, several times faster), std::hypot otherwise.
inline double norm(Point a) {
  const double s = a.x * a.x + a.y * a.y;
  if (s > 1e-280 && s < 1e280) return std::sqrt(s);
  return std::hypot(a.x, a.y);
}
inline double squared_distance(Point a, Point b) { return squared_norm(a - b); }
inline double distance(Point a, Point b) { return norm(a - b); }
/// a rotated by +90 degrees.
inline Point perp(Point a) { return {-a.y, a.x}; }

/// An axis-aligned bounding box.
struct Bounds {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
/// The bounding box of a non-empty point set.
inline Bounds bounds_of(std::span<const Point> pts) {
  Bounds b{pts[0].x, pts[0].y, pts[0].x, pts[0].y};
  for (const Point& p : pts) {
    b.x0 = std::min(b.x0, p.x), b.x1 = std::max(b.x1, p.x);
    b.y0 = std::min(b.y0, p.y), b.y1 = std::max(b.y1, p.y);
  }
  return b;
}

}  // namespace fitconnect::detail
