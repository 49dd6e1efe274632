#include "core/features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/circle_fit.h"
#include "core/geometry.h"

namespace fitconnect::detail {
namespace {

/// The partner of `at` other than `from`, or kNone.
std::uint32_t other_partner(const ConnectState& st, std::uint32_t at, std::uint32_t from) {
  const auto& t = st.links[at];
  if (t[0] == from) return t[1];
  if (t[1] == from) return t[0];
  return kNone;
}


}  // namespace

std::uint32_t terminus_candidate(const ConnectState& st, std::uint32_t p) {
  if (st.state[p] != State::conforming || st.degree(p) != 1) return kNone;
  const std::uint32_t a = st.links[p][0] != kNone ? st.links[p][0] : st.links[p][1];
  const int s = st.side_in(p, a);
  if (s < 0) return kNone;
  // REF-BUG fix (§5.4 B): a partner without a second link is simply not a candidate.
  const std::uint32_t b = other_partner(st, a, p);
  if (b == kNone) return kNone;
  const std::uint32_t c = other_partner(st, b, a);
  if (c == kNone) return kNone;
  if (st.state[b] != State::curve || st.state[c] != State::curve) return kNone;
  if (st.side_in(p, b) != s || st.side_in(p, c) != s) return kNone;
  return a;
}

namespace {

using ChainRun = std::array<std::uint32_t, kChainEndSamples + 1>;

/// Fills run[from..] with the samples after run[from - 1] along the links, coming from
/// run[from - 2]; false if the chain ends first.
bool follow_chain(const ConnectState& st, ChainRun& run, std::size_t from) {
  for (std::size_t j = from; j < run.size(); ++j) {
    run[j] = other_partner(st, run[j - 1], run[j - 2]);
    if (run[j] == kNone) return false;
  }
  return true;
}

/// ends_smooth_chain()'s tests on a run p, then the samples of its chain: the fit of the run, or
/// an invalid one if the run fails them.
CircleFit smooth_run_fit(const ConnectState& st, const ChainRun& run) {
  double shortest = std::numeric_limits<double>::infinity(), longest_other = 0.0;
  for (std::size_t j = 0; j + 1 < run.size(); ++j) {
    const double link = distance(st.points[run[j]], st.points[run[j + 1]]);
    shortest = std::min(shortest, link);
    if (j > 0) longest_other = std::max(longest_other, link);
  }
  if (!(distance(st.points[run[0]], st.points[run[1]]) <= kChainEndLinkRatio * longest_other)) return {};
  const CircleFit circle = fit_circle(st.points, run);
  if (!circle.valid || !(residuals(circle, st.points, run).max_abs <= kChainEndResidual * shortest)) return {};
  return circle;
}

}  // namespace

bool ends_smooth_chain(const ConnectState& st, std::uint32_t p) {
  if (st.degree(p) != 1) return false;
  ChainRun run{};
  run[0] = p;
  run[1] = st.links[p][0] != kNone ? st.links[p][0] : st.links[p][1];
  return follow_chain(st, run, 2) && smooth_run_fit(st, run).valid;  // short chains: no
}

bool terminus_by_inconsistency(ConnectState& st, std::uint32_t p, std::uint32_t partner,
                               const PointFit& previous) {
  // The refit may mirror the side labels (the centre can flip sides): identify the feature's side
  // by the list holding the partner, not by the old index (§9.12).
  const int s = st.side_in(p, partner);
  const int slot = st.slot_of(p, partner);
  if (s < 0 || slot < 0 || !st.fit[p].side[1 - s].empty()) return false;
  const auto list = st.fit[p].side[s];
  const std::uint32_t walked = mark_chain(st, p, slot, list);
  const bool foreign = std::any_of(list.begin(), list.end(), [&](std::uint32_t x) {
    return is_on_curve(st.state[x]) && !st.chain_marks.has(x, walked);
  });
  if (!foreign) return false;
  st.fit[p] = previous;
  st.set_state(p, State::terminus);
  st.affected.insert(p);
  const int keep = st.side_in(p, partner);
  if (keep >= 0 && st.slot_of(p, partner) != keep) std::swap(st.links[p][0], st.links[p][1]);
  return true;
}


namespace {

/// e(p) of ALGORITHM.md §6.5: the largest distance of a fitted point, p included, from p's fit.
double noise_extent(const PointFit& f, std::span<const Point> points, std::uint32_t p) {
  return std::max(std::abs(f.circle.residual(points[p])), residuals(f.circle, points, f.side.all()).max_abs);
}

}  // namespace

bool much_noisier_fit(std::span<const Point> points, std::uint32_t p, const PointFit& before,
                      const PointFit& after) {
  if (after.size() < kNoisierEndFitMinSize || before.size() < kNoisierEndFitMinBefore ||
      !before.exists() || !after.exists())
    return false;
  const auto members = before.side.all();
  double e_before = noise_extent(before, points, p);
  // On noise-free samples e(before) is a rounding error: compare with a share of the reach.
  double reach2 = 0.0;
  for (std::uint32_t q : members) {
    const Point d = points[q] - points[p];
    reach2 = std::max(reach2, dot(d, d));
  }
  e_before = std::max(e_before, kNoisierEndFitFloor * std::sqrt(reach2));
  return residuals_above(after, points, p, kNoisierEndFitFactor * e_before, kNoisierEndFitMinOff);
}

bool fit_blends_smooth_curves(ConnectState& st, std::uint32_t p) {
  const PointFit& f = st.fit[p];
  // The cached smoothness first: on noisy inputs it fails at once, for almost every p.
  if (f.size() < kBlendFitMinSize || !f.exists() || st.knn[p].size() == 0 ||
      st.smooth_nearest_cached(p) != SmoothNearest::yes)
    return false;
  const auto members = f.side.all();
  const double d1 = distance(st.points[p], st.points[st.knn[p][0]]);
  return residuals(f.circle, st.points, members).max_abs > kBlendResidual * d1 &&
         noise_free_share_at_least(st, members, kBlendSmoothShare);
}

bool noise_free_share_at_least(ConnectState& st, std::span<const std::uint32_t> fitted, double share) {
  const auto rough_limit = static_cast<std::size_t>((1.0 - share) * static_cast<double>(fitted.size()));
  std::size_t rough = 0;
  for (std::uint32_t q : fitted)
    if (st.smooth_nearest_cached(q) != SmoothNearest::yes && ++rough > rough_limit) return false;
  return true;
}

namespace {

/// D1 for a CONFORMING p with one link: link the single NONCONFORMING point on its free side as a
/// TERMINUS (p becomes CURVE), or else make p the TERMINUS.
void attach_open_end(ConnectState& st, std::uint32_t p) {
  const PointFit& f = st.fit[p];
  const std::uint32_t partner = st.links[p][0] != kNone ? st.links[p][0] : st.links[p][1];
  int s = st.side_in(p, partner);
  if (s < 0) s = st.slot_of(p, partner);
  std::uint32_t x = kNone;
  int count = 0;
  for (std::uint32_t q : f.side[1 - s])
    if (st.state[q] == State::nonconforming) x = q, ++count;
  if (count == 1 && st.degree(x) == 0) {
    st.link(p, st.free_slot(p), x, st.side_in(x, p) == 0 ? 0 : 1);
    st.set_state(x, State::terminus);
    st.set_state(p, State::curve);
    st.affected.insert(p);
    st.affected.insert(x);
  } else {
    st.set_state(p, State::terminus);
    st.affected.insert(p);
  }
}

/// D2's partner for a one-sided NONCONFORMING p: the nearest unremoved point y on the non-empty
/// side, if y is an open end (CONFORMING, one link). Returns kNone otherwise.
std::uint32_t one_sided_partner(const ConnectState& st, std::uint32_t p, int ne) {
  const std::uint32_t q = first_outward(st.fit[p], st.points, p, ne,
                                        [&](std::uint32_t x) { return st.state[x] != State::removed; });
  return q != kNone && st.state[q] == State::conforming && st.degree(q) == 1 ? q : kNone;
}

/// The nearest sample beyond the end p, on the empty side of its tangent (`inward` points from p
/// to its nearest neighbour), among its kSmoothEndSearch nearest; kNone if there is none.
std::uint32_t nearest_beyond(const ConnectState& st, std::uint32_t p, Point inward) {
  for (std::size_t m = 32;; m *= 2) {
    const std::vector<std::uint32_t> near = st.index.nearest_others(p, m);
    for (std::uint32_t q : near)
      if (dot(st.points[q] - st.points[p], inward) < 0.0) return q;
    if (near.size() < m || m >= kSmoothEndSearch) return kNone;
  }
}

/// p and its kChainEndSamples nearest others (K(p)'s first, when K(p) holds them).
ChainRun with_nearest(const NeighborIndex& index, std::uint32_t p, const GrowingNeighbors& knn) {
  ChainRun run{};
  run[0] = p;
  const auto others = std::span(run).subspan(1);
  if (knn.size() >= others.size()) {
    for (std::size_t j = 0; j < others.size(); ++j) others[j] = knn[j];
  } else if (index.nearest_others(p, others.size(), others) < others.size()) {
    run[1] = kNone;  // fewer samples than that
  }
  return run;
}

}  // namespace

double nearest_fit_residual(const NeighborIndex& index, std::uint32_t p, const GrowingNeighbors& knn) {
  const auto run = with_nearest(index, p, knn);
  if (run[1] == kNone) return std::numeric_limits<double>::infinity();
  const std::span<const Point> pts = index.points();
  const CircleFit circle = fit_circle(pts, run);
  if (!circle.valid) return std::numeric_limits<double>::infinity();
  return residuals(circle, pts, run).max_abs / distance(pts[p], pts[run[1]]);
}

bool settle_smooth_end(ConnectState& st, std::uint32_t p) {
  const PointFit& f = st.fit[p];
  const GrowingNeighbors& knn = st.knn[p];
  if (st.state[p] != State::nonconforming || st.degree(p) != 0 || f.side[0].empty() == f.side[1].empty() ||
      knn.size() < kChainEndSamples)
    return false;
  const SmoothNearest smooth = st.smooth_nearest_cached(p);
  if (smooth == SmoothNearest::no) return false;
  const int ne = f.side[0].empty() ? 1 : 0;
  const std::uint32_t y = one_sided_partner(st, p, ne);
  if (y == kNone || st.side_in(y, p) != st.free_slot(y)) return false;
  CircleFit circle;
  if (smooth == SmoothNearest::yes) {
    circle = fit_circle(st.points, with_nearest(st.index, p, knn));
  } else {
    // The chain p would continue: its partner y (one link) and the samples after it.
    ChainRun run{};
    run[0] = p;
    run[1] = y;
    run[2] = st.links[y][0] != kNone ? st.links[y][0] : st.links[y][1];
    if (!follow_chain(st, run, 3)) return false;
    circle = smooth_run_fit(st, run);
    if (!circle.valid) return false;
  }
  const std::uint32_t beyond = nearest_beyond(st, p, st.points[knn[0]] - st.points[p]);
  if (beyond != kNone && !(std::abs(circle.residual(st.points[beyond])) >
                           kSmoothEndOffArc * distance(st.points[p], st.points[beyond])))
    return false;  // the curve goes on past a gap in its sampling
  st.link(p, ne, y, st.free_slot(y));
  st.set_state(y, State::curve);
  st.set_state(p, State::terminus);
  st.affected.insert(p);
  st.affected.insert(y);
  return true;
}

void settle_exhausted(ConnectState& st, std::uint32_t p, bool locally) {
  const PointFit& f = st.fit[p];
  if (st.state[p] == State::conforming && st.degree(p) == 1) {
    attach_open_end(st, p);  // D1
    return;
  }
  if (st.state[p] == State::nonconforming && (f.side[0].empty() != f.side[1].empty())) {
    // D2: all neighbours on one side; join the nearest unsettled open end there.
    const int ne = f.side[0].empty() ? 1 : 0;
    const std::uint32_t y = one_sided_partner(st, p, ne);
    if (y != kNone && st.degree(p) == 0) {
      st.link(p, ne, y, st.free_slot(y));
      st.set_state(y, State::curve);
      st.set_state(p, State::terminus);
      st.affected.insert(p);
      st.affected.insert(y);
    }
    // Otherwise p stays pending (REF); the loop stops once a whole pass changes nothing. Stopped
    // by the bound (connect.cpp) instead, it would stay pending for good and keep its neighbours
    // from settling: it is an outlier (D3).
    if (st.state[p] != State::nonconforming || !locally || !st.bound_open_ends) return;
  }
  // D3: an isolated outlier, or a conforming point that never found a partner.
  if (st.degree(p) > 0) unlink_all(st, p);
  st.set_state(p, State::removed);
}

bool unblock_open_end(ConnectState& st, std::uint32_t p) {
  const PointFit& f = st.fit[p];
  const std::uint32_t partner = st.links[p][0] != kNone ? st.links[p][0] : st.links[p][1];
  int linked = st.side_in(p, partner);
  if (linked < 0) linked = st.slot_of(p, partner);
  const int free_side = 1 - linked;
  const auto free_list = f.side[free_side];

  // Noise loops. e(p) over the fit, p included (§6.5).
  thread_local std::vector<std::uint32_t> fitted, loop, noise;
  fitted.assign(f.side.all().begin(), f.side.all().end());
  fitted.push_back(p);
  const double band = 2.0 * residuals(f.circle, st.points, fitted).max_abs;
  noise.clear();
  const std::uint32_t walked = st.chain_marks.fresh();
  for (std::uint32_t q : free_list) {
    if (st.state[q] != State::curve || st.chain_marks.has(q, walked)) continue;
    // Walk one way from q while on the free side; a loop comes back to q. Every point is walked
    // once: a walk that meets an earlier walk's point is not on a loop through q.
    loop.assign(1, q);
    st.chain_marks.stamp[q] = walked;
    std::uint32_t prev = q, cur = st.links[q][0];
    bool closed = false;
    while (cur != kNone && st.side_in(p, cur) == free_side) {
      if (cur == q) {
        closed = true;
        break;
      }
      if (st.chain_marks.has(cur, walked)) break;
      st.chain_marks.stamp[cur] = walked;
      loop.push_back(cur);
      const std::uint32_t next = other_partner(st, cur, prev);
      prev = cur;
      cur = next;
    }
    if (!closed) continue;
    Point lo = st.points[q], hi = lo;
    for (std::uint32_t x : loop) {
      lo = {std::min(lo.x, st.points[x].x), std::min(lo.y, st.points[x].y)};
      hi = {std::max(hi.x, st.points[x].x), std::max(hi.y, st.points[x].y)};
    }
    if (distance(lo, hi) <= band) noise.insert(noise.end(), loop.begin(), loop.end());
  }
  for (std::uint32_t x : noise)
    if (st.degree(x) > 0) unlink_all(st, x);

  // Termini that cannot reach p.
  bool woke = false;
  for (std::uint32_t t : free_list) {
    if (st.state[t] != State::terminus || st.side_in(t, p) >= 0) continue;
    // A terminus at the growth cap, or holding every other sample (a tile's are not all there
    // are), cannot grow towards p: woken, it would be settled again at once, and p would wake it
    // again on its next visit, pass after pass.
    if (st.knn[t].size() >= kGrowthCap || (!st.frontier && st.knn[t].exhausted(st.index))) continue;
    const bool reaches = holds_in_knn(st, t, p);
    // A terminus already holding p in K past the bound would be settled again at once, and so
    // would a clean one (bounded by its neighbours' fits, docs/algorithm.md "Clean open ends"):
    // p would wake it again on its next visit, pass after pass.
    if (reaches && (st.knn[t].size() >= kOpenEndGrowthFloor || is_clean_end(st, t)))
      continue;
    if (!reaches) st.woken_by[t] = p;
    st.set_state(t, State::conforming);
    woke = true;
  }
  return !noise.empty() || woke;
}

bool segments_intersect(Point a, Point b, Point c, Point d) {
  auto orient = [](Point p, Point q, Point r) {
    const double v = cross(q - p, r - p);
    const double scale = std::max({std::abs(q.x - p.x), std::abs(q.y - p.y), std::abs(r.x - p.x),
                                   std::abs(r.y - p.y)});
    if (std::abs(v) <= 1e-14 * scale * scale) return 0;
    return v > 0 ? 1 : -1;
  };
  auto on_segment = [](Point p, Point q, Point r) {  // r collinear with p-q: is it within?
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

namespace {

/// The local spacing of p (local_spacing()), with `nearest(q, k, out)` giving q's first k
/// neighbours (nearest first, as NeighborIndex::nearest_others()) through `out` and returning how
/// many there are; 0 where p has fewer than kIsolationNeighbours others. Its nearest neighbour
/// through `nearest_of_p`.
template <typename Nearest>
double spacing_around(std::span<const Point> pts, std::uint32_t p, Nearest&& nearest,
                      std::uint32_t* nearest_of_p = nullptr) {
  std::array<std::uint32_t, kIsolationNeighbours> buffer{};
  const std::span<const std::uint32_t> near = nearest(p, kIsolationNeighbours, buffer);
  if (near.size() < kIsolationNeighbours) return 0.0;  // too few samples to tell
  if (nearest_of_p != nullptr) *nearest_of_p = near[0];
  std::array<double, kIsolationNeighbours> spacing{};
  for (std::size_t j = 0; j < near.size(); ++j) {
    std::array<std::uint32_t, kIsolationNeighbours> theirs{};
    const auto list = nearest(near[j], kIsolationSpacingRank, theirs);
    spacing[j] = list.empty() ? 0.0 : distance(pts[near[j]], pts[list.back()]);
  }
  const std::size_t m = near.size();
  std::nth_element(spacing.begin(), spacing.begin() + m / 2, spacing.begin() + m);
  return spacing[m / 2];
}

/// is_isolated_sample() for a `nearest` as spacing_around() takes it.
template <typename Nearest>
bool isolated(std::span<const Point> pts, std::uint32_t p, Nearest&& nearest) {
  std::uint32_t first = 0;
  const double median = spacing_around(pts, p, nearest, &first);
  return median > 0.0 && distance(pts[p], pts[first]) > kIsolationRatio * median;
}

/// `nearest` for spacing_around() from the lists cached in K (every sample's first kPrefetched,
/// prefetch_neighbours()), which spare the tree queries: the same lists, in the same order.
auto cached_nearest(const ConnectState& st) {
  return [&st](std::uint32_t q, std::size_t k, std::span<std::uint32_t> out) {
    const auto cached = st.knn[q].cached();
    if (cached.size() >= k) return cached.first(k);
    return std::span<const std::uint32_t>(out.data(), st.index.nearest_others(q, k, out.first(k)));
  };
}

}  // namespace

bool is_isolated_sample(const NeighborIndex& index, std::uint32_t p) {
  return isolated(index.points(), p, [&](std::uint32_t q, std::size_t k, std::span<std::uint32_t> out) {
    return std::span<const std::uint32_t>(out.data(), index.nearest_others(q, k, out.first(k)));
  });
}

bool is_isolated_sample(const ConnectState& st, std::uint32_t p) {
  return isolated(st.points, p, cached_nearest(st));
}

double local_spacing(const ConnectState& st, std::uint32_t p) {
  return spacing_around(st.points, p, cached_nearest(st));
}

bool conforms_across_gap(const ConnectState& st, std::uint32_t p) {
  const PointFit& f = st.fit[p];
  if (!f.conforming || f.side[0].empty() || f.side[1].empty() || st.knn[p].size() == 0) return false;
  const Point o = st.points[p];
  const auto squared = [&](std::uint32_t q) { const Point d = st.points[q] - o; return dot(d, d); };
  // The nearest fitted point on a side is no farther than the first along the arc, and p's
  // nearest neighbour no farther than either: two cheap tests settle nearly every fit.
  const double limit2 = kGapRatio * kGapRatio * squared(st.knn[p][0]);
  double spacing = -1.0;  // measured once, where needed
  for (int i = 0; i < 2; ++i) {
    if (squared(f.side[i][0]) <= limit2) continue;
    double nearest2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t q : f.side[i]) nearest2 = std::min(nearest2, squared(q));
    if (nearest2 <= limit2) continue;
    if (spacing < 0.0) spacing = local_spacing(st, p);
    if (spacing > 0.0 && nearest2 > kGapRatio * kGapRatio * spacing * spacing)
      return !is_exact_fit(f, st.points, p);
  }
  return false;
}

namespace {

/// Relinks the detour a-p-b of the CURVE point p as a-b; undone (false) where a or b would then
/// break Condition 4.
bool bypass_detour(ConnectState& st, std::uint32_t p) {
  const std::uint32_t a = st.links[p][0], b = st.links[p][1];
  if (st.state[a] == State::corner || st.state[b] == State::corner || st.slot_of(a, b) >= 0) return false;
  const int ja = st.slot_of(a, p), jb = st.slot_of(b, p);
  st.links[a][ja] = b;
  st.links[b][jb] = a;
  st.links[p] = {kNone, kNone};
  st.set_state(p, State::removed);  // off the curves, for Condition 4's walk
  if (is_consistent(st, a) && is_consistent(st, b)) return true;
  st.set_state(p, State::curve);
  st.links[a][ja] = p;
  st.links[b][jb] = p;
  st.links[p] = {a, b};
  return false;
}

/// Removes the TERMINUS p, and then its partner too while that is left without links or is an
/// isolated end itself. Returns how many samples it removed.
std::size_t drop_isolated_end(ConnectState& st, std::uint32_t p) {
  std::size_t dropped = 0;
  while (true) {
    const int jp = st.links[p][0] != kNone ? 0 : 1;
    const std::uint32_t q = st.links[p][jp];
    const int jq = st.slot_of(q, p);
    // A corner keeps two CURVE partners (§4.5 rule 1): neither it nor its partner is cut short.
    const std::uint32_t beyond = st.links[q][1 - jq];
    if (st.state[q] == State::corner || (beyond != kNone && st.state[beyond] == State::corner))
      return dropped;
    st.links[p][jp] = kNone;
    st.links[q][jq] = kNone;
    if (st.degree(q) == 1 && !is_consistent(st, q)) {
      st.links[p][jp] = q;
      st.links[q][jq] = p;
      return dropped;
    }
    st.set_state(p, State::removed);
    ++dropped;
    if (st.degree(q) == 0) {
      st.set_state(q, State::removed);
      return dropped + 1;
    }
    st.set_state(q, State::terminus);
    if (!is_isolated_sample(st, q)) return dropped;
    p = q;
  }
}

}  // namespace

std::size_t drop_isolated_detours(ConnectState& st) {
  std::size_t dropped = 0;
  const auto pts = st.points;
  for (std::uint32_t p = 0; p < st.size(); ++p) {
    if (st.state[p] == State::curve) {
      // The shape of a detour first: two distances, where the isolation test reads 9 lists.
      const Point a = pts[st.links[p][0]], b = pts[st.links[p][1]];
      const double ab = distance(a, b);
      if (ab >= kDetourSpan * std::min(distance(pts[p], a), distance(pts[p], b))) continue;
      if (is_isolated_sample(st, p) && bypass_detour(st, p)) ++dropped;
    } else if (st.state[p] == State::terminus && is_isolated_sample(st, p)) {
      dropped += drop_isolated_end(st, p);
    }
  }
  return dropped;
}

namespace {

/// The distance from sample a to its second nearest (about the spacing along a curve, twice it
/// at an open end), from the cached K, else 0.
double second_nearest_distance(const ConnectState& st, std::uint32_t a) {
  const auto cached = st.knn[a].cached();
  return cached.size() >= 2 ? distance(st.points[a], st.points[cached[1]]) : 0.0;
}

/// Whether each end of the edge p-q lies on the other's fitted circle (or line), within
/// kEmptyEdgeFitFactor times that fit's noise extent or the spacing s: the bridge of a gap in
/// the sampling of one curve. Never for a corner, whose edges leave its fit by definition.
bool is_fit_continued(const ConnectState& st, std::uint32_t p, std::uint32_t q, double s) {
  const auto close_to_fit = [&](std::uint32_t a, std::uint32_t b) {
    const PointFit& f = st.fit[a];
    if (st.state[a] == State::corner || !f.exists()) return false;
    const double noise = noise_extent(f, st.points, a);
    return std::abs(f.circle.residual(st.points[b])) <= std::max(kEmptyEdgeFitFactor * noise, s);
  };
  return close_to_fit(p, q) && close_to_fit(q, p);
}

/// Whether the edge p-q crosses empty space: it is longer than 2 kEmptyEdgeFactor times the
/// spacing s of its ends (the larger of their distances to their 2nd nearest), some point along
/// it (tested every s / 2) lies farther than kEmptyEdgeFactor s from every sample, and it does
/// not continue the fits of both ends (is_fit_continued()).
bool crosses_empty_space(const ConnectState& st, std::uint32_t p, std::uint32_t q) {
  const auto pts = st.points;
  const double length = distance(pts[p], pts[q]);
  // Two reads of the cached K per edge: the pass costs 2 % of a noise-free circle of 10^6.
  const double s = std::max(second_nearest_distance(st, p), second_nearest_distance(st, q));
  if (s <= 0.0 || length <= 2.0 * kEmptyEdgeFactor * s) return false;
  const double limit2 = kEmptyEdgeFactor * kEmptyEdgeFactor * s * s;
  // At most kEmptyEdgeSteps tests: ends whose 2nd nearest lies next to them (near-duplicates, a
  // tight cluster) would ask for astronomically many (a fuzzer's input: 2e291). Coarser steps
  // can only miss a gap, so such an edge is kept rather than cut.
  const double wanted = std::ceil(length / (0.5 * s));
  const auto steps = wanted < static_cast<double>(kEmptyEdgeSteps) ? static_cast<std::size_t>(wanted)
                                                                    : kEmptyEdgeSteps;
  bool empty = false;
  for (std::size_t j = 1; j < steps && !empty; ++j) {
    const double t = static_cast<double>(j) / static_cast<double>(steps);
    const Point x = pts[p] + t * (pts[q] - pts[p]);
    const Point d = pts[st.index.nearest_one(x)] - x;
    empty = dot(d, d) > limit2;
  }
  return empty && !is_fit_continued(st, p, q, s);
}

}  // namespace

std::size_t cut_edges_across_empty_space(ConnectState& st) {
  // Decided on the state the loop left, then cut: the result does not depend on the order.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> cuts;
  for (std::uint32_t p = 0; p < st.size(); ++p)
    for (std::uint32_t q : st.links[p])
      if (q != kNone && p < q && crosses_empty_space(st, p, q)) cuts.emplace_back(p, q);
  for (const auto& [p, q] : cuts) {
    st.links[p][st.slot_of(p, q)] = kNone;
    st.links[q][st.slot_of(q, p)] = kNone;
  }
  // An end left with one link is a TERMINUS (a corner too: it has lost one of its runs); one
  // left with none is no curve.
  for (const auto& [p, q] : cuts)
    for (std::uint32_t x : {p, q}) {
      const int deg = st.degree(x);
      if (deg == 1 && st.state[x] != State::terminus) st.set_state(x, State::terminus);
      if (deg == 0 && st.state[x] != State::removed) st.set_state(x, State::removed);
    }
  return cuts.size();
}

bool try_sharp_corner(ConnectState& st, std::uint32_t p) {
  const PointFit& f = st.fit[p];
  const auto pts = st.points;
  // Membership in D and in the traced runs by marks: O(1) per test (D can be large).
  // D's CURVE points, collected without a branch per point (written always, counted if CURVE).
  thread_local std::vector<std::uint32_t> curve_points;
  const auto all = f.side.all();
  if (curve_points.size() < all.size()) curve_points.resize(all.size());
  std::size_t curve_count = 0;
  const std::uint32_t in_d_tag = st.side_marks.fresh();
  for (std::uint32_t q : all) {
    st.side_marks.stamp[q] = in_d_tag;
    curve_points[curve_count] = q;
    curve_count += st.state[q] == State::curve ? 1 : 0;
  }
  // Two open runs need two CURVE points in D: most non-conforming visits stop here.
  if (curve_count < 2) return false;
  const std::span<const std::uint32_t> starts(curve_points.data(), curve_count);
  auto in_d = [&](std::uint32_t x) { return x != kNone && st.side_marks.has(x, in_d_tag); };
  const std::uint32_t traced_tag = st.chain_marks.fresh();

  // 1. Trace the curve runs through the neighbourhood. REF starts from the CURVE points by index;
  // a run is the same path whichever of its points it is traced from, and any through-run ends
  // the test, so only the order of the open runs depends on it: each is keyed by the first of
  // its CURVE points in index order, and they are sorted by that key at the end (no sort of all
  // starts, which most visits would pay for before finding a through-run).
  struct Run {
    std::vector<std::uint32_t> points;  // inner end first, exit end last
    std::uint32_t exit = kNone;         // the partner outside D of the last point
    std::uint32_t first = kNone;        // the smallest order_of() of its CURVE points
  };
  // Scratch kept between calls (one set per thread): this test runs on most non-conforming
  // visits, and a heap block per open run was 2 % of the instructions on the noisy BUNNY.
  thread_local std::array<Run, 2> open_runs;
  std::size_t open_count = 0;
  for (std::uint32_t m : starts) {
    if (st.chain_marks.has(m, traced_tag)) continue;
    thread_local std::vector<std::uint32_t> seq[2];  // scratch: most runs are traced and dropped
    seq[0].clear();
    seq[1].clear();
    bool exits[2] = {false, false};
    std::uint32_t exit_point[2] = {kNone, kNone};
    for (int dir = 0; dir < 2; ++dir) {
      std::uint32_t prev = m, cur = st.links[m][dir];
      for (std::size_t guard = 0; guard < f.size(); ++guard) {
        if (cur == kNone || cur == m) break;
        if (!in_d(cur)) {
          exits[dir] = cur != p;
          exit_point[dir] = cur;
          break;
        }
        seq[dir].push_back(cur);
        const std::uint32_t next = st.links[cur][0] == prev ? st.links[cur][1] : st.links[cur][0];
        prev = cur;
        cur = next;
      }
    }
    st.chain_marks.stamp[m] = traced_tag;
    for (const auto& s : seq)
      for (std::uint32_t x : s) st.chain_marks.stamp[x] = traced_tag;
    if (exits[0] && exits[1]) return false;  // 2. a through-run: nothing happens
    if (exits[0] == exits[1]) continue;
    if (open_count == 2) return false;  // a third open run: a T-junction (unsupported)
    Run& run = open_runs[open_count++];
    run.points.assign(seq[0].rbegin(), seq[0].rend());
    run.points.push_back(m);
    run.points.insert(run.points.end(), seq[1].begin(), seq[1].end());
    if (exits[0]) std::reverse(run.points.begin(), run.points.end());
    run.exit = exits[0] ? exit_point[0] : exit_point[1];
    run.first = kNone;
    for (std::uint32_t x : run.points)
      if (st.state[x] == State::curve) run.first = std::min(run.first, st.order_of(x));
  }
  if (open_count != 2) return false;  // more would be a T-junction (unsupported)
  if (open_runs[1].first < open_runs[0].first) std::swap(open_runs[0], open_runs[1]);
  const auto d = f.side.all();

  // 3. Angle test: where each run leaves the neighbourhood disc, seen from p, <= 60 degrees.
  double rho = 0.0;  // the disc's radius (computed only now: most visits never get here)
  for (std::uint32_t q : d) rho = std::max(rho, distance(pts[p], pts[q]));
  Point x_r[2];
  for (int r = 0; r < 2; ++r) {
    const Point u = pts[open_runs[r].points.back()], v = pts[open_runs[r].exit];
    const Point uv = v - u, pu = u - pts[p];
    const double a = squared_norm(uv), b = 2.0 * dot(pu, uv), c = squared_norm(pu) - rho * rho;
    if (a == 0.0) return false;
    const double root = std::sqrt(std::max(0.0, b * b - 4.0 * a * c));
    double t = (-b - root) / (2.0 * a);
    if (t < -1e-4 || t > 1.0 + 1e-4) t = (-b + root) / (2.0 * a);
    x_r[r] = u + t * uv;
  }
  const Point e1 = x_r[0] - pts[p], e2 = x_r[1] - pts[p];
  const double phi = std::abs(std::atan2(cross(e1, e2), dot(e1, e2))) * 180.0 / std::numbers::pi;
  if (phi > 60.0) return false;

  // 3'. Beside a clean curve, no corner edge much longer than its run's edges (a deviation from
  // REF, docs/algorithm.md "Clean curves"). Noisy samples have no clean points: nothing changes.
  if (st.spare_clean_curves && st.clean_fixed_count > 0 &&
      std::any_of(d.begin(), d.end(), [&](std::uint32_t q) { return st.clean_fixed[q] != 0; })) {
    for (const Run& run : open_runs) {
      const auto& r = run.points;
      double longest = distance(pts[r.back()], pts[run.exit]);
      for (std::size_t i = 0; i + 1 < r.size(); ++i)
        longest = std::max(longest, distance(pts[r[i]], pts[r[i + 1]]));
      if (distance(pts[p], pts[r.front()]) > kCornerEdgeMaxRatio * longest) return false;
    }
  }

  // 3''. No isolated sample is a corner (a deviation from REF, docs/algorithm.md "Isolated samples
  // are not corners"): an outlier between the ends of a gap would join them by two long edges.
  if (st.remove_fit_outliers && is_isolated_sample(st, p)) return false;

  // 4. Crossing test: the new edges p-f_R must not cross existing edges near p.
  auto linkable = [&](std::uint32_t x) {
    const State s = st.state[x];
    return s == State::conforming || s == State::curve || s == State::terminus;
  };
  thread_local std::vector<std::uint32_t> ends;  // scratch
  ends.assign(d.begin(), d.end());
  ends.push_back(p);
  for (const Run& run : open_runs) {
    const std::uint32_t fr = run.points.front();
    for (std::uint32_t a : ends) {
      if (!linkable(a)) continue;
      for (std::uint32_t b : st.links[a]) {
        if (b == kNone || !linkable(b) || a == fr || b == fr) continue;
        if (segments_intersect(pts[p], pts[fr], pts[a], pts[b])) return false;
      }
    }
  }
  // Each inner end must be left with exactly one link once p's old links are gone, so that
  // linking it to p makes it a proper CURVE point (G1).
  for (const Run& run : open_runs) {
    const std::uint32_t fr = run.points.front();
    if (st.degree(fr) - (st.slot_of(fr, p) >= 0 ? 1 : 0) != 1) return false;
  }

  // 5. Commit. Unlinking p's old links can dissolve a neighbouring corner and with it an inner
  // end's other link; then the corner is off (p stays NONCONFORMING, as after a failed test).
  if (st.degree(p) > 0) {
    unlink_all(st, p);
    for (const Run& run : open_runs)
      if (st.degree(run.points.front()) != 1) return false;
  }
  st.set_state(p, State::corner);
  st.affected.insert(p);
  for (const Run& run : open_runs) {
    const std::uint32_t fr = run.points.front();
    st.link(p, st.free_slot(p), fr, st.free_slot(fr));
    st.set_state(fr, State::curve);
    st.affected.insert(fr);
  }
  return true;
}

}  // namespace fitconnect::detail
