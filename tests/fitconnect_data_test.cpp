// FitConnect on the paper's point sets (../shared/data, skipped when absent): topology as the
// paper reports it and output counts against the authors' program (REF, data README).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fitconnect/fitconnect.h"
#include "fitconnect/io.h"
#include "fitconnect/metrics.h"
#include "fitconnect/sample.h"
#include "core/connect.h"
#include "manifold_check.h"
#include "moved_copies.h"

namespace fs = std::filesystem;
using namespace fitconnect;
using fitconnect::test::check_manifold;

namespace {

const fs::path kData = FITCONNECT_DATA_DIR;

/// The shared file, or an empty path (and the test is skipped) when the data folder is absent.
fs::path data_file(const std::string& rel) {
  const fs::path p = kData / rel;
  return fs::exists(p) ? p : fs::path{};
}

#define REQUIRE_DATA(path, rel)                                                            \
  const fs::path path = data_file(rel);                                                    \
  if (path.empty()) GTEST_SKIP() << "shared data not found at " << (kData / rel).string(); \
  static_assert(true)

/// REF reads the paper/ files with y flipped (data README); its result is not mirror-invariant.
std::vector<Point> load(const fs::path& path, bool flip_y) {
  auto pts = read_points(path);
  if (flip_y)
    for (Point& p : pts) p.y = -p.y;
  return pts;
}

std::size_t output_count(const Result& r) {
  std::size_t n = 0;
  for (const Curve& c : r.curves) n += c.indices.size();
  return n;
}

struct RefCase {
  const char* file;
  bool flip_y;
  std::size_t ref_out;
  double tolerance;  // relative; 0.10 is the bar
};

void PrintTo(const RefCase& c, std::ostream* os) { *os << c.file; }

class OneClosedCurve : public testing::TestWithParam<RefCase> {};

TEST_P(OneClosedCurve, CountWithinToleranceOfRef) {
  const RefCase& c = GetParam();
  REQUIRE_DATA(path, c.file);
  const auto pts = load(path, c.flip_y);
  const Result r = reconstruct(pts);
  EXPECT_EQ(check_manifold(r, pts.size()), "");
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_TRUE(r.curves[0].closed);
  EXPECT_FALSE(r.stats.pass_cap_hit);
  const double out = static_cast<double>(output_count(r));
  EXPECT_NEAR(out, static_cast<double>(c.ref_out), c.tolerance * static_cast<double>(c.ref_out))
      << c.file << ": " << out << " output vertices, REF " << c.ref_out;
}

// Known divergences (issue 3, docs/algorithm.md "Parity with REF"): on the two noisiest circles
// our counts differ from REF by more than 10%; bot.txt did too (43 against 62) with REF's rule for
// noisier fits of open ends (Options::reject_noisier_end_fits = false). They keep the topology.
// Rounding the input to float (as REF stores it) changes nothing, and these files have no kNN
// ties; every file whose operation count differs from the paper's has a sharp corner that is
// later dissolved. On these two circles the count is not a stable property of the input: copies
// moved by 0.1 % of a sample spacing give 14–30 vertices on circle 1r (REF's 16 at the 50th
// percentile) and 17–21 on circle 0.75r (REF's 19 at the 33rd; `paper_tables --only stability`,
// and the test NoisiestCirclesREFsCountIsTypicalOfSlightlyMovedCopies below).
INSTANTIATE_TEST_SUITE_P(
    Paper, OneClosedCurve,
    testing::Values(RefCase{"paper/Keyboard0.txt", true, 448, 0.10},
                    RefCase{"paper/Monitor0.txt", true, 460, 0.10},
                    RefCase{"paper/Cup0.txt", true, 136, 0.10},
                    RefCase{"paper/Mouse0.txt", true, 103, 0.10},
                    RefCase{"paper/apple_2percent_noise.txt", true, 156, 0.10},
                    RefCase{"paper/butterfly_2percent_noise.txt", true, 154, 0.10},
                    RefCase{"paper/crab_2percent_noise.txt", true, 222, 0.10},
                    RefCase{"paper/dolphin_2percent_noise.txt", true, 146, 0.10},
                    RefCase{"paper/fish.txt", true, 46, 0.10},
                    RefCase{"paper/bot.txt", true, 62, 0.10}));

INSTANTIATE_TEST_SUITE_P(
    Synthetic, OneClosedCurve,
    testing::Values(RefCase{"synthetic/tab1_circle_0.1r.txt", false, 95, 0.10},
                    RefCase{"synthetic/tab1_circle_0.25r.txt", false, 74, 0.10},
                    RefCase{"synthetic/tab1_circle_0.5r.txt", false, 55, 0.10},
                    RefCase{"synthetic/tab1_circle_0.75r.txt", false, 19, 0.15},
                    RefCase{"synthetic/tab1_circle_1r.txt", false, 16, 0.15},
                    RefCase{"synthetic/tab1_lfs_0.txt", false, 116, 0.10},
                    RefCase{"synthetic/tab1_lfs_0.1.txt", false, 116, 0.10},
                    RefCase{"synthetic/tab1_lfs_1_3.txt", false, 116, 0.10},
                    RefCase{"synthetic/tab1_lfs_0.5.txt", false, 115, 0.10},
                    RefCase{"synthetic/tab1_bunny_highnoise.txt", false, 263, 0.10},
                    RefCase{"synthetic/fig10c_bunny_highnoise_srand1.txt", false, 248, 0.10},
                    RefCase{"synthetic/fig4_fig7b_highnoiseclosed.txt", false, 17, 0.30}));

// The two noisiest circles, whose counts differ from REF's by more than 10 % (above): there the
// count is one draw from a wide spread. 100 copies, each coordinate moved by at most 1e-3 of the
// median sample spacing (the copies of `paper_tables --only stability`), stay one closed curve,
// and REF's count is typical of theirs: between their 10th and 90th percentile (today 33 % on
// circle 0.75r, 50 % on circle 1r). A systematic divergence from REF here would push it out.
TEST(SharedData, NoisiestCirclesREFsCountIsTypicalOfSlightlyMovedCopies) {
  const std::pair<const char*, double> cases[] = {{"synthetic/tab1_circle_0.75r.txt", 19},
                                                  {"synthetic/tab1_circle_1r.txt", 16}};
  for (const auto& [file, ref] : cases) {
    REQUIRE_DATA(path, file);
    const auto pts = load(path, false);
    const double h = test::median_spacing(pts);
    ASSERT_GT(h, 0.0);
    std::vector<double> counts;
    for (std::uint64_t copy = 1; copy <= 100; ++copy) {
      const Result r = reconstruct(test::moved_copy(pts, 1e-3 * h, copy));
      ASSERT_EQ(check_manifold(r, pts.size()), "") << file << " copy " << copy;
      ASSERT_EQ(r.curves.size(), 1u) << file << " copy " << copy;
      EXPECT_TRUE(r.curves[0].closed) << file << " copy " << copy;
      counts.push_back(static_cast<double>(output_count(r)));
    }
    const double percentile = test::percentile_of(ref, counts);
    EXPECT_GT(percentile, 10.0) << file;
    EXPECT_LT(percentile, 90.0) << file;
    const auto [lo, hi] = std::minmax_element(counts.begin(), counts.end());
    EXPECT_LT(*lo, *hi) << file << ": the copies should spread";  // else the test says nothing
  }
}

// The paper's Table 1 counts REF's passes ("# Iter") and fitted points ("Operations"). They pin
// down the whole visit sequence, not just the output: on these files ours are identical.
struct Table1Case {
  const char* file;
  std::uint64_t passes;
  std::uint64_t operations;
};

void PrintTo(const Table1Case& c, std::ostream* os) { *os << c.file; }

class Table1Counters : public testing::TestWithParam<Table1Case> {};

TEST_P(Table1Counters, PassesAndOperationsEqualThePapers) {
  const Table1Case& c = GetParam();
  REQUIRE_DATA(path, c.file);
  const Result r = reconstruct(load(path, false));
  EXPECT_EQ(r.stats.passes, c.passes) << c.file;
  EXPECT_EQ(r.stats.operations, c.operations) << c.file;
}

INSTANTIATE_TEST_SUITE_P(Synthetic, Table1Counters,
                         testing::Values(Table1Case{"synthetic/tab1_circle_0.1r.txt", 3, 440},
                                         Table1Case{"synthetic/tab1_circle_0.25r.txt", 18, 2008},
                                         Table1Case{"synthetic/tab1_lfs_0.txt", 1, 348},
                                         Table1Case{"synthetic/tab1_lfs_0.1.txt", 1, 348},
                                         Table1Case{"synthetic/tab1_lfs_1_3.txt", 2, 368},
                                         Table1Case{"synthetic/tab1_lfs_0.5.txt", 2, 388}));

TEST(SyntheticTopology, HoleWithOutliersGivesTwoClosedCurvesAndDropsTheOutliers) {
  REQUIRE_DATA(path, "synthetic/fig7a_holeoutliers.txt");
  const auto pts = load(path, false);
  const Result r = reconstruct(pts);
  EXPECT_EQ(check_manifold(r, pts.size()), "");
  ASSERT_EQ(r.curves.size(), 2u);
  EXPECT_TRUE(r.curves[0].closed);
  EXPECT_TRUE(r.curves[1].closed);
  // The generator's outliers sit at (±1.1, -2), away from both circles (radii 0.6 and 1.6).
  int outliers = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double rad = std::hypot(pts[i].x, pts[i].y);
    if (std::abs(rad - 0.6) > 0.05 && std::abs(rad - 1.6) > 0.05) {
      ++outliers;
      EXPECT_EQ(r.samples[i].kind, SampleClass::removed) << "outlier " << i << " was connected";
    }
  }
  EXPECT_EQ(outliers, 2);
}

