#include "core/fit_state.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>

#include "core/geometry.h"
#include "fitconnect/errors.h"

namespace fitconnect::detail {

SideLists::SideLists(std::span<const std::uint32_t> l0, std::span<const std::uint32_t> l1)
    : n0_(static_cast<std::uint32_t>(l0.size())), n1_(static_cast<std::uint32_t>(l1.size())) {
  if (on_heap()) heap_ = new std::uint32_t[count()];
  std::uint32_t* const out = data();
  std::copy(l0.begin(), l0.end(), out);
  std::copy(l1.begin(), l1.end(), out + l0.size());
}

SideLists::SideLists(const SideLists& other) : SideLists(other[0], other[1]) {}

SideLists& SideLists::operator=(const SideLists& other) {
  if (this != &other) *this = SideLists(other);
  return *this;
}

int PointFit::side_of(std::uint32_t q) const {
  for (std::size_t s = 0; s < 2; ++s)
    if (std::find(side[s].begin(), side[s].end(), q) != side[s].end()) return static_cast<int>(s);
  return -1;
}

int PointFit::rank_in(int s, std::uint32_t q) const {
  const auto list = side[static_cast<std::size_t>(s)];
  const auto it = std::find(list.begin(), list.end(), q);
  return it == list.end() ? -1 : static_cast<int>(it - list.begin());
}

namespace {

/// A key that sorts the fitted points exactly as CircleFit::coordinate() would, without atan2 (the
/// visit loop's hottest call): on a circle, the "diamond angle" of q around the centre measured
/// from the ray centre->p, a strictly increasing function of the angle in (-pi, pi] that is
/// negative exactly where the angle is (the antipode gets +2, as the angle gets +pi).
double order_key(const CircleFit& c, Point p, Point q) {
  if (c.is_line) return c.coordinate(p, q);
  const Point a = p - c.center, b = q - c.center;
  const double cr = cross(a, b), dt = dot(a, b), d = std::abs(cr) + std::abs(dt);
  if (d == 0.0) return 0.0;  // q at the centre: no angle (Condition 3 rejects such a fit)
  const double u = 1.0 - dt / d;
  return cr >= 0.0 ? u : -u;
}

using Keyed = std::pair<double, std::uint32_t>;  // (order key, kNN rank)

// The two outward orders (§4.2), ties broken by kNN rank: L1 ascending, L0 descending.
struct OutwardL0 {
  bool operator()(const Keyed& a, const Keyed& b) const {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  }
};
struct OutwardL1 {
  bool operator()(const Keyed& a, const Keyed& b) const { return a < b; }
};

/// Sorts v, whose ranks are a permutation of 0..n-1, by `less` (one of the two outward orders):
/// a stable LSD radix sort (no comparisons, so no mispredicted branches, which made std::sort the
/// costlier half of sorting a noisy fit's sides) on a 16-bit bucket of the key, linear in it
/// between the list's smallest and largest key (monotone, so it never reverses two keys), from
/// rank order for L1 (ascending key, ties in rank order) and from reverse rank order by the
/// complemented bucket for L0 (descending key, ties in reverse rank order); then an insertion
/// sort by the full key, which only has to swap neighbours that share a bucket. Two passes of 8
/// bits where the top 32 bits of the key's representation took four (their upper bits are the
/// sign and exponent, which most keys of a list share).
template <class Less>
void radix_outward(std::span<Keyed> v, Less less) {
  constexpr bool descending = std::is_same_v<Less, OutwardL0>;
  struct Item {
    std::uint32_t bucket, rank;
  };
  constexpr int kDigits = 2;
  constexpr double kTop = 65535.0;  // buckets 0..2^16 - 1
  thread_local std::vector<Keyed> by_rank;
  thread_local std::vector<Item> from, to;
  thread_local std::array<std::array<std::uint32_t, 256>, kDigits> count;
  const std::size_t n = v.size();
  by_rank.resize(n);
  from.resize(n);
  to.resize(n);
  double lo = v[0].first, hi = v[0].first;
  for (const Keyed& e : v) {
    by_rank[e.second] = e;
    lo = std::min(lo, e.first);
    hi = std::max(hi, e.first);
  }
  double scale = kTop / (hi - lo);
  if (!(scale < std::numeric_limits<double>::infinity())) scale = 0.0;  // one key, or no range
  for (auto& c : count) c.fill(0);
  for (std::size_t i = 0; i < n; ++i) {
    const Keyed& e = by_rank[descending ? n - 1 - i : i];
    // In [0, kTop] up to rounding, which is monotone too; clamped (a NaN to 0).
    const double t = (e.first - lo) * scale;
    const auto up = t > 0.0 ? static_cast<std::uint32_t>(std::min(t, kTop)) : 0u;
    const std::uint32_t bucket = descending ? 65535u - up : up;
    from[i] = {bucket, e.second};
    ++count[0][bucket & 0xff];
    ++count[1][bucket >> 8];
  }
  for (int d = 0; d < kDigits; ++d) {
    auto& c = count[d];
    if (c[(from[0].bucket >> (8 * d)) & 0xff] == n) continue;  // one value: nothing to move
    std::uint32_t sum = 0;
    for (std::uint32_t& x : c) sum += std::exchange(x, sum);
    for (std::size_t i = 0; i < n; ++i) to[c[(from[i].bucket >> (8 * d)) & 0xff]++] = from[i];
    from.swap(to);
  }
  // Many keys in one bucket (points on one ray from the centre, say) would make the insertion
  // sort quadratic: past a budget of moves, std::sort finishes the job.
  std::size_t budget = 4 * n + 32;
  for (std::size_t i = 0; i < n; ++i) {
    const Keyed x = by_rank[from[i].rank];
    std::size_t j = i;
    for (; j > 0 && less(x, v[j - 1]); --j) v[j] = v[j - 1];
    v[j] = x;
    budget -= std::min(budget, i - j);
    if (budget == 0) {
      for (std::size_t k = i + 1; k < n; ++k) v[k] = by_rank[from[k].rank];
      std::sort(v.begin(), v.end(), less);
      return;
    }
  }
}

/// Sorts v (in kNN rank order, v[j].second == j) by `less`, one of the two outward orders
/// (a strict total order), in O(n + moves): insertion sort while the input is nearly sorted (a
/// noise-free fit's sides), a radix sort once the moves show it is not (std::sort below 48).
template <class Less>
void sort_nearly_sorted(std::span<Keyed> v, Less less) {
  constexpr std::size_t kRadixFrom = 48;
  if (v.size() >= kRadixFrom) {
    // More than one descent in eight: far from sorted (a noisy fit), so skip the insertion sort
    // that would only run out of moves.
    std::size_t descents = 0;
    for (std::size_t i = 1; i < v.size(); ++i)
      descents += less(Keyed{v[i].first, 0}, Keyed{v[i - 1].first, 0}) ? 1 : 0;
    if (8 * descents > v.size()) return radix_outward(v, less);
  }
  std::size_t budget = 4 * v.size() + 32;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const Keyed x = v[i];
    std::size_t j = i;
    for (; j > 0 && less(x, v[j - 1]); --j) {
      v[j] = v[j - 1];
      if (--budget == 0) {
        v[j - 1] = x;  // keep v a permutation, then sort it outright
        if (v.size() < kRadixFrom) std::sort(v.begin(), v.end(), less);
        else radix_outward(v, less);
        return;
      }
    }
    v[j] = x;
  }
}

/// The squared distances to the centre of a circle fit (radius R) of the neighbours that lie
/// within own / kFitOutlierFactor of the circle: the open interval (lo, hi), empty when p's own
/// distance to the circle `own` is only a rounding (at most 1e-9 of `reach`, p's distance to its
/// farthest fitted neighbour). The test of is_fit_outlier(), shared with make_fit()'s pass.
struct OutlierBand {
  double lo = 0.0, hi = -1.0;  // empty
};
OutlierBand outlier_band(double radius, double own, double reach) {
  OutlierBand band;
  if (!(own > 1e-9 * reach)) return band;
  const double t = own / kFitOutlierFactor;
  band.lo = radius > t ? (radius - t) * (radius - t) : -1.0;
  band.hi = (radius + t) * (radius + t);
  return band;
}

/// |a - b| < limit, by squares where they cannot under- or overflow.
bool closer_than(Point a, Point b, double limit) {
  const double l2 = limit * limit;
  if (l2 > 1e-290 && l2 < 1e290) return squared_distance(a, b) < l2;
  return distance(a, b) < limit;
}

}  // namespace

