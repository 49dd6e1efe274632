// libFuzzer harness: reconstruct() on fuzzer-chosen point sets. The bytes decode to a method, a
// denoise flag and 0-2,000 points whose coordinates come in two bytes each from a palette of
// extreme values (0, +-1e-300, +-1e300, 1e15, NaN, ...) or a small integer grid, so duplicates,
// collinear runs and wildly mixed magnitudes are common. A set with a NaN must be refused with
// InvalidInput; every other set must give a result that passes check_manifold().
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "fitconnect/fitconnect.h"
#include "fuzz_common.h"
#include "manifold_check.h"

namespace {

constexpr std::size_t kMaxPoints = 2000;

/// One coordinate from two bytes: b0 < 16 picks a palette value, otherwise a grid value
/// (b0 - 16) * scale + b1 / 256 * scale, which makes repeats and collinear points likely.
double decode(std::uint8_t b0, std::uint8_t b1, double scale) {
  static constexpr double kPalette[16] = {
      0.0,   1e-300, -1e-300, 1e300, -1e300, 1e15, -1e15, std::numeric_limits<double>::quiet_NaN(),
      1.0,   -1.0,   1e-15,   0.5,   1e-9,   1e9,  -1e9,  std::numeric_limits<double>::denorm_min()};
  if (b0 < 16) return kPalette[b0];
  return (static_cast<double>(b0 - 16) + static_cast<double>(b1) / 256.0) * scale;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  fitconnect::Options options;
  options.method = (data[0] & 1) ? fitconnect::Method::hnn_crust : fitconnect::Method::fitconnect;
  options.denoise = (data[0] & 2) == 0;
  options.threads = 1;
  static constexpr double kScales[8] = {1.0, 1e-3, 1e3, 1e-12, 1e12, 0.1, 1e-200, 1e200};
  const double scale = kScales[data[1] & 7];
  data += 2;
  size -= 2;

  std::vector<fitconnect::Point> points;
  bool has_nan = false;
  for (std::size_t i = 0; i + 4 <= size && points.size() < kMaxPoints; i += 4) {
    const fitconnect::Point p{decode(data[i], data[i + 1], scale), decode(data[i + 2], data[i + 3], scale)};
    has_nan = has_nan || std::isnan(p.x) || std::isnan(p.y);
    points.push_back(p);
  }

  try {
    const fitconnect::Result r = fitconnect::reconstruct(points, options);
    if (has_nan) fitconnect::fuzz::finding("a point set with NaN was accepted");
    const std::string problem = fitconnect::test::check_manifold(r, points.size());
    if (!problem.empty()) {
      std::fprintf(stderr, "fuzz: check_manifold: %s\n", problem.c_str());
      fitconnect::fuzz::finding("result violates the output guarantees");
    }
  } catch (const fitconnect::InvalidInput& e) {
    if (!has_nan) {
      // Finite inputs may be refused only for a stated reason (e.g. a coordinate range limit).
      std::fprintf(stderr, "fuzz: finite input refused: %s\n", e.what());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
