// libFuzzer harness: the SVG path parser (parse_svg) on arbitrary text. Every polyline it returns
// must have finite coordinates.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fitconnect/sample.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fitconnect::fuzz::expect_clean([&] {
    const auto curves =
        fitconnect::parse_svg(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.svg");
    for (const auto& c : curves)
      for (const auto& p : c.points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y))
          fitconnect::fuzz::finding("parse_svg returned a non-finite point");
  });
  return 0;
}
