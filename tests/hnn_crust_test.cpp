// HNN-Crust (ALGORITHM.md §2) on dense noise-free samples: the links must reproduce each generating
// curve exactly, whatever the input order.
#include "core/hnn_crust.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "core/curves.h"
#include "core/neighbors.h"
#include "fitconnect/errors.h"
#include "shapes.h"

namespace fitconnect::detail {
namespace {

/// One generating curve: its samples in curve order.
struct Piece {
  std::vector<Point> points;
  bool closed = true;
};

/// Where a sample came from: which piece, at which position.
struct Label {
  std::size_t piece;
  std::size_t position;
};

/// Runs HNN-Crust on the pieces' samples in shuffled order and checks that the chains are exactly
/// the pieces: one chain per piece, closed as the piece, visiting each sample once, and every
/// consecutive pair adjacent in the generating order.
void expect_recovers(const std::vector<Piece>& pieces, std::uint64_t seed, const std::string& what) {
  std::vector<Point> all;
  std::vector<Label> label;
  for (std::size_t c = 0; c < pieces.size(); ++c)
    for (std::size_t i = 0; i < pieces[c].points.size(); ++i) {
      all.push_back(pieces[c].points[i]);
      label.push_back({c, i});
    }
  const auto order = test::shuffle_order(all.size(), seed);
  const std::vector<Point> pts = test::shuffled(all, seed);
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(pts[i], all[order[i]]);
  std::vector<Label> at(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) at[i] = label[order[i]];

  const NeighborIndex index(pts);
  const Links links = hnn_crust(index);
  ASSERT_EQ(links.size(), pts.size()) << what;
  // Mutuality (Condition 2), no self links, no repeated partner.
  ASSERT_NO_THROW(check_links(links, what)) << what;
  for (std::uint32_t i = 0; i < links.size(); ++i)
    for (std::uint32_t q : links[i])
      if (q != kNone) {
        EXPECT_TRUE(links[q][0] == i || links[q][1] == i) << what;
      }

  const std::vector<Chain> chains = extract_chains(links);
  ASSERT_EQ(chains.size(), pieces.size()) << what;
  std::vector<int> piece_seen(pieces.size(), 0);
  std::vector<int> sample_seen(pts.size(), 0);
  for (const Chain& chain : chains) {
    ASSERT_FALSE(chain.vertices.empty());
    const std::size_t c = at[chain.vertices.front()].piece;
    ++piece_seen[c];
    const std::size_t n = pieces[c].points.size();
    EXPECT_EQ(chain.closed, pieces[c].closed) << what << " piece " << c;
    ASSERT_EQ(chain.vertices.size(), n) << what << " piece " << c;
    const std::size_t steps = chain.closed ? n : n - 1;
    for (std::size_t j = 0; j < steps; ++j) {
      const Label a = at[chain.vertices[j]], b = at[chain.vertices[(j + 1) % n]];
      ASSERT_EQ(a.piece, c) << what;
      ASSERT_EQ(b.piece, c) << what;
      const std::size_t gap = a.position > b.position ? a.position - b.position : b.position - a.position;
      EXPECT_TRUE(gap == 1 || (pieces[c].closed && gap == n - 1))
          << what << " piece " << c << ": positions " << a.position << " and " << b.position;
    }
    for (std::uint32_t v : chain.vertices) ++sample_seen[v];
  }
  for (int s : piece_seen) EXPECT_EQ(s, 1) << what;
  for (int s : sample_seen) EXPECT_EQ(s, 1) << what;
  // Degrees: 2 everywhere on closed pieces; 1 exactly at the two ends of open ones.
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    const Piece& piece = pieces[at[i].piece];
    const bool end = !piece.closed && (at[i].position == 0 || at[i].position + 1 == piece.points.size());
    EXPECT_EQ(degree(links, i), end ? 1 : 2) << what << " sample " << i;
  }
}

TEST(HnnCrust, DenseCircle) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    expect_recovers({{test::circle(1000, 1.0)}}, seed, "circle 1000");
    expect_recovers({{test::circle(1000, 5e-3, {1e4, -3e4}, 0.1)}}, seed, "far small circle");
  }
  expect_recovers({{test::circle(50, 2.0)}}, 4, "circle 50");
  expect_recovers({{test::circle(7, 2.0)}}, 4, "heptagon");
}

