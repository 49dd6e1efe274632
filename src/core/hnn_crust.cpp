#include "core/hnn_crust.h"

#include <array>

#include "core/geometry.h"

namespace fitconnect::detail {

Links hnn_crust(const NeighborIndex& index) {
  const auto n = static_cast<std::uint32_t>(index.size());
  const auto pts = index.points();
  // REF scans a k-NN list of 15 including the sample itself: n0 plus 13 half-neighbour candidates.
  constexpr std::size_t kCandidates = 14;
  std::vector<std::array<std::uint32_t, 2>> proposal(n, {kNone, kNone});
  for (std::uint32_t s = 0; s < n; ++s) {
    const auto knn = index.nearest_others(s, kCandidates);
    if (knn.empty()) continue;
    const std::uint32_t n0 = knn[0];
    proposal[s][0] = n0;
    const double d_sn0 = squared_distance(pts[s], pts[n0]);
    for (std::size_t j = 1; j < knn.size(); ++j) {
      const std::uint32_t q = knn[j];
      const double d_n0q = squared_distance(pts[n0], pts[q]);
      // Condition 1 (strict): the two neighbours are farther apart than either is from s.
      if (d_n0q > d_sn0 && d_n0q > squared_distance(pts[s], pts[q])) {
        proposal[s][1] = q;
        break;
      }
    }
  }
  // Condition 2: keep an edge only if both ends propose it.
  Links links(n, {kNone, kNone});
  auto proposes = [&](std::uint32_t a, std::uint32_t b) {
    return proposal[a][0] == b || proposal[a][1] == b;
  };
  for (std::uint32_t s = 0; s < n; ++s) {
    int slot = 0;
    for (int j = 0; j < 2; ++j) {
      const std::uint32_t q = proposal[s][j];
      if (q != kNone && proposes(q, s)) links[s][slot++] = q;
    }
  }
  return links;
}

}  // namespace fitconnect::detail
