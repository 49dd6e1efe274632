#include "core/curves.h"

#include <algorithm>

#include "fitconnect/errors.h"

namespace fitconnect::detail {

void check_links(const Links& links, const std::string& stage, std::span<const std::uint32_t> rank) {
  const auto n = static_cast<std::uint32_t>(links.size());
  auto name = [&](std::uint32_t i) { return std::to_string(rank.empty() || i >= n ? i : rank[i]); };
  for (std::uint32_t i = 0; i < n; ++i) {
    for (int s = 0; s < 2; ++s) {
      const std::uint32_t q = links[i][s];
      if (q == kNone) continue;
      auto fail = [&](const std::string& why) {
        throw InternalError("fitconnect internal error after " + stage + ": sample " + name(i) +
                            " slot " + std::to_string(s) + ": " + why +
                            " (this is a bug; please report it with the input)");
      };
      if (q >= n) fail("partner index out of range");
      if (q == i) fail("linked to itself");
      if (links[i][1 - s] == q) fail("both slots hold the same partner");
      if (links[q][0] != i && links[q][1] != i) fail("link to " + name(q) + " is not mutual");
    }
  }
}

std::vector<Chain> extract_chains(const Links& links, std::span<const std::uint32_t> rank,
                                  std::span<const std::uint32_t> unrank) {
  check_links(links, "reconstruction", rank);
  const auto n = static_cast<std::uint32_t>(links.size());
  // Ends, starts and directions are chosen by sample index (key); the walks follow the links'
  // own numbering, where a curve's samples sit close in memory.
  auto key = [&](std::uint32_t i) { return rank.empty() ? i : rank[i]; };
  auto in_links = [&](std::uint32_t k) { return unrank.empty() ? k : unrank[k]; };
  std::vector<char> seen(n, 0);
  std::vector<Chain> chains;
  auto walk = [&](std::uint32_t start, std::uint32_t first_step) {
    Chain chain;
    std::uint32_t prev = kNone, cur = start;
    std::uint32_t next = first_step;
    while (true) {
      if (seen[cur]) throw InternalError("fitconnect internal error: sample " +
                                         std::to_string(key(cur)) + " visited twice while ordering");
      seen[cur] = 1;
      chain.vertices.push_back(key(cur));
      if (next == kNone) break;
      if (next == start) { chain.closed = true; break; }
      prev = cur;
      cur = next;
      next = links[cur][0] == prev ? links[cur][1] : links[cur][0];
    }
    return chain;
  };
  // Open chains first from their ends (degree 1), so that a cycle walk never starts mid-path.
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t i = in_links(k);
    if (seen[i] || degree(links, i) != 1) continue;
    chains.push_back(walk(i, links[i][0] != kNone ? links[i][0] : links[i][1]));
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t i = in_links(k);
    if (seen[i] || degree(links, i) != 2) continue;
    const std::uint32_t a = links[i][0], b = links[i][1];
    chains.push_back(walk(i, key(a) < key(b) ? a : b));
    if (!chains.back().closed)
      throw InternalError("fitconnect internal error: a component without ends is not a cycle");
  }
  std::sort(chains.begin(), chains.end(),
            [](const Chain& a, const Chain& b) { return a.vertices.front() < b.vertices.front(); });
  return chains;
}

}  // namespace fitconnect::detail
