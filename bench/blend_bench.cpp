// Cost of blending (paper §4.4): reconstruct() with Options::denoise on and off on the same
// inputs; the difference of the two is the blending stage.
#include "reconstruct_cases.h"

namespace {

void BM_DenoiseOff(benchmark::State& state) { fitconnect::bench::run_reconstruct(state, false); }
void BM_DenoiseOn(benchmark::State& state) { fitconnect::bench::run_reconstruct(state, true); }
BENCHMARK(BM_DenoiseOff)->ArgsProduct({{0, 1}, {1000, 10'000}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DenoiseOn)->ArgsProduct({{0, 1}, {1000, 10'000}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
