// paper_tables: reproduces the paper's Table 1 and Table 2 and a Fig. 14/15-style ε sweep on the
// shared data, printing REF's published and measured figures beside ours as Markdown (issue 5).
//
//   build/bench/paper_tables [--data DIR] [--runs N] [--seeds K] [--markdown FILE] [--only LIST]
//
// Not a test: it times things and prints tables for a human (docs/toolkit.md, "Paper tables").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fitconnect/fitconnect.h"
#include "fitconnect/io.h"
#include "fitconnect/metrics.h"
#include "fitconnect/sample.h"
#include "moved_copies.h"

namespace fs = std::filesystem;
using namespace fitconnect;

namespace {

/// What the paper (Table 1) and REF (shared/data/README.md) report for one input file.
struct Reference {
  std::string paper_column;  ///< the Table 1 column ("" if the file is not in Table 1)
  long paper_out = -1, paper_iter = -1, paper_ops = -1;
  std::string paper_seconds;
  std::string ref_out;     ///< REF output vertices (and "/ edges" where the README gives them)
  std::string ref_closed;  ///< REF: one closed curve?
  std::string ref_seconds;
};

// Table 1 of the paper (fitconnect-cgf2018.txt, the Input/Output/#Iter/Operations/Runtime rows)
// and the REF columns of the shared data README, keyed by file name. Published figures, typed in.
const std::map<std::string, Reference>& references() {
  static const std::map<std::string, Reference> refs = {
      {"Keyboard0.txt", {"KEYBOARD", 448, 96, 40196, "1.168", "448", "yes", "0.031"}},
      {"Monitor0.txt", {"MONITOR", 460, 38, 1191322, "13.523", "460", "yes", "0.75"}},
      {"Cup0.txt", {"CUP", 136, 304, 131532, "0.871", "136", "yes", "0.091"}},
      {"Mouse0.txt", {"MOUSE", 103, 2, 3787, "0.076", "103", "yes", "0.0032"}},
      {"apple_2percent_noise.txt", {"APPLE", 156, 49, 2576, "0.048", "156", "yes", "0.0026"}},
      {"butterfly_2percent_noise.txt", {"BUTTERFLY", 154, 14, 1147, "0.028", "154", "yes", "0.0014"}},
      {"crab_2percent_noise.txt", {"CRAB", 222, 47, 7777, "0.220", "222", "yes", "0.0082"}},
      {"dolphin_2percent_noise.txt", {"DOLPHIN", 146, 18, 3092, "0.070", "146", "yes", "0.0030"}},
      {"fish.txt", {"FISH", 46, 461, 1441983, "14.045", "46", "yes", "0.98"}},
      {"bot.txt", {"BOTTLE", 62, 462, 726360, "10.266", "62", "yes", "0.68"}},
      {"tab1_circle_0.1r.txt", {"CIRCLE 0.1r", 95, 3, 440, "0.009", "95", "yes", "≤ 0.012"}},
      {"tab1_circle_0.25r.txt", {"CIRCLE 0.25r", 74, 18, 2008, "0.033", "74", "yes", "≤ 0.012"}},
      {"tab1_circle_0.5r.txt", {"CIRCLE 0.5r", 55, 25, 4247, "0.056", "55", "yes", "≤ 0.012"}},
      {"tab1_circle_0.75r.txt", {"CIRCLE 0.75r", 19, 51, 12450, "0.097", "19", "yes", "≤ 0.012"}},
      {"tab1_circle_1r.txt", {"CIRCLE 1r", 16, 64, 19268, "0.122", "16", "yes", "≤ 0.012"}},
      {"tab1_lfs_0.txt", {"BUNNY 0", 116, 1, 348, "0.007", "116", "yes", "< 0.001"}},
      {"tab1_lfs_0.1.txt", {"BUNNY 0.1lfs", 116, 1, 348, "0.007", "116", "yes", "< 0.001"}},
      {"tab1_lfs_1_3.txt", {"BUNNY 1/3lfs", 116, 2, 368, "0.008", "116", "yes", "< 0.001"}},
      {"tab1_lfs_0.5.txt", {"BUNNY 0.5lfs", 115, 2, 388, "0.008", "115", "yes", "< 0.001"}},
      {"tab1_bunny_highnoise.txt", {"BUNNY (2512)", 263, 261, 1183601, "57.914", "263", "yes", "0.81"}},
      {"fig10c_bunny_highnoise_srand1.txt", {"", -1, -1, -1, "", "248", "yes", "0.85"}},
      {"fig4_fig7b_highnoiseclosed.txt", {"", -1, -1, -1, "", "17 / 17", "yes", "0.0015"}},
      {"fig7a_holeoutliers.txt", {"", -1, -1, -1, "", "20 / 20", "– (2 closed)", "0.0001"}},
      {"fig7c_spiral.txt", {"", -1, -1, -1, "", "76 / 75", "no (open)", "0.014"}},
      {"fig7d_opencurves.txt", {"", -1, -1, -1, "", "16 / 14", "no (two open)", "0.0007"}},
      {"fig14a_features_0.txt", {"", -1, -1, -1, "", "50 / 49", "no (open)", "< 0.004"}},
      {"fig14b_features_0.05.txt", {"", -1, -1, -1, "", "22 / 21", "no (open)", "< 0.004"}},
      {"fig15a_sharpcorner.txt", {"", -1, -1, -1, "", "57 / 57", "yes", "0.008"}},
      {"fig15b_tcrossing.txt", {"", -1, -1, -1, "", "10 / 9", "– (T-junction)", "0.002"}},
  };
  return refs;
}

/// Table 1 row order: the paper's column order, then any other file alphabetically.
const std::vector<std::string>& paper_order() {
  static const std::vector<std::string> order = {
      "tab1_circle_0.1r.txt", "tab1_circle_0.25r.txt", "tab1_circle_0.5r.txt",
      "tab1_circle_0.75r.txt", "tab1_circle_1r.txt", "tab1_lfs_0.txt", "tab1_lfs_0.1.txt",
      "tab1_lfs_1_3.txt", "tab1_lfs_0.5.txt", "Keyboard0.txt", "Monitor0.txt", "Cup0.txt",
      "Mouse0.txt", "apple_2percent_noise.txt", "butterfly_2percent_noise.txt",
      "crab_2percent_noise.txt", "dolphin_2percent_noise.txt", "fish.txt", "bot.txt",
      "tab1_bunny_highnoise.txt"};
  return order;
}

/// REF's Table 2 on the shared circle files (data README): max/mean/rms in, max/mean/rms out.
struct Table2Ref {
  const char* file;
  double delta;
  double in[3], out[3];
};
constexpr Table2Ref kTable2Ref[] = {
    {"tab1_circle_0.1r.txt", 0.10, {0.076, 0.016, 0.023}, {0.073, 0.013, 0.020}},
    {"tab1_circle_0.25r.txt", 0.25, {0.183, 0.039, 0.059}, {0.109, 0.024, 0.034}},
    {"tab1_circle_0.5r.txt", 0.50, {0.367, 0.079, 0.117}, {0.126, 0.041, 0.053}},
    {"tab1_circle_0.75r.txt", 0.75, {0.553, 0.118, 0.175}, {0.188, 0.053, 0.069}},
    {"tab1_circle_1r.txt", 1.00, {0.741, 0.155, 0.230}, {0.233, 0.079, 0.098}},
};

struct Args {
  fs::path data = FITCONNECT_DATA_DIR;
  int runs = 5;
  int seeds = 5;
  int copies = 20;       ///< jittered copies per file and amplitude in the stability table
  std::string markdown;  ///< also write the tables to this file
  bool table1 = true, table2 = true, sweep = true, stability = true;
};

[[noreturn]] void usage(const std::string& problem) {
  std::cerr << "paper_tables: " << problem << "\n"
            << "usage: paper_tables [--data DIR] [--runs N] [--seeds K] [--markdown FILE] "
               "[--copies J] [--only table1,table2,sweep,stability]\n";
  std::exit(2);
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(opt + " needs a value");
      return argv[++i];
    };
    auto positive = [&](const std::string& v) {
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n < 1 || n > 1000) usage(opt + " must be 1..1000, got '" + v + "'");
      return static_cast<int>(n);
    };
    if (opt == "--data") {
      a.data = value();
    } else if (opt == "--runs") {
      a.runs = positive(value());
    } else if (opt == "--seeds") {
      a.seeds = positive(value());
    } else if (opt == "--copies") {
      a.copies = positive(value());
    } else if (opt == "--markdown") {
      a.markdown = value();
    } else if (opt == "--only") {
      // (Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "," + std::string&&.)
      std::string list = ",";
      list += value();
      list += ",";
      a.table1 = list.find(",table1,") != std::string::npos;
      a.table2 = list.find(",table2,") != std::string::npos;
      a.sweep = list.find(",sweep,") != std::string::npos;
      a.stability = list.find(",stability,") != std::string::npos;
      if (!a.table1 && !a.table2 && !a.sweep && !a.stability)
        usage("--only takes table1, table2, sweep and/or stability");
    } else if (opt == "-h" || opt == "--help") {
      std::cout << "paper_tables: the paper's Table 1, Table 2 and an ε sweep on the shared data, "
                   "REF beside ours (Markdown on stdout).\n"
                   "  --data DIR      shared data folder (default " FITCONNECT_DATA_DIR ")\n"
                   "  --runs N        timed runs per Table 1 file, median reported (default 5)\n"
                   "  --seeds K       samplings per ε in the sweep (default 5)\n"
                   "  --copies J      jittered copies per file and amplitude in the stability "
                   "table (default 20)\n"
                   "  --markdown FILE also write the tables to FILE, with a generated-by header\n"
                   "  --only LIST     some of table1,table2,sweep,stability (default all)\n";
      std::exit(0);
    } else {
      usage("unknown option '" + opt + "'");
    }
  }
  return a;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// Seconds with about 2 significant digits (0.0032, 0.75, 14).
