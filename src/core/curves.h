// Link slots -> ordered curves, and the manifold guarantees G1 (ALGORITHM.md §1): every vertex has
// degree <= 2, every link is mutual, every component is a simple path or cycle.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace fitconnect::detail {

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

/// Two link slots per sample (partner index or kNone). A link is always set at both ends.
using Links = std::vector<std::array<std::uint32_t, 2>>;

/// Number of set slots of sample i.
inline int degree(const Links& links, std::uint32_t i) {
  return (links[i][0] != kNone) + (links[i][1] != kNone);
}

/// Throws InternalError (naming `stage`) if a link is one-sided, points to itself, out of range, or
/// both slots hold the same partner. With `rank` (links over a renumbering, spatial_order.h) the
/// message names sample rank[i] instead of i.
void check_links(const Links& links, const std::string& stage,
                 std::span<const std::uint32_t> rank = {});

/// A connected component of the link graph, in walking order.
struct Chain {
  bool closed = false;
  std::vector<std::uint32_t> vertices;  ///< a cycle does not repeat its first vertex
};

/// Every component with at least one link, as an ordered chain. Deterministic: open chains start
/// at their smaller-index end, cycles at their smallest index, walking towards the smaller-index
/// neighbour; chains are sorted by first vertex. Checks the links first (check_links).
/// With a permutation (`rank`: links index -> sample index, `unrank` its inverse), `links` are over
/// the renumbered samples and the chains come out over the sample indices, exactly as
/// extract_chains(links_to_work(links, ...)) would give them; the walks then follow the
/// renumbering's memory order (docs/performance.md, fourteenth round).
std::vector<Chain> extract_chains(const Links& links, std::span<const std::uint32_t> rank = {},
                                  std::span<const std::uint32_t> unrank = {});

}  // namespace fitconnect::detail