TEST(SyntheticTopology, TwoOpenCurvesStayApart) {
  REQUIRE_DATA(path, "synthetic/fig7d_opencurves.txt");
  const auto pts = load(path, false);
  const Result r = reconstruct(pts);
  EXPECT_EQ(check_manifold(r, pts.size()), "");
  ASSERT_EQ(r.curves.size(), 2u);
  for (const Curve& c : r.curves) {
    EXPECT_FALSE(c.closed);
    // Each curve stays on one semicircle (centres (0,0) and (0,4)): all its points on one side.
    const bool upper = pts[c.indices[0]].y > 2.0;
    for (std::uint32_t i : c.indices) EXPECT_EQ(pts[i].y > 2.0, upper);
  }
}

class OneOpenCurve : public testing::TestWithParam<const char*> {};

TEST_P(OneOpenCurve, IsFound) {
  REQUIRE_DATA(path, GetParam());
  const auto pts = load(path, false);
  const Result r = reconstruct(pts);
  EXPECT_EQ(check_manifold(r, pts.size()), "");
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_FALSE(r.curves[0].closed);
  EXPECT_GE(r.curves[0].indices.size(), pts.size() / 5);
}

INSTANTIATE_TEST_SUITE_P(Synthetic, OneOpenCurve,
                         testing::Values("synthetic/fig7c_spiral.txt",
                                         "synthetic/fig14a_features_0.txt",
                                         "synthetic/fig14b_features_0.05.txt"));