std::string seconds_text(double s) {
  char buf[64];
  if (s >= 10)
    std::snprintf(buf, sizeof buf, "%.1f", s);
  else if (s >= 0.1)
    std::snprintf(buf, sizeof buf, "%.2f", s);
  else
    std::snprintf(buf, sizeof buf, "%.2g", s);
  return buf;
}

std::size_t output_vertices(const Result& r) {
  std::size_t n = 0;
  for (const Curve& c : r.curves) n += c.indices.size();
  return n;
}

std::size_t output_edges(const Result& r) {
  std::size_t n = 0;
  for (const Curve& c : r.curves) n += c.indices.size() - (c.closed || c.indices.empty() ? 0 : 1);
  return n;
}

/// "1 closed", "2 open", "1 closed + 3 open", "none".
std::string curve_summary(const Result& r) {
  std::size_t closed = 0, open = 0;
  for (const Curve& c : r.curves) (c.closed ? closed : open) += 1;
  if (closed + open == 0) return "none";
  std::string s;
  if (closed) s = std::to_string(closed) + " closed";
  if (open) s += (s.empty() ? "" : " + ") + std::to_string(open) + " open";
  return s;
}

std::vector<Point> read_input(const fs::path& file, bool flip_y) {
  std::vector<Point> p = read_points(file);
  // REF flips y before reconstructing the paper files (data README); its result, and ours, is not
  // mirror-invariant, so the comparison needs the same frame.
  if (flip_y)
    for (Point& q : p) q.y = -q.y;
  return p;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<fs::path> table1_files(const fs::path& data) {
  std::vector<fs::path> files;
  for (const char* sub : {"paper", "synthetic"}) {
    const fs::path dir = data / sub;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".txt") files.push_back(e.path());
  }
  const auto& order = paper_order();
  auto rank = [&](const fs::path& p) {
    const auto it = std::find(order.begin(), order.end(), p.filename().string());
    return static_cast<std::size_t>(it - order.begin());
  };
  std::sort(files.begin(), files.end(), [&](const fs::path& a, const fs::path& b) {
    const auto ra = rank(a), rb = rank(b);
    return ra != rb ? ra < rb : a.filename() < b.filename();
  });
  return files;
}

