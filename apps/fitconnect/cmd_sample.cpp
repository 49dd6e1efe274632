// `fitconnect sample SHAPE [FILE] [options] -o points.xy [--truth truth.json]`: synthetic input
// with a known truth (issue 5).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "fitconnect/sample.h"

namespace fitconnect::cli {
namespace {

struct SampleArgs {
  std::string shape, file, output, truth;
  std::size_t count = 0;
  std::string spacing, noise = "0";
  double eps = 0, jitter = 0, outliers = 0;
  std::string noise_model = "paper", noise_profile = "uniform";
  std::uint64_t seed = 1;
  bool ordered = false, quiet = false;
  std::vector<double> center, semi_axes, size;
  double radius = 1.0, amplitude = 0.1, periods = 5.0, turns = 2.0;
};

int run(const SampleArgs& a) {
  ShapeSpec spec;
  spec.kind = parse_shape(a.shape);
  const bool needs_file = spec.kind == ShapeKind::svg || spec.kind == ShapeKind::polyline;
  if (needs_file && a.file.empty())
    throw InvalidInput("sample " + a.shape + " needs a FILE: fitconnect sample " + a.shape + " FILE -o points.xy");
  if (!needs_file && !a.file.empty()) throw InvalidInput("sample " + a.shape + " takes no FILE (got '" + a.file + "')");
  spec.file = a.file;
  if (a.center.size() == 2) spec.center = {a.center[0], a.center[1]};
  spec.radius = a.radius;
  if (a.semi_axes.size() == 2) spec.a = a.semi_axes[0], spec.b = a.semi_axes[1];
  if (a.size.size() == 2) spec.width = a.size[0], spec.height = a.size[1];
  spec.amplitude = a.amplitude, spec.periods = a.periods, spec.turns = a.turns;

  SampleOptions o;
  o.count = a.count;
  if (!a.spacing.empty()) o.spacing = parse_amount(a.spacing);
  o.eps = a.eps;
  o.jitter = a.jitter;
  o.noise = parse_amount(a.noise);
  o.noise_model = a.noise_model == "gauss" ? NoiseModel::gauss : NoiseModel::paper;
  o.noise_profile = a.noise_profile == "varying" ? NoiseProfile::varying : NoiseProfile::uniform;
  o.outliers = a.outliers;
  o.seed = a.seed;
  o.ordered = a.ordered;

  TruthFile t;
  t.shape = spec;
  t.truth = make_shape(spec);
  t.sampling = o;
  const SampleSet s = sample_truth(t.truth, o);
  t.points = s.points.size();
  t.outliers = s.outliers;
  // Points first, truth second: a truth file never describes points that were not written.
  write_points_xy(a.output, s.points);
  if (!a.truth.empty()) write_truth(a.truth, t);
  if (!a.quiet && a.output != "-")
    std::cerr << "sampled " << s.points.size() << " points (" << s.outliers << " outliers) from "
              << a.shape << " (" << t.truth.curves.size() << (t.truth.curves.size() == 1 ? " curve" : " curves")
              << ") into " << a.output << (a.truth.empty() ? "" : ", truth in " + a.truth) << "\n";
  return kExitOk;
}

}  // namespace

Action add_sample_command(CLI::App& app) {
  auto args = std::make_shared<SampleArgs>();
  CLI::App* sub = app.add_subcommand("sample", "Sample a shape with a known truth (for eval and benchmarks).");
  sub->footer(
      "Shapes: circle, ellipse, rectangle, rhombus, sine (amplitude growing along x, paper Fig. 17),\n"
      "spiral (open), svg FILE (every path), polyline FILE (a truth file written by this command).\n"
      "Examples:\n"
      "  fitconnect sample circle --count 100 --noise 0.5 --noise-profile varying -o c.xy --truth c.json\n"
      "  fitconnect sample svg drawing.svg --eps 0.3 --noise 1/3lfs -o d.xy --truth d.json\n"
      "  fitconnect sample ellipse --semi-axes 2 1 --spacing 0.01diag --outliers 0.1 -o e.xy\n"
      "Exit codes: 0 success, 2 bad usage or bad input (message on stderr), 1 internal error.");
  sub->add_option("SHAPE", args->shape, "circle, ellipse, rectangle, rhombus, sine, spiral, svg or polyline")
      ->required();
  sub->add_option("FILE", args->file, "The SVG file (svg) or truth file (polyline).");
  sub->add_option("-o,--output", args->output, "Write the points here ('x y' lines); '-' for stdout.")->required();
  sub->add_option("--truth", args->truth, "Also write the truth file (JSON) that eval scores against.");
  auto* count = sub->add_option("--count", args->count, "Number of samples, uniform in arc length (default 100).");
  auto* spacing = sub->add_option("--spacing", args->spacing,
                                  "Arc-length spacing at most this; absolute or relative (0.01diag).");
  auto* eps = sub->add_option("--eps", args->eps, "ε-sampling: neighbour distance <= eps * lfs.")
                  ->check(CLI::PositiveNumber);
  count->excludes(spacing)->excludes(eps);
  spacing->excludes(eps);
  sub->add_option("--jitter", args->jitter, "Move each sample along the curve by up to +-jitter/2 spacings (0..1).")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--noise", args->noise,
                  "Noise magnitude delta: absolute (0.05) or relative (0.01diag, 0.33lfs, 1/3lfs).");
  sub->add_option("--noise-model", args->noise_model,
                  "paper: uniform length in [0, delta] along a random direction (default); gauss: "
                  "sigma delta per coordinate.")
      ->check(CLI::IsMember({"paper", "gauss"}));
  sub->add_option("--noise-profile", args->noise_profile,
                  "uniform (default) or varying: 0 at top and bottom, delta at the sides (the paper's circles).")
      ->check(CLI::IsMember({"uniform", "varying"}));
  sub->add_option("--outliers", args->outliers, "Add this fraction of points uniform in the bounding box.")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", args->seed, "Random seed (default 1); same seed, same file everywhere.");
  sub->add_flag("--ordered", args->ordered, "Keep the points in curve order (default: shuffled).");
  sub->add_flag("-q,--quiet", args->quiet, "Print nothing but errors.");
  sub->add_option("--center", args->center, "Centre X Y of the analytic shapes (default 0 0).")->expected(2);
  sub->add_option("--radius", args->radius, "circle radius; spiral outer radius (default 1).");
  sub->add_option("--semi-axes", args->semi_axes, "ellipse semi-axes A B (default 1 0.5).")->expected(2);
  sub->add_option("--size", args->size, "rectangle sides / rhombus diagonals W H (default 2 1).")->expected(2);
  sub->add_option("--amplitude", args->amplitude, "sine: final amplitude (default 0.1).");
  sub->add_option("--periods", args->periods, "sine: periods over x in [-1, 1] (default 5).");
  sub->add_option("--turns", args->turns, "spiral: turns (default 2).");
  return [args] { return run(*args); };
}

}  // namespace fitconnect::cli
