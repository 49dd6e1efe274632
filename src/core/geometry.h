// Small inline vector operations on fitconnect::Point (internal).
#pragma once

#include <cmath>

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

}  // namespace fitconnect::detail