/// A Table 1 file, kept for parting_table().
struct Row {
  std::string name;
  Reference ref;
  std::vector<Point> pts;
  Stats stats;
};

/// Operations after `passes` passes (a run stopped by Options::max_passes).
std::uint64_t operations_after(const std::vector<Point>& pts, std::uint64_t passes) {
  Options o;
  o.max_passes = passes;
  return reconstruct(pts, o).stats.operations;
}

/// Where REF's run must already differ from ours: the operations only grow from pass to pass, so
/// had REF made our visits up to the end of pass P, its total would be at least our count after P
/// passes. The first P at which that count exceeds the paper's total bounds from above where the
/// two runs part (the Table 1 counters are the only trace of REF's run we have; issue 3).
void parting_table(const std::vector<Row>& rows, std::ostream& out) {
  out << "### Where REF's run must already differ from ours\n\n"
         "Operations only grow from pass to pass: had REF made our visits up to the end of pass P, "
         "its total would be at least our count after P passes. So where our count passes the "
         "paper's total, REF's run had left ours by then (found by stopping ours after P passes, "
         "Options::max_passes). Files whose counters are the paper's are left out.\n\n"
      << "| file | paper #iter | paper ops | our passes | our ops | ours after paper #iter passes | "
         "REF's run differs from ours by pass |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (const Row& row : rows) {
    const auto paper_ops = static_cast<std::uint64_t>(row.ref.paper_ops);
    if (row.stats.operations == paper_ops &&
        row.stats.passes == static_cast<std::uint64_t>(row.ref.paper_iter))
      continue;
    const std::uint64_t at_iter =
        operations_after(row.pts, static_cast<std::uint64_t>(std::max(1L, row.ref.paper_iter)));
    std::string parted = "– (ours stays below)";
    if (row.stats.operations > paper_ops) {
      // The smallest P in [1, passes] with operations_after(P) > paper_ops (monotone in P).
      std::uint64_t lo = 1, hi = row.stats.passes;
      while (lo < hi) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        if (operations_after(row.pts, mid) > paper_ops) hi = mid;
        else lo = mid + 1;
      }
      // The bisection assumes the count only grows with P; check it where it matters.
      if (operations_after(row.pts, lo) <= paper_ops ||
          (lo > 1 && operations_after(row.pts, lo - 1) > paper_ops))
        throw std::runtime_error(row.name + ": operations do not grow with the passes near pass " +
                                 std::to_string(lo));
      parted = std::to_string(lo);
    }
    out << "| " << row.name << " | " << row.ref.paper_iter << " | " << row.ref.paper_ops << " | "
        << row.stats.passes << " | " << row.stats.operations << " | " << at_iter << " | " << parted
        << " |\n";
    out.flush();
  }
  out << "\n";
}

