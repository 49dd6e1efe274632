// Cost of one Hyper circle fit (ALGORITHM.md §3) at the neighbourhood sizes FitConnect visits:
// k = 2 (3 points) on the first pass, and larger fits as K(p) grows.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "core/circle_fit.h"

namespace {

/// n noisy samples of a 90 degree arc (a typical growing neighbourhood).
std::vector<fitconnect::Point> noisy_arc(std::size_t n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  std::vector<fitconnect::Point> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 1.5707963267948966 * static_cast<double>(i) / static_cast<double>(n - 1);
    p[i] = {3.0 + std::cos(t) + noise(rng), -2.0 + std::sin(t) + noise(rng)};
  }
  return p;
}

void BM_FitCircle(benchmark::State& state) {
  const auto pts = noisy_arc(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto fit = fitconnect::detail::fit_circle(pts);
    benchmark::DoNotOptimize(fit);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FitCircle)->Arg(3)->Arg(10)->Arg(50)->Arg(500);

void BM_FitCircleGather(benchmark::State& state) {
  const auto pts = noisy_arc(static_cast<std::size_t>(state.range(0)));
  std::vector<std::uint32_t> idx(pts.size());
  std::iota(idx.begin(), idx.end(), 0u);
  for (auto _ : state) {
    auto fit = fitconnect::detail::fit_circle(pts, idx);
    benchmark::DoNotOptimize(fit);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FitCircleGather)->Arg(3)->Arg(10)->Arg(50);

}  // namespace

BENCHMARK_MAIN();