TEST(SyntheticTopology, SharpCornerRhombusIsOneClosedCurveThroughItsCorners) {
  REQUIRE_DATA(path, "synthetic/fig15a_sharpcorner.txt");
  const auto pts = load(path, false);
  const Result r = reconstruct(pts);
  EXPECT_EQ(check_manifold(r, pts.size()), "");
  ASSERT_EQ(r.curves.size(), 1u);
  EXPECT_TRUE(r.curves[0].closed);
  int corners = 0;
  for (const Sample& s : r.samples) corners += s.kind == SampleClass::corner;
  EXPECT_GE(corners, 2) << "the acute corners of the rhombus are detected (paper §4.3)";
  // The curve reaches out to the two acute tips (the extreme x samples): it does not round them
  // off by more than a tenth of the shape's width.
  double xmin = 1e300, xmax = -1e300, cmin = 1e300, cmax = -1e300;
  for (const Point& p : pts) xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
  for (const Point& p : r.curves[0].points) cmin = std::min(cmin, p.x), cmax = std::max(cmax, p.x);
  EXPECT_LT(cmin - xmin, 0.1 * (xmax - xmin));
  EXPECT_LT(xmax - cmax, 0.1 * (xmax - xmin));
}

TEST(SyntheticTopology, TJunctionFinishesWithAValidManifold) {
  REQUIRE_DATA(path, "synthetic/fig15b_tcrossing.txt");
  const auto pts = load(path, false);
  const Result r = reconstruct(pts);
  EXPECT_EQ(check_manifold(r, pts.size()), "");
  EXPECT_FALSE(r.stats.pass_cap_hit);
  EXPECT_GE(r.curves.size(), 1u);
}

