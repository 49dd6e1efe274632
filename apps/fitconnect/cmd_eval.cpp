// `fitconnect eval RESULT --truth TRUTH [--json] [--tolerance T]`: score a reconstruction against
// a truth file written by `fitconnect sample` (issue 5). Exit code 0 whatever the score.
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "fitconnect/io.h"
#include "fitconnect/metrics.h"
#include "fitconnect/sample.h"

namespace fitconnect::cli {
namespace {

struct EvalArgs {
  std::string result, truth;
  bool json = false;
  double tolerance = 0, tolerance_fraction = 0.01, step = 0;
};

int run(const EvalArgs& a) {
  const TruthFile truth = read_truth(a.truth);
  const Result result = read_result_json(a.result);
  EvalOptions o;
  o.tolerance = a.tolerance;
  o.tolerance_fraction = a.tolerance_fraction;
  o.step = a.step;
  const Evaluation ev = evaluate(result, truth.truth.curves, o);
  if (a.json) {
    std::cout << to_json(ev);
    return kExitOk;
  }
  std::cout << to_text(ev);
  if (truth.truth.is_circle) {
    // The paper's Table 2 output measure (edges sampled every 0.01 radius units).
    const double r = truth.truth.circle_radius;
    const ErrorStats t2 = curve_circle_error(result.curves, truth.truth.circle_center, r, kTable2Step * r);
    std::cout << "Table 2 (circle):  max " << t2.max << "  mean " << t2.mean << "  rms " << t2.rms
              << "  (exact max " << curve_circle_exact_max(result.curves, truth.truth.circle_center, r) << ")\n";
  }
  return kExitOk;
}

}  // namespace

Action add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand("eval", "Score a reconstruction against a truth file from 'fitconnect sample'.");
  sub->footer(
      "Example:\n"
      "  fitconnect sample circle --noise 0.25 -o c.xy --truth c.json\n"
      "  fitconnect reconstruct c.xy -o c_out.json\n"
      "  fitconnect eval c_out.json --truth c.json\n"
      "Exit code 0 whatever the score; 2 for bad usage or unreadable files.");
  sub->add_option("RESULT", args->result, "The JSON that 'fitconnect reconstruct -o FILE.json' wrote.")->required();
  sub->add_option("--truth", args->truth, "The truth file ('fitconnect sample ... --truth FILE').")->required();
  sub->add_flag("--json", args->json, "Print the evaluation as JSON.");
  sub->add_option("--tolerance", args->tolerance,
                  "Agreement distance for coverage, precision and matching (default: "
                  "--tolerance-fraction times the truth's bounding-box diagonal).")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tolerance-fraction", args->tolerance_fraction,
                  "Tolerance as a fraction of the truth's bounding-box diagonal (default 0.01).")
      ->check(CLI::PositiveNumber);
  sub->add_option("--step", args->step, "Sampling step along curves (default: tolerance / 4).")
      ->check(CLI::PositiveNumber);
  return [args] { return run(*args); };
}

}  // namespace fitconnect::cli
