// bench/output_hash: a fingerprint of everything reconstruct() returns, per input, so that a
// change meant to be output-identical (most speed work, docs/performance.md) can be checked:
// run it on two builds and compare, or let `bench/compare.sh A B --outputs` do both.
//
// Inputs: every .txt file of the shared data's paper/ and synthetic/ folders (paper files read
// with y flipped, as REF reads them; skipped with a note when the folder is absent), then the
// three bench cases of bench/scaling at one size. Per input it prints the counts and two 64-bit
// FNV-1a hashes: `decisions`, of what the loop decided (the curves' closedness and vertex
// indices, every sample's class, curve and duplicate, the loop counters), and `hash`, of all of
// it and every floating-point value besides (the curves' positions, every sample's position,
// fit and whether it is a line, normal and noise). The last line hashes all of the latter. A
// change that moves the fits by rounding only leaves `decisions` as it was (docs/performance.md,
// twenty-ninth round).
//
// Uses the public API only (fitconnect.h, io.h) so bench/compare.sh can compile this same file
// against older revisions of the library.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "bench_inputs.h"
#include "fitconnect/fitconnect.h"
#include "shared_data.h"

namespace {

using namespace fitconnect;
namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: output_hash [--data DIR] [--n N] [--threads T] [--no-files] [--no-cases]\n"
    "  --data DIR   the shared data folder (default: the one CMake was given, else ../shared/data)\n"
    "  --n N        size of the three bench cases (default 100000; seed 1)\n"
    "  --threads T  Options::threads (default 1; the result must not depend on it)\n"
    "  --no-files   skip the shared data files;  --no-cases  skip the bench cases\n";

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  template <class T>
  void add(const T& v) {
    bytes(&v, sizeof v);
  }
  void add(Point p) {
    add(p.x);
    add(p.y);
  }
};

/// The hash of what reconstruct() decided (`floats` false: no floating-point value enters it), or
/// of all it returns (true).
std::uint64_t fingerprint(const Result& r, bool floats) {
  Fnv f;
  f.add(r.curves.size());
  for (const Curve& c : r.curves) {
    f.add(c.closed);
    f.add(c.indices.size());
    for (std::uint32_t i : c.indices) f.add(i);
    if (floats)
      for (Point p : c.points) f.add(p);
  }
  for (const Sample& s : r.samples) {
    f.add(static_cast<int>(s.kind));
    f.add(s.curve);
    f.add(s.duplicate_of);
    f.add(s.has_fit);
    // Whether the fit is a line counts with the floats: near-collinear fits (18 samples of the
    // 10^5 circle) fall on either side of the line test by rounding, as their radius does.
    if (!floats) continue;
    f.add(s.fit_is_line);
    f.add(s.position);
    f.add(s.fit_center);
    f.add(s.fit_radius);
    f.add(s.normal);
    f.add(s.noise);
    f.add(s.rms_residual);
  }
  f.add(r.stats.passes);
  f.add(r.stats.visits);
  f.add(r.stats.fits);
  f.add(r.stats.operations);
  return f.h;
}

std::uint64_t report(const std::string& name, const std::vector<Point>& points, unsigned threads) {
  Options options;
  options.threads = threads;
  const Result r = reconstruct(points, options);
  std::size_t vertices = 0, closed = 0;
  for (const Curve& c : r.curves) {
    vertices += c.indices.size();
    closed += c.closed ? 1 : 0;
  }
  const std::uint64_t h = fingerprint(r, true);
  std::printf("%-40s points %8zu curves %4zu (%zu closed) vertices %8zu passes %6llu visits %8llu "
              "fits %8llu operations %10llu decisions %016llx hash %016llx\n",
              name.c_str(), points.size(), r.curves.size(), closed, vertices,
              static_cast<unsigned long long>(r.stats.passes),
              static_cast<unsigned long long>(r.stats.visits),
              static_cast<unsigned long long>(r.stats.fits),
              static_cast<unsigned long long>(r.stats.operations),
              static_cast<unsigned long long>(fingerprint(r, false)),
              static_cast<unsigned long long>(h));
  std::fflush(stdout);
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = bench::default_data_dir();
  std::size_t n = 100000;
  unsigned threads = 1;
  bool files = true, cases = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&] { return bench::option_value(argc, argv, i, "output_hash", kUsage); };
    try {
      if (a == "--data") data = value();
      else if (a == "--n") n = std::stoul(value());
      else if (a == "--threads") threads = static_cast<unsigned>(std::stoul(value()));
      else if (a == "--no-files") files = false;
      else if (a == "--no-cases") cases = false;
      else if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      } else {
        std::cerr << "output_hash: unknown argument '" << a << "'\n" << kUsage;
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "output_hash: " << a << " needs a number\n" << kUsage;
      return 2;
    }
  }
  if (n < 3) {
    std::cerr << "output_hash: --n must be at least 3\n";
    return 2;
  }
  Fnv all;
  try {
    if (files) {
      const std::vector<bench::DataFile> found = bench::shared_data_files(data);
      for (const bench::DataFile& f : found)
        all.add(report(f.folder + "/" + f.path.filename().string(), bench::read_in_ref_frame(f),
                       threads));
      if (found.empty()) std::printf("# no shared data under %s: files skipped\n", data.string().c_str());
    }
    if (cases)
      for (const std::string& c : bench::case_names())
        all.add(report(c + " " + std::to_string(n), bench::make_case(c, n, 1), threads));
  } catch (const std::exception& e) {
    std::cerr << "output_hash: " << e.what() << "\n";
    return 1;
  }
  std::printf("all %016llx\n", static_cast<unsigned long long>(all.h));
  return 0;
}
