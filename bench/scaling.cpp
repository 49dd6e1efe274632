// bench/scaling: wall time, peak memory and loop counters of reconstruct() for N = 10^3 ... 10^6
// on three inputs (noise-free circle, noisy circle, open spiral with 1% outliers), and the growth
// exponent of each (issue 8). Every run happens in a forked child, so its peak RSS (wait4) is its
// own and a size that crashes or hangs cannot take the others down.
//
// Uses the public API only (fitconnect.h, types.h) so bench/compare.sh can compile this same file
// against older revisions of the library.
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_inputs.h"
#include "fitconnect/fitconnect.h"

namespace {

using namespace fitconnect;

constexpr const char* kUsage =
    "usage: scaling [--max N] [--repeat R] [--threads T] [--json] [--budget S] [--timeout S]\n"
    "               [--case NAME[,NAME...]] [--n N] [--seed S] [--no-denoise] [--schedule S]\n"
    "               [--no-reserve-heap]\n"
    "  --max N      largest size (default 1000000); sizes are 10^3, 10^4, 10^5, 10^6\n"
    "  --n N        run this one size only (any N >= 3)\n"
    "  --repeat R   runs per size, the median is reported (default 3 for N <= 1e5, else 1)\n"
    "  --threads T  Options::threads (default 0 = all cores)\n"
    "  --budget S   skip the next size of a case once a run took more than S s (default 120)\n"
    "  --timeout S  kill a run after S s (default 600)\n"
    "  --case LIST  circle, noisy-circle, spiral-outliers (default all three)\n"
    "  --seed S     RNG seed of the inputs (default 1)\n"
    "  --no-denoise Options::denoise = false\n"
    "  --schedule S Options::schedule: tiled or reference (default: the library's default;\n"
    "               revisions before the tiled schedule have only reference)\n"
    "  --no-reserve-heap  do not call reserve_heap() before reconstruct(), as the CLI does (it\n"
    "               is in the timed run; revisions without it never call it)\n"
    "  --json       one JSON document instead of the Markdown table\n";

struct Args {
  std::size_t max_n = 1'000'000;
  std::optional<std::size_t> only_n;
  std::optional<unsigned> repeat;
  unsigned threads = 0;
  double budget = 120.0;
  unsigned timeout = 600;
  std::vector<std::string> cases = bench::case_names();
  std::uint64_t seed = 1;
  bool denoise = true;
  bool reserve_heap = true;  // as the CLI does
  std::string schedule;  // empty: the library's default
  bool json = false;
};

/// What one child run reports back through its pipe (plain data, written with one write()).
struct RunReport {
  int ok = 0;  // 1: reconstruct() returned
  double seconds = 0.0;
  std::uint64_t points = 0, passes = 0, visits = 0, fits = 0, largest_k = 0;
  std::uint64_t curves = 0, closed = 0, on_curves = 0, removed = 0;
  int cap_hit = 0;
  unsigned threads = 0;
  char error[200] = {};
};

/// Stats::largest_neighbourhood where the library has it (bench/compare.sh compiles this driver
/// against older revisions too, which lack it), else 0.
template <class S>
std::uint64_t largest_neighbourhood(const S& s) {
  if constexpr (requires { s.largest_neighbourhood; }) return s.largest_neighbourhood;
  else return 0;
}

/// Options::schedule by name. bench/compare.sh compiles this driver against older revisions too,
/// whose only order is REF's: there "reference" is their default and "tiled" an error.
template <class O>
void set_schedule(O& o, const std::string& name) {
  if (name.empty()) return;  // the library's default
  if constexpr (requires(O& x) { decltype(x.schedule)::tiled; }) {
    o.schedule = name == "reference" ? decltype(o.schedule)::reference : decltype(o.schedule)::tiled;
  } else if (name != "reference") {
    throw std::runtime_error("this revision has no tiled schedule (use --schedule reference)");
  }
}

struct Run {
  enum class Outcome { ok, failed, timeout, crashed } outcome = Outcome::ok;
  RunReport report;
  double rss_mb = 0.0;
  double cpu_seconds = 0.0;  // user + system time of the child (input generation included)
  std::string why;  // for failed/crashed
};

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "scaling: " << message << "\n" << kUsage;
  std::exit(2);
}

std::uint64_t parse_count(const std::string& flag, const char* text) {
  // Accept 1000, 1e5, 100000 (as doubles, then checked to be whole and positive).
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v >= 1) || v > 1e12 || v != std::floor(v))
    usage_error(flag + " needs a positive whole number, got '" + text + "'");
  return static_cast<std::uint64_t>(v);
}

