#include "core/connect.h"

#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "core/features.h"
#include "core/pass_fits.h"
#include "core/tile_phase.h"
#include "core/geometry.h"
#include "core/huge_pages.h"
#include "core/parallel.h"
#include "fitconnect/errors.h"

namespace fitconnect::detail {
namespace {

/// One end of a removed link: put it back into play (§5.5). A CORNER dissolves completely (it
/// needs both partners), demoting its other partner; a CURVE or TERMINUS becomes CONFORMING.
/// As in REF, a corner whose partner merely stops being CURVE is left until Q reaches it
/// (§4.5 rule 1); dissolving it eagerly changes results on the paper's data (fish, BUNNY).
void lost_link(ConnectState& st, std::uint32_t x) {
  const State s = st.state[x];
  if (s == State::corner) {
    st.set_state(x, State::nonconforming);
    for (int i = 0; i < 2; ++i) {
      const std::uint32_t r = st.links[x][i];
      if (r == kNone) continue;
      st.links[x][i] = kNone;
      st.links[r][st.slot_of(r, x)] = kNone;
      lost_link(st, r);
    }
    st.affected.insert(x);
  } else if (s == State::curve || s == State::terminus) {
    st.set_state(x, State::conforming);
  }
}

/// F1: the farthest neighbour on side i that has p in its own fit and its slot facing p free.
std::uint32_t farthest_consistent_neighbour(const ConnectState& st, std::uint32_t p, int i) {
  const auto list = st.fit[p].side[i];
  for (std::size_t j = list.size(); j-- > 0;) {
    const std::uint32_t q = list[j];
    const State s = st.state[q];
    if (s != State::conforming && s != State::terminus && s != State::curve) continue;
    // A CURVE point never accepts a new partner: test that first, it needs no look at q's fit.
    if (s == State::curve && st.slot_of(q, p) < 0) continue;
    const int jq = st.side_in(q, p);
    if (jq < 0) continue;
    if (s != State::curve && st.links[q][jq] != kNone && st.links[q][jq] != p) continue;
    return q;
  }
  return kNone;
}

/// Purge(x, s) (F6): cut every fixed curve point in L_s(x) that is not on x's own chain.
void purge(ConnectState& st, std::uint32_t x, int s) {
  // x's list is only read before anything is cut (and cutting demotes, which never reorders a
  // fit), so a view of it will do.
  const auto list = st.fit[x].side[s];
  // Collect first: unlinking changes the links the walk follows (and the marks are scratch).
  const std::uint32_t walked = mark_chain(st, x, s, list);
  thread_local std::vector<std::uint32_t> foreign;  // scratch: a purge runs on most links
  foreign.clear();
  for (std::uint32_t y : list)
    if (is_on_curve(st.state[y]) && !st.chain_marks.has(y, walked)) foreign.push_back(y);
  // A deviation from REF (docs/algorithm.md "Clean curves"): a fit that is not clean does not cut
  // a curve point whose fit is. The link loses instead: x gives up its partner on side s, which
  // leaves x consistent (Condition 4 asks nothing of a side without a partner).
  if (st.spare_clean_curves && st.clean_fixed_count > 0 && !foreign.empty() &&
      std::any_of(foreign.begin(), foreign.end(), [&](std::uint32_t y) { return st.clean_fixed[y] != 0; }) &&
      !is_clean_fit(st.fit[x], st.points, x)) {
    unlink_one(st, x, s);
    return;
  }
  for (std::uint32_t y : foreign)
    if (is_on_curve(st.state[y])) unlink_all(st, y);  // an earlier cut may have freed it already
}

/// Whether p's fit holds a point y off p's chain on its side (Chain(p, s), walked from the partner
/// in that list) for which `wanted(y)` holds.
template <typename Wanted>
bool holds_off_chain(const ConnectState& st, std::uint32_t p, Wanted&& wanted) {
  const PointFit& f = st.fit[p];
  for (int i = 0; i < 2; ++i) {
    const auto list = f.side[i];
    // The chain on side i starts at the partner in that list (F4 puts it in slot i after F).
    int slot = -1;
    for (int t = 0; t < 2; ++t)
      if (st.links[p][t] != kNone && st.side_in(p, st.links[p][t]) == i) slot = t;
    const std::uint32_t walked = slot >= 0 ? mark_chain(st, p, slot, list) : st.chain_marks.fresh();
    for (std::uint32_t y : list)
      if (!st.chain_marks.has(y, walked) && wanted(y)) return true;
  }
  return false;
}

/// Options::spare_clean_curves, for a linked p whose new conforming fit is not clean: true when
/// that fit holds a curve point with a clean fit that is not on p's chain on its side, which F6
/// would cut (docs/algorithm.md "Clean curves").
bool holds_foreign_clean_curve(const ConnectState& st, std::uint32_t p) {
  // Most fits hold no clean curve point at all: one pass over bytes decides that.
  bool any = false;
  for (std::uint32_t y : st.fit[p].side.all()) any |= st.clean_fixed[y] != 0;
  return any && holds_off_chain(st, p, [&](std::uint32_t y) { return st.clean_fixed[y] != 0; });
}

/// Options::spare_clean_curves, for a new conforming fit of p that is not clean, where p has no
/// link or is the linked end of a smooth chain (ends_smooth_chain()): true when at least
/// kSmoothFitShare of the fitted points are noise-free (SmoothNearest::yes) and one of them is a
/// curve point off p's chain, which F6 would cut once p links (docs/algorithm.md "Points beside
/// noise-free curves").
bool holds_smooth_curve(ConnectState& st, std::uint32_t p) {
  const auto members = st.fit[p].side.all();
  if (!noise_free_share_at_least(st, members, kSmoothFitShare)) return false;
  auto smooth_curve_point = [&](std::uint32_t y) {
    return is_on_curve(st.state[y]) && st.smooth_nearest_cached(y) == SmoothNearest::yes;
  };
  if (st.degree(p) == 0) return std::any_of(members.begin(), members.end(), smooth_curve_point);
  return st.degree(p) == 1 && ends_smooth_chain(st, p) && holds_off_chain(st, p, smooth_curve_point);
}

/// F: UpdateFarthestConsistentNeighbors and the rules that follow it (§5.4 F1-F7).
void update_links(ConnectState& st, std::uint32_t p) {
  const std::uint32_t cand[2] = {farthest_consistent_neighbour(st, p, 0),
                                 farthest_consistent_neighbour(st, p, 1)};
  // F2: drop partners that are no longer candidates.
  for (int s = 0; s < 2; ++s) {
    const std::uint32_t t = st.links[p][s];
    if (t != kNone && t != cand[0] && t != cand[1]) unlink_one(st, p, s);
  }
  // F3: add the new links.
  for (int i = 0; i < 2; ++i) {
    const std::uint32_t c = cand[i];
    if (c == kNone || st.slot_of(p, c) >= 0) continue;
    const int jc = st.side_in(c, p);
    const int sp = st.free_slot(p);
    if (sp < 0 || jc < 0 || st.links[c][jc] != kNone) continue;  // cannot happen after F1/F2
    st.link(p, sp, c, jc);
    if (st.degree(p) == 2) {
      st.set_state(p, State::curve);
      st.affected.insert(p);
    }
    if (st.degree(c) == 2) {
      st.set_state(c, State::curve);
      st.affected.insert(c);
    }
  }
  // F4: slot i must hold the partner from side list i.
  for (int s = 0; s < 2; ++s) {
    const std::uint32_t t = st.links[p][s];
    if (t != kNone && st.side_in(p, t) != s) {
      std::swap(st.links[p][0], st.links[p][1]);
      break;
    }
  }
  // F5: redundant points between p and a partner on both their arcs (REF's restricted rule).
  for (int i = 0; i < 2; ++i) {
    const std::uint32_t q = st.links[p][i];
    if (q == kNone) continue;
    const int rq = st.fit[p].rank_in(i, q);
    const int jq = st.side_in(q, p);
    if (rq < 0 || jq < 0) continue;
    const int rp = st.fit[q].rank_in(jq, p);
    const auto a_list = st.fit[p].side[i];
    const auto b_list = st.fit[q].side[jq];
    thread_local std::vector<std::uint32_t> redundant;  // scratch, as in purge()
    redundant.clear();
    for (int a = 0; a < rq; ++a) {
      const std::uint32_t x = a_list[a];
      if (is_pending(st.state[x]) &&
          std::find(b_list.begin(), b_list.begin() + rp, x) != b_list.begin() + rp)
        redundant.push_back(x);
    }
    for (std::uint32_t x : redundant) {
      if (st.state[x] == State::conforming) unlink_all(st, x);
      st.set_state(x, State::removed);
    }
  }
  // F6: the new link wins: cut foreign curve pieces from both neighbourhoods.
  for (int i = 0; i < 2; ++i) {
    if (st.links[p][i] == kNone) continue;
    purge(st, p, i);
    const std::uint32_t q = st.links[p][i];
    if (q == kNone || st.state[q] == State::corner) continue;
    const int j = st.slot_of(q, p);
    if (j >= 0) purge(st, q, j);
  }
  // F7: one-point obstacle — a conforming x between p and its partner whose edge jumps over p.
  if (st.degree(p) == 1) {
    const int s = st.links[p][0] != kNone ? 0 : 1;
    const std::uint32_t q = st.links[p][s];
    const int rq = st.fit[p].rank_in(s, q);
    for (int a = 0; a < rq; ++a) {
      const std::uint32_t x = st.fit[p].side[s][a];
      if (st.state[x] != State::conforming) continue;
      if (st.degree(x) == 1) {
        const std::uint32_t y = st.links[x][0] != kNone ? st.links[x][0] : st.links[x][1];
        if (st.side_in(p, y) == 1 - s) {
          unlink_one(st, p, s);
          st.set_state(p, State::removed);
        }
      }
      break;
    }
  }
}

/// G: ExistsEdgeIn — p lies under an existing edge a-b spanning its neighbourhood.
void remove_if_inside_edge(ConnectState& st, std::uint32_t p) {
  for (std::uint32_t t : st.links[p])
    if (t != kNone && st.state[t] == State::curve) return;
  auto fixed = [&](std::uint32_t x) {
    return st.state[x] == State::curve || st.state[x] == State::corner;
  };
  // "Every point before a (in L0) and before b (in L1) is REMOVED or UNVISITED": a and b can only
  // be the first point of each list, outward, that is neither.
  auto unclear = [&](std::uint32_t x) {
    return st.state[x] != State::removed && st.state[x] != State::unvisited;
  };
  const std::uint32_t a = first_outward(st.fit[p], st.points, p, 0, unclear);
  if (a == kNone || !fixed(a)) return;
  const std::uint32_t b = first_outward(st.fit[p], st.points, p, 1, unclear);
  if (b == kNone || !fixed(b) || (st.links[a][0] != b && st.links[a][1] != b)) return;
  unlink_all(st, p);
  st.set_state(p, State::removed);
}

/// A pending point without links that the curve already passes: some CURVE point on each side of
/// its fit, joined by a chain of CURVE points inside the fit. It can never be linked (CURVE points
/// take no new partner), so REF lets it grow to the whole input and removes it at exhaustion (D3).
bool bypassed_by_curve(const ConnectState& st, std::uint32_t p) {
  const PointFit& f = st.fit[p];
  // Only once everything around p is settled: then no neighbour can change p's outcome later.
  for (std::uint32_t q : f.side.all())
    if (st.state[q] != State::curve && st.state[q] != State::corner && st.state[q] != State::removed)
      return false;
  for (std::uint32_t a : f.side[0]) {
    if (st.state[a] != State::curve) continue;
    for (std::uint32_t first : st.links[a]) {
      std::uint32_t prev = a, cur = first;
      for (std::size_t guard = 0; guard < f.size() && cur != kNone && cur != a; ++guard) {
        const int side = st.side_in(p, cur);
        if (side < 0 || st.state[cur] != State::curve) break;
        if (side == 1) return true;
        const std::uint32_t next = st.links[cur][0] == prev ? st.links[cur][1] : st.links[cur][0];
        prev = cur;
        cur = next;
      }
    }
    return false;  // only the nearest CURVE point of L0 is tried
  }
  return false;
}

/// Local exhaustion (a documented deviation from REF, for speed; ALGORITHM.md §7.2): a pending
/// point whose neighbourhood is settled and has grown to kGrowthFactor times the largest fitted
/// neighbourhood among its curve neighbours (plus kGrowthSlack) is treated as exhausted. REF grows
/// open ends, gap ends and outliers to the whole input (Θ(N) visits each) before applying D1-D3;
/// the paper relates hole size to "the captured feature size, represented by the size of the
/// local neighborhood fit" (§4.2), which is what the bound measures.
/// A linked open end (CONFORMING, one link) is bounded too, at kOpenEndGrowthFloor: its growth
/// purges inconsistent pieces (F6), which is how REF closes gaps in noisy curves, and on the
/// paper's data such ends grow to 445 neighbours (fish; unlinked points to 578, bot) and still end
/// on the curve. A bounded end first tries to clear what blocks it (unblock_open_end(), features.h).
/// A linked end whose fit is clean (is_clean_fit(): the end of a noise-free curve, where no noise
/// gap waits to be closed) is bounded as an unlinked point is: REF grows it one neighbour a pass
/// until it holds the whole input, and at T-junctions one end after another does (docs/algorithm.md
/// "Clean open ends").
constexpr std::size_t kOwnFitGrowthFactor = 32;

bool locally_exhausted(ConnectState& st, std::uint32_t p) {
  st.waits_at_bound[p] = 0;  // set again below if it still holds
  const State sp = st.state[p];
  if (sp != State::conforming && sp != State::nonconforming) return false;
  const int links = st.degree(p);
  // Past a hard bound nothing keeps a pending point growing any more, settled or not: a
  // neighbourhood that large nearly always holds some pending point somewhere, so "wait until it
  // is settled" need not end (two outliers side by side on the spiral of 10^6 grew to 67,637
  // neighbours). Unlinked points stop at the floor: those that waited there for ends still
  // growing towards it were nearly half of all fitted points on the spiral with outliers, and
  // settling them at once keeps more of the spiral on its curve (docs/performance.md, seventh
  // round). Linked ends keep the room up to kGrowthCap, where unblock_open_end() works (capped at
  // the floor too, the noisy circle of 10^6 kept a noise loop and stayed open).
  if (st.bound_open_ends && st.knn[p].size() >= (links == 0 ? kOpenEndGrowthFloor : kGrowthCap)) {
    st.woken_by.erase(p);
    return true;
  }
  bool clean_end = false;
  if (links > 0) {
    if (!st.bound_open_ends || sp != State::conforming || links != 1) return false;
    // The cheap test first; a clean fit stops at its first point off the band (one or two on
    // noisy samples).
    clean_end = st.knn[p].size() >= kGrowthFactor + kGrowthSlack && st.fit[p].exists() &&
                is_clean_end(st, p);
    if (!clean_end && st.knn[p].size() < kOpenEndGrowthFloor) return false;
  }
  const bool bounded_by_features = links == 0 || clean_end;
  // A terminus woken by a blocked open end grows until that end is in its K.
  if (!st.woken_by.empty()) {
    if (const auto it = st.woken_by.find(p); it != st.woken_by.end()) {
      if (!holds_in_knn(st, p, it->second)) return false;
      st.woken_by.erase(it);
    }
  }
  const PointFit& f = st.fit[p];
  if (!f.exists()) return false;
  // An unlinked point is at its bound only once K(p) reaches kGrowthFactor * feature +
  // kGrowthSlack (below, with feature >= 1): short of the smallest such bound, or of the bound
  // the largest fit seen so far sets, the answer is no, whatever the other neighbours hold.
  const std::size_t grown = st.knn[p].size();
  if (bounded_by_features && grown < kGrowthFactor + kGrowthSlack) return false;
  std::size_t feature = 0;
  bool blocked = false;
  for (std::uint32_t q : f.side.all()) {
    if (is_pending(st.state[q])) {
      // A pending neighbour that has grown past the open-end floor itself is stuck as well:
      // waiting for it would let both grow to the whole input (two ends facing each other).
      if (st.bound_open_ends && st.knn[q].size() >= kOpenEndGrowthFloor) continue;
      // Nor does one that is itself at its bound and waits only for its own pending neighbours:
      // a cluster of outliers would otherwise hold each other up until all reach the floor.
      if (st.bound_open_ends && st.waits_at_bound[q] && st.degree(q) == 0) continue;
      blocked = true;
      continue;
    }
    if (st.state[q] == State::removed) continue;
    // A fit past the floor belongs to an end or outlier that grew itself, not to a feature of
    // the curve: it would let p grow eight times as far.
    const std::size_t size = st.fit[q].size();
    feature = std::max(feature, size < kOpenEndGrowthFloor || !st.bound_open_ends ? size : 1);
    if (bounded_by_features && kGrowthFactor * feature + kGrowthSlack > grown) return false;
  }
  // A point whose larger fits keep failing while K(p) grows (J keeps its last conforming fit),
  // among removed and pending points only: that fit is the only feature it has. Its own fit is
  // measured with a wider factor, kOwnFitGrowthFactor (a smaller one, 16, already changes the
  // paper's Monitor, bot, fish and BUNNY; 32 leaves every shared file as it was).
  bool own_fit = false;
  if (feature == 0 && st.bound_open_ends && sp == State::conforming && links == 0 &&
      f.size() < st.knn[p].size() + 1 && f.size() < kOpenEndGrowthFloor) {
    feature = f.size();
    own_fit = true;
  }
  // Among removed points only there is no feature to measure against: keep growing.
  if (feature == 0) return false;
  // A linked end that is not clean: the floor alone, checked above (its neighbours' fits are
  // often other ends that grew, so 8 x feature would let it run on to several thousand).
  if (!bounded_by_features) return !blocked;
  const std::size_t bound = (own_fit ? kOwnFitGrowthFactor : kGrowthFactor) * feature + kGrowthSlack;
  const bool at_bound =
      st.knn[p].size() >= (st.bound_open_ends ? std::min(bound, kOpenEndGrowthFloor) : bound);
  if (st.bound_open_ends) st.waits_at_bound[p] = at_bound && blocked;
  return at_bound && !blocked;
}

/// I: propagate Q — unlink every linked referrer of an affected point that became inconsistent.
void propagate(ConnectState& st) {
  if (st.affected.empty()) return;
  // The affected points share most of their referrers, and only unlink_all() below changes the
  // state while Q is worked off: a referrer found consistent is not tested again until it does
  // (the test is a function of the state alone, so the answer would be the same).
  std::uint32_t unchanged = st.consistent_marks.fresh();
  while (!st.affected.empty()) {
    // One sweep in ascending order; the successor is fixed before q is processed (§5.4 I).
    std::uint32_t q = st.affected.first();
    while (q != kNone) {
      const std::uint32_t successor = st.affected.after(q);
      st.affected.erase(q);
      st.referrers.for_each(q, [&](std::uint32_t n) {
        if (st.degree(n) == 0) return;
        if (st.consistent_marks.has(n, unchanged)) return;
        if (is_consistent(st, n)) {
          st.consistent_marks.stamp[n] = unchanged;
          return;
        }
        unlink_all(st, n);
        unchanged = st.consistent_marks.fresh();
      });
      if (successor == kNone) break;
      q = st.affected.from(successor);
    }
  }
}

}  // namespace

ConnectState::ConnectState(const NeighborIndex& idx, std::unique_ptr<VisitSchedule> schedule,
                           std::span<const std::uint32_t> order_rank,
                           std::span<const std::uint32_t> order_unrank)
    : index(idx),
      points(idx.points()),
      knn(large_vector<GrowingNeighbors>(idx.size())),
      fit(large_vector<PointFit>(idx.size())),
      state(large_vector<State>(idx.size(), State::unvisited)),
      links(large_vector<std::array<std::uint32_t, 2>>(idx.size(), std::array{kNone, kNone})),
      referrers(idx.size()),
      pending(std::move(schedule)),
      rank(order_rank) {
  affected.set_order(order_rank, order_unrank);
  side_marks.stamp = large_vector<std::uint32_t>(idx.size(), 0u);
  chain_marks.stamp = large_vector<std::uint32_t>(idx.size(), 0u);
  consistent_marks.stamp = large_vector<std::uint32_t>(idx.size(), 0u);
  waits_at_bound = large_vector<std::uint8_t>(idx.size(), std::uint8_t{0});
}

void ConnectState::note_clean_fixed(std::uint32_t p) {
  const std::uint8_t now = is_on_curve(state[p]) && is_clean_fit(fit[p], points, p) ? 1 : 0;
  // Allocated with the first clean fixed point: most noisy inputs never have one.
  if (clean_fixed.empty()) {
    if (!now) return;
    clean_fixed.assign(size(), 0);
  }
  clean_fixed_count += now;
  clean_fixed_count -= clean_fixed[p];
  clean_fixed[p] = now;
}

bool clean_neighbourhood(const NeighborIndex& index, std::uint32_t p, const GrowingNeighbors& knn) {
  // p first, then its nearest others: the points is_clean_fit() would judge on a fit of K(p)'s
  // first kCleanFitMinSize - 1 (the fit alone is needed, not its side lists).
  std::array<std::uint32_t, kCleanFitMinSize> fitted{};
  fitted[0] = p;
  const auto others = std::span(fitted).subspan(1);
  const auto cached = knn.cached();
  if (cached.size() >= others.size()) std::copy_n(cached.begin(), others.size(), others.begin());
  else if (index.nearest_others(p, others.size(), others) < others.size()) return false;
  const std::span<const Point> pts = index.points();
  const CircleFit circle = fit_circle(pts, fitted);
  if (!circle.valid) return false;
  return residuals(circle, pts, fitted).max_abs <= kCleanFitResidual * distance(pts[p], pts[others.back()]);
}

bool is_clean_end(ConnectState& st, std::uint32_t p) {
  return is_clean_fit(st.fit[p], st.points, p) || st.locally_clean(p);
}

namespace {

SmoothNearest smooth_class(double residual_share) {
  return residual_share <= kSmoothEndResidual ? SmoothNearest::yes
         : residual_share <= kSmoothEndLoose  ? SmoothNearest::loose
                                              : SmoothNearest::no;
}

}  // namespace

SmoothNearest ConnectState::smooth_nearest_cached(std::uint32_t p) {
  if (smooth_nearest.empty()) smooth_nearest.assign(size(), static_cast<std::uint8_t>(SmoothNearest::unknown));
  if (smooth_nearest[p] == static_cast<std::uint8_t>(SmoothNearest::unknown))
    smooth_nearest[p] = static_cast<std::uint8_t>(smooth_class(nearest_fit_residual(index, p, knn[p])));
  return static_cast<SmoothNearest>(smooth_nearest[p]);
}

void ConnectState::note_nearest_fit(std::uint32_t p) {
  const PointFit& f = fit[p];
  if (knn[p].size() != kChainEndSamples || f.size() != kChainEndSamples + 1) return;
  if (smooth_nearest.empty()) smooth_nearest.assign(size(), static_cast<std::uint8_t>(SmoothNearest::unknown));
  if (smooth_nearest[p] != static_cast<std::uint8_t>(SmoothNearest::unknown)) return;
  // nearest_fit_residual()'s value: the same points in the same order (p, then K(p)), so the
  // same circle, and the largest residual over them all.
  double r = std::numeric_limits<double>::infinity();
  if (f.circle.valid) {
    std::array<std::uint32_t, kChainEndSamples + 1> run{};
    run[0] = p;
    for (std::size_t j = 0; j < kChainEndSamples; ++j) run[j + 1] = knn[p][j];
    r = residuals(f.circle, points, run).max_abs / distance(points[p], points[run[1]]);
  }
  smooth_nearest[p] = static_cast<std::uint8_t>(smooth_class(r));
}

bool ConnectState::locally_clean(std::uint32_t p) {
  if (local_clean.empty()) local_clean.assign(size(), 0);
  if (local_clean[p] == 0) {
    local_clean[p] = clean_neighbourhood(index, p, knn[p]) ? 2 : 1;
    local_clean_found += local_clean[p] == 2;
  }
  return local_clean[p] == 2;
}

namespace {

/// Is q within a neighbour list of o that is sorted by distance and ends at `last`? By distance:
/// 1 (nearer), 0 (farther), or -1 for a near-tie, where the list's order also depends on the tie
/// rule and on how the tree rounded, so only a search of the list can tell.
int within_by_distance(Point o, Point q, Point last) {
  const double dq = squared_distance(o, q), dl = squared_distance(o, last);
  if (dq < dl * (1.0 - 1e-9)) return 1;
  if (dq > dl * (1.0 + 1e-9)) return 0;
  return -1;
}

}  // namespace

int ConnectState::side_in(std::uint32_t owner, std::uint32_t q) const {
  const PointFit& f = fit[owner];
  const std::size_t m = f.size() - 1;  // fitted neighbours: K(owner)[0, m)
  if (m == 0 || q == owner) return -1;
  const std::uint32_t last = f.last_neighbour;  // == knn[owner][m - 1], without reading K
  const Point o = points[owner];
  const int within = q == last ? 1 : within_by_distance(o, points[q], points[last]);
  if (within < 0) return f.side_of(q);
  return within == 0 ? -1 : outward_key(f.circle, o, points[q]) < 0.0 ? 0 : 1;
}

bool holds_in_knn(const ConnectState& st, std::uint32_t p, std::uint32_t q) {
  const auto list = st.knn[p].list();
  if (list.empty() || q == p) return false;
  const int within = within_by_distance(st.points[p], st.points[q], st.points[list.back()]);
  return within < 0 ? std::find(list.begin(), list.end(), q) != list.end() : within == 1;
}

void ConnectState::set_state(std::uint32_t p, State s) {
  if (state[p] == s) return;
  const bool was = is_pending(state[p]);
  state[p] = s;
  if (!was) waits_at_bound[p] = 0;  // back in U (or still out): judged afresh at its next visit
  // Linked points' lists are walked in order by their partners' rules (F5, F6, blending); a
  // NONCONFORMING fit is left unordered until then (make_fit, SideOrder::if_conforming).
  if (s == State::curve || s == State::terminus || s == State::corner) order_sides(fit[p], points, p);
  // Only a point becoming fixed, or a clean fixed one leaving, changes clean_fixed.
  if (spare_clean_curves && (is_on_curve(s) || (!clean_fixed.empty() && clean_fixed[p])))
    note_clean_fixed(p);
  changed = true;
  if (was && !is_pending(s)) pending->erase(p);
  if (!was && is_pending(s)) pending->insert(p);
}

void ConnectState::link(std::uint32_t p, int sp, std::uint32_t q, int sq) {
  if (links[p][sp] != kNone || links[q][sq] != kNone || p == q)
    throw InternalError("fitconnect internal error: linking into an occupied slot");
  links[p][sp] = q;
  links[q][sq] = p;
  changed = true;
}

void unlink_one(ConnectState& st, std::uint32_t p, int i) {
  const std::uint32_t q = st.links[p][i];
  if (q != kNone) {
    st.links[p][i] = kNone;
    const int j = st.slot_of(q, p);
    if (j >= 0) st.links[q][j] = kNone;
    st.changed = true;
    lost_link(st, q);
    lost_link(st, p);
  }
  st.affected.insert(p);
}

void unlink_all(ConnectState& st, std::uint32_t p) {
  for (int i = 0; i < 2; ++i)
    if (st.links[p][i] != kNone) unlink_one(st, p, i);
  if (st.state[p] == State::corner) st.set_state(p, State::nonconforming);
  else if (st.state[p] == State::curve || st.state[p] == State::terminus)
    st.set_state(p, State::conforming);
  st.affected.insert(p);
}

namespace {

/// The walk of §4.4; calls visit(x) for each point walked.
template <class Visit>
void walk_chain(const ConnectState& st, std::uint32_t p, int i,
                std::span<const std::uint32_t> side_list, Visit&& on_point) {
  const std::uint32_t in_side = st.side_marks.fresh();
  for (std::uint32_t x : side_list) st.side_marks.stamp[x] = in_side;
  std::uint32_t prev = p, cur = st.links[p][i];
  std::size_t walked = 0;
  while (cur != kNone && cur != p && walked < side_list.size() && st.side_marks.has(cur, in_side)) {
    on_point(cur);
    ++walked;
    const std::uint32_t next = st.links[cur][0] == prev ? st.links[cur][1] : st.links[cur][0];
    prev = cur;
    cur = next;
  }
}

}  // namespace

std::vector<std::uint32_t> chain(const ConnectState& st, std::uint32_t p, int i,
                                 std::span<const std::uint32_t> side_list) {
  std::vector<std::uint32_t> out;
  walk_chain(st, p, i, side_list, [&](std::uint32_t x) { out.push_back(x); });
  return out;
}

std::uint32_t mark_chain(const ConnectState& st, std::uint32_t p, int i,
                         std::span<const std::uint32_t> side_list) {
  const std::uint32_t tag = st.chain_marks.fresh();
  walk_chain(st, p, i, side_list, [&](std::uint32_t x) { st.chain_marks.stamp[x] = tag; });
  return tag;
}

bool is_consistent(const ConnectState& st, std::uint32_t n) {
  if (st.degree(n) == 0) return true;
  if (st.state[n] == State::corner) {
    for (std::uint32_t t : st.links[n])
      if (t == kNone || st.state[t] != State::curve) return false;
    return true;
  }
  for (int i = 0; i < 2; ++i) {
    const std::uint32_t t = st.links[n][i];
    if (t == kNone || st.state[t] == State::corner) continue;
    if (st.side_in(n, t) != i) return false;  // rule 2: slot/side correspondence
    const auto list = st.fit[n].side[i];
    const std::uint32_t walked = mark_chain(st, n, i, list);
    // Rule 3: every fixed point on this side is on n's chain. Nearly every call finds the side
    // consistent and reads the whole list, so the test is accumulated without a branch per point.
    bool foreign = false;
    for (std::uint32_t x : list)
      foreign |= is_on_curve(st.state[x]) & !st.chain_marks.has(x, walked);
    if (foreign) return false;
  }
  return true;
}

void visit(ConnectState& st, std::uint32_t p) {
  const State old = st.state[p];
  // B. Terminus candidate, judged on the current fit before growing.
  const std::uint32_t candidate_partner = terminus_candidate(st, p);

  // C. Grow K(p) by one (two on the first visit) and refit. A. The previous fit is kept (moved,
  // not copied) for E and J; K(p) is not restored.
  GrowingNeighbors& knn = st.knn[p];
  const std::size_t before = knn.size();
  const bool exhausted = old != State::unvisited && knn.exhausted(st.index);
  const bool locally = old != State::unvisited && !exhausted && locally_exhausted(st, p);
  const bool grows = !exhausted && !locally;
  // K(p)'s size after C: no more than the others there are (a tile's own are not all there are:
  // past them the visit waits, below).
  const std::size_t grown = grown_size(before, st.bound_open_ends);
  const std::size_t wanted =
      old == State::unvisited ? 2 : st.frontier ? grown : std::min(grown, st.size() - 1);
  // In the tile phase a visit that needs a neighbour the tile may not hold is not made: p waits,
  // unchanged, for the passes over all samples (tile_phase.h); nor is the tile's exhaustion the
  // input's.
  if (st.frontier && (exhausted || (grows && !st.frontier->may_grow(st, p, wanted)))) {
    st.frontier->defer(st, p);
    return;
  }
  ++st.counters.visits;
  // The fit made ahead for this K(p), if any (withdrawn before K(p) changes; pass_fits.h).
  std::optional<PointFit> ready;
  if (st.ahead) ready = st.ahead->claim(p, grows ? wanted : 0);
  bool grew = false;
  if (old == State::unvisited) {
    knn.grow_to(st.index, p, 2);
    grew = true;
  } else if (grows) {
    knn.grow_to(st.index, p, wanted);
    grew = true;  // not exhausted, so wanted > before
  }
  PointFit previous;
  if (grew) {
    for (std::size_t j = before; j < knn.size(); ++j) st.referrers.add(knn[j], p);
    previous = std::exchange(st.fit[p], ready ? std::move(*ready)
                                              : make_fit(st.points, p, knn.list(), SideOrder::if_conforming));
    ++st.counters.fits;
    st.changed = true;
    if (st.spare_clean_curves) st.note_nearest_fit(p);
    st.set_state(p, st.fit[p].conforming ? State::conforming : State::nonconforming);
    // A deviation from REF (docs/algorithm.md "Noisier fits of open ends"): an open end whose
    // larger fit conforms only by reaching over another stretch of curve, far noisier than its
    // last conforming fit, does not take it (so F6 cannot cut that curve); J keeps the old one.
    if (st.reject_noisier_end_fits && old == State::conforming && st.fit[p].conforming &&
        st.degree(p) == 1 && much_noisier_fit(st.points, p, previous, st.fit[p]))
      st.set_state(p, State::nonconforming);
    // Nor (docs/algorithm.md "Fits across a gap") does a linked end take a fit that conforms
    // only across a gap beside it: F1 would link it across, F5 and F6 remove and cut beyond.
    if (st.reject_noisier_end_fits && st.state[p] == State::conforming && st.degree(p) == 1 &&
        conforms_across_gap(st, p))
      st.set_state(p, State::nonconforming);
  }
  st.counters.operations += st.fit[p].size();
  // A deviation from REF (docs/algorithm.md "Clean curves"): a linked point does not take a fit
  // of kCleanFitMinSize points or more that is not clean if it holds a clean stretch of another
  // curve (F6 would cut it); J keeps the last fit. (Smaller fits are not tested: most visits of
  // noise-free inputs make them, and the test would fetch a byte per fitted point.)
  if (grew && st.spare_clean_curves && st.clean_fixed_count > 0 &&
      st.state[p] == State::conforming && st.degree(p) > 0 &&
      st.fit[p].size() >= kCleanFitMinSize && !is_clean_fit(st.fit[p], st.points, p) &&
      holds_foreign_clean_curve(st, p))
    st.set_state(p, State::nonconforming);
  // Nor a point without links, or the linked end of a smooth chain, that would cut a noise-free
  // curve where most of its fit is noise-free samples (docs/algorithm.md "Points beside
  // noise-free curves").
  if (grew && st.spare_clean_curves && st.state[p] == State::conforming && st.degree(p) <= 1 &&
      st.fit[p].size() >= kCleanFitMinSize && !is_clean_fit(st.fit[p], st.points, p) &&
      holds_smooth_curve(st, p))
    st.set_state(p, State::nonconforming);
  // Nor (docs/algorithm.md "Fits across noise-free curves") a fit of noise-free samples of more
  // than one curve: F5 and F6 would remove and cut them. J keeps the last fit.
  if (grew && st.spare_clean_curves && st.state[p] == State::conforming && fit_blends_smooth_curves(st, p))
    st.set_state(p, State::nonconforming);
  // An outlier of its own fit (a deviation from REF, docs/algorithm.md "Outliers of their own
  // fit"): its neighbourhood is a good fit of some curve, but p itself lies far outside it. If
  // the fit conforms (p's projection lies inside the arc), p would link, and its fit would cut
  // that curve (F6) wherever it is not p's own chain; if not, p (an open end of a chain of
  // outliers, say) would grow on to the bound and settle as a curve of its own. It is removed.
  if (grew && st.remove_fit_outliers && st.fit[p].p_is_outlier) {
    // Unless p is the end of a smooth chain whose fit grew past its curve (ends_smooth_chain()):
    // the larger neighbourhood is inconsistent with the feature (§4.2), so p keeps its last
    // fit and is a TERMINUS, as in rule E.
    if (old == State::conforming && ends_smooth_chain(st, p)) {
      st.fit[p] = std::move(previous);
      st.set_state(p, State::terminus);
      st.affected.insert(p);
      propagate(st);  // I
      return;
    }
    if (st.degree(p) > 0) unlink_all(st, p);
    st.set_state(p, State::removed);
    st.affected.insert(p);
    propagate(st);  // I
    return;
  }

  if (!grew) {
    // A bounded open end first clears what blocks it and stays pending; otherwise D.
    if (locally && st.degree(p) == 1 && unblock_open_end(st, p)) st.changed = true;
    else settle_exhausted(st, p, locally);  // D
  } else if (candidate_partner != kNone) {
    terminus_by_inconsistency(st, p, candidate_partner, previous);  // E
  }
  if (st.state[p] == State::conforming) update_links(st, p);  // F
  if (st.state[p] == State::conforming || st.state[p] == State::nonconforming)
    remove_if_inside_edge(st, p);  // G
  // G'. A deviation for speed (docs/algorithm.md): an unlinkable point the curve already passes is
  // removed now, not after growing to the whole input.
  if (st.state[p] == State::conforming && st.degree(p) == 0 && bypassed_by_curve(st, p)) {
    st.set_state(p, State::removed);
    st.affected.insert(p);
  }
  // D2 early, for the end of a noise-free curve (a deviation from REF, settle_smooth_end()). Not
  // in the tile phase: what lies beyond p may be outside the tile.
  if (grew && st.spare_clean_curves && !st.frontier && st.state[p] == State::nonconforming)
    settle_smooth_end(st, p);
  if (st.state[p] == State::nonconforming) try_sharp_corner(st, p);  // H
  propagate(st);  // I
  // J. A failed larger fit keeps the last conforming fit and its links; K(p) keeps growing.
  if (st.state[p] == State::nonconforming && old == State::conforming) {
    if (grew) st.fit[p] = std::move(previous);
    st.set_state(p, State::conforming);
  }
}

void prefetch_neighbours(ConnectState& st, unsigned threads) {
  // One buffer for all (huge pages): a heap block per sample cost a malloc and, at 10^6 samples,
  // 12,000 page faults of a growing heap (docs/performance.md, 11th round).
  st.prefetched = large_vector<std::uint32_t>(kPrefetched * st.size());
  parallel_for(st.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      const std::span<std::uint32_t> slot(st.prefetched.data() + kPrefetched * p, kPrefetched);
      const auto self = static_cast<std::uint32_t>(p);
      st.knn[p].borrow(slot.first(st.index.nearest_others(self, kPrefetched, slot)));
    }
  });
}

