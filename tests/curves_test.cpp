// Link slots -> ordered chains (extract_chains) and the manifold guarantee G1 (check_links), on
// hand-built link sets.
#include "core/curves.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fitconnect/errors.h"

namespace fitconnect::detail {
namespace {

using Ids = std::vector<std::uint32_t>;

/// Links of n samples with the given undirected edges, each put into the first free slot.
Links make_links(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  Links links(n, {kNone, kNone});
  auto put = [&](std::uint32_t a, std::uint32_t b) {
    if (links[a][0] == kNone) links[a][0] = b;
    else links[a][1] = b;
  };
  for (const auto& [a, b] : edges) {
    put(a, b);
    put(b, a);
  }
  return links;
}

/// Paths and cycles of 2-9 vertices over scrambled labels of n samples, some samples left out,
/// and how many components there are.
std::pair<Links, std::size_t> random_paths_and_cycles(std::uint32_t n, std::mt19937_64& rng) {
  std::vector<std::uint32_t> label(n);
  for (std::uint32_t i = 0; i < n; ++i) label[i] = i;
  std::shuffle(label.begin(), label.end(), rng);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::uint32_t at = 0;
  std::size_t components = 0;
  while (at + 3 <= n) {
    const std::uint32_t len = 2 + static_cast<std::uint32_t>(rng() % 8);
    if (at + len > n) break;
    const bool cycle = len >= 3 && rng() % 2 == 0;
    for (std::uint32_t j = 0; j + 1 < len; ++j) edges.emplace_back(label[at + j], label[at + j + 1]);
    if (cycle) edges.emplace_back(label[at + len - 1], label[at]);
    at += len + static_cast<std::uint32_t>(rng() % 2);  // sometimes leave an isolated vertex
    ++components;
  }
  return {make_links(n, edges), components};
}

TEST(ExtractChains, EmptyAndIsolated) {
  EXPECT_TRUE(extract_chains({}).empty());
  EXPECT_TRUE(extract_chains(Links(5, {kNone, kNone})).empty());
  EXPECT_EQ(degree(Links(1, {kNone, kNone}), 0), 0);
}

TEST(ExtractChains, Path) {
  // 3 - 0 - 4 - 1, plus isolated 2: starts at the smaller end (1).
  const Links links = make_links(5, {{3, 0}, {0, 4}, {4, 1}});
  EXPECT_EQ(degree(links, 0), 2);
  EXPECT_EQ(degree(links, 3), 1);
  EXPECT_EQ(degree(links, 2), 0);
  const auto chains = extract_chains(links);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_FALSE(chains[0].closed);
  EXPECT_EQ(chains[0].vertices, (Ids{1, 4, 0, 3}));
  // A single edge.
  const auto edge = extract_chains(make_links(2, {{1, 0}}));
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_FALSE(edge[0].closed);
  EXPECT_EQ(edge[0].vertices, (Ids{0, 1}));
}

TEST(ExtractChains, PathWithLinksInEitherSlot) {
  // The same path with partners stored in slot 1 and slot 0 holes: the walk must not care.
  Links links(4, {kNone, kNone});
  links[0] = {kNone, 2};
  links[2] = {3, 0};
  links[3] = {kNone, 2};
  const auto chains = extract_chains(links);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_FALSE(chains[0].closed);
  EXPECT_EQ(chains[0].vertices, (Ids{0, 2, 3}));
}

TEST(ExtractChains, Cycle) {
  // 5 - 2 - 7 - 0 - 4 - 5: starts at 0 and walks to its smaller neighbour (4), no repeat.
  const Links links = make_links(8, {{5, 2}, {2, 7}, {7, 0}, {0, 4}, {4, 5}});
  const auto chains = extract_chains(links);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_TRUE(chains[0].closed);
  EXPECT_EQ(chains[0].vertices, (Ids{0, 4, 5, 2, 7}));
  // The smallest cycle, a triangle.
  const auto tri = extract_chains(make_links(3, {{0, 1}, {1, 2}, {2, 0}}));
  ASSERT_EQ(tri.size(), 1u);
  EXPECT_TRUE(tri[0].closed);
  EXPECT_EQ(tri[0].vertices, (Ids{0, 1, 2}));
}

TEST(ExtractChains, SeveralComponentsSortedByFirstVertex) {
  // Cycle {1, 6, 8}, path 9 - 3 - 2, edge 4 - 7, isolated 0 and 5.
  const Links links = make_links(10, {{1, 6}, {6, 8}, {8, 1}, {9, 3}, {3, 2}, {7, 4}});
  const auto chains = extract_chains(links);
  ASSERT_EQ(chains.size(), 3u);
  EXPECT_TRUE(chains[0].closed);
  EXPECT_EQ(chains[0].vertices, (Ids{1, 6, 8}));
  EXPECT_FALSE(chains[1].closed);
  EXPECT_EQ(chains[1].vertices, (Ids{2, 3, 9}));
  EXPECT_FALSE(chains[2].closed);
  EXPECT_EQ(chains[2].vertices, (Ids{4, 7}));
}

TEST(ExtractChains, RandomPermutedCyclesAndPaths) {
  // Random unions of cycles and paths over scrambled labels: every linked vertex appears exactly
  // once, consecutive vertices are linked, and the documented start rules hold.
  std::mt19937_64 rng(17);
  for (int round = 0; round < 50; ++round) {
    const std::uint32_t n = 60;
    const auto [links, expect_components] = random_paths_and_cycles(n, rng);
    const auto chains = extract_chains(links);
    ASSERT_EQ(chains.size(), expect_components);
    std::vector<int> seen(n, 0);
    for (std::size_t c = 0; c < chains.size(); ++c) {
      const auto& v = chains[c].vertices;
      if (c > 0) {
        EXPECT_LT(chains[c - 1].vertices.front(), v.front());
      }
      for (std::uint32_t x : v) ++seen[x];
      const std::size_t steps = chains[c].closed ? v.size() : v.size() - 1;
      for (std::size_t j = 0; j < steps; ++j) {
        const std::uint32_t a = v[j], b = v[(j + 1) % v.size()];
        EXPECT_TRUE(links[a][0] == b || links[a][1] == b);
      }
      if (chains[c].closed) {
        EXPECT_EQ(*std::min_element(v.begin(), v.end()), v.front());
        EXPECT_LT(v[1], v.back());
        for (std::uint32_t x : v) EXPECT_EQ(degree(links, x), 2);
      } else {
        EXPECT_LT(v.front(), v.back());
        EXPECT_EQ(degree(links, v.front()), 1);
        EXPECT_EQ(degree(links, v.back()), 1);
      }
    }
    for (std::uint32_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], degree(links, i) > 0 ? 1 : 0);
  }
}

TEST(ExtractChains, OverARenumberingGivesTheChainsOfTheSampleIndices) {
  // reconstruct() keeps the links in its spatial numbering and asks for the chains over the
  // sample indices: they must be those of the links renumbered back (the oracle), including
  // where an end or a cycle's start is decided by index, and its errors must name sample indices.
  std::mt19937_64 rng(23);
  for (int round = 0; round < 40; ++round) {
    const std::uint32_t n = 80;
    const Links by_sample = random_paths_and_cycles(n, rng).first;
    // rank: renumbered index -> sample index; unrank its inverse.
    std::vector<std::uint32_t> rank(n), unrank(n);
    for (std::uint32_t i = 0; i < n; ++i) rank[i] = i;
    std::shuffle(rank.begin(), rank.end(), rng);
    for (std::uint32_t i = 0; i < n; ++i) unrank[rank[i]] = i;
    Links renumbered(n, {kNone, kNone});
    for (std::uint32_t u = 0; u < n; ++u)
      for (int s = 0; s < 2; ++s)
        renumbered[unrank[u]][s] = by_sample[u][s] == kNone ? kNone : unrank[by_sample[u][s]];
    const auto expected = extract_chains(by_sample);
    const auto chains = extract_chains(renumbered, rank, unrank);
    ASSERT_EQ(chains.size(), expected.size()) << "round " << round;
    for (std::size_t c = 0; c < chains.size(); ++c) {
      EXPECT_EQ(chains[c].closed, expected[c].closed) << "round " << round << " chain " << c;
      EXPECT_EQ(chains[c].vertices, expected[c].vertices) << "round " << round << " chain " << c;
    }
  }
  // A one-sided link is reported under the sample's own index.
  Links links(3, {kNone, kNone});
  links[2][0] = 0;  // renumbered 2 = sample 7
  const std::vector<std::uint32_t> rank = {5, 6, 7};  // names only: the check reads no unrank
  try {
    check_links(links, "test", rank);
    FAIL() << "a one-sided link passed";
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 7 slot 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("link to 5 is not mutual"), std::string::npos) << e.what();
  }
}

