// fit_margin: how close one sample's fit is to passing or failing Condition 3 (paper §3,
// ALGORITHM.md §4.3). For sample P of FILE and each neighbourhood size K in the range, the fit of
// P and its K nearest other samples (ties by index, as the library breaks them), its two far ends
// t0 and t1, and the chord margin |t̂0 t̂1| - max(|p̂ t̂0|, |p̂ t̂1|): positive = conforming.
//
//   build/bench/fit_margin FILE P K[-K2] [--flip-y] [--angles]
//
// A research tool, not a benchmark: on the noisiest circles of Table 1 a whole run's output
// hinges on one such test a hair from zero (docs/algorithm.md, "Parity with REF"). The samples
// are taken as they are in the file (no merging of duplicates, no unit frame), so a margin can
// differ from the library's by rounding where the file holds duplicates.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "core/fit_state.h"
#include "core/geometry.h"
#include "fitconnect/errors.h"
#include "fitconnect/io.h"

namespace {

using namespace fitconnect;
using namespace fitconnect::detail;

constexpr const char* kUsage =
    "usage: fit_margin FILE P K[-K2] [--flip-y] [--angles]\n"
    "  the fit of sample P (0-based) and its K nearest other samples, for each K in the range:\n"
    "  Condition 3 (conforming or not) and its chord margin, absolute and relative\n"
    "  --flip-y  read the file with y flipped (as REF reads the paper's files)\n"
    "  --angles  also print each fitted sample's signed angle from P around the centre\n";

unsigned long parse_count(const std::string& text, const char* what) {
  char* end = nullptr;
  const unsigned long value = std::strtoul(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || text[0] == '-')
    throw InvalidInput(std::string("fit_margin: ") + what + " must be a non-negative integer, not '" +
                       text + "'");
  return value;
}

/// Condition 3 of a fit whose sides are in outward order: margin > 0 iff conforming (circles).
struct Margin {
  double absolute = 0.0, relative = 0.0;
  std::uint32_t t0 = 0, t1 = 0;
};
Margin chord_margin(const PointFit& f, std::span<const Point> pts, std::uint32_t p) {
  Margin m;
  m.t0 = f.side[0].back();
  m.t1 = f.side[1].back();
  const CircleFit& c = f.circle;
  const Point ph = c.project(pts[p]), h0 = c.project(pts[m.t0]), h1 = c.project(pts[m.t1]);
  const double d = distance(h0, h1);
  m.absolute = d - std::max(distance(ph, h0), distance(ph, h1));
  m.relative = d > 0.0 ? m.absolute / d : 0.0;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    bool flip = false, angles = false;
    std::vector<std::string> positional;
    for (const std::string& a : args) {
      if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      }
      if (a == "--flip-y") flip = true;
      else if (a == "--angles") angles = true;
      else if (!a.empty() && a[0] == '-') throw InvalidInput("fit_margin: unknown option " + a + "\n" + kUsage);
      else positional.push_back(a);
    }
    if (positional.size() != 3) throw InvalidInput(std::string("fit_margin: FILE, P and K are needed\n") + kUsage);
    std::vector<Point> pts = read_points(positional[0]);
    if (flip)
      for (Point& q : pts) q.y = -q.y;
    const unsigned long p = parse_count(positional[1], "P");
    const std::string& range = positional[2];
    const std::size_t dash = range.find('-', 1);
    const unsigned long k_first = parse_count(range.substr(0, dash), "K");
    const unsigned long k_last =
        dash == std::string::npos ? k_first : parse_count(range.substr(dash + 1), "K2");
    if (p >= pts.size())
      throw InvalidInput("fit_margin: P = " + std::to_string(p) + " but " + positional[0] + " holds " +
                         std::to_string(pts.size()) + " samples");
    if (k_first < 2 || k_last < k_first || k_last >= pts.size())
      throw InvalidInput("fit_margin: K must lie in [2, " + std::to_string(pts.size() - 1) +
                         "] (and K <= K2)");

    // The other samples by (squared distance, index): the library's K(p) for each K.
    std::vector<std::pair<double, std::uint32_t>> by_distance;
    for (std::uint32_t i = 0; i < pts.size(); ++i)
      if (i != p) by_distance.emplace_back(squared_distance(pts[i], pts[p]), i);
    std::sort(by_distance.begin(), by_distance.end());
    std::printf("sample %lu (%.9g, %.9g) of %s (%zu samples%s)\n", p, pts[p].x, pts[p].y,
                positional[0].c_str(), pts.size(), flip ? ", y flipped" : "");
    std::printf("| K | fit | radius | t0 | t1 | conforming | margin | relative |\n|---|---|---|---|---|---|---|---|\n");
    const auto self = static_cast<std::uint32_t>(p);
    for (unsigned long k = k_first; k <= k_last; ++k) {
      std::vector<std::uint32_t> neighbours;
      for (unsigned long j = 0; j < k; ++j) neighbours.push_back(by_distance[j].second);
      const PointFit f = make_fit(pts, self, neighbours, SideOrder::always);
      if (!f.circle.valid) {
        std::printf("| %lu | none (coincident samples) | | | | no | | |\n", k);
        continue;
      }
      const char* kind = f.circle.is_line ? "line" : "circle";
      if (f.side[0].empty() || f.side[1].empty()) {
        std::printf("| %lu | %s | %.6g | | | no (one side empty) | | |\n", k, kind, f.circle.radius);
        continue;
      }
      if (f.circle.is_line) {
        std::printf("| %lu | line | | %u | %u | %s | | |\n", k, f.side[0].back(), f.side[1].back(),
                    f.conforming ? "yes" : "no");
        continue;
      }
      const Margin m = chord_margin(f, pts, self);
      std::printf("| %lu | circle | %.6g | %u | %u | %s | %.3g | %.3g |\n", k, f.circle.radius, m.t0, m.t1,
                  f.conforming ? "yes" : "no", m.absolute, m.relative);
      if (angles) {
        std::printf("  angles from %lu:", p);
        for (std::uint32_t q : neighbours) std::printf(" %u:%.6f", q, f.circle.coordinate(pts[p], pts[q]));
        std::printf("\n");
      }
    }
    return 0;
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "fit_margin: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fit_margin: %s\n", e.what());
    return 1;
  }
}
