// Termini (open curves, paper §4.2), the exhaustion rules, and sharp corners (paper §4.3).
// ALGORITHM.md §5.4 B, D, E, H and §6.1-6.2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/connect.h"

namespace fitconnect::detail {

/// Rule B: p is CONFORMING with one link, and the curve continues from its partner through two
/// more CURVE points inside p's fit on that side (M_COUNT = 2). Returns the partner, or kNone.
std::uint32_t terminus_candidate(const ConnectState& st, std::uint32_t p);

/// Rule E: after growing, the side holding `partner` contains a curve point foreign to p's chain
/// while the other side is empty: the larger neighbourhood is inconsistent with the feature, so p
/// keeps `previous` (its last fit) and becomes a TERMINUS. Returns true if it did.
bool terminus_by_inconsistency(ConnectState& st, std::uint32_t p, std::uint32_t partner,
                               const PointFit& previous);

/// Whether `after`, the refit of a linked open end p, is much noisier than `before`, its last
/// conforming fit; visit() then does not let it conform (a deviation from REF, docs/algorithm.md
/// "Noisier fits of open ends"). Condition 3 is a betweenness test: an end that grows far enough
/// conforms as soon as its fit's arc reaches past it, also by taking in another curve, which F6
/// then cuts; such a fit is far noisier than the end's own. True when `after` has
/// kNoisierEndFitMinSize points or more, `before` kNoisierEndFitMinBefore or more, and at least
/// kNoisierEndFitMinOff of the points fitted by `after` (p included) lie farther from it than
/// kNoisierEndFitFactor x max(e(before), kNoisierEndFitFloor x reach(before)), where e is the
/// noise extent (max |residual| over the fitted points, p included) and reach the largest
/// distance from p to a fitted point (the scale where e(before) is a rounding error). A few such
/// points are noise that grows along the curve (the noise model of 1/3 lfs), not another curve.
bool much_noisier_fit(std::span<const Point> points, std::uint32_t p, const PointFit& before,
                      const PointFit& after);
inline constexpr std::size_t kNoisierEndFitMinSize = 32;
inline constexpr std::size_t kNoisierEndFitMinBefore = 16;
inline constexpr double kNoisierEndFitFactor = 3.0;
inline constexpr double kNoisierEndFitFloor = 0.05;
inline constexpr std::size_t kNoisierEndFitMinOff = 4;

/// Whether p's new fit spans more than one noise-free curve (a deviation from REF,
/// Options::spare_clean_curves, docs/algorithm.md "Fits across noise-free curves"); visit() then
/// does not let it conform. Condition 3 is a betweenness test: at a T-junction, or where two
/// curves pass close, a fit of samples of both conforms, F1 links p to the farthest neighbour
/// that agrees, F5 removes the noise-free samples in between as redundant and F6 cuts the rest.
/// True when the fit has kBlendFitMinSize points or more, p and its kChainEndSamples nearest make
/// a fit within kSmoothEndResidual of p's nearest-neighbour distance d1 (settle_smooth_end()'s
/// test), some fitted point lies farther than kBlendResidual x d1 from the new fit, and at least
/// kBlendSmoothShare of the fitted points pass the same smoothness test as p: noise-free samples,
/// not noise, for which a single smooth sample is chance.
bool fit_blends_smooth_curves(ConnectState& st, std::uint32_t p);
/// Whether at least `share` of `fitted` are noise-free (SmoothNearest::yes). Stops once more than
/// the rest are not: a noisy fit fails within its first part.
bool noise_free_share_at_least(ConnectState& st, std::span<const std::uint32_t> fitted, double share);
inline constexpr std::size_t kBlendFitMinSize = 6;
inline constexpr double kBlendResidual = 0.5;
inline constexpr double kBlendSmoothShare = 0.25;
/// The share of noise-free points (SmoothNearest::yes) in a fit at which a point without links, or
/// the linked end of a smooth chain, does not take it if it would cut a noise-free curve
/// (connect.cpp, holds_smooth_curve(); docs/algorithm.md "Points beside noise-free curves"). At
/// 0.25 a drawing sampled with noise of an eighth of its spacing lost 18 % of its coverage.
inline constexpr double kSmoothFitShare = 0.5;

/// Whether the linked open end p lies on the smooth continuation of its own chain: p and the next
/// kChainEndSamples points along its links make a fit (§3) that none of them is farther from than
/// kChainEndResidual times the shortest of their links, and p's own link is at most
/// kChainEndLinkRatio times the longest of the others. visit() then makes an end that is an outlier
/// of its grown fit a TERMINUS instead of removing it (a deviation from REF, docs/algorithm.md
/// "Outliers of their own fit"): the fit of the end of a short curve grows past its curve, until
/// the others beside it are most of the fit. An outlier linked to the end of a curve jumps off
/// its arc or takes a link far longer than the curve's; a chain of outliers is no smooth arc.
bool ends_smooth_chain(const ConnectState& st, std::uint32_t p);
inline constexpr std::size_t kChainEndSamples = 5;
/// On the noise-free line drawings (ε = 0.3 and 0.5) the ends' median is 0.008 and 446 of 456
/// are below 0.05; on their noisy samplings 1 of 698 is.
inline constexpr double kChainEndResidual = 0.05;
inline constexpr double kChainEndLinkRatio = 3.0;

/// D2 early for the end of a noise-free curve (a deviation from REF, Options::spare_clean_curves,
/// docs/algorithm.md "Ends of noise-free curves"): a NONCONFORMING p without links whose
/// neighbours all lie on one side of its fit, whose kChainEndSamples nearest and itself make a
/// fit none of them is farther from than kSmoothEndResidual times p's nearest-neighbour distance
/// (or, up to kSmoothEndLoose times it, whose D2 partner's chain p continues as
/// ends_smooth_chain() asks: at sparse samplings the nearest of an end span a bend), and beyond
/// which (on the empty side of the tangent at p) the nearest sample, if any within
/// kSmoothEndSearch neighbours, lies off that fit's continuation by more than kSmoothEndOffArc
/// times its distance (another curve, not a gap in the sampling of this one). p links to its D2
/// partner now (the nearest unremoved point on the non-empty side, if that is an open end whose
/// free slot faces p) and is a TERMINUS. REF waits until K(p) holds every other sample; the end of
/// a short curve conforms long before, as soon as its fit reaches across the gap to the samples
/// beyond, links there, and F6 cuts its own curve, which F5 then removes. Returns true if p
/// settled.
bool settle_smooth_end(ConnectState& st, std::uint32_t p);
/// settle_smooth_end()'s first test: the largest distance of p and its kChainEndSamples nearest
/// others from their fit, over p's nearest-neighbour distance (infinite if there are fewer).
double nearest_fit_residual(const NeighborIndex& index, std::uint32_t p, const GrowingNeighbors& knn);
/// On the noise-free samplings of the shared drawings 312 of 402 such ends are below 0.02, on
/// their noisy samplings 2 of 2,285 (0.05: 359 and 20).
inline constexpr double kSmoothEndResidual = 0.02;
/// Where p's partner's chain is tested instead: 0.1 (on the noisy samplings of the drawings few
/// candidates are below it, so the chain walk is rarely made).
inline constexpr double kSmoothEndLoose = 0.1;
inline constexpr double kSmoothEndOffArc = 0.1;
inline constexpr std::size_t kSmoothEndSearch = 1024;

/// Rules D1-D3 for a p whose K(p) already holds every other sample, or (`locally`) whose growth
/// was stopped by the bound on growth (connect.cpp).
void settle_exhausted(ConnectState& st, std::uint32_t p, bool locally = false);

/// A linked open end p whose growth was stopped by the bound on open ends (connect.cpp) clears
/// what keeps its free side blocked, before D1 may make it a TERMINUS (a deviation from REF,
/// docs/algorithm.md "Blocked open ends"). Both blockers come from noise:
///  * a closed loop of curve points lying wholly on p's free side that fits inside p's noise band
///    (bounding box diagonal <= 2 e(p)) is noise, not a curve: it is unlinked;
///  * a TERMINUS on the free side whose fit does not reach p cannot accept p: it is woken
///    (CONFORMING again) and grows until p is in its K, so that REF's own rules can link the two.
/// Returns true if anything changed (p then stays pending).
bool unblock_open_end(ConnectState& st, std::uint32_t p);

/// §6.2: a NONCONFORMING p between exactly two open curve runs meeting at <= 60 degrees, with
/// no crossing, becomes a CORNER linked to both runs. Returns true if it did.
/// A deviation from REF (Options::spare_clean_curves, docs/algorithm.md "Clean curves"): where
/// p's neighbourhood holds a clean curve point, no new corner edge may be longer than
/// kCornerEdgeMaxRatio times the longest edge of its run in the neighbourhood (its exit edge
/// included). Another (Options::remove_fit_outliers): an isolated p (is_isolated_sample()) is
/// not a corner.
bool try_sharp_corner(ConnectState& st, std::uint32_t p);
/// Beside noise-free curves a corner's edges are about as long as its runs' own: an edge far
/// longer joins the far end of a branch to another branch across the neighbourhood disc (at a
/// T-junction, a bar's end to the foot of the stem), not two runs that meet at p.
inline constexpr double kCornerEdgeMaxRatio = 3.0;

/// Whether sample p is isolated: its nearest neighbour lies more than kIsolationRatio times
/// farther than the median, over p's kIsolationNeighbours nearest samples, of each one's distance
/// to its own kIsolationSpacingRank-th nearest (their local spacing, which a pair of close samples
/// does not shrink). A sample of a curve, noisy or not, lies within its neighbours' spacing; an
/// outlier beside a curve lies many spacings off it. try_sharp_corner() makes no such p a corner
/// (a deviation from REF, Options::remove_fit_outliers; docs/algorithm.md "Isolated samples are
/// not corners"). Duplicates make no sample isolated.
bool is_isolated_sample(const NeighborIndex& index, std::uint32_t p);
/// The same, from the neighbour lists cached in st.knn where they are long enough.
bool is_isolated_sample(const ConnectState& st, std::uint32_t p);
/// Of the corners tried on the shared files, the ones that pass the angle test lie within 1.7
/// of their neighbours' spacing, on 124 noisy samplings of the shared drawings within 3.1; on
/// shapes with outliers the curves' samples within 3.8, the outliers' median 4.8
/// (docs/algorithm.md).
inline constexpr double kIsolationRatio = 4.0;
inline constexpr std::size_t kIsolationNeighbours = 8;
inline constexpr std::size_t kIsolationSpacingRank = 4;

/// The local spacing of sample p, as is_isolated_sample() measures it: the median, over p's
/// kIsolationNeighbours nearest samples, of each one's distance to its own
/// kIsolationSpacingRank-th nearest (0 where there are too few samples to tell).
double local_spacing(const ConnectState& st, std::uint32_t p);

/// Whether p's fit conforms only across a gap (Options::reject_noisier_end_fits; a deviation from
/// REF, docs/algorithm.md "Fits across a gap"): it conforms, but on one side the nearest fitted
/// point lies more than kGapRatio times farther from p than p's local spacing (local_spacing())
/// and than p's nearest neighbour, and the fit is not exact (is_exact_fit(): noise-free samples,
/// whose gaps are bridged as REF and HNN-Crust bridge them). Condition 3 is a betweenness test:
/// the end of a sampled stretch passes it as soon as its neighbourhood reaches a sample beyond
/// the gap, on another curve or farther along its own; F1 then links p across the gap, or F5 and
/// F6 remove and cut what its fit holds. On a sampled curve (§3) the arc beside p is not empty.
bool conforms_across_gap(const ConnectState& st, std::uint32_t p);
/// None of the shared files changes at 8, 10 or 12 (the noisy bench circle of 2·10^4 does at 6);
/// on 93 lightly noisy samplings of the shared drawings 12 did best (docs/algorithm.md).
inline constexpr double kGapRatio = 12.0;

/// After the visit loop (Options::remove_fit_outliers; docs/algorithm.md "Isolated samples off
/// the curves"): an isolated sample (is_isolated_sample()) that the curves pass through on a
/// detour, a CURVE point whose partners lie closer to each other than half its edges to them,
/// gives way to an edge between those partners; an isolated TERMINUS is removed, and its
/// partner becomes the end (or goes too, if it is left without links or is isolated itself).
/// Only where Condition 4 still holds for the partners, and no corner is a partner or loses a
/// CURVE partner. Samples are taken in index order, so the result does not depend on threads. Returns
/// how many samples it removed.
std::size_t drop_isolated_detours(ConnectState& st);
/// A detour's partners lie closer to each other than this share of its shorter edge.
inline constexpr double kDetourSpan = 0.5;

/// After the visit loop (Options::reject_noisier_end_fits; a deviation from REF, docs/algorithm.md
/// "Edges across empty space"): cuts every edge that crosses empty space, one longer than 2
/// kEmptyEdgeFactor times the spacing s of its ends (the larger of their distances to their 2nd
/// nearest sample) along which some point lies farther than kEmptyEdgeFactor s from every sample,
/// unless it continues the fits of both ends (each end within kEmptyEdgeFitFactor times the
/// other's noise extent, or s, of the other's circle or line: the bridge of a gap in the sampling
/// of one curve; never at a corner). Such edges join the ends of separate curves: a denoised edge
/// passes along the samples it stands for. An end left with one link becomes a TERMINUS, one with
/// none is REMOVED. Returns how many edges it cut.
std::size_t cut_edges_across_empty_space(ConnectState& st);
/// None of the shared files loses an edge at 2 or 3; the measured gains are at 3.
inline constexpr double kEmptyEdgeFactor = 3.0;
inline constexpr double kEmptyEdgeFitFactor = 3.0;
/// The most points along one edge that the test of empty space asks the tree about.
inline constexpr std::size_t kEmptyEdgeSteps = 4096;

/// Closed-segment intersection (touching counts; parallel segments only if collinear and
/// overlapping — the fix of REF's test, ALGORITHM.md §6.2 step 4).
bool segments_intersect(Point a, Point b, Point c, Point d);

}  // namespace fitconnect::detail