double parse_seconds(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v > 0)) usage_error(flag + " needs seconds > 0");
  return v;
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage_error(f + " needs a value");
      return argv[++i];
    };
    if (f == "--max") a.max_n = parse_count(f, value());
    else if (f == "--n") a.only_n = parse_count(f, value());
    else if (f == "--repeat") a.repeat = static_cast<unsigned>(parse_count(f, value()));
    else if (f == "--threads") {
      const char* v = value();
      a.threads = std::string(v) == "0" ? 0u : static_cast<unsigned>(parse_count(f, v));
    } else if (f == "--budget") a.budget = parse_seconds(f, value());
    else if (f == "--timeout") a.timeout = static_cast<unsigned>(std::ceil(parse_seconds(f, value())));
    else if (f == "--seed") a.seed = parse_count(f, value());
    else if (f == "--no-denoise") a.denoise = false;
    else if (f == "--no-reserve-heap") a.reserve_heap = false;
    else if (f == "--schedule") {
      a.schedule = value();
      if (a.schedule != "tiled" && a.schedule != "reference")
        usage_error("unknown schedule '" + a.schedule + "' (tiled or reference)");
    }
    else if (f == "--json") a.json = true;
    else if (f == "--case") {
      a.cases.clear();
      std::stringstream ss(value());
      for (std::string c; std::getline(ss, c, ',');) {
        const auto& known = bench::case_names();
        if (std::find(known.begin(), known.end(), c) == known.end())
          usage_error("unknown case '" + c + "'");
        a.cases.push_back(c);
      }
      if (a.cases.empty()) usage_error("--case needs at least one case");
    } else if (f == "--help" || f == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else usage_error("unknown argument '" + f + "'");
  }
  return a;
}

/// The child's work: build the input, time reconstruct(), report counts. Never returns.
[[noreturn]] void child_run(int fd, const std::string& name, std::size_t n, const Args& a) {
  alarm(a.timeout);  // SIGALRM's default action ends the child; the parent reports a timeout
  RunReport r;
  try {
    const auto pts = bench::make_case(name, n, a.seed);
    Options o;
    o.threads = a.threads;
    o.denoise = a.denoise;
    set_schedule(o, a.schedule);
    const auto t0 = std::chrono::steady_clock::now();
#ifdef FITCONNECT_HAS_RESERVE_HEAP
    if (a.reserve_heap) reserve_heap(pts.size());
#endif
    const Result res = reconstruct(pts, o);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.points = pts.size();
    r.passes = res.stats.passes;
    r.visits = res.stats.visits;
    r.fits = res.stats.fits;
    r.largest_k = largest_neighbourhood(res.stats);
    r.cap_hit = res.stats.pass_cap_hit ? 1 : 0;
    r.threads = res.stats.threads;
    r.curves = res.curves.size();
    for (const Curve& c : res.curves) {
      r.closed += c.closed ? 1 : 0;
      r.on_curves += c.indices.size();
    }
    r.removed = res.removed().size();
    r.ok = 1;
  } catch (const std::exception& e) {
    std::snprintf(r.error, sizeof r.error, "%s", e.what());
  }
  const ssize_t w = write(fd, &r, sizeof r);
  _exit(w == static_cast<ssize_t>(sizeof r) && r.ok ? 0 : 1);
}

Run run_once(const std::string& name, std::size_t n, const Args& a) {
  std::cout.flush();
  std::cerr.flush();
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    child_run(fds[1], name, n, a);
  }
  close(fds[1]);
  Run run;
  std::size_t got = 0;
  auto* buf = reinterpret_cast<char*>(&run.report);
  while (got < sizeof run.report) {
    const ssize_t k = read(fds[0], buf + got, sizeof run.report - got);
    if (k <= 0) break;
    got += static_cast<std::size_t>(k);
  }
  close(fds[0]);
  int status = 0;
  struct rusage ru {};
  while (wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  run.rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
  run.cpu_seconds = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                    1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  if (WIFSIGNALED(status)) {
    run.outcome = WTERMSIG(status) == SIGALRM ? Run::Outcome::timeout : Run::Outcome::crashed;
    run.why = WTERMSIG(status) == SIGALRM ? "killed after " + std::to_string(a.timeout) + " s"
                                           : std::string(strsignal(WTERMSIG(status)));
  } else if (got != sizeof run.report || !run.report.ok) {
    run.outcome = Run::Outcome::failed;
    run.why = got == sizeof run.report ? run.report.error : "no report from the child";
  }
  return run;
}

