// `fitconnect reconstruct`: read a point file, reconstruct the curves, write them or summarise
// them.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include "commands.h"
#include "fitconnect/fitconnect.h"
#include "fitconnect/io.h"
#if FITCONNECT_CLI_RENDER
#include "picture.h"
#include "renderer.h"
#endif

namespace fitconnect::cli {
namespace {

struct ReconstructArgs {
  std::vector<std::string> inputs;  // one, or several (batch: -o names a folder)
  std::string output;
  std::string format;
  std::string method = "fitconnect";
  std::string schedule = "tiled";
  bool no_denoise = false;
  bool details = false;
  bool quiet = false;
  bool progress = false;
  bool ref_open_ends = false;
  bool ref_outliers = false;
  bool ref_end_fits = false;
  bool ref_purges = false;
  bool ref_blend = false;
  std::uint64_t max_points = Options{}.max_points;
  std::uint64_t max_work = 0;
  std::uint64_t max_passes = Options{}.max_passes;
  unsigned threads = 0;
  std::string render;  // picture of the result (cairo renderer); empty = none
#if FITCONNECT_CLI_RENDER
  PictureArgs picture;
#endif
};

/// Curves listed one by one in the summary; beyond this only a count, so a noisy scan with
/// thousands of fragments does not flood the terminal.
constexpr std::size_t kListedCurves = 20;

std::string plural(std::size_t n, const char* word) {
  const std::string w(word);
  return std::to_string(n) + " " + w + (n == 1 ? "" : w.ends_with("s") ? "es" : "s");
}

/// A pass cap this high is met only by the inputs the summary's note names.
constexpr std::uint64_t kManyPasses = 10000;

void print_summary(std::ostream& out, const Result& r, std::size_t n_points, std::uint64_t max_passes) {
  std::size_t closed = 0;
  for (const Curve& c : r.curves) closed += c.closed;
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.3f", r.stats.seconds);
  out << plural(n_points, "point") << " -> " << plural(r.curves.size(), "curve") << " (" << closed
      << " closed, " << r.curves.size() - closed << " open) by " << r.stats.method << " in "
      << seconds << " s\n";
  for (std::size_t c = 0; c < r.curves.size() && c < kListedCurves; ++c)
    out << "  curve " << c << ": " << (r.curves[c].closed ? "closed" : "open") << ", "
        << r.curves[c].indices.size() << " vertices\n";
  if (r.curves.size() > kListedCurves)
    out << "  ... and " << r.curves.size() - kListedCurves << " more curves\n";
  out << "  removed: " << plural(r.removed().size(), "point");
  if (r.stats.duplicates > 0) out << " (" << r.stats.duplicates << " exact duplicates merged)";
  out << '\n';
  if (r.stats.pass_cap_hit) {
    out << "  note: stopped at the pass limit (" << plural(r.stats.passes, "pass");
    // Stats::passes adds the most passes of one tile to those over all samples; the limit
    // bounds each phase (Options::max_passes).
    if (r.stats.passes > max_passes)
      out << " in all, the tile phase's included; --max-passes " << max_passes << " bounds each phase";
    else
      out << ", --max-passes";
    out << "): the result is partial; raise --max-passes";
    // Which inputs get that far (docs/robustness.md, "The shape campaign"): with the default
    // growth bounds, only dense noise-free T-junctions and crossings, whose ends keep eating
    // into the curve; with REF's open-end rule also long open curves.
    if (r.stats.passes >= kManyPasses)
      out << ". So many passes are needed by noise-free drawings with T-junctions or crossings "
             "(README, Known limitations; --method hnn-crust keeps those whole), and, with "
             "--ref-open-ends, by open curves (about one pass per sample)";
    out << '\n';
  }
}

Options make_options(const ReconstructArgs& a) {
  Options options;
  options.method = parse_method(a.method);
  options.denoise = !a.no_denoise;
  options.max_points = a.max_points;
  options.max_operations = a.max_work;
  options.max_passes = a.max_passes;
  options.threads = a.threads;
  options.bound_open_ends = !a.ref_open_ends;
  options.remove_fit_outliers = !a.ref_outliers;
  options.reject_noisier_end_fits = !a.ref_end_fits;
  options.spare_clean_curves = !a.ref_purges;
  options.local_blend = !a.ref_blend;
  options.schedule = parse_schedule(a.schedule);
  // Progress on standard error (share of samples settled), for long runs: when stderr is a
  // terminal, or forced with --progress. The line is cleared when the run ends.
  if (!a.quiet && (a.progress || isatty(fileno(stderr))))
    options.progress = [](double settled) {
      std::fprintf(stderr, "\rfitconnect: %3.0f%% of samples settled", 100.0 * settled);
      std::fflush(stderr);
    };
  return options;
}

/// Draws a result over its input into a picture file (empty: no picture).
using DrawPicture = std::function<void(const std::vector<Point>&, const Result&)>;

/// One input: read, reconstruct, then draw (`draw`, into `picture`), write (`format`, to
/// `output`) and summarise. `label`: the summary's first line names the input (several inputs
/// in one run).
void reconstruct_one(const ReconstructArgs& a, const Options& options, const std::string& input,
                     const std::string& output, std::optional<Format> format, bool label,
                     const DrawPicture& draw = {}, const std::string& picture = {}) {
  // The reader stops at the limit, so an oversized file fails before its points are all stored.
  const std::vector<Point> points = read_points(input, ReadOptions{.max_points = options.max_points});
  if (points.size() > options.max_points)
    throw InvalidInput(input + ": " + std::to_string(points.size()) +
                       " points, more than --max-points " + std::to_string(options.max_points));
  // The heap readied for the run (see reserve_heap(); same results; a later, smaller input
  // finds it ready). It grows and advises the heap; the run itself then faults in the 2 MB
  // pages it writes (0.1 ms each, up to ~3 ms on this VM when the host must back the page:
  // docs/performance.md, 22nd round). Its time counts as the run's (seconds and prepare).
  const auto reserve_start = std::chrono::steady_clock::now();
  reserve_heap(points.size());
  const std::chrono::duration<double> reserve_took = std::chrono::steady_clock::now() - reserve_start;
  Result result = reconstruct(points, options);
  result.stats.seconds += reserve_took.count();
  result.stats.phases.prepare += reserve_took.count();
  if (options.progress) std::fprintf(stderr, "\r%*s\r", 40, "");

  if (draw) draw(points, result);
  // With -o - stdout carries the data, so the summary goes to stderr.
  std::ostream& log = output == "-" ? std::cerr : std::cout;
  if (format) write_result(output, result, points, *format, WriteOptions{.details = a.details});
  if (!a.quiet) {
    if (label) log << input << ": ";
    print_summary(log, result, points.size(), options.max_passes);
    if (format && output != "-") log << "wrote " << output << '\n';
  }
  if (draw && !a.quiet) log << "wrote " << picture << '\n';
}

std::string extension_of(Format format) {
  switch (format) {
    case Format::json: return ".json";
    case Format::obj: return ".obj";
    case Format::xy: return ".xy";
    case Format::svg: return ".svg";
    case Format::geojson: return ".geojson";
  }
  return ".json";
}

/// Several inputs in one process (a process start costs several times a small input's run on
/// this kind of machine: docs/performance.md, thirty-fourth round). Each input's result goes to
/// FOLDER/STEM.EXT; every name is checked before the first run. An input that fails is reported
/// and skipped; the exit code then says so (2, or 1 if a failure was internal).
int reconstruct_many(const ReconstructArgs& a, const Options& options) {
  const std::string count = std::to_string(a.inputs.size()) + " INPUTs";
  for (const std::string& input : a.inputs)
    if (input == "-")
      throw InvalidInput("standard input ('-') can only be the one INPUT, not one of " + count);
  if (!a.render.empty())
    throw InvalidInput("--render draws one INPUT; with " + count +
                       ", write their results into a folder (-o FOLDER) and draw each with "
                       "'fitconnect render'");
  if (a.output == "-")
    throw InvalidInput("-o - writes one INPUT's result; with " + count +
                       ", -o names the folder for their results");
  namespace fs = std::filesystem;
  std::optional<Format> format;
  std::vector<std::string> outputs(a.inputs.size());
  if (!a.output.empty()) {
    std::error_code error;
    if (!fs::is_directory(a.output, error))
      throw InvalidInput(a.output + ": with " + count +
                         ", -o must name an existing folder, into which each INPUT's result is "
                         "written as STEM.json (or the --format's extension)");
    format = a.format.empty() ? Format::json : parse_format(a.format);
    std::map<fs::path, std::string> taken;
    for (std::size_t i = 0; i < a.inputs.size(); ++i) {
      const fs::path out = fs::path(a.output) / (fs::path(a.inputs[i]).stem().string() + extension_of(*format));
      const fs::path key = fs::weakly_canonical(out, error);
      if (const auto it = taken.find(key); it != taken.end())
        throw InvalidInput("the INPUTs " + it->second + " and " + a.inputs[i] + " would both be written to " +
                           out.string() + " (rename one, or run them separately)");
      taken.emplace(key, a.inputs[i]);
      outputs[i] = out.string();
    }
    for (const std::string& input : a.inputs)
      if (const auto it = taken.find(fs::weakly_canonical(input, error)); it != taken.end())
        throw InvalidInput("the result of " + it->second + " would overwrite the INPUT " + input +
                           " (choose another -o folder or --format)");
  }
  std::size_t failed = 0;
  bool internal = false;
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    try {
      reconstruct_one(a, options, a.inputs[i], outputs[i], format, true);
      continue;
    } catch (...) {
      if (options.progress) std::fprintf(stderr, "\r%*s\r", 40, "");
      internal |= report_exception(std::current_exception(), a.inputs[i]) == kExitInternal;
    }
    ++failed;
  }
  if (failed == 0) return kExitOk;
  if (failed == a.inputs.size())
    std::cerr << "fitconnect: all " << count << " failed\n";
  else
    std::cerr << "fitconnect: " << failed << " of " << count << " failed (the others' results are "
              << (format ? "written" : "above") << ")\n";
  return internal ? kExitInternal : kExitBadInput;
}

int run(const ReconstructArgs& a) {
  const Options options = make_options(a);
  if (a.inputs.size() > 1) return reconstruct_many(a, options);
  // Decide the output format before the (possibly long) run, so a typo fails at once.
  std::optional<Format> format;
  if (!a.output.empty())
    format = !a.format.empty() ? parse_format(a.format)
             : a.output == "-" ? Format::json
                               : format_from_path(a.output);
  DrawPicture draw;
#if FITCONNECT_CLI_RENDER
  if (!a.render.empty()) {  // checked before the run, like the output format
    image_format_from_path(a.render);
    load_renderer();  // a missing renderer fails before the run and before any output
    draw = [&a, picture = picture_options(a.picture, std::filesystem::path(a.inputs[0]).filename().string())](
               const std::vector<Point>& points, const Result& result) {
      draw_picture(a.render, points, result, picture);
    };
  }
#endif
  reconstruct_one(a, options, a.inputs[0], a.output, format, false, draw, a.render);
  return kExitOk;
}

}  // namespace