namespace {

/// Condition 3 on given far ends t0 (of L0) and t1 (of L1); both lists non-empty.
/// `neighbours_checked`: the caller has already made sure no neighbour is at the centre.
bool conforming_with_ends(const PointFit& fit, std::span<const Point> points, std::uint32_t p,
                          std::uint32_t t0, std::uint32_t t1, bool neighbours_checked = false) {
  const CircleFit& c = fit.circle;
  if (c.is_line) {
    // L0 holds u < 0 by construction; L1's far end must be strictly beyond p.
    return c.coordinate(points[p], points[t1]) > 0.0;
  }
  // A fitted point at the centre has no angle: the fit cannot order it (§9.6).
  const double tiny = 1e-12 * c.radius;
  if (closer_than(points[p], c.center, tiny)) return false;
  if (!neighbours_checked)
    for (std::uint32_t q : fit.side.all())
      if (closer_than(points[q], c.center, tiny)) return false;
  const Point ph = c.project(points[p]), h0 = c.project(points[t0]), h1 = c.project(points[t1]);
  const double d = squared_distance(h0, h1);
  return d > squared_distance(ph, h0) && d > squared_distance(ph, h1);
}

/// Rewrites `list` (currently in kNN order) in the outward order given by `keyed`'s sort.
template <class Less>
void sort_list(std::span<std::uint32_t> list, std::span<Keyed> keyed, Less less) {
  sort_nearly_sorted(keyed, less);
  thread_local std::vector<std::uint32_t> copy;
  copy.assign(list.begin(), list.end());
  for (std::size_t j = 0; j < keyed.size(); ++j) list[j] = copy[keyed[j].second];
}

}  // namespace

