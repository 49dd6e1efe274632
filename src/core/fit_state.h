// Per-point fit state: the circle fitted to {p} ∪ K(p), its two side lists, and Condition 3.
// Paper §4.1-4.2 ("Conforming fit"); ALGORITHM.md §4.1-4.3.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/circle_fit.h"

namespace fitconnect::detail {

/// The fitted neighbourhood of a sample p.
struct PointFit {
  CircleFit circle;
  /// L0 (angles below 0, running from p towards -pi) and L1 (angles >= 0, from p towards +pi):
  /// the fitted neighbours (p excluded), each list ordered outward from p along the arc (§4.2).
  std::array<std::vector<std::uint32_t>, 2> side;
  bool conforming = false;  ///< Condition 3 holds (§4.3)

  /// 0 or 1 when q is in L0 or L1, -1 when q is not in this fit.
  [[nodiscard]] int side_of(std::uint32_t q) const;
  /// Rank of q in side list s (0 = next to p), or -1.
  [[nodiscard]] int rank_in(int s, std::uint32_t q) const;
  /// 1 + |L0| + |L1|: the number of fitted points (Table 1's "Operations" unit).
  [[nodiscard]] std::size_t size() const { return 1 + side[0].size() + side[1].size(); }
  /// True once a fit exists (a fitted point always has at least one neighbour).
  [[nodiscard]] bool exists() const { return circle.valid; }
};

/// \brief Fits {p} ∪ neighbours (Hyper fit), splits the neighbours into side lists by their signed
/// angle around the centre from the ray centre->p (stable on ties, kNN order, p first) and
/// evaluates Condition 3 on the projected points.
/// \param points     all (distinct) samples
/// \param p          the sample the fit belongs to
/// \param neighbours K(p), sorted by distance (p not included)
PointFit make_fit(std::span<const Point> points, std::uint32_t p,
                  std::span<const std::uint32_t> neighbours);

/// \brief Condition 3 (§4.3): both side lists non-empty and, with t0/t1 the farthest neighbour on
/// each side, the projected chord t̂0 t̂1 strictly longer than p̂ t̂0 and p̂ t̂1. For a line fit: one
/// neighbour strictly on each side of p. A fitted point at the circle centre fails it (§9.6).
bool is_conforming(const PointFit& fit, std::span<const Point> points, std::uint32_t p);

}  // namespace fitconnect::detail
