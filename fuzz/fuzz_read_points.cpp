// libFuzzer harness: the point reader (text and PLY, chosen by the input's first bytes) on arbitrary
// bytes. Every returned point must be finite and the set non-empty; a reader may only throw
// InvalidInput or IoError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fitconnect/io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fitconnect::fuzz::expect_clean([&] {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    const auto points = fitconnect::read_points(in, "fuzz");
    if (points.empty()) fitconnect::fuzz::finding("read_points returned no points");
    for (const auto& p : points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        fitconnect::fuzz::finding("read_points returned a non-finite point");
  });
  return 0;
}
