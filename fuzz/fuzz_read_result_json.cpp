// libFuzzer harness: read_result_json on arbitrary bytes. A document it accepts must survive a
// write/read round trip (to_json of the parsed result is read back without error).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fitconnect/io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fitconnect::fuzz::expect_clean([&] {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    const fitconnect::Result r = fitconnect::read_result_json(in, "fuzz.json");
    std::istringstream again(fitconnect::to_json(r));
    try {
      (void)fitconnect::read_result_json(again, "again.json");
    } catch (const fitconnect::InvalidInput& e) {
      std::fprintf(stderr, "fuzz: round trip rejected: %s\n", e.what());
      fitconnect::fuzz::finding("a result read from JSON does not read back after to_json");
    }
  });
  return 0;
}