/// Runs every shared data file with the default options and with `ref` and checks that both give
/// the same curves (indices and positions), passes and operations; `extra(name, r, r_ref)` adds
/// checks of its own. Returns the number of files (0: the data folder is absent).
template <class Extra>
std::size_t expect_same_curves_on_every_shared_file(const Options& ref, Extra extra,
                                                    const Options& base = Options{}) {
  std::size_t files = 0;
  for (const char* dir : {"paper", "synthetic"}) {
    if (!fs::exists(kData / dir)) continue;
    for (const auto& entry : fs::directory_iterator(kData / dir)) {
      if (entry.path().extension() != ".txt") continue;
      ++files;
      const auto pts = load(entry.path(), std::string(dir) == "paper");
      const Result r = reconstruct(pts, base), r_ref = reconstruct(pts, ref);
      const std::string name = entry.path().filename().string();
      EXPECT_EQ(r.stats.passes, r_ref.stats.passes) << name;
      EXPECT_EQ(r.stats.operations, r_ref.stats.operations) << name;
      extra(name, r, r_ref);
      EXPECT_EQ(r.curves.size(), r_ref.curves.size()) << name;
      if (r.curves.size() != r_ref.curves.size()) continue;
      for (std::size_t c = 0; c < r.curves.size(); ++c) {
        EXPECT_EQ(r.curves[c].indices, r_ref.curves[c].indices) << name << " curve " << c;
        EXPECT_EQ(r.curves[c].points, r_ref.curves[c].points) << name << " curve " << c;
      }
    }
  }
  return files;
}

// The growth bounds (Options::bound_open_ends: the 1,024 floor, the 2,048 cap, outlier groups that
// stop waiting for each other, growth in steps past 640) are for inputs larger and noisier than the
// paper's: on every shared file no neighbourhood reaches the steps (so each K grows one by one, as
// REF's), and the curves are exactly those of REF's rule.
TEST(SharedData, GrowthBoundsNeverChangeTheCurves) {
  if (!fs::exists(kData / "paper")) GTEST_SKIP() << "shared data not found at " << kData.string();
  Options ref;
  ref.bound_open_ends = false;
  const std::size_t files = expect_same_curves_on_every_shared_file(
      ref, [](const std::string& name, const Result& r, const Result& r_ref) {
        EXPECT_LT(r.stats.largest_neighbourhood, detail::kStepGrowthFrom) << name;
        EXPECT_EQ(r.stats.largest_neighbourhood, r_ref.stats.largest_neighbourhood) << name;
      });
  EXPECT_GE(files, 25u);
}