namespace {

/// Memory prefetch for the upcoming visits (visit order is by index, so on large inputs each visit
/// starts in a cold part of memory). Three stages, each reading only what the previous visit's
/// stage fetched: p's own records three visits ahead; p's neighbour list and its neighbours'
/// records two ahead; the neighbours' side lists one ahead. Hints only: no effect on results.
void prefetch_records(const ConnectState& st, std::uint32_t q) {
  __builtin_prefetch(&st.state[q]);
  __builtin_prefetch(&st.links[q]);
  __builtin_prefetch(&st.knn[q]);
  __builtin_prefetch(&st.fit[q]);
  __builtin_prefetch(&st.points[q]);
}
void prefetch_neighbourhood(const ConnectState& st, std::uint32_t q) {
  const auto cached = st.knn[q].cached();
  const std::size_t m = std::min<std::size_t>(cached.size(), st.knn[q].size() + 1);
  for (std::size_t j = 0; j < m && j < 16; ++j) {
    prefetch_records(st, cached[j]);
    st.referrers.prefetch(cached[j]);
  }
  if (m > 16) __builtin_prefetch(cached.data() + m - 1);
  if (!st.fit[q].side.all().empty()) __builtin_prefetch(st.fit[q].side.all().data());
}
void prefetch_neighbour_fits(const ConnectState& st, std::uint32_t q) {
  const auto cached = st.knn[q].cached();
  const std::size_t m = std::min<std::size_t>(cached.size(), st.knn[q].size() + 1);
  for (std::size_t j = 0; j < m && j < 16; ++j)
    if (!st.fit[cached[j]].side.all().empty()) __builtin_prefetch(st.fit[cached[j]].side.all().data());
}

}  // namespace

