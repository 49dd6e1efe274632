// Large arrays on huge pages (src/core/huge_pages.h): large_vector() is an ordinary vector to its
// users, and on Linux with transparent huge pages in "madvise" or "always" mode its buffer lies in
// a mapping the kernel may back with 2 MB pages (/proc/self/smaps "THPeligible"), which an
// unadvised buffer of the same size is not in "madvise" mode. reserve_heap() grows glibc's heap
// once, advises the growth and leaves the next allocations on it; results do not change.
#include <gtest/gtest.h>
#if defined(__GLIBC__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "core/huge_pages.h"
#include "fitconnect/fitconnect.h"
#include "fitconnect/sample.h"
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

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
constexpr bool kGlibcMalloc = true;
#else
constexpr bool kGlibcMalloc = false;  // another allocator, or a sanitizer's: reserve_heap() is off
#endif

const void* heap_end() {
#if defined(__GLIBC__)
  return sbrk(0);
#else
  return nullptr;
#endif
}

// Each test runs in a process of its own (gtest_discover_tests), so the heap starts unreserved.
TEST(ReserveHeap, GrowsTheHeapOnceOnHugePagesAndTheNextAllocationsLieThere) {
  const auto mode = thp_mode();
  if (!kGlibcMalloc || !mode || *mode == "never")
    GTEST_SKIP() << "needs glibc's malloc and transparent huge pages";
  EXPECT_EQ(reserve_heap(255), 0u) << "below 256 samples nothing is done";
  const std::size_t points = 20'000;  // 20,000 KB + 16 MB, in whole 2 MB pages
  const std::size_t advised = reserve_heap(points);
  EXPECT_GE(advised, points * 1024 + (std::size_t{16} << 20) - (std::size_t{4} << 20));
  EXPECT_LE(advised, points * 1024 + (std::size_t{18} << 20));
  const void* const end = heap_end();
  // A second call finds enough free heap and grows nothing.
  EXPECT_EQ(reserve_heap(points), 0u);
  EXPECT_EQ(heap_end(), end);
  // Blocks up to 32 MB now come from the reserved heap, on memory the kernel may back with 2 MB
  // pages, without growing it further.
  std::vector<std::unique_ptr<char[]>> blocks;
  for (const std::size_t size : {std::size_t{64}, std::size_t{4} << 10, std::size_t{300} << 10,
                                 std::size_t{6} << 20}) {
    blocks.emplace_back(new char[size]);
    const char* const block = blocks.back().get();
    EXPECT_LT(static_cast<const void*>(block), end) << size << " bytes";
    const auto eligible = thp_eligible(block + size / 2);
    if (!eligible) GTEST_SKIP() << "/proc/self/smaps has no THPeligible field here";
    if (size >= (std::size_t{300} << 10)) {
      EXPECT_EQ(*eligible, 1) << size << " bytes";
    }
  }
  EXPECT_EQ(heap_end(), end);
}