// Removing outliers of their own fit (Options::remove_fit_outliers) is for outliers beside long
// arcs of dense curves: on the paper's data no point is removed that way, and every shared file
// gives exactly the curves, positions and operations of REF's rules.
TEST(SharedData, OutlierRemovalNeverChangesTheCurves) {
  if (!fs::exists(kData / "paper")) GTEST_SKIP() << "shared data not found at " << kData.string();
  Options ref;
  ref.remove_fit_outliers = false;
  const std::size_t files = expect_same_curves_on_every_shared_file(
      ref, [](const std::string&, const Result&, const Result&) {});
  EXPECT_GE(files, 25u);
}

// Local blending (Options::local_blend) leaves out the fits of ends grown over the bends of an
// open curve: it decides nothing (the same curves and counters everywhere), and of the shared
// files only the noise-free sine of Fig. 14a could move. It did, back onto its samples (mean
// distance 0.0087 under REF's blend, 0.0008 local), until its end samples settled at once
// (settle_smooth_end(), features.h): its ends no longer grow over the bends, and both blends
// leave it on its samples.
TEST(SharedData, LocalBlendingMovesOnlyTheNoiseFreeSineOntoItsSamples) {
  if (!fs::exists(kData / "paper")) GTEST_SKIP() << "shared data not found at " << kData.string();
  Options ref;
  ref.local_blend = false;
  std::set<std::string> moved;
  double sine_local = -1.0, sine_ref = -1.0;
  for (const char* dir : {"paper", "synthetic"}) {
    for (const auto& entry : fs::directory_iterator(kData / dir)) {
      if (entry.path().extension() != ".txt") continue;
      const auto pts = load(entry.path(), std::string(dir) == "paper");
      const Result r = reconstruct(pts), r_ref = reconstruct(pts, ref);
      const std::string name = entry.path().filename().string();
      EXPECT_EQ(r.stats.passes, r_ref.stats.passes) << name;
      ASSERT_EQ(r.curves.size(), r_ref.curves.size()) << name;
      auto mean_off_samples = [&](const Result& res) {
        double sum = 0.0;
        std::size_t count = 0;
        for (const Curve& c : res.curves)
          for (std::size_t j = 0; j < c.indices.size(); ++j, ++count)
            sum += std::hypot(c.points[j].x - pts[c.indices[j]].x, c.points[j].y - pts[c.indices[j]].y);
        return sum / static_cast<double>(std::max<std::size_t>(count, 1));
      };
      for (std::size_t c = 0; c < r.curves.size(); ++c) {
        EXPECT_EQ(r.curves[c].indices, r_ref.curves[c].indices) << name << " curve " << c;
        if (r.curves[c].points != r_ref.curves[c].points) moved.insert(name);
      }
      if (name == "fig14a_features_0.txt") {
        sine_local = mean_off_samples(r);
        sine_ref = mean_off_samples(r_ref);
      }
    }
  }
  EXPECT_TRUE(moved.empty() || moved == std::set<std::string>{"fig14a_features_0.txt"});
  EXPECT_LT(sine_local, 0.002);  // the sine's final amplitude is 0.1
  EXPECT_LT(sine_local, sine_ref + 1e-12);
}