TEST(CheckLinks, AcceptsValidLinks) {
  EXPECT_NO_THROW(check_links({}, "test"));
  EXPECT_NO_THROW(check_links(make_links(6, {{0, 1}, {1, 2}, {2, 0}, {4, 5}}), "test"));
}

TEST(CheckLinks, RejectsOneSidedLink) {
  Links links = make_links(3, {{0, 1}});
  links[2][1] = 0;  // 2 -> 0 but 0 does not link back
  EXPECT_THROW(check_links(links, "test"), InternalError);
  EXPECT_THROW(extract_chains(links), InternalError);
  // One-sided in the other slot, and a dangling half of a removed edge.
  Links half(2, {kNone, kNone});
  half[0][0] = 1;
  EXPECT_THROW(check_links(half, "test"), InternalError);
}

TEST(CheckLinks, RejectsSelfLink) {
  Links links(3, {kNone, kNone});
  links[1][0] = 1;
  EXPECT_THROW(check_links(links, "test"), InternalError);
  Links both(1, {0, kNone});
  EXPECT_THROW(check_links(both, "test"), InternalError);
  EXPECT_THROW(extract_chains(both), InternalError);
}

TEST(CheckLinks, RejectsDuplicatePartner) {
  Links links(2, {kNone, kNone});
  links[0] = {1, 1};  // a two-cycle on one edge
  links[1] = {0, 0};
  EXPECT_THROW(check_links(links, "test"), InternalError);
  EXPECT_THROW(extract_chains(links), InternalError);
}

TEST(CheckLinks, RejectsOutOfRange) {
  Links links(3, {kNone, kNone});
  links[2][1] = 3;
  EXPECT_THROW(check_links(links, "test"), InternalError);
  links[2][1] = 1000000;
  EXPECT_THROW(check_links(links, "test"), InternalError);
}

TEST(CheckLinks, MessageNamesStageAndSample) {
  Links links(4, {kNone, kNone});
  links[3][0] = 1;
  try {
    check_links(links, "stage-xyz");
    FAIL() << "no exception";
  } catch (const InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("stage-xyz"), std::string::npos) << what;
    EXPECT_NE(what.find("sample 3"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace fitconnect::detail