/// One row of the table: a case at one size.
struct Row {
  std::string name;
  std::size_t n = 0;
  std::string skipped;  // non-empty: why this size was not run
  std::vector<Run> runs;
  double median = 0.0;
  double cpu_median = 0.0;  // CPU time: on a shared machine wall time alone can mislead
  double rss_mb = 0.0;  // largest over the runs
  [[nodiscard]] bool ok() const {
    return skipped.empty() && !runs.empty() && runs.back().outcome == Run::Outcome::ok;
  }
};

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

Row measure(const std::string& name, std::size_t n, const Args& a) {
  Row row{name, n, {}, {}, 0.0, 0.0};
  const unsigned repeat = a.repeat.value_or(n <= 100'000 ? 3u : 1u);
  std::vector<double> times, cpu;
  for (unsigned r = 0; r < repeat; ++r) {
    row.runs.push_back(run_once(name, n, a));
    const Run& run = row.runs.back();
    row.rss_mb = std::max(row.rss_mb, run.rss_mb);
    if (run.outcome != Run::Outcome::ok) break;
    times.push_back(run.report.seconds);
    cpu.push_back(run.cpu_seconds);
    if (run.report.seconds > a.budget) break;  // one over-budget run is measurement enough
  }
  if (!times.empty()) row.median = median_of(times), row.cpu_median = median_of(cpu);
  return row;
}

/// Least-squares slope of log(time) against log(N) over the rows with N >= 10^4.
std::optional<double> growth_exponent(const std::vector<Row>& rows, const std::string& name) {
  std::vector<double> x, y;
  for (const Row& r : rows)
    if (r.name == name && r.n >= 10'000 && r.ok() && r.median > 0) {
      x.push_back(std::log(static_cast<double>(r.n)));
      y.push_back(std::log(r.median));
    }
  if (x.size() < 2) return std::nullopt;
  const double k = static_cast<double>(x.size());
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i];
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - sx / k) * (x[i] - sx / k);
    sxy += (x[i] - sx / k) * (y[i] - sy / k);
  }
  return sxy / sxx;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

struct Machine {
  long cores = 0;
  std::string load;  // /proc/loadavg at the end: other work on the machine skews wall times
  std::string cpu = "unknown";
  double ram_gib = 0.0;
};

Machine describe_machine() {
  Machine m;
  m.cores = sysconf(_SC_NPROCESSORS_ONLN);
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      m.cpu = trim(line.substr(line.find(':') + 1));
      break;
    }
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);)
    if (line.rfind("MemTotal:", 0) == 0) {
      m.ram_gib = std::strtod(line.c_str() + 9, nullptr) / (1024.0 * 1024.0);
      break;
    }
  std::ifstream loadavg("/proc/loadavg");
  std::string l1, l5, l15;
  if (loadavg >> l1 >> l5 >> l15) m.load = l1 + " " + l5 + " " + l15;
  return m;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) out += ' ';
    else out += c;
  }
  return out + "\"";
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// "0.0123" / "12.3": three significant digits, enough for timings on a shared machine.
std::string seconds_text(double s) { return s >= 100 ? fmt("%.0f", s) : fmt("%.3g", s); }

std::string failure_text(const Row& r) {
  if (!r.skipped.empty()) return r.skipped;
  const Run& run = r.runs.back();
  switch (run.outcome) {
    case Run::Outcome::timeout: return "timeout (" + run.why + ")";
    case Run::Outcome::crashed: return "crashed (" + run.why + ")";
    case Run::Outcome::failed: return "failed (" + run.why + ")";
    case Run::Outcome::ok: break;
  }
  return "";
}

void print_markdown(const Machine& m, const Args& a, const std::vector<Row>& rows) {
  std::cout << "machine: " << m.cores << " cores (nproc), " << m.cpu << ", "
            << fmt("%.1f", m.ram_gib) << " GiB RAM, load average " << m.load << "\n"
            << "fitconnect " << version() << ", threads option " << a.threads
            << (a.threads == 0 ? " (all cores)" : "") << ", denoise " << (a.denoise ? "on" : "off")
            << ", schedule " << (a.schedule.empty() ? "default" : a.schedule) << ", seed " << a.seed << ", budget " << a.budget << " s, timeout " << a.timeout
            << " s\n\n";
  std::cout << "| case | N | points | time (s) | CPU (s) | runs | peak RSS (MB) | passes | visits | fits | "
               "largest K | curves (closed) | on curves | removed |\n"
            << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    std::cout << "| " << r.name << " | " << r.n << " | ";
    if (!r.ok()) {
      std::cout << "| " << failure_text(r);
      if (!r.runs.empty()) std::cout << " | | " << r.runs.size() << " | " << fmt("%.0f", r.rss_mb);
      std::cout << " |\n";
      continue;
    }
    const RunReport& q = r.runs.back().report;
    std::cout << q.points << " | " << seconds_text(r.median) << " | "
              << seconds_text(r.cpu_median) << " | " << r.runs.size() << " | "
              << fmt("%.0f", r.rss_mb) << " | " << q.passes << (q.cap_hit ? " (cap)" : "") << " | "
              << q.visits << " | " << q.fits << " | " << q.largest_k << " | " << q.curves << " (" << q.closed << ") | "
              << q.on_curves << " | " << q.removed << " |\n";
  }
  std::cout << "\ngrowth exponent (least-squares slope of log time vs log N, N >= 10^4):";
  for (const std::string& name : a.cases) {
    const auto e = growth_exponent(rows, name);
    std::cout << " " << name << " " << (e ? fmt("%.2f", *e) : std::string("n/a (fewer than 2 sizes)"))
              << (&name != &a.cases.back() ? ";" : "\n");
  }
}