PointFit make_fit(std::span<const Point> points, std::uint32_t p,
                  std::span<const std::uint32_t> neighbours, SideOrder order) {
  PointFit fit;
  if (!neighbours.empty()) fit.last_neighbour = neighbours.back();
  // Scratch buffers reused across calls (one set per thread): make_fit runs once per visit. The
  // fitted points are gathered once into `local` (p first), which the fit and the keys then scan.
  thread_local std::vector<Point> local;
  thread_local std::vector<Keyed> below, above;
  thread_local std::vector<std::uint32_t> ids[2];
  thread_local std::vector<double> keys;
  local.resize(neighbours.size() + 1);
  Point* const gathered = local.data();  // raw pointers: the loops below are the hottest code
  gathered[0] = points[p];
  for (std::size_t j = 0; j < neighbours.size(); ++j) gathered[j + 1] = points[neighbours[j]];
  fit.circle = fit_circle(local);
  if (!fit.circle.valid) return fit;
  const CircleFit& c = fit.circle;

  // One pass: the signed position along the fit relative to p (θ(p) = 0) splits the neighbours,
  // each list in kNN order for now, each key remembering its rank within its list; on the way,
  // the far end of each side (the last element of its outward order, all Condition 3 needs: L0
  // outward is decreasing key with later ranks first on ties, L1 increasing key, earlier first)
  // and the nearest squared distance of a neighbour to the centre (Condition 3 rejects a fitted
  // point at the centre).
  // Scratch sized once for the worst case and written by index (no growth checks in the loop).
  const std::size_t n = neighbours.size();
  if (below.size() < n) below.resize(n), above.resize(n), ids[0].resize(n), ids[1].resize(n);
  Keyed* const keyed0 = below.data();
  Keyed* const keyed1 = above.data();
  std::uint32_t* const ids0 = ids[0].data();
  std::uint32_t* const ids1 = ids[1].data();
  std::uint32_t count0 = 0, count1 = 0, far0 = 0, far1 = 0;
  // Both far keys start at 0: every L0 key is below it and every L1 key at or above it, so the
  // first key of a side always takes the place of its far end, as "the only one so far" would.
  double far0_key = 0.0, far1_key = 0.0;
  double nearest_to_centre = std::numeric_limits<double>::infinity();
  const Point pc = gathered[0] - c.center;
  // is_fit_outlier() on a large circle fit, counted on the way (the squared distance to the
  // centre is computed for the centre test anyway): the neighbours whose squared distance to the
  // centre lies in (lo, hi) are within own / kFitOutlierFactor of the circle.
  const bool outlier_test = !c.is_line && n + 1 >= kFitOutlierMinSize;
  const OutlierBand band = outlier_test ? outlier_band(c.radius, std::abs(norm(pc) - c.radius),
                                                       distance(gathered[0], gathered[n]))
                                        : OutlierBand{};
  std::size_t within_band = 0;
  // Puts neighbour j on its side, without a branch: which side a neighbour of a noisy fit falls
  // on follows no pattern in kNN order, and a mispredicted branch per neighbour cost more than
  // writing the entry to both lists (both have room for all n) and advancing only one of them
  // (docs/performance.md, round 13). The far keys need no side test: an L1 key (>= 0) is never
  // below far0_key (<= 0), nor an L0 key (< 0) at or above far1_key (>= 0).
  auto place = [&](std::size_t j, double key) {
    const std::uint32_t left = key < 0.0 ? 1u : 0u;
    keyed0[count0] = {key, count0};
    ids0[count0] = neighbours[j];
    keyed1[count1] = {key, count1};
    ids1[count1] = neighbours[j];
    // Masks, all ones where this neighbour is the side's far end so far, else zero.
    const std::uint32_t farther0 = 0u - static_cast<std::uint32_t>(key < far0_key);
    const std::uint32_t farther1 = 0u - static_cast<std::uint32_t>(key >= far1_key);
    far0 ^= (far0 ^ count0) & farther0;
    far1 ^= (far1 ^ count1) & farther1;
    far0_key = std::min(far0_key, key);
    far1_key = std::max(far1_key, key);
    count0 += left;
    count1 += 1u - left;
  };
  if (c.is_line) {
    for (std::size_t j = 0; j < n; ++j) place(j, order_key(c, gathered[0], gathered[j + 1]));
  } else {
    // The keys first, in a loop of arithmetic only, which the compiler vectorises (a division
    // per neighbour, 8 at a time with AVX-512); then the placing, which cannot be.
    if (keys.size() < n) keys.resize(n);
    double* const key_of = keys.data();
    const Point centre = c.center;
    const double lo = band.lo, hi = band.hi;
    std::size_t within = 0;
    std::uint64_t nearest_bits = std::bit_cast<std::uint64_t>(nearest_to_centre);
    for (std::size_t j = 0; j < n; ++j) {
      // order_key(), written out to share q - c with the centre test.
      const double bx = gathered[j + 1].x - centre.x, by = gathered[j + 1].y - centre.y;
      const double cr = pc.x * by - pc.y * bx, dt = pc.x * bx + pc.y * by;
      const double d = std::abs(cr) + std::abs(dt);
      const double b2 = bx * bx + by * by;
      // The minimum of b2 >= 0 (or NaN) as that of its bits, which are in the same order, so the
      // compiler can vectorise it (a NaN's bits are above every number's: skipped, as std::min).
      nearest_bits = std::min(nearest_bits, std::bit_cast<std::uint64_t>(b2));
      within += static_cast<std::size_t>((b2 > lo) & (b2 < hi));
      // u with the sign of cr (cr < 0: -u), by flipping its sign bit, not by a branch; at d = 0
      // cr is zero too, so the key is +0 as order_key() has it.
      const double u = d == 0.0 ? 0.0 : 1.0 - dt / d;
      const std::uint64_t flip = static_cast<std::uint64_t>(cr < 0.0) << 63;
      key_of[j] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(u) ^ flip);
    }
    within_band = within;
    nearest_to_centre = std::bit_cast<double>(nearest_bits);
    for (std::size_t j = 0; j < n; ++j) place(j, key_of[j]);
  }
  fit.side = SideLists({ids[0].data(), count0}, {ids[1].data(), count1});
  if (!fit.side[0].empty() && !fit.side[1].empty()) {
    const std::uint32_t t0 = fit.side[0][far0], t1 = fit.side[1][far1];
    if (c.is_line) {
      fit.conforming = conforming_with_ends(fit, points, p, t0, t1);
    } else {
      // The centre test of conforming_with_ends() on the distance found above, where its squared
      // form is exact (the same products and sums); otherwise the general test.
      const double tiny = 1e-12 * c.radius, l2 = tiny * tiny;
      if (l2 > 1e-290 && l2 < 1e290)
        fit.conforming =
            !(nearest_to_centre < l2) && conforming_with_ends(fit, points, p, t0, t1, true);
      else
        fit.conforming = conforming_with_ends(fit, points, p, t0, t1);
    }
  }
  if (outlier_test) fit.p_is_outlier = 2 * within_band > n;
  else if (c.is_line && fit.size() >= kFitOutlierMinSize)
    fit.p_is_outlier = is_fit_outlier(c, points, p, neighbours);
  if (order == SideOrder::always || fit.conforming) {
    sort_list(fit.side[0], {below.data(), count0}, OutwardL0{});
    sort_list(fit.side[1], {above.data(), count1}, OutwardL1{});
  } else {
    fit.ordered = false;
  }
  return fit;
}

