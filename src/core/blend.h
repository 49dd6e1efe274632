// Denoising by blending the local fits (paper §4.4, ALGORITHM.md §6.3): each output vertex moves
// to the mean of the points where its normal line meets the circular fits that cover it.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/connect.h"

namespace fitconnect::detail {

/// \brief Blended positions of every (distinct) sample, in the frame of `points`.
/// Corners and their partners keep their raw position; a CURVE vertex starts from its projection
/// onto its own fit; every CURVE owner i adds, for each k in its fitted neighbourhood, the
/// intersection of k's normal line with Γ(i) that lies within i's arc on k's side (the one
/// angularly closest to k if both do). Samples no fit reaches keep their raw position.
/// \param state, links, fit  the final state of the visit loop
/// \param threads  worker threads; the result is bit-identical for any count
/// \param sum_order  the owners in the order their contributions are added (empty: index order).
///   With the samples numbered spatially (spatial_order.h), SpatialOrder::unrank gives the sums
///   of the work set's numbering bit for bit, while the intersections are computed in memory order.
/// \param local  Options::local_blend, a deviation from REF (docs/algorithm.md "Local
///   blending"): no sample takes a projection onto the fit of a grown owner (grown_fit()); a
///   sample flagged in `clean` takes none onto a fit that is not exact (a point of it farther off
///   than kCleanFitResidual times its reach), its own included; and a flagged owner whose fit is
///   not exact gives none. Such fits are those of open ends grown over several bends of an open
///   curve and then linked, and every vertex they cover would move towards them.
/// \param clean  empty, or 1 where a sample lies on a noise-free stretch of curve
///   (clean_samples()).
std::vector<Point> blend_positions(std::span<const Point> points, const std::vector<State>& state,
                                   const Links& links, const std::vector<PointFit>& fit,
                                   unsigned threads = 1,
                                   std::span<const std::uint32_t> sum_order = {},
                                   bool local = false, std::span<const std::uint8_t> clean = {});

/// \brief The `clean` argument of blend_positions(): 1 where `is_clean(k)` holds, asked only of
/// the samples it can matter for (a CURVE owner whose fit is not exact, and the samples of that
/// fit; 0 elsewhere). On a noise-free curve most fits are exact, and the test costs a neighbour
/// query per sample. `is_clean` is called from worker threads.
std::vector<std::uint8_t> clean_samples(std::span<const Point> points, const std::vector<State>& state,
                                        const std::vector<PointFit>& fit, unsigned threads,
                                        const std::function<bool(std::uint32_t)>& is_clean);

/// grown_fit()'s slack: half local exhaustion's kGrowthSlack. With 32, the ends of the paper's
/// noise-free sine (fig14a_features_0, 50 samples: fits of all 50 beside partners' fits of 3)
/// stayed under the bound and flattened it; 16 changes nothing else measured (the paper's other
/// 28 files, 124 noisy samplings of the shared drawings; docs/algorithm.md "Local blending").
inline constexpr std::size_t kGrownFitSlack = 16;

/// A CURVE point's fit that grew far past its curve neighbours': more than kGrowthFactor times
/// the larger of its CURVE partners' fits plus kGrownFitSlack points (kGrowthFactor is the factor
/// at which a pending point stops growing, connect.h): an open end grown that far, then linked.
bool grown_fit(const std::vector<State>& state, const Links& links, const std::vector<PointFit>& fit,
               std::uint32_t i);

}  // namespace fitconnect::detail
