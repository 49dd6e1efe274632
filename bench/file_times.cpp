// bench/file_times: warm reconstruction time of each shared data file, the best of R runs in one
// process (the paper files read with y flipped, as REF reads them); with --cold, the median of R
// runs each in a fresh process, as a user running the CLI once per file sees it (the helper
// thread and the caches start cold; docs/performance.md, sixteenth round). Printed as "name
// seconds" lines, for `bench/compare.sh A B --files [--cold]`, which runs two revisions' builds
// in alternation and gives the ratios.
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

#include <sys/wait.h>
#include <unistd.h>

#include "fitconnect/fitconnect.h"
#include "shared_data.h"

namespace {

using namespace fitconnect;
namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: file_times [--data DIR] [--reps R] [--threads T] [--only NAME[,NAME...]] [--cold]\n"
    "                  [--no-reserve-heap]\n"
    "  --data DIR   the shared data folder (default: the one CMake was given, else ../shared/data)\n"
    "  --reps R     runs per file in this process, the best is printed (default 10)\n"
    "  --threads T  Options::threads (default 0 = all cores)\n"
    "  --only LIST  only these files (names without .txt, e.g. Monitor0,fish)\n"
    "  --cold       each run in a fresh process (this program run again for the one file); the\n"
    "               median of the R runs is printed\n"
    "  --no-reserve-heap  do not call reserve_heap() before each run, as the CLI does (timed with\n"
    "               the run, as in the CLI's seconds; revisions without it never call it)\n";

/// One run of `self --data DIR --threads T --only NAME --reps 1` in a fresh process: its seconds.
double cold_run(const std::string& self, const fs::path& data, unsigned threads,
                const std::string& name, bool reserve) {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error("pipe failed");
  const std::string data_arg = data.string(), threads_arg = std::to_string(threads);
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    const char* args[] = {self.c_str(), "--data", data_arg.c_str(), "--threads", threads_arg.c_str(),
                          "--only", name.c_str(), "--reps", "1",
                          reserve ? nullptr : "--no-reserve-heap", nullptr};
    execv(self.c_str(), const_cast<char* const*>(args));
    _exit(127);
  }
  close(out[1]);
  std::string text;
  char buffer[256];
  for (ssize_t got; (got = read(out[0], buffer, sizeof buffer)) > 0;) text.append(buffer, got);
  close(out[0]);
  int status = 0;
  waitpid(child, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("the run for " + name + " in a fresh process failed");
  std::istringstream line(text);
  std::string got_name;
  double seconds = 0;
  if (!(line >> got_name >> seconds) || got_name != name)
    throw std::runtime_error("the run for " + name + " printed '" + text + "'");
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = bench::default_data_dir();
  int reps = 10;
  unsigned threads = 0;
  std::set<std::string> only;
  bool cold = false;
  bool reserve = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&] { return bench::option_value(argc, argv, i, "file_times", kUsage); };
    try {
      if (a == "--data") data = value();
      else if (a == "--reps") reps = std::max(1, std::stoi(value()));
      else if (a == "--threads") threads = static_cast<unsigned>(std::stoul(value()));
      else if (a == "--cold") cold = true;
      else if (a == "--no-reserve-heap") reserve = false;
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
    // This program, run again for each cold run (Linux: /proc/self/exe; else as it was called).
    std::error_code error;
    const fs::path exe = fs::read_symlink("/proc/self/exe", error);
    const std::string self = error ? std::string(argv[0]) : exe.string();
    for (const bench::DataFile& file : bench::shared_data_files(data)) {
      if (!only.empty() && !only.count(file.stem())) continue;
      if (cold) {
        std::vector<double> runs;
        for (int r = 0; r < reps; ++r) runs.push_back(cold_run(self, data, threads, file.stem(), reserve));
        std::sort(runs.begin(), runs.end());
        const std::size_t m = runs.size();
        const double median = m % 2 == 1 ? runs[m / 2] : 0.5 * (runs[m / 2 - 1] + runs[m / 2]);
        std::printf("%s %.9f\n", file.stem().c_str(), median);
        std::fflush(stdout);
        ++timed;
        continue;
      }
      const std::vector<Point> points = bench::read_in_ref_frame(file);
      Options options;
      options.threads = threads;
      double best = 1e300;
      for (int r = 0; r < reps; ++r) {
        const auto start = std::chrono::steady_clock::now();
        // Timed with the run: it takes the first 2 MB page fault off the run (0.1-0.2 ms). A
        // no-op once enough heap is free, as in the later warm runs.
#ifdef FITCONNECT_HAS_RESERVE_HEAP
        if (reserve) reserve_heap(points.size());
#endif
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