bool residuals_above(const PointFit& fit, std::span<const Point> points, std::uint32_t p, double t,
                     std::size_t enough) {
  const CircleFit& c = fit.circle;
  const Point n{c.direction.y, -c.direction.x};
  // A circle: |q - c| - r > t or < -t, i.e. |q - c|^2 outside [(r - t)^2, (r + t)^2] (the inner
  // bound only when t < r).
  const double outer = (c.radius + t) * (c.radius + t);
  const double inner = t < c.radius ? (c.radius - t) * (c.radius - t) : -1.0;
  const auto off = [&](Point q) {
    const Point d = q - c.center;
    if (c.is_line) return std::abs(dot(n, d)) > t;
    const double d2 = dot(d, d);
    return d2 > outer || d2 < inner;
  };
  std::size_t count = off(points[p]) ? 1 : 0;
  for (std::uint32_t q : fit.side.all()) {
    if (count >= enough) break;
    if (off(points[q])) ++count;
  }
  return count >= enough;
}

bool is_exact_fit(const PointFit& fit, std::span<const Point> points, std::uint32_t p) {
  if (!fit.exists() || fit.last_neighbour == static_cast<std::uint32_t>(-1)) return false;
  // Exact when not one fitted point lies off the band (the test stops at the first that does, so
  // a noisy fit costs a point or two).
  const double band = kCleanFitResidual * distance(points[p], points[fit.last_neighbour]);
  return !residuals_above(fit, points, p, band, 1);
}

