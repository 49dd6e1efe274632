// Large arrays on huge pages (src/core/huge_pages.h): large_vector() is an ordinary vector to its
// users, and on Linux with transparent huge pages in "madvise" or "always" mode its buffer lies in
// a mapping the kernel may back with 2 MB pages (/proc/self/smaps "THPeligible"), which an
// unadvised buffer of the same size is not in "madvise" mode.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "core/huge_pages.h"
#include "fitconnect/types.h"

using namespace fitconnect;
using namespace fitconnect::detail;

namespace {

TEST(HugePages, LargeVectorIsAnOrdinaryVector) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{10}, std::size_t{3} << 20}) {
    const auto filled = large_vector<std::uint32_t>(n, 7u);
    ASSERT_EQ(filled.size(), n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(filled[i], 7u) << i;
    const auto plain = large_vector<Point>(n);
    ASSERT_EQ(plain.size(), n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(plain[i] == (Point{0, 0})) << i;
  }
  // Advice on odd ranges is harmless.
  advise_huge_pages(nullptr, std::size_t{1} << 30);
  int x = 0;
  advise_huge_pages(&x, sizeof x);
}

/// The transparent-huge-page mode ("always", "madvise" or "never"), if the kernel says.
std::optional<std::string> thp_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  const auto open = line.find('['), close = line.find(']');
  if (open == std::string::npos || close == std::string::npos) return std::nullopt;
  return line.substr(open + 1, close - open - 1);
}

/// The "THPeligible" value of the mapping that holds address a, from /proc/self/smaps.
std::optional<int> thp_eligible(const void* a) {
  std::ifstream in("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(a);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= at && at < hi;
      continue;
    }
    if (inside && line.rfind("THPeligible:", 0) == 0) return std::stoi(line.substr(12));
  }
  return std::nullopt;
}

TEST(HugePages, LargeBuffersAreAdvisedWhereTheKernelAllowsIt) {
  const auto mode = thp_mode();
  if (!mode || *mode == "never")
    GTEST_SKIP() << "transparent huge pages are off or unknown on this machine";
  const std::size_t n = std::size_t{8} << 20;  // 64 MB of uint64_t
  const std::vector<std::uint64_t> unadvised(n, 1);
  const auto advised = large_vector<std::uint64_t>(n, std::uint64_t{1});
  const auto eligible = thp_eligible(advised.data() + n / 2);
  if (!eligible) GTEST_SKIP() << "/proc/self/smaps has no THPeligible field here";
  EXPECT_EQ(*eligible, 1) << "THP mode " << *mode;
  if (*mode == "madvise") {
    EXPECT_EQ(thp_eligible(unadvised.data() + n / 2).value_or(-1), 0)
        << "an unadvised buffer should not be eligible in madvise mode";
  }
}

}  // namespace