void print_json(const Machine& m, const Args& a, const std::vector<Row>& rows) {
  std::cout << "{\"machine\": {\"cores\": " << m.cores << ", \"cpu\": " << json_string(m.cpu)
            << ", \"ram_gib\": " << fmt("%.2f", m.ram_gib)
            << ", \"load\": " << json_string(m.load) << "},\n \"version\": "
            << json_string(version()) << ", \"threads_option\": " << a.threads
            << ", \"denoise\": " << (a.denoise ? "true" : "false")
            << ", \"schedule\": " << json_string(a.schedule.empty() ? "default" : a.schedule)
            << ", \"seed\": " << a.seed
            << ",\n \"rows\": [";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::cout << (i ? ",\n  " : "\n  ") << "{\"case\": " << json_string(r.name) << ", \"n\": " << r.n
              << ", \"ok\": " << (r.ok() ? "true" : "false");
    if (!r.ok()) std::cout << ", \"status\": " << json_string(failure_text(r));
    std::cout << ", \"runs\": " << r.runs.size() << ", \"rss_mb\": " << fmt("%.1f", r.rss_mb);
    if (r.ok()) {
      const RunReport& q = r.runs.back().report;
      std::cout << ", \"seconds\": " << fmt("%.6g", r.median) << ", \"times\": [";
      for (std::size_t j = 0; j < r.runs.size(); ++j)
        std::cout << (j ? ", " : "") << fmt("%.6g", r.runs[j].report.seconds);
      std::cout << "], \"cpu_seconds\": " << fmt("%.6g", r.cpu_median) << ", \"points\": " << q.points << ", \"passes\": " << q.passes
                << ", \"pass_cap_hit\": " << (q.cap_hit ? "true" : "false")
                << ", \"visits\": " << q.visits << ", \"fits\": " << q.fits
                << ", \"largest_neighbourhood\": " << q.largest_k
                << ", \"threads\": " << q.threads << ", \"curves\": " << q.curves
                << ", \"closed\": " << q.closed << ", \"on_curves\": " << q.on_curves
                << ", \"removed\": " << q.removed;
    }
    std::cout << "}";
  }
  std::cout << "],\n \"exponents\": {";
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    const auto e = growth_exponent(rows, a.cases[i]);
    std::cout << (i ? ", " : "") << json_string(a.cases[i]) << ": "
              << (e ? fmt("%.4f", *e) : std::string("null"));
  }
  std::cout << "}}\n";
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse_args(argc, argv);
  std::vector<std::size_t> sizes;
  if (a.only_n) sizes.push_back(*a.only_n);
  else
    for (std::size_t n = 1000; n <= std::min<std::size_t>(a.max_n, 1'000'000); n *= 10)
      sizes.push_back(n);
  if (sizes.empty()) usage_error("--max below 1000 leaves no size to run");

  std::vector<Row> rows;
  for (const std::string& name : a.cases) {
    std::string skip;  // set once a size of this case went over budget or failed
    for (std::size_t n : sizes) {
      if (!skip.empty()) {
        rows.push_back(Row{name, n, skip, {}, 0.0, 0.0, 0.0});
        continue;
      }
      if (!a.json) std::cerr << "scaling: " << name << " N=" << n << " ..." << std::endl;
      rows.push_back(measure(name, n, a));
      const Row& r = rows.back();
      if (!r.ok()) skip = "skipped (previous size: " + failure_text(r) + ")";
      else if (r.median > a.budget)
        skip = "skipped (previous size took " + seconds_text(r.median) + " s)";
    }
  }
  const Machine m = describe_machine();
  if (a.json) print_json(m, a, rows);
  else print_markdown(m, a, rows);
  return 0;
}