Action add_reconstruct_command(CLI::App& app) {
  auto args = std::make_shared<ReconstructArgs>();
  CLI::App* sub = app.add_subcommand(
      "reconstruct", "Reconstruct the curves through a set of unordered 2D points.");
  sub->footer(
      "Examples:\n"
      "  fitconnect reconstruct points.xy                   # print a summary of the curves\n"
      "  fitconnect reconstruct points.xy -o curves.json    # write them (format from the name)\n"
      "  fitconnect reconstruct scan.ply -o - --format obj  # OBJ to standard output\n"
      "  cat points.csv | fitconnect reconstruct - --method hnn-crust -o curves.svg\n"
      "  fitconnect reconstruct frames/*.xy -o results/       # one results/STEM.json per file\n"
      "Exit codes: 0 success, 2 bad usage, bad input or the --max-work limit reached (message on stderr), 1 internal error.");
  sub->add_option("INPUT", args->inputs,
                  "Point file: text (x y per line, separated by spaces, tabs or a comma; '#' "
                  "comments, blank lines and one header line skipped) or PLY (ascii or "
                  "binary_little_endian). '-' reads standard input. Several files are "
                  "reconstructed one after the other in one process (faster than one process "
                  "each): -o then names an existing folder, which gets STEM.json (or the "
                  "--format's extension) per file; a file that fails is reported and skipped.")
      ->required();
  auto* output = sub->add_option(
      "-o,--output", args->output,
      "Write the curves to this file, or '-' for standard output. The format follows the "
      "extension (.json .obj .xy .txt .svg .geojson) unless --format is given; '-' defaults to "
      "json. The file is written completely or not at all. Example: -o curves.svg");
  sub->add_option("--format", args->format,
                  "Output format: json, obj, xy, svg or geojson (overrides the extension). "
                  "Example: -o - --format geojson")
      ->needs(output);
  sub->add_option("--method", args->method,
                  "Algorithm: fitconnect (noisy input, open curves, outliers; the default) or "
                  "hnn-crust (noise-free dense samples only). Example: --method hnn-crust")
      ->check(CLI::IsMember({"fitconnect", "hnn-crust", "hnn_crust"}));
  sub->add_flag("--no-denoise", args->no_denoise,
                "Keep the input positions as curve vertices instead of moving them onto the "
                "blended fits.");
  sub->add_flag("--details", args->details,
                "JSON output: add a 'samples' array with every input point's class, curve, "
                "position, fitted circle and noise.");
  sub->add_flag("-q,--quiet", args->quiet, "Print nothing but errors.");
  sub->add_flag("--progress", args->progress,
                "Show the share of samples settled on standard error while running (default: "
                "only when standard error is a terminal).");
  sub->add_option("--max-points", args->max_points,
                  "Refuse inputs with more points than this (default 50000000). Example: "
                  "--max-points 1000000")
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-work", args->max_work,
                  "Stop with an error (exit 2, nothing written) once the fitted neighbourhoods add "
                  "up to more than this many points (the 'operations' count of the stats); 0 = no "
                  "limit (default). Bounds the time on inputs that are not curve samples, such as "
                  "grids or filled areas. Example: --max-work 1000000000");
  sub->add_option("--max-passes", args->max_passes,
                  "Stop the visit loop after this many passes and output what is settled (the "
                  "summary then says so; default 99999, REF's cap). With --ref-open-ends, open "
                  "curves need about one pass per sample. Example: --max-passes 200000")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--ref-open-ends", args->ref_open_ends,
               "Let open curve ends grow until their neighbourhood holds the whole input, as the "
               "authors' program does, instead of stopping them at 1,024 neighbours (the ends of "
               "noise-free curves at 8 times their neighbours' fits + 32) and clearing what blocks "
               "them (noise loops, termini out of reach), and let groups of outliers wait for each "
               "other. For comparisons with REF; the same result on the paper's data, much slower "
               "on large noisy inputs and on noise-free open curves.");
  sub->add_flag("--ref-outliers", args->ref_outliers,
               "Keep a point that lies far outside its own fitted circle (more than 10 times "
               "farther than the median of its 31 or more fitted neighbours), as the authors' "
               "program does, instead of removing it as an outlier: it may conform, link and cut "
               "the curve beside it, or grow into a curve of outliers; and let an isolated point "
               "(its nearest neighbour more than 4 times its neighbours' spacing away) become a "
               "sharp corner, which joins the ends of a gap in a curve through it, the end of an "
               "open curve, or a detour of a curve. For comparisons "
               "with REF; the same result on the paper's data, a quarter of a dense curve lost "
               "beside 1 % outliers.");
  sub->add_flag("--ref-end-fits", args->ref_end_fits,
               "Let a linked open curve end take a larger fit that conforms only by reaching over "
               "another stretch of curve (of 32 points or more, 4 of them more than 3 times as far "
               "off as the noise of its last conforming fit) or across a gap (its nearest fitted "
               "neighbour on one side more than 12 local spacings away), and keep the edges that "
               "cross empty space (more than 3 sample spacings from every sample) between the ends "
               "of separate curves, as the authors' program does: the end then links into that "
               "curve and cuts it (an open arc beside a closed curve is joined into it), and "
               "separate noisy strokes come out joined. For comparisons with REF; of the paper's "
               "29 files only bot.txt changes (43 vertices with it, 60 without; REF 62).");
  sub->add_flag("--ref-purges", args->ref_purges,
               "Let a fit that is not clean cut a clean stretch of curve (a fit of 6 points or more "
               "that none leaves by more than 1/1000 of its reach), as the authors' program does, "
               "let a linked point take such a fit, let a sharp corner beside such a stretch "
               "link to a run far away, settle the end of a noise-free curve only once its "
               "neighbourhood holds every sample, let a fit of noise-free samples of two curves "
               "conform (it links across the junction and removes the samples between), and let a "
               "point without links or an open end cut a noise-free curve its fit reaches. For "
               "comparisons with REF; the same result on the paper's data but Cup0 (131 vertices "
               "instead of 132, REF 136), but noise-free drawings with junctions are eaten from "
               "their ends where the ends grow far enough (with --ref-open-ends a T of 1,800 "
               "samples keeps 706 of them instead of 1,688).");
  sub->add_flag("--ref-blend", args->ref_blend,
               "Blend every vertex with every fit that covers it, as the authors' program does, "
               "instead of leaving out the fits of curve points that grew far past their "
               "neighbours' (more than 8 times their curve partners' fits + 16 points: open ends "
               "grown over the bends of an open curve) and, on noise-free stretches, fits that "
               "are not exact. For comparisons with REF; the same result on the paper's data but "
               "its noise-free sine (fig14a_features_0, whose vertices then move off their "
               "samples), and open curves are flattened towards those fits (a sine of 500 samples "
               "with noise 0.002: RMS error 0.0135 against its truth instead of 0.0007).");
  sub->add_option("--schedule", args->schedule,
                  "Visit order of the FitConnect loop: tiled (the default: REF's passes, made "
                  "tile by tile over spatial tiles of up to 8,192 points; the same result as "
                  "reference on inputs of up to 8,192 points; on larger ones the tiles are first "
                  "reconstructed on their own, in parallel, then their seams: faster, and the "
                  "same result for any --threads) or reference (REF's passes over all points in "
                  "input order, for comparisons with REF). Example: --schedule reference")
      ->check(CLI::IsMember({"tiled", "reference"}));
  sub->add_option("--threads", args->threads,
                  "Worker threads for the parallel stages; 0 = all cores (default). The result "
                  "does not depend on it.");
#if FITCONNECT_CLI_RENDER
  auto* render_opt = sub->add_option(
      "--render", args->render,
      "Also draw the result over the input: PNG, SVG or PDF by the extension (see 'fitconnect "
      "render --help' for the layers). Example: --render out.png --layers points,curves,fits,noise");
  add_picture_options(sub, args->picture);
  for (const char* name : {"--layers", "--size", "--color-by"}) sub->get_option(name)->needs(render_opt);
#endif
  return [args] { return run(*args); };
}

}  // namespace fitconnect::cli
