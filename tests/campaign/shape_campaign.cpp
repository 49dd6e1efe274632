// A seeded campaign of curve-like inputs: the guarantees of reconstruct() checked on each, and its
// result compared between one and two threads (docs/robustness.md, "Shape campaign").
//
// The unit tests run 1,000 small adversarial sets (FitConnect.RandomAndAdversarialInputs...) and
// the libFuzzer harness mostly degenerate ones (fuzz/); this program covers what lies between:
// noisy samples of curves of many kinds (open, closed, touching, crossing, junctions, spirals,
// duplicates, outliers, far from the origin), from 3 points up to several tiles.
//
//   shape_campaign [--from A] [--to B] [--large] [--quiet]
//
// Seeds A..B-1 (default 1..200). --large: 9,000 to 39,000 points each (the tile phase, several
// tiles, on both thread counts). Each input also goes through --method hnn-crust, whose result
// must keep the guarantees too. Prints every failure with its seed and a last line
// "N passed, M failed"; exits 1 if any failed, 2 on bad usage.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fitconnect/fitconnect.h"
#include "manifold_check.h"
#include "shapes.h"

namespace {

using fitconnect::Point;
using fitconnect::test::uniform01;

/// A standard normal from the raw engine (Box-Muller), so that the inputs are the same everywhere.
double gaussian(std::mt19937_64& rng) {
  const double u = 1.0 - uniform01(rng), v = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

constexpr int kKinds = 12;
const char* const kKindNames[kKinds] = {
    "uniform",      "circle",           "two circles",  "spiral",
    "collinear",    "grid",             "T-junction",   "Lissajous with duplicates",
    "wavy circle",  "figure eight",     "three branches at a bend", "tiny circle far out"};

struct Input {
  int kind = 0;
  std::vector<Point> points;
};

/// The input of one seed: a kind, a size, a noise level and an outlier rate, all from the seed.
Input make_input(std::uint64_t seed, bool large) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 7);
  Input in;
  in.kind = static_cast<int>(rng() % kKinds);
  // One draw per statement: the order of two calls within an expression is unspecified.
  std::size_t n = 0;
  if (large) {
    n = 9000 + rng() % 30000;
  } else {
    const std::uint64_t size_draw = rng();
    n = 3 + size_draw % (rng() % 4 == 0 ? 3000 : 400);
  }
  const std::uint64_t noise_draw = rng();
  const double noise = static_cast<double>(noise_draw % 3) * 0.02 * uniform01(rng);
  const double outliers = rng() % 3 == 0 ? 0.05 * uniform01(rng) : 0.0;
  const double tau = 2 * std::numbers::pi;
  auto& p = in.points;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = uniform01(rng), s = uniform01(rng);
    Point q;
    switch (in.kind) {
      case 0: q = {t, s}; break;
      case 1: q = {std::cos(tau * t), std::sin(tau * t)}; break;
      case 2: q = {static_cast<double>(i % 2) * (2.0 + 0.03 * static_cast<double>(seed % 5)) +
                       std::cos(tau * t), std::sin(tau * t)};
        break;
      case 3: q = {6 * t * std::cos(12 * t), 6 * t * std::sin(12 * t)}; break;
      case 4: q = {t, 0.0}; break;
      case 5: q = {std::floor(20 * t), std::floor(20 * s)}; break;
      case 6: q = t < 0.5 ? Point{4 * t - 1, 0.0} : Point{1.0, 4 * t - 3}; break;  // ends at x = 1
      case 7: q = i > 0 && rng() % 2 ? p[rng() % i] : Point{std::cos(5 * t), std::sin(3 * t)}; break;
      case 8: q = {std::cos(tau * t) * (1 + 0.3 * std::sin(9 * tau * t)), std::sin(tau * t)}; break;
      case 9: q = {std::sin(tau * t), std::sin(2 * tau * t)}; break;
      case 10: q = i % 3 == 0 ? Point{0.5, s} : Point{t, t < 0.5 ? 0.0 : t - 0.5}; break;  // at (0.5, 0)
      default: q = {1e8 + 1e-8 * std::cos(tau * t), 1e-8 * std::sin(tau * t)}; break;
    }
    if (in.kind != 4 && in.kind != 5) {
      q.x += noise * gaussian(rng);
      q.y += noise * gaussian(rng);
    }
    if (outliers > 0 && uniform01(rng) < outliers) q = {3 * uniform01(rng) - 1, 3 * uniform01(rng) - 1};
    p.push_back(q);
  }
  return in;
}

