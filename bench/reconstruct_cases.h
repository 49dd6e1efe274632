// The reconstruct() benchmark cases shared by connect_bench and blend_bench: a circle case and a
// size, passed as benchmark arguments (range(0): 0 noise-free, 1 noisy δ = 3h; range(1): N).
#pragma once

#include <benchmark/benchmark.h>

#include <vector>

#include "bench_inputs.h"
#include "fitconnect/fitconnect.h"

namespace fitconnect::bench {

/// Runs reconstruct() on the case named by the state's arguments; one thread, so the figures do
/// not depend on what else the machine is doing on its other core.
inline void run_reconstruct(benchmark::State& state, bool denoise) {
  const auto n = static_cast<std::size_t>(state.range(1));
  const auto pts = state.range(0) == 0 ? random_circle(n, 1) : noisy_circle(n, 1);
  Options options;
  options.denoise = denoise;
  options.threads = 1;
  std::uint64_t visits = 0, passes = 0;
  for (auto _ : state) {
    const Result r = reconstruct(pts, options);
    visits = r.stats.visits;
    passes = r.stats.passes;
    benchmark::DoNotOptimize(r.curves.data());
  }
  state.SetLabel(state.range(0) == 0 ? "noise-free" : "noisy 3h");
  state.counters["visits"] = static_cast<double>(visits);
  state.counters["passes"] = static_cast<double>(passes);
  state.SetItemsProcessed(state.iterations() * state.range(1));
}

}  // namespace fitconnect::bench