void table1(const Args& a, std::ostream& out) {
  std::vector<Row> parting;
  out << "## Table 1: input, output, passes, operations, seconds\n\n"
      << "Ours: FitConnect with default options (denoise on, all cores), seconds = median of "
      << a.runs << " runs of reconstruct() (Stats::seconds); output = vertices on curves. "
      << "Paper files read with y flipped, as REF does. Paper = the published Table 1 "
         "(2018 hardware); REF = the authors' program on this kind of machine (data README, ±50%). "
         "out is \"vertices / edges\" where REF's figure is.\n\n"
      << "| file | paper column | in | out | paper out | REF out | curves | REF closed | passes | paper #iter | operations | paper ops | s | REF s | paper s |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const fs::path& file : table1_files(a.data)) {
    const std::string name = file.filename().string();
    const bool flip = file.parent_path().filename() == "paper";
    const auto it = references().find(name);
    const Reference ref = it != references().end() ? it->second : Reference{};
    const std::vector<Point> pts = read_input(file, flip);
    std::vector<double> secs;
    Result r;
    for (int run = 0; run < a.runs; ++run) {
      r = reconstruct(pts);
      secs.push_back(r.stats.seconds);
    }
    auto num = [](long v) { return v < 0 ? std::string("–") : std::to_string(v); };
    out << "| " << name << " | " << (ref.paper_column.empty() ? "–" : ref.paper_column) << " | "
        << pts.size() << " | " << output_vertices(r)
        // REF's figure is "vertices / edges" where the README gives both (open curves, outliers).
        << (ref.ref_out.find('/') != std::string::npos ? " / " + std::to_string(output_edges(r)) : "")
        << " | " << num(ref.paper_out) << " | "
        << (ref.ref_out.empty() ? "–" : ref.ref_out) << " | " << curve_summary(r) << " | "
        << (ref.ref_closed.empty() ? "–" : ref.ref_closed) << " | " << r.stats.passes
        << (r.stats.pass_cap_hit ? " (cap)" : "") << " | " << num(ref.paper_iter) << " | "
        << r.stats.operations << " | " << num(ref.paper_ops) << " | " << seconds_text(median(secs))
        << " | " << (ref.ref_seconds.empty() ? "–" : ref.ref_seconds) << " | "
        << (ref.paper_seconds.empty() ? "–" : ref.paper_seconds) << " |\n";
    out.flush();
    if (ref.paper_ops >= 0) parting.push_back({name, ref, pts, r.stats});
  }
  out << "\n";
  parting_table(parting, out);
}

