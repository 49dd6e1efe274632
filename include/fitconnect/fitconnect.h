/// \file fitconnect.h
/// \brief Curve reconstruction from unordered, noisy 2D samples.
///
/// Implements FitConnect: S. Ohrhallinger and M. Wimmer, "FitConnect: Connecting Noisy 2D Samples
/// by Fitted Neighborhoods", Computer Graphics Forum 38(1), 2019 (Eurographics 2018 track), and its
/// noise-free base case HNN-Crust (Ohrhallinger, Mitchell, Wimmer, SGP 2016).
#pragma once

#include <span>
#include <string>

#include "fitconnect/errors.h"
#include "fitconnect/types.h"

namespace fitconnect {

/// \brief Reconstructs the curves through a set of unordered 2D samples.
/// \param points  the samples (#P), in any order; exact duplicates are merged
/// \param options algorithm and run options; the defaults need no tuning
/// \return the curves (ordered, open or closed), per-sample classes and fits, and counters
/// \throw InvalidInput if a coordinate is NaN or infinite, or there are more than max_points
/// \throw InternalError if an internal guarantee (degree <= 2, mutual links) breaks: a bug
Result reconstruct(std::span<const Point> points, const Options& options = {});

/// The library version, "MAJOR.MINOR.PATCH".
std::string version();

}  // namespace fitconnect