void run_visit_loop(ConnectState& st, const std::function<void(double)>& progress,
                    std::uint64_t max_operations) {
  const double n = static_cast<double>(std::max<std::size_t>(st.size(), 1));
  std::uint64_t pass = 0;
  while (true) {
    const std::uint32_t p = st.pending->next();
    if (p == kNone) break;
    if (st.size() > 4096) {  // small inputs stay in cache
      if (const std::uint32_t q = st.pending->peek(3); q != kNone) prefetch_records(st, q);
      if (const std::uint32_t q = st.pending->peek(2); q != kNone) prefetch_neighbourhood(st, q);
      if (const std::uint32_t q = st.pending->peek(1); q != kNone) prefetch_neighbour_fits(st, q);
    }
    if (st.ahead && st.ahead->planned()) {
      if (const std::uint32_t q = st.pending->peek(2); q != kNone) st.ahead->prefetch(q, 2);
      if (const std::uint32_t q = st.pending->peek(1); q != kNone) st.ahead->prefetch(q, 1);
    }
    if (st.pending->passes() != pass) {
      // A pass in which nothing changed would repeat forever (every remaining point is exhausted
      // and stuck): stop here instead of spinning to the pass cap as REF does (§7.1).
      if (pass > 0 && !st.changed) {
        st.counters.stalled = true;
        break;
      }
      pass = st.pending->passes();
      st.changed = false;
      if (st.ahead) st.ahead->start_pass(st);
      if (progress) progress(1.0 - static_cast<double>(st.pending->pending()) / n);
    }
    visit(st, p);
    if (max_operations > 0 && st.counters.operations > max_operations)
      throw LimitExceeded(
          "fitconnect: stopped after fitting " + std::to_string(st.counters.operations) +
          " points in " + std::to_string(st.pending->passes()) + " passes, over the work limit of " +
          std::to_string(max_operations) + " (Options::max_operations, --max-work): " +
          std::to_string(st.pending->pending()) + " of " + std::to_string(st.size()) +
          " samples still unsettled. Inputs that are not samples of curves (filled areas, grids) "
          "make the neighbourhoods grow without end; raise the limit, or try --method hnn-crust");
#ifndef NDEBUG
    check_invariants(st, "a visit", true);
#endif
  }
}

