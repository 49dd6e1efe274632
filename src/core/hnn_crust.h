// HNN-Crust (Ohrhallinger, Mitchell, Wimmer, SGP 2016): the noise-free base case of FitConnect
// (paper §3, ALGORITHM.md §2). Each sample proposes its nearest and its half neighbour; mutual
// proposals become edges (Conditions 1 and 2).
#pragma once

#include "core/curves.h"
#include "core/neighbors.h"

namespace fitconnect::detail {

/// Links of HNN-Crust on the indexed (distinct) samples.
Links hnn_crust(const NeighborIndex& index);

}  // namespace fitconnect::detail
