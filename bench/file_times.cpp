// bench/file_times: warm reconstruction time of each shared data file, the best of R runs in one
// process (the paper files read with y flipped, as REF reads them). Printed as "name seconds"
// lines, for `bench/compare.sh A B --files`, which runs two revisions' builds in alternation and
// gives the ratios; the cold time a user sees is the CLI's `seconds` (docs/performance.md).
//
// Uses the public API only (fitconnect.h, io.h) so bench/compare.sh can compile this same file
// against older revisions of the library.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fitconnect/fitconnect.h"
#include "shared_data.h"

namespace {

using namespace fitconnect;
namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: file_times [--data DIR] [--reps R] [--threads T] [--only NAME[,NAME...]]\n"
    "  --data DIR   the shared data folder (default: the one CMake was given, else ../shared/data)\n"
    "  --reps R     runs per file in this process, the best is printed (default 10)\n"
    "  --threads T  Options::threads (default 0 = all cores)\n"
    "  --only LIST  only these files (names without .txt, e.g. Monitor0,fish)\n";

}  // namespace

int main(int argc, char** argv) {
  fs::path data = bench::default_data_dir();
  int reps = 10;
  unsigned threads = 0;
  std::set<std::string> only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&] { return bench::option_value(argc, argv, i, "file_times", kUsage); };
    try {
      if (a == "--data") data = value();
      else if (a == "--reps") reps = std::max(1, std::stoi(value()));
      else if (a == "--threads") threads = static_cast<unsigned>(std::stoul(value()));
      else if (a == "--only") {
        std::stringstream list(value());
        for (std::string name; std::getline(list, name, ',');)
          if (!name.empty()) only.insert(name);
      } else if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      } else {
        std::cerr << "file_times: unknown argument '" << a << "'\n" << kUsage;
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "file_times: " << a << " needs a number\n" << kUsage;
      return 2;
    }
  }
  std::size_t timed = 0;
  try {
    for (const bench::DataFile& file : bench::shared_data_files(data)) {
      if (!only.empty() && !only.count(file.stem())) continue;
      const std::vector<Point> points = bench::read_in_ref_frame(file);
      Options options;
      options.threads = threads;
      double best = 1e300;
      for (int r = 0; r < reps; ++r) {
        const auto start = std::chrono::steady_clock::now();
        const Result result = reconstruct(points, options);
        const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
        best = std::min(best, took.count());
        if (result.samples.size() != points.size()) throw std::runtime_error("lost samples");
      }
      std::printf("%s %.9f\n", file.stem().c_str(), best);
      std::fflush(stdout);
      ++timed;
    }
  } catch (const std::exception& e) {
    std::cerr << "file_times: " << e.what() << "\n";
    return 1;
  }
  if (timed == 0) {
    std::cerr << "file_times: no shared data files under " << data.string()
              << (only.empty() ? "" : " with those names") << "\n";
    return 1;
  }
  return 0;
}
