/// \file fitconnect.h
/// \brief Curve reconstruction from unordered, noisy 2D samples.
///
/// Implements FitConnect: S. Ohrhallinger and M. Wimmer, "FitConnect: Connecting Noisy 2D Samples
/// by Fitted Neighborhoods", Computer Graphics Forum 38(1), 2019 (Eurographics 2018 track), and its
/// noise-free base case HNN-Crust (Ohrhallinger, Mitchell, Wimmer, SGP 2016).
#pragma once

#include <cstddef>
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

/// \brief Optional, process-wide: readies the heap for reconstructing about `points` samples.
///
/// On Linux with glibc the heap grows now by what such a run allocates (about 1 KB per sample,
/// at least 16 MB, at most 1 GB of address space) and that part is backed by 2 MB pages: on a
/// virtual machine each fresh 4 KB page otherwise costs a page fault of several microseconds,
/// 10 % of a run on the paper's larger files and up to a third at 10^4-10^5 samples
/// (docs/performance.md, seventeenth round). From 200,000 samples a thread of idle priority then
/// faults in the first ~400 bytes per sample of that heap ahead of the run, using only time no
/// other thread wants (eighteenth round). Results are the same with or without it. Lasting:
/// glibc then serves blocks up to 32 MB from the heap and keeps freed memory for reuse instead of
/// returning it to the system, which is why reconstruct() does not do it for you; the command-line
/// tool does. Call it from the main thread (other threads allocate from arenas of their own).
/// It does nothing below 256 samples (a first 2 MB page costs more than such a run saves), nor
/// elsewhere (other systems, other allocators, sanitizer builds).
/// \return the bytes of heap newly advised for huge pages; 0 if nothing was done (also when an
///         earlier call left enough free heap)
std::size_t reserve_heap(std::size_t points);
/// Defined where reserve_heap() exists (bench/compare.sh builds drivers against older versions).
#define FITCONNECT_HAS_RESERVE_HEAP 1

/// The library version, "MAJOR.MINOR.PATCH".
std::string version();

}  // namespace fitconnect