TEST(HnnCrust, DenseEllipse) {
  for (std::uint64_t seed : {1u, 2u})
    expect_recovers({{test::ellipse(1000, 2.0, 1.0, {3, -1})}}, seed, "ellipse 2:1");
  expect_recovers({{test::ellipse(1000, 1.0, 0.3)}}, 5, "ellipse 1:0.3");
}

TEST(HnnCrust, TwoDisjointCircles) {
  for (std::uint64_t seed : {1u, 2u}) {
    expect_recovers({{test::circle(500, 1.0)}, {test::circle(500, 1.0, {3, 0})}}, seed,
                    "two equal circles");
    expect_recovers({{test::circle(700, 2.0)}, {test::circle(300, 0.5, {0.3, 0.2})}}, seed,
                    "nested circles");
  }
}

TEST(HnnCrust, NoisyFreeCircleAndEllipseTogether) {
  auto pts = test::circle(400, 1.0, {-3, 0});
  expect_recovers({{pts}, {test::ellipse(600, 1.5, 0.8, {2, 0.5})}}, 9, "circle + ellipse");
}

TEST(HnnCrust, OpenArcGivesOneOpenChain) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    expect_recovers({{test::arc(300, 1.0, 0.0, 1.5 * std::numbers::pi), false}}, seed, "3/4 arc");
    expect_recovers({{test::arc(100, 4.0, 0.2, 0.9, {-7, 7}), false}}, seed, "short arc");
  }
  expect_recovers({{test::arc(200, 1.0, 0.0, 1.0), false}, {test::circle(200, 0.5, {3, 3})}}, 8,
                  "arc + circle");
}

TEST(HnnCrust, TinyInputs) {
  const std::vector<Point> none;
  EXPECT_TRUE(hnn_crust(NeighborIndex(none)).empty());
  const std::vector<Point> one{{1, 1}};
  const Links l1 = hnn_crust(NeighborIndex(one));
  ASSERT_EQ(l1.size(), 1u);
  EXPECT_EQ(degree(l1, 0), 0);
  // Two points are mutual nearest neighbours: one edge.
  const std::vector<Point> two{{0, 0}, {1, 0}};
  const Links l2 = hnn_crust(NeighborIndex(two));
  ASSERT_NO_THROW(check_links(l2, "two"));
  EXPECT_EQ(degree(l2, 0), 1);
  EXPECT_EQ(degree(l2, 1), 1);
  // A triangle never closes: some angle is <= 60 degrees, and that vertex gets no half neighbour
  // (C1 is strict). Here the apex 2 joins the two base points.
  const std::vector<Point> tri{{0, 0}, {1, 0}, {0.5, 0.8}};
  const auto chains = extract_chains(hnn_crust(NeighborIndex(tri)));
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_FALSE(chains[0].closed);
  EXPECT_EQ(chains[0].vertices, (std::vector<std::uint32_t>{0, 2, 1}));
  // A square (all angles 90 degrees) closes.
  const std::vector<Point> square{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  const auto sq = extract_chains(hnn_crust(NeighborIndex(square)));
  ASSERT_EQ(sq.size(), 1u);
  EXPECT_TRUE(sq[0].closed);
  EXPECT_EQ(sq[0].vertices, (std::vector<std::uint32_t>{0, 2, 1, 3}));
}

TEST(HnnCrust, DuplicatesDoNotBreakTheManifoldGuarantee) {
  // Duplicates are merged before HNN-Crust runs (ALGORITHM.md §9.1), but the stage itself must
  // still return valid links on them.
  auto pts = test::circle(100, 1.0);
  pts.insert(pts.end(), pts.begin(), pts.begin() + 30);
  pts = test::shuffled(pts, 3);
  const Links links = hnn_crust(NeighborIndex(pts));
  EXPECT_NO_THROW(check_links(links, "duplicates"));
  EXPECT_NO_THROW(extract_chains(links));
}

}  // namespace
}  // namespace fitconnect::detail
