// Cost of the connectivity stage: the whole reconstruct() without denoising (Options::denoise =
// false), so the time is the k-NN, the visit loop of Algorithm 1 and curve extraction.
#include "reconstruct_cases.h"

namespace {

void BM_Connect(benchmark::State& state) { fitconnect::bench::run_reconstruct(state, false); }
BENCHMARK(BM_Connect)->ArgsProduct({{0, 1}, {1000, 10'000}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
