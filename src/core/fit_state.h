// Per-point fit state: the circle fitted to {p} ∪ K(p), its two side lists, and Condition 3.
// Paper §4.1-4.2 ("Conforming fit"); ALGORITHM.md §4.1-4.3.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "core/circle_fit.h"

namespace fitconnect::detail {

/// L0 and L1 in one buffer, L0 first: one allocation per fit instead of two (a fit is stored for
/// every sample, and one is made per visit), and none for fits of up to kInline neighbours, whose
/// lists sit in the object itself (most fits on curves with little noise: a malloc and a free per
/// visit were 7 % of the visit loop's instructions on the noise-free circle, docs/performance.md,
/// 11th round). side[s] is a view of list s; all() both, L0 first. A view lives as long as the
/// object keeps its contents: moving the lists elsewhere, like assigning to them, ends it.
class SideLists {
 public:
  static constexpr std::uint32_t kInline = 6;

  SideLists() = default;
  SideLists(std::span<const std::uint32_t> l0, std::span<const std::uint32_t> l1);
  SideLists(const SideLists& other);
  SideLists& operator=(const SideLists& other);
  SideLists(SideLists&& other) noexcept { take(other); }
  SideLists& operator=(SideLists&& other) noexcept {
    if (this != &other) {
      release();
      take(other);
    }
    return *this;
  }
  ~SideLists() { release(); }

  [[nodiscard]] std::span<std::uint32_t> operator[](std::size_t s) {
    return s == 0 ? std::span<std::uint32_t>(data(), n0_)
                  : std::span<std::uint32_t>(data() + n0_, n1_);
  }
  [[nodiscard]] std::span<const std::uint32_t> operator[](std::size_t s) const {
    return s == 0 ? std::span<const std::uint32_t>(data(), n0_)
                  : std::span<const std::uint32_t>(data() + n0_, n1_);
  }
  [[nodiscard]] std::span<std::uint32_t> all() { return {data(), count()}; }
  [[nodiscard]] std::span<const std::uint32_t> all() const { return {data(), count()}; }

 private:
  [[nodiscard]] std::size_t count() const { return std::size_t{n0_} + n1_; }
  [[nodiscard]] bool on_heap() const { return count() > kInline; }
  [[nodiscard]] std::uint32_t* data() { return on_heap() ? heap_ : inline_; }
  [[nodiscard]] const std::uint32_t* data() const { return on_heap() ? heap_ : inline_; }
  void release() {
    if (on_heap()) delete[] heap_;
    n0_ = n1_ = 0;
  }
  /// Takes other's lists and leaves it empty (this one must hold no heap block).
  void take(SideLists& other) noexcept {
    n0_ = other.n0_;
    n1_ = other.n1_;
    if (other.on_heap()) heap_ = other.heap_;
    else std::memcpy(inline_, other.inline_, sizeof inline_);
    other.n0_ = other.n1_ = 0;  // other no longer owns a heap block
  }

  union {
    std::uint32_t* heap_;  // count() > kInline
    std::uint32_t inline_[kInline] = {};
  };
  std::uint32_t n0_ = 0, n1_ = 0;
};

/// The fitted neighbourhood of a sample p.
struct PointFit {
  CircleFit circle;
  /// L0 (angles below 0, running from p towards -pi) and L1 (angles >= 0, from p towards +pi):
  /// the fitted neighbours (p excluded), each list ordered outward from p along the arc (§4.2).
  SideLists side;
  bool conforming = false;  ///< Condition 3 holds (§4.3)
  /// p lies far outside this fit: a fit of kFitOutlierMinSize points or more in which more than
  /// half of p's neighbours lie within a tenth of p's distance to the circle (is_fit_outlier()).
  /// Not evaluated on smaller fits.
  bool p_is_outlier = false;
  /// The side lists are in outward order. A non-conforming fit made with SideOrder::if_conforming
  /// has them in kNN order (same members) until order_sides(): most such fits are rejected at once.
  bool ordered = true;
  /// The farthest fitted neighbour (the last of the K(p) prefix the fit was made of), or
  /// UINT32_MAX: side_in() compares distances with it, and reading it here spares a visit the
  /// load of K(p)'s list (in the padding: the struct does not grow).
  std::uint32_t last_neighbour = static_cast<std::uint32_t>(-1);

