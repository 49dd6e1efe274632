// Cost of the k-NN stage (src/core/neighbors.h): building the k-d tree, the k nearest others of
// every sample, and growing K(p) one neighbour at a time as FitConnect's visit loop does (§4.1).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "bench_inputs.h"
#include "core/neighbors.h"

namespace {

using fitconnect::detail::GrowingNeighbors;
using fitconnect::detail::NeighborIndex;

void BM_IndexBuild(benchmark::State& state) {
  const auto pts = fitconnect::bench::random_circle(static_cast<std::size_t>(state.range(0)), 1);
  for (auto _ : state) {
    NeighborIndex index(pts);
    benchmark::DoNotOptimize(index);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_IndexBuild)->Arg(1000)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond);

/// nearest_others(p, k) for every sample p: items = queries.
void BM_NearestOthers(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto k = static_cast<std::size_t>(state.range(1));
  const auto pts = fitconnect::bench::noisy_circle(n, 1);
  const NeighborIndex index(pts);
  for (auto _ : state) {
    for (std::uint32_t p = 0; p < n; ++p) benchmark::DoNotOptimize(index.nearest_others(p, k));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_NearestOthers)->ArgsProduct({{10'000, 100'000}, {2, 8, 32}})
    ->Unit(benchmark::kMillisecond);

/// K(p) grown by one from empty to k with grow(), for every sample: items = grow() calls.
void BM_GrowingNeighbors(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto k = static_cast<std::size_t>(state.range(1));
  const auto pts = fitconnect::bench::noisy_circle(n, 1);
  const NeighborIndex index(pts);
  for (auto _ : state) {
    for (std::uint32_t p = 0; p < n; ++p) {
      GrowingNeighbors list;
      while (list.size() < k && list.grow(index, p)) {
      }
      benchmark::DoNotOptimize(list.list().data());
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(1));
}
BENCHMARK(BM_GrowingNeighbors)->ArgsProduct({{10'000, 100'000}, {2, 8, 64}})
    ->Unit(benchmark::kMillisecond);

/// One sample's K(p) grown to the whole input: the worst case of an open end or an outlier
/// (ALGORITHM.md §7.2). items = grow() calls.
void BM_GrowToAll(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto pts = fitconnect::bench::noisy_circle(n, 1);
  const NeighborIndex index(pts);
  for (auto _ : state) {
    GrowingNeighbors list;
    while (list.grow(index, 0)) {
    }
    benchmark::DoNotOptimize(list.list().data());
  }
  state.SetItemsProcessed(state.iterations() * (state.range(0) - 1));
}
BENCHMARK(BM_GrowToAll)->Arg(1000)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMillisecond);

/// Outliers beside a dense curve, each K(p) grown by one to 2,048 (the growth cap of the visit
/// loop): 100 points at 0.05 to 0.3 inside a noise-free circle of N samples. Their neighbours
/// are a few other outliers, then an arc of the circle at nearly one distance, where a radius
/// guessed by scaling the last distance takes in far more of the arc than asked for (the case of
/// the spiral with outliers, docs/performance.md, tenth round). items = grow() calls.
void BM_OutliersBesideACurve(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto pts = fitconnect::bench::random_circle(n, 1);
  std::mt19937_64 rng(2);
  constexpr std::uint32_t kOutliers = 100;
  for (std::uint32_t i = 0; i < kOutliers; ++i) {
    const double r = 0.7 + 0.25 * fitconnect::bench::uniform01(rng);
    const double a = 2.0 * std::numbers::pi * fitconnect::bench::uniform01(rng);
    pts.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const NeighborIndex index(pts);
  for (auto _ : state) {
    for (std::uint32_t p = static_cast<std::uint32_t>(n); p < pts.size(); ++p) {
      GrowingNeighbors list;
      while (list.size() < 2048 && list.grow(index, p)) {
      }
      benchmark::DoNotOptimize(list.list().data());
    }
  }
  state.SetItemsProcessed(state.iterations() * kOutliers * 2048);
}
BENCHMARK(BM_OutliersBesideACurve)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
