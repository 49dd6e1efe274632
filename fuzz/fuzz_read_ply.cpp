// libFuzzer harness: the PLY reader. The input is prefixed with "ply\n" so that every execution
// reaches the PLY header parser (fuzz_read_points mostly explores the text reader).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fitconnect/io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  if (!text.starts_with("ply\n")) text.insert(0, "ply\n");
  fitconnect::fuzz::expect_clean([&] {
    std::istringstream in(text);
    const auto points = fitconnect::read_points(in, "fuzz.ply");
    if (points.empty()) fitconnect::fuzz::finding("read_points returned no points");
    for (const auto& p : points)
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        fitconnect::fuzz::finding("read_points returned a non-finite point");
  });
  return 0;
}