  /// 0 or 1 when q is in L0 or L1, -1 when q is not in this fit.
  [[nodiscard]] int side_of(std::uint32_t q) const;
  /// Rank of q in side list s (0 = next to p), or -1.
  [[nodiscard]] int rank_in(int s, std::uint32_t q) const;
  /// 1 + |L0| + |L1|: the number of fitted points (Table 1's "Operations" unit).
  [[nodiscard]] std::size_t size() const { return 1 + side[0].size() + side[1].size(); }
  /// True once a fit exists (a fitted point always has at least one neighbour).
  [[nodiscard]] bool exists() const { return circle.valid; }
};

/// is_clean_fit(): the smallest fit that can be clean (three points always lie on a circle), and
/// the largest residual, as a share of the fit's reach, that a clean fit may have. Noise-free
/// samples of lines and circles fit to rounding, of Bézier drawings mostly to 1e-6 .. 1e-3; the
/// fits that F6 meets on the paper's noisy files lie above 1e-2 (docs/algorithm.md "Clean
/// curves").
inline constexpr std::size_t kCleanFitMinSize = 6;
inline constexpr double kCleanFitResidual = 1e-3;

/// \brief Whether `enough` or more fitted points of `fit` (p included) lie farther than `t` from its
/// circle or line, by squared distances (no square root per point; the test runs on many refits
/// of open ends), stopping at the `enough`-th.
bool residuals_above(const PointFit& fit, std::span<const Point> points, std::uint32_t p, double t,
                     std::size_t enough);

/// \brief Whether no fitted point of p's fit (p included) lies farther from its circle or line
/// than kCleanFitResidual times its reach, whatever its size (three points always do).
bool is_exact_fit(const PointFit& fit, std::span<const Point> points, std::uint32_t p);

/// \brief Whether p's fit is clean (Options::spare_clean_curves): it holds kCleanFitMinSize points
/// or more and none (p included) lies farther from its circle or line than kCleanFitResidual
/// times its reach (the distance from p to its farthest fitted neighbour, fit.last_neighbour): a
/// noise-free stretch of curve. Stops at the first point off the band.
bool is_clean_fit(const PointFit& fit, std::span<const Point> points, std::uint32_t p);

/// The smallest fit (1 + |L0| + |L1|) on which make_fit() tests whether p is an outlier of it:
/// on smaller ones the median residual says little (and the paper's data then changes: from 16
/// points eight shared files do, from 24 or 32 none; docs/algorithm.md "Outliers of their own
/// fit").
inline constexpr std::size_t kFitOutlierMinSize = 32;
/// p is an outlier of its fit when its distance to the circle is more than this many times that
/// of the median fitted neighbour.
inline constexpr double kFitOutlierFactor = 10.0;

/// \brief Whether p lies far outside the fit of {p} ∪ neighbours: its distance to the circle
/// (or line) is more than kFitOutlierFactor times that of more than half of its neighbours, and
/// more than a rounding error (1e-9 of its distance to the farthest neighbour). Paper §4.3
/// (Condition 3) tests only that p's projection lies inside the fitted arc, which an outlier
/// beside a curve passes as soon as its neighbourhood is a long enough piece of that curve.
/// \param neighbours K(p), sorted by distance (p not included)
bool is_fit_outlier(const CircleFit& circle, std::span<const Point> points, std::uint32_t p,
                    std::span<const std::uint32_t> neighbours);

/// When make_fit() puts the side lists in outward order: always, or only for a conforming fit.
enum class SideOrder { always, if_conforming };

/// \brief Fits {p} ∪ neighbours (Hyper fit), splits the neighbours into side lists by their signed
/// angle around the centre from the ray centre->p (stable on ties, kNN order, p first) and
/// evaluates Condition 3 on the projected points.
/// \param points     all (distinct) samples
/// \param p          the sample the fit belongs to
/// \param neighbours K(p), sorted by distance (p not included)
PointFit make_fit(std::span<const Point> points, std::uint32_t p,
                  std::span<const std::uint32_t> neighbours, SideOrder order = SideOrder::always);

/// The sort key of q on p's fit: increasing with the signed position along the fit (§4.2).
double outward_key(const CircleFit& circle, Point p, Point q);

/// \brief The first point of side list s, in outward order, that satisfies `pred`, or -1 (as
/// std::uint32_t) if none does. O(k) on an unordered fit, without sorting it.
template <class Pred>
std::uint32_t first_outward(const PointFit& fit, std::span<const Point> points, std::uint32_t p,
                            int s, Pred pred) {
  const auto list = fit.side[static_cast<std::size_t>(s)];
  constexpr auto none = static_cast<std::uint32_t>(-1);
  if (fit.ordered) {
    for (std::uint32_t q : list)
      if (pred(q)) return q;
    return none;
  }
  // Outward on L0 is decreasing key, later kNN rank first on ties; on L1 increasing key, earlier
  // rank first (see make_fit).
  std::uint32_t best = none;
  double best_key = 0.0;
  for (std::uint32_t q : list) {
    if (!pred(q)) continue;
    const double key = outward_key(fit.circle, points[p], points[q]);
    if (best == none || (s == 0 ? key >= best_key : key < best_key)) {
      best = q;
      best_key = key;
    }
  }
  return best;
}

/// Puts the side lists of a fit made by make_fit(..., SideOrder::if_conforming) in outward order,
/// exactly as make_fit(..., SideOrder::always) would have.
void order_sides(PointFit& fit, std::span<const Point> points, std::uint32_t p);

/// \brief Condition 3 (§4.3): both side lists non-empty and, with t0/t1 the farthest neighbour on
/// each side, the projected chord t̂0 t̂1 strictly longer than p̂ t̂0 and p̂ t̂1. For a line fit: one
/// neighbour strictly on each side of p. A fitted point at the circle centre fails it (§9.6).
bool is_conforming(const PointFit& fit, std::span<const Point> points, std::uint32_t p);

}  // namespace fitconnect::detail