// What a run leaves allocated (scratch buffers kept per thread, the caller's results) takes a
// little of the reserve for good. The next call, before the next run, must still find the heap
// free enough and grow nothing: growing puts a filler over the free heap, so the next run would
// start on fresh memory (a 2 MB page to clear, 0.1-3 ms on this kind of machine).
TEST(ReserveHeap, ARunThatKeepsALittleOfTheReserveDoesNotMakeTheNextCallGrowIt) {
  const auto mode = thp_mode();
  if (!kGlibcMalloc || !mode || *mode == "never")
    GTEST_SKIP() << "needs glibc's malloc and transparent huge pages";
  const std::size_t points = 300;  // the 16 MB floor: 18 MB
  ASSERT_GT(reserve_heap(points), 0u);
  const void* const end = heap_end();
  std::vector<std::unique_ptr<char[]>> kept;
  for (int i = 0; i < 8; ++i) kept.emplace_back(new char[std::size_t{256} << 10]);  // 2 MB
  EXPECT_EQ(reserve_heap(points), 0u) << "grown again for 2 MB still held";
  EXPECT_EQ(heap_end(), end);
  // A much larger input still gets its reserve.
  EXPECT_GT(reserve_heap(100'000), 0u);
}

/// Whether the 4 KB page holding address a is resident (mincore); nullopt where unknown.
std::optional<bool> resident(const void* a) {
#if defined(__GLIBC__)
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  auto* const at = reinterpret_cast<void*>(reinterpret_cast<std::uintptr_t>(a) & ~(page - 1));
  unsigned char in = 0;
  if (mincore(at, page, &in) != 0) return std::nullopt;
  return (in & 1) != 0;
#else
  (void)a;
  return std::nullopt;
#endif
}

TEST(HugePages, FaultInParallelMapsTheWholeRangeWithoutWritingIt) {
#if defined(__GLIBC__) && defined(MADV_POPULATE_WRITE)
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs two cores";
  const std::size_t bytes = kFaultInParallelBytes + (std::size_t{3} << 20);
  void* const map = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(map, MAP_FAILED);
  auto* const p = static_cast<char*>(map);
  if (!resident(p).has_value()) GTEST_SKIP() << "mincore() does not answer here";
  ASSERT_FALSE(*resident(p + bytes / 2));
  // Too small: left alone.
  fault_in_parallel(p, kFaultInParallelBytes - 4096);
  EXPECT_FALSE(*resident(p)) << "below kFaultInParallelBytes nothing is faulted in";
  fault_in_parallel(p, bytes);
  const long page = sysconf(_SC_PAGESIZE);
  std::size_t missing = 0;
  for (std::size_t at = 0; at < bytes; at += static_cast<std::size_t>(page))
    if (!*resident(p + at)) ++missing;
  EXPECT_EQ(missing, 0u) << "of " << bytes / static_cast<std::size_t>(page) << " pages";
  // Mapped, not written: the memory still reads as zeros.
  for (std::size_t at = 0; at < bytes; at += 4096) ASSERT_EQ(p[at], 0) << at;
  munmap(map, bytes);
  // One thread asked (reconstruct() with Options::threads = 1): nothing is done.
  void* const again = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(again, MAP_FAILED);
  {
    const ParallelFaultsScope one_thread(false);
    fault_in_parallel(again, bytes);
    EXPECT_FALSE(*resident(static_cast<char*>(again) + bytes / 2)) << "one thread was asked";
  }
  fault_in_parallel(again, bytes);  // the scope has ended
  EXPECT_TRUE(*resident(static_cast<char*>(again) + bytes / 2));
  munmap(again, bytes);
#else
  GTEST_SKIP() << "needs Linux's MADV_POPULATE_WRITE";
#endif
}

TEST(HugePages, LargeVectorsFromSixteenMegabytesAreFaultedInBeforeTheyAreFilled) {
  // Behaviour seen from outside: the same contents as std::vector, at every size around the
  // threshold.
  for (const std::size_t n : {kFaultInParallelBytes / 8 - 1, kFaultInParallelBytes / 8,
                              kFaultInParallelBytes / 8 + 12345}) {
    const auto v = large_vector<std::uint64_t>(n, std::uint64_t{0x0123456789abcdef});
    ASSERT_EQ(v.size(), n);
    std::size_t wrong = 0;
    for (const std::uint64_t x : v) wrong += x != 0x0123456789abcdef;
    EXPECT_EQ(wrong, 0u) << n;
  }
}

TEST(ReserveHeap, FromTwoHundredThousandSamplesTheFirstPartIsFaultedInAheadOfUse) {
  const auto mode = thp_mode();
  if (!kGlibcMalloc || !mode || *mode == "never")
    GTEST_SKIP() << "needs glibc's malloc and transparent huge pages";
  const std::size_t points = 300'000;  // 293 MB + 16 MB reserved; the first 120 MB faulted in
  ASSERT_GT(reserve_heap(points), std::size_t{200} << 20);
  // The next block lies at the start of the reservation; nothing here writes to it.
  std::unique_ptr<char[]> block(new char[std::size_t{8} << 20]);
  const char* const first = block.get() + (std::size_t{4} << 20);
  const char* const last = block.get() + (std::size_t{112} << 20);  // heap, beyond the block
  const auto* const untouched = static_cast<const char*>(heap_end()) - (std::size_t{8} << 20);
  if (!resident(first).has_value()) GTEST_SKIP() << "mincore() does not answer here";
  // The helper runs at idle priority: give it time on a busy machine.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!(resident(first).value_or(false) && resident(last).value_or(false)) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // An idle-priority thread gets no time while every core is busy (other processes): then the
  // test cannot tell a slow helper from a missing one.
  if (!(resident(first).value_or(false) && resident(last).value_or(false))) {
    double load = 0.0;
    if (std::ifstream("/proc/loadavg") >> load; load >= std::thread::hardware_concurrency())
      GTEST_SKIP() << "every core was busy (load average " << load
                   << "): the idle-priority helper had no time to fault the heap in";
  }
  EXPECT_TRUE(resident(first).value_or(false)) << "the reserved heap was not faulted in";
  EXPECT_TRUE(resident(last).value_or(false)) << "the reserved heap was not faulted in";
  // Only about 400 bytes per sample: once the helper had time to go on, the end of the
  // reservation is still untouched.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_FALSE(resident(untouched).value_or(true));
}

TEST(ReserveHeap, BelowTwoHundredThousandSamplesNothingIsFaultedIn) {
  const auto mode = thp_mode();
  if (!kGlibcMalloc || !mode || *mode == "never")
    GTEST_SKIP() << "needs glibc's malloc and transparent huge pages";
  ASSERT_GT(reserve_heap(150'000), std::size_t{100} << 20);
  std::unique_ptr<char[]> block(new char[std::size_t{8} << 20]);
  const char* const inside = block.get() + (std::size_t{4} << 20);
  if (!resident(inside).has_value()) GTEST_SKIP() << "mincore() does not answer here";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(resident(inside).value_or(true));
  EXPECT_FALSE(resident(block.get() + (std::size_t{60} << 20)).value_or(true));
}

TEST(ReserveHeap, ResultsAreTheSameWithAndWithout) {
  ShapeSpec circle;
  SampleOptions how;
  how.count = 3000;
  how.noise = parse_amount("0.01");
  how.seed = 7;
  const std::vector<Point> points = sample_truth(make_shape(circle), how).points;
  const Result before = reconstruct(points);
  const std::size_t advised = reserve_heap(points.size());
  if (kGlibcMalloc && thp_mode().value_or("never") != "never") {
    EXPECT_GT(advised, 0u);
  }
  const Result after = reconstruct(points);
  ASSERT_EQ(after.curves.size(), before.curves.size());
  for (std::size_t c = 0; c < before.curves.size(); ++c) {
    EXPECT_EQ(after.curves[c].closed, before.curves[c].closed);
    EXPECT_EQ(after.curves[c].indices, before.curves[c].indices) << "curve " << c;
    ASSERT_EQ(after.curves[c].points.size(), before.curves[c].points.size());
    for (std::size_t i = 0; i < before.curves[c].points.size(); ++i)
      ASSERT_TRUE(after.curves[c].points[i] == before.curves[c].points[i]) << c << " " << i;
  }
  ASSERT_EQ(after.samples.size(), before.samples.size());
  for (std::size_t i = 0; i < before.samples.size(); ++i) {
    EXPECT_EQ(after.samples[i].kind, before.samples[i].kind) << i;
    EXPECT_EQ(after.samples[i].fit_radius, before.samples[i].fit_radius) << i;
  }
  EXPECT_EQ(after.stats.visits, before.stats.visits);
  EXPECT_EQ(after.stats.operations, before.stats.operations);
}

}  // namespace