void table2(const Args& a, std::ostream& out) {
  out << "## Table 2: distance | |p| − 1 | to the unit circle, input samples and output polygon\n\n"
      << "Output = the curves' Curve::points as reconstruct() returns them (denoised positions), "
         "each edge sampled every 0.01 with the far end excluded (metrics.h curve_circle_error). "
         "REF = the published/measured figures of the data README.\n\n"
      << "| δ | max in | REF | mean in | REF | rms in | REF | out | curves | max out | REF | mean out | REF | rms out | REF |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Table2Ref& t : kTable2Ref) {
    const fs::path file = a.data / "synthetic" / t.file;
    if (!fs::exists(file)) {
      out << "| " << fixed(t.delta, 2) << " | (" << file.string() << " missing) |\n";
      continue;
    }
    const std::vector<Point> pts = read_input(file, false);
    const Result r = reconstruct(pts);
    const ErrorStats in = circle_error(pts, {0, 0}, 1.0);
    const ErrorStats o = curve_circle_error(r.curves, {0, 0}, 1.0, kTable2Step);
    out << "| " << fixed(t.delta, 2) << " | " << fixed(in.max, 3) << " | " << fixed(t.in[0], 3) << " | "
        << fixed(in.mean, 3) << " | " << fixed(t.in[1], 3) << " | " << fixed(in.rms, 3) << " | "
        << fixed(t.in[2], 3) << " | " << output_vertices(r) << " | " << curve_summary(r) << " | "
        << fixed(o.max, 3) << " | " << fixed(t.out[0], 3) << " | " << fixed(o.mean, 3) << " | "
        << fixed(t.out[1], 3) << " | " << fixed(o.rms, 3) << " | " << fixed(t.out[2], 3) << " |\n";
  }
  out << "\n";
}

/// Bounding-box diagonal of polylines.
double diagonal(const std::vector<Polyline>& curves) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Polyline& c : curves)
    for (const Point& p : c.points) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  return std::hypot(x1 - x0, y1 - y0);
}