// Every shared file is one tile, where the second core makes the fits of 16 points and more
// ahead of the visits (PassFits): results are bit for bit those of one thread, fits and noise
// of every sample included.
TEST(SharedData, TwoThreadsGiveExactlyTheResultOfOne) {
  if (!fs::exists(kData / "paper")) GTEST_SKIP() << "shared data not found at " << kData.string();
  Options one, two;
  one.threads = 1;
  two.threads = 2;
  const std::size_t files = expect_same_curves_on_every_shared_file(
      one,
      [](const std::string& name, const Result& r, const Result& r_one) {
        EXPECT_EQ(r.stats.threads, 2u) << name;
        ASSERT_EQ(r.samples.size(), r_one.samples.size()) << name;
        for (std::size_t i = 0; i < r.samples.size(); ++i) {
          const Sample &a = r.samples[i], &b = r_one.samples[i];
          ASSERT_EQ(a.kind, b.kind) << name << " sample " << i;
          ASSERT_EQ(a.position, b.position) << name << " sample " << i;
          ASSERT_EQ(a.fit_center, b.fit_center) << name << " sample " << i;
          ASSERT_EQ(a.fit_radius, b.fit_radius) << name << " sample " << i;
          ASSERT_EQ(a.noise, b.noise) << name << " sample " << i;
        }
      },
      two);
  EXPECT_GE(files, 25u);
}

// Not taking a linked open end's much noisier fit (Options::reject_noisier_end_fits) is for
// open curves beside other curves; among the shared files it changes bot.txt alone, whose neck
// side is no longer cut (docs/algorithm.md "Noisier fits of open ends"), towards REF's output
// count. Every other file runs exactly as with REF's rule: same curves, positions, passes and
// operations.
TEST(SharedData, NoisierEndFitsChangeOnlyBotTowardsREFsCount) {
  if (!fs::exists(kData / "paper")) GTEST_SKIP() << "shared data not found at " << kData.string();
  const std::map<std::string, std::size_t> moved = {{"bot.txt", 62}};
  Options ref;
  ref.reject_noisier_end_fits = false;
  std::size_t files = 0;
  std::set<std::string> changed;
  for (const char* dir : {"paper", "synthetic"}) {
    for (const auto& entry : fs::directory_iterator(kData / dir)) {
      if (entry.path().extension() != ".txt") continue;
      ++files;
      const auto pts = load(entry.path(), std::string(dir) == "paper");
      const Result r = reconstruct(pts), r_ref = reconstruct(pts, ref);
      const std::string name = entry.path().filename().string();
      bool same = r.curves.size() == r_ref.curves.size() &&
                  r.stats.passes == r_ref.stats.passes &&
                  r.stats.operations == r_ref.stats.operations;
      for (std::size_t c = 0; same && c < r.curves.size(); ++c)
        same = r.curves[c].indices == r_ref.curves[c].indices &&
               r.curves[c].points == r_ref.curves[c].points;
      if (same) continue;
      changed.insert(name);
      const auto it = moved.find(name);
      if (it == moved.end()) continue;
      EXPECT_EQ(check_manifold(r, pts.size()), "") << name;
      ASSERT_EQ(r.curves.size(), 1u) << name;
      EXPECT_TRUE(r.curves[0].closed) << name;
      const auto off = [&](const Result& x) {
        return std::abs(static_cast<double>(output_count(x)) - static_cast<double>(it->second));
      };
      EXPECT_LT(off(r), off(r_ref)) << name << ": " << output_count(r) << " output vertices, "
                                    << output_count(r_ref) << " with REF's rule, REF "
                                    << it->second;
    }
  }
  EXPECT_GE(files, 25u);
  EXPECT_EQ(changed, (std::set<std::string>{"bot.txt"}));
}

// Noise-free ε-samplings of the shared drawing f1 (junctions, close strokes): every run is a
// valid manifold and settles in a few thousand passes. A clean end at its bound (8 times its
// neighbours' fits + 32) once woke a clean terminus that its neighbourhood already held, which
// settled again at once, and the two took turns until the pass cap (seed 5: 99,999 passes).
/// The shape of a shared SVG drawing (svg/NAME), and its noise-free ε-sampling.
GroundTruth drawing(const fs::path& path) {
  ShapeSpec spec;
  spec.kind = ShapeKind::svg;
  spec.file = path;
  return make_shape(spec);
}
std::vector<Point> eps_sampling(const GroundTruth& truth, double eps, std::uint64_t seed) {
  SampleOptions sampling;
  sampling.eps = eps;
  sampling.seed = seed;
  return sample_truth(truth, sampling).points;
}