/// "" when r1 (one thread) and r2 (two) are the same result, else what differs.
std::string compare_results(const fitconnect::Result& r1, const fitconnect::Result& r2) {
  if (r1.curves.size() != r2.curves.size()) return "the number of curves";
  for (std::size_t c = 0; c < r1.curves.size(); ++c) {
    const auto &a = r1.curves[c], &b = r2.curves[c];
    if (a.closed != b.closed || a.indices != b.indices) return "curve " + std::to_string(c);
    for (std::size_t k = 0; k < a.points.size(); ++k)
      if (a.points[k].x != b.points[k].x || a.points[k].y != b.points[k].y)
        return "the denoised positions of curve " + std::to_string(c);
  }
  for (std::size_t i = 0; i < r1.samples.size(); ++i)
    if (r1.samples[i].kind != r2.samples[i].kind) return "the class of sample " + std::to_string(i);
  if (r1.stats.visits != r2.stats.visits || r1.stats.operations != r2.stats.operations)
    return "the visit counters";
  return "";
}

/// "" when seed passes, else why not.
std::string run_seed(std::uint64_t seed, bool large, std::size_t& size, int& kind) {
  const Input in = make_input(seed, large);
  size = in.points.size();
  kind = in.kind;
  fitconnect::Options one, two;
  one.threads = 1;
  two.threads = 2;
  fitconnect::Result r1, r2;
  try {
    r1 = fitconnect::reconstruct(in.points, one);
    r2 = fitconnect::reconstruct(in.points, two);
  } catch (const std::exception& e) {
    return std::string("threw: ") + e.what();
  }
  if (std::string why = fitconnect::test::check_manifold(r1, size); !why.empty()) return why;
  if (r1.stats.pass_cap_hit) return "hit the pass cap";
  if (std::string why = compare_results(r1, r2); !why.empty()) return "1 and 2 threads differ in " + why;
  // HNN-Crust, the noise-free base case, keeps the same guarantees on the same inputs.
  fitconnect::Options hnn;
  hnn.method = fitconnect::Method::hnn_crust;
  try {
    const fitconnect::Result r = fitconnect::reconstruct(in.points, hnn);
    if (std::string why = fitconnect::test::check_manifold(r, size); !why.empty())
      return "hnn-crust: " + why;
  } catch (const std::exception& e) {
    return std::string("hnn-crust threw: ") + e.what();
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t from = 1, to = 200;
  bool large = false, quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto number = [&](std::uint64_t& out) {
      char* end = nullptr;
      if (i + 1 >= argc || (out = std::strtoull(argv[++i], &end, 10), *end != '\0')) {
        std::fprintf(stderr, "shape_campaign: %s needs a whole number\n", arg.c_str());
        std::exit(2);
      }
    };
    if (arg == "--from") number(from);
    else if (arg == "--to") number(to);
    else if (arg == "--large") large = true;
    else if (arg == "--quiet") quiet = true;
    else {
      std::fprintf(stderr,
                   "usage: shape_campaign [--from A] [--to B] [--large] [--quiet]\n"
                   "  seeds A..B-1 (default 1..200); --large: 9,000-39,000 points a seed\n");
      return arg == "--help" || arg == "-h" ? 0 : 2;
    }
  }
  std::uint64_t passed = 0, failed = 0;
  for (std::uint64_t seed = from; seed < to; ++seed) {
    std::size_t size = 0;
    int kind = 0;
    const std::string why = run_seed(seed, large, size, kind);
    if (why.empty()) {
      ++passed;
    } else {
      ++failed;
      std::printf("seed %llu (%s, %zu points): %s\n", static_cast<unsigned long long>(seed),
                  kKindNames[kind], size, why.c_str());
    }
    const std::uint64_t done = seed - from + 1;
    if (!quiet && done % (large ? 10 : 500) == 0) {
      std::fprintf(stderr, "shape_campaign: %llu of %llu seeds, %llu failed\n",
                   static_cast<unsigned long long>(done),
                   static_cast<unsigned long long>(to > from ? to - from : 0),
                   static_cast<unsigned long long>(failed));
    }
    std::fflush(stdout);
  }
  std::printf("%llu passed, %llu failed\n", static_cast<unsigned long long>(passed),
              static_cast<unsigned long long>(failed));
  return failed == 0 ? 0 : 1;
}