void sweep(const Args& a, std::ostream& out) {
  out << "## ε sweep (paper Fig. 14/15): SVG truth ε-sampled, noise 1/3 lfs\n\n"
      << "Each ε: " << a.seeds << " samplings (seeds 1.." << a.seeds
      << ", `fitconnect sample svg FILE --eps ε --noise 1/3lfs --seed S`), reconstructed with the "
         "defaults. one closed = the result is exactly one closed curve (the paper: 95 of 95 "
         "samplings of its BUNNY, ε 0.005–0.1, noise 1/3 lfs). Coverage and Hausdorff from "
         "evaluate() (tolerance 1% of the bounding-box diagonal); Hausdorff in % of that diagonal.\n\n"
      << "| shape | ε | points (mean) | one closed | curves (mean) | coverage mean | coverage min | precision mean | Hausdorff max % |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const char* svg : {"blob2.svg", "complex.svg"}) {
    const fs::path file = a.data / "svg" / svg;
    if (!fs::exists(file)) {
      out << "| " << svg << " | (" << file.string() << " missing) |\n";
      continue;
    }
    ShapeSpec spec;
    spec.kind = ShapeKind::svg;
    spec.file = file;
    const GroundTruth truth = make_shape(spec);
    const double diag = diagonal(truth.curves);
    int total = 0, good = 0;
    for (int e = 1; e <= 10; ++e) {
      SampleOptions o;
      o.eps = 0.05 * e;
      o.noise = parse_amount("1/3lfs");
      double points = 0, curves = 0, cov = 0, cov_min = 1, prec = 0, haus = 0;
      int one_closed = 0;
      for (int seed = 1; seed <= a.seeds; ++seed) {
        o.seed = static_cast<std::uint64_t>(seed);
        const SampleSet s = sample_truth(truth, o);
        const Result r = reconstruct(s.points);
        const Evaluation ev = evaluate(r, truth.curves);
        points += static_cast<double>(s.points.size());
        curves += static_cast<double>(r.curves.size());
        one_closed += r.curves.size() == 1 && r.curves[0].closed ? 1 : 0;
        cov += ev.coverage;
        cov_min = std::min(cov_min, ev.coverage);
        prec += ev.precision;
        haus = std::max(haus, ev.distance.hausdorff);
      }
      const double k = a.seeds;
      total += a.seeds;
      good += one_closed;
      out << "| " << svg << " | " << fixed(o.eps, 2) << " | " << fixed(points / k, 0) << " | "
          << one_closed << "/" << a.seeds << " | " << fixed(curves / k, 1) << " | " << fixed(cov / k, 3)
          << " | " << fixed(cov_min, 3) << " | " << fixed(prec / k, 3) << " | "
          << fixed(100 * haus / diag, 2) << " |\n";
      out.flush();
    }
    out << "| **" << svg << "** | **all** | | **" << good << " of " << total << "** | | | | | |\n";
  }
  out << "\n";
}

/// REF's output vertex count: the leading number of Reference::ref_out, or -1.
long ref_count(const Reference& ref) {
  char* end = nullptr;
  const long n = std::strtol(ref.ref_out.c_str(), &end, 10);
  return end == ref.ref_out.c_str() ? -1 : n;
}