void check_invariants(const ConnectState& st, const char* where, bool deep) {
  check_links(st.links, where);
  for (std::uint32_t p = 0; p < st.size(); ++p) {
    const int deg = st.degree(p);
    const State s = st.state[p];
    auto fail = [&](const std::string& why) {
      throw InternalError(std::string("fitconnect internal error after ") + where + ": sample " +
                          std::to_string(p) + ": " + why + " (this is a bug; please report it)");
    };
    if ((s == State::curve || s == State::corner) && deg != 2) fail("a curve vertex without two links");
    if (s == State::terminus && deg != 1) fail("a terminus without exactly one link");
    if ((s == State::nonconforming || s == State::removed || s == State::unvisited) && deg != 0)
      fail("an unlinkable state holds a link");
    if (s == State::conforming && deg > 1) fail("a pending point with two links");
    if (is_pending(s) != st.pending->contains(p) && !(st.frontier && st.frontier->deferred(p)))
      fail("pending set out of step with the state");
    // side_in() relies on the fit being a prefix of K(p): check it against the lists.
    if (deep) {
      const PointFit& f = st.fit[p];
      for (int side = 0; side < 2; ++side)
        for (std::uint32_t q : f.side[side])
          if (st.side_in(p, q) != side) fail("side_in() disagrees with the side lists");
      const auto cached = st.knn[p].cached();
      for (std::size_t j = f.size() - 1; j < cached.size(); ++j)
        if (st.side_in(p, cached[j]) != -1) fail("side_in() finds a point outside the fit");
    }
    // G3 (REF's per-visit assertion), except corner rule 1, which REF repairs lazily (above).
    if (deep && deg > 0 && s != State::corner && !is_consistent(st, p))
      fail("Condition 4 (G3) does not hold");
  }
}

}  // namespace fitconnect::detail