bool is_clean_fit(const PointFit& fit, std::span<const Point> points, std::uint32_t p) {
  return fit.size() >= kCleanFitMinSize && is_exact_fit(fit, points, p);
}

void order_sides(PointFit& fit, std::span<const Point> points, std::uint32_t p) {
  if (fit.ordered) return;
  // The lists are in kNN order, so list position breaks ties exactly as the kNN rank does.
  thread_local std::vector<Keyed> keyed;
  for (int s = 0; s < 2; ++s) {
    const auto list = fit.side[static_cast<std::size_t>(s)];
    keyed.clear();
    for (std::uint32_t j = 0; j < list.size(); ++j)
      keyed.emplace_back(order_key(fit.circle, points[p], points[list[j]]), j);
    if (s == 0) sort_list(list, keyed, OutwardL0{});
    else sort_list(list, keyed, OutwardL1{});
  }
  fit.ordered = true;
}

double outward_key(const CircleFit& circle, Point p, Point q) { return order_key(circle, p, q); }

bool is_fit_outlier(const CircleFit& circle, std::span<const Point> points, std::uint32_t p,
                    std::span<const std::uint32_t> neighbours) {
  if (!circle.valid || neighbours.empty()) return false;
  const double own = std::abs(circle.residual(points[p]));
  const double reach = distance(points[p], points[neighbours.back()]);
  // A distance of rounding size is no evidence (samples exactly on a circle or a line).
  if (!(own > 1e-9 * reach)) return false;
  // own > factor x the median |residual| of the neighbours, without sorting them: count those
  // within own / factor of the fit (on a circle: in squared distance to the centre, no square
  // root per point).
  std::size_t closer = 0;
  if (circle.is_line) {
    for (std::uint32_t q : neighbours)
      if (std::abs(circle.residual(points[q])) < own / kFitOutlierFactor) ++closer;
  } else {
    const OutlierBand band = outlier_band(circle.radius, own, reach);
    for (std::uint32_t q : neighbours) {
      const double d2 = squared_distance(points[q], circle.center);
      if (d2 > band.lo && d2 < band.hi) ++closer;
    }
  }
  return 2 * closer > neighbours.size();
}

bool is_conforming(const PointFit& fit, std::span<const Point> points, std::uint32_t p) {
  if (!fit.circle.valid || fit.side[0].empty() || fit.side[1].empty()) return false;
  if (!fit.ordered) throw InternalError("fitconnect internal error: Condition 3 on unordered sides");
  return conforming_with_ends(fit, points, p, fit.side[0].back(), fit.side[1].back());
}

}  // namespace fitconnect::detail
