// The tile phase of Schedule::tiled on inputs of more than one tile (issue 8: the visit loop on
// several cores). Before the passes over all samples, every tile is reconstructed on its own, the
// tiles in parallel: a tile's visits run in REF's order over its samples, with one restriction,
// that a visit which would grow K(p) by a neighbour the whole input's K(p) might not share (a
// sample of another tile as near, or the tile's last sample) is deferred: p stays pending, and the
// passes over all samples that follow take it up. So every visit of a tile reads and writes only
// that tile's samples (a K(p) of the tile's samples only reaches no other tile's state, nor does
// R(q) of a sample in it), tiles cannot influence each other, and the result does not depend on
// how many threads run them or in which order. The merged state is a state of the visit loop
// like any other (the invariants hold; it is checked), from which the usual passes go on.
// docs/algorithm.md "Tiles on their own first, in parallel"; docs/performance.md, 24th round.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/connect.h"
#include "core/neighbors.h"
#include "core/spatial_order.h"

namespace fitconnect::detail {

/// The boundary of one tile's state: which growth its visits may make, and who waits.
class TileFrontier {
 public:
  explicit TileFrontier(std::size_t size) : deferred_(size, 0) {}

  /// True when growing K(p) of the tile's state `st` to k entries keeps it the prefix of the whole
  /// input's K(p): the tile holds k others, and no sample outside the tile lies as near as the
  /// k-th of them.
  bool may_grow(ConnectState& st, std::uint32_t p, std::size_t k);
  /// p's visit waits for the passes over all samples: out of U, state unchanged.
  void defer(ConnectState& st, std::uint32_t p) {
    deferred_[p] = 1;
    st.pending->erase(p);
  }
  [[nodiscard]] bool deferred(std::uint32_t p) const { return deferred_[p] != 0; }

 private:
  std::vector<std::uint8_t> deferred_;
};

/// Counters of the tile phase, for Stats.
struct TilePhaseCounters {
  std::uint64_t passes = 0;    ///< the most passes one tile took
  std::uint64_t deferred = 0;  ///< samples still pending when their tile was done
  bool cap_hit = false;        ///< some tile stopped at the pass cap
};

/// The tiled visit order's keys (make_tiled_visit_order()): inside tile [b, e) they are [b, e),
/// in the order of the samples' ranks.
struct TiledOrder {
  std::span<const std::uint32_t> key, unkey;
};

/// Runs the tile phase into `st`, a fresh state over all samples (`st.index` the whole tree,
/// the samples in internal order, `order` their tiles and ranks, `tiled` the keys that order
/// each tile's visits): every tile's visits on up to `threads` threads, then their states
/// copied into st (U left with the pending samples only). `progress` as in run_visit_loop()
/// (called on the calling thread; what it throws ends the run once the threads are joined).
/// With max_operations > 0, throws LimitExceeded for the whole input once a tile alone or all
/// of them together fit more points; otherwise what a tile's visits throw.
TilePhaseCounters run_tile_phase(ConnectState& st, const SpatialOrder& order,
                                 const TiledOrder& tiled, unsigned threads,
                                 std::uint64_t max_passes, std::uint64_t max_operations,
                                 const std::function<void(double)>& progress);

}  // namespace fitconnect::detail