/// How far the output count is a property of the input: each file reconstructed again with every
/// coordinate moved by a uniform amount of at most a × its median sample spacing, far below the
/// noise of the noisy files. Where tiny moves give a wide spread of counts, one count of REF's
/// (one draw from that spread) says little about how close a reimplementation is (issue 3).
void stability(const Args& a, std::ostream& out) {
  constexpr double kAmplitudes[] = {1e-6, 1e-4, 1e-3, 1e-2};
  out << "## Stability: output counts of slightly moved copies of each file\n\n"
      << "Each file with a REF count, reconstructed as it is and as " << a.copies
      << " copies whose coordinates are each moved by a uniform amount in [−a·h, a·h] "
         "(h = the file's median distance to the nearest other sample; splitmix64, copy c of a "
         "file seeded with c). Per amplitude a: the output vertex counts of the copies as "
         "min–median–max, how many lie within ±10 % of REF's count, and how many give other "
         "curves (number, open/closed) than the file itself, and REF's count as a percentile of "
         "the copies' (the share of copies below it, plus half of those equal to it: near 50 % "
         "where REF's count is typical of ours, 0 % or 100 % where every copy lies on one side "
         "of it). The last column: the smallest a at which a copy gives exactly REF's count, and "
         "how many do. Paper files with y flipped, as REF reads them.\n\n"
      << "| file | h | REF out | ours |";
  for (double amp : kAmplitudes) out << " a = " << amp << " |";
  out << " REF's count exactly |\n|---|---|---|---|";
  for (std::size_t i = 0; i < std::size(kAmplitudes); ++i) out << "---|";
  out << "---|\n";
  for (const fs::path& file : table1_files(a.data)) {
    const std::string name = file.filename().string();
    const auto it = references().find(name);
    if (it == references().end() || ref_count(it->second) < 0) continue;
    const long ref = ref_count(it->second);
    const std::vector<Point> pts = read_input(file, file.parent_path().filename() == "paper");
    const Result base = reconstruct(pts);
    const std::string base_curves = curve_summary(base);
    const double h = test::median_spacing(pts);
    auto within = [&](std::size_t n) {
      return std::abs(static_cast<double>(n) - static_cast<double>(ref)) <= 0.1 * static_cast<double>(ref);
    };
    out << "| " << name << " | " << std::setprecision(3) << h << " | " << ref << " | "
        << output_vertices(base) << (within(output_vertices(base)) ? "" : " (out)") << " |";
    std::string exactly =
        output_vertices(base) == static_cast<std::size_t>(ref) ? "the file itself" : "–";
    for (double amp : kAmplitudes) {
      std::vector<double> counts;
      int in_bounds = 0, other_curves = 0, exact = 0;
      for (int c = 1; c <= a.copies; ++c) {
        const Result r = reconstruct(test::moved_copy(pts, amp * h, static_cast<std::uint64_t>(c)));
        counts.push_back(static_cast<double>(output_vertices(r)));
        in_bounds += within(output_vertices(r)) ? 1 : 0;
        exact += output_vertices(r) == static_cast<std::size_t>(ref) ? 1 : 0;
        other_curves += curve_summary(r) != base_curves ? 1 : 0;
      }
      const auto [lo, hi] = std::minmax_element(counts.begin(), counts.end());
      out << " " << fixed(*lo, 0) << "–" << fixed(median(counts), 0) << "–" << fixed(*hi, 0) << ", "
          << in_bounds << " in ±10 %";
      if (other_curves > 0) out << ", " << other_curves << " other curves";
      // Where REF's count falls among the copies' (mid-rank: ties count half).
      out << ", REF at " << fixed(test::percentile_of(static_cast<double>(ref), counts), 0) << " %";
      out << " |";
      if (exactly == "–" && exact > 0) {
        std::ostringstream text;
        text << "a = " << amp << " (" << exact << " of " << a.copies << ")";
        exactly = text.str();
      }
    }
    out << " " << exactly << " |\n";
    out.flush();
  }
  out << "\n";
}

std::string today() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse_args(argc, argv);
  if (!fs::is_directory(a.data)) usage("shared data not found at " + a.data.string() + " (use --data DIR)");
  try {
    std::ostringstream md;
    // Print each table as soon as it is done (Table 1 takes a while), and keep a copy for --markdown.
    auto emit = [&](void (*table)(const Args&, std::ostream&)) {
      std::ostringstream part;
      table(a, part);
      std::cout << part.str() << std::flush;
      md << part.str();
    };
    std::cout << "# FitConnect vs the paper and REF (fitconnect " << version() << ")\n\n";
    if (a.table1) emit(table1);
    if (a.table2) emit(table2);
    if (a.sweep) emit(sweep);
    if (a.stability) emit(stability);
    if (!a.markdown.empty()) {
      std::ofstream f(a.markdown);
      // The command as given (minus the program's path), so the header says how to redo it.
      std::string command = "build/bench/paper_tables";
      for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
      f << "<!-- Generated by `" << command << "` on " << today()
        << " (fitconnect " << version() << "); do not edit by hand, rerun the command. -->\n\n"
        << "# FitConnect vs the paper and REF\n\n"
        << "Generated on " << today() << " by `build/bench/paper_tables` (fitconnect " << version()
        << "), " << a.runs << " timed runs per Table 1 file, " << a.seeds << " seeds per ε.\n\n"
        << md.str();
      if (!f) throw IoError(a.markdown + ": cannot write");
    }
  } catch (const std::exception& e) {
    std::cerr << "paper_tables: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