/// Reconstructs the ε-samplings of `truth` for each of `epsilons` and seeds 1-5, checks each
/// result's guarantees, coverage >= `each` and precision >= 0.99, and returns the mean coverage.
double mean_coverage_of_eps_samplings(const GroundTruth& truth, std::initializer_list<double> epsilons,
                                      double each) {
  double total = 0.0;
  std::size_t runs = 0;
  for (double eps : epsilons) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto pts = eps_sampling(truth, eps, seed);
      const Result r = reconstruct(pts);
      EXPECT_EQ(check_manifold(r, pts.size()), "") << "eps " << eps << " seed " << seed;
      const Evaluation e = evaluate(r, truth.curves);
      EXPECT_GE(e.coverage, each) << "eps " << eps << " seed " << seed;
      EXPECT_GE(e.precision, 0.99) << "eps " << eps << " seed " << seed;
      total += e.coverage;
      ++runs;
    }
  }
  return total / static_cast<double>(runs);
}

TEST(SharedDrawings, NoiseFreeSamplingsOfF1SettleFarBelowThePassCap) {
  REQUIRE_DATA(path, "svg/f1.svg");
  const GroundTruth truth = drawing(path);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto pts = eps_sampling(truth, 0.3, seed);
    const Result r = reconstruct(pts);
    EXPECT_EQ(check_manifold(r, pts.size()), "") << "seed " << seed;
    EXPECT_FALSE(r.stats.pass_cap_hit) << "seed " << seed;
    EXPECT_LT(r.stats.passes, 10000u) << "seed " << seed;
  }
}

// Noise-free ε-samplings of the shared drawing f3: its short strokes (14-60 samples) lie between
// longer ones. The fit of a stroke's open end grows past the stroke, until the others beside it
// are most of the fit and the end lies far outside it; as an outlier of its own fit it was
// removed, its partner became the end, grew, and went too, until the stroke was gone (f3 at
// ε = 0.3, seed 5: coverage 0.919, 4 of 6 strokes lost). The end of a smooth chain is a terminus
// instead (ends_smooth_chain(), features.h). At ε = 0.5 a stroke's end sample and its 5 nearest
// span a bend and fit only within 0.02-0.05 of its spacing: settled at once only by its
// partner's chain (settle_smooth_end()), seed 4 kept 0.976 of its strokes.
TEST(SharedDrawings, ShortStrokesOfF3KeepTheirSamples) {
  REQUIRE_DATA(path, "svg/f3.svg");
  EXPECT_GE(mean_coverage_of_eps_samplings(drawing(path), {0.1, 0.3, 0.5}, 0.99), 0.998);
}

// Noise-free ε-samplings of the shared drawing f1, whose strokes end on others or leave them
// (T- and Y-junctions). A fit of samples of two strokes conforms; F1 linked p far along it and F5
// removed the samples between as redundant, a stroke's length at a time (ε = 0.5, seed 4: 41 % of
// a stroke lost, coverage 0.977; mean 0.991). Such a fit does not conform now
// (fit_blends_smooth_curves(), features.h; mean 0.996, lowest 0.978), nor one of a sample
// without links or of a smooth chain's end that would cut a noise-free curve (connect.cpp,
// holds_smooth_curve(): a junction sample's fit reached a closed curve 17 spacings away and cut
// its bottom off).
TEST(SharedDrawings, StrokesOfF1KeepTheirSamplesAtJunctions) {
  REQUIRE_DATA(path, "svg/f1.svg");
  EXPECT_GE(mean_coverage_of_eps_samplings(drawing(path), {0.3, 0.5}, 0.995), 0.999);
}

}  // namespace
