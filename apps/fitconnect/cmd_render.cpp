// `fitconnect render`: draw a result JSON over its input points to PNG, SVG or PDF; plus the
// picture options that `reconstruct --render` shares.
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "fitconnect/io.h"
#include "fitconnect/render.h"
#include "picture.h"
#include "renderer.h"

namespace fitconnect::cli {
namespace {

struct RenderArgs {
  std::string result;
  std::string input;
  std::string output;
  std::string truth;
  PictureArgs picture;
  bool quiet = false;
};

Point json_point(const nlohmann::json& j, const std::string& where) {
  if (j.is_array() && j.size() >= 2 && j[0].is_number() && j[1].is_number())
    return {j[0].get<double>(), j[1].get<double>()};
  if (j.is_object() && j.contains("x") && j.contains("y") && j["x"].is_number() && j["y"].is_number())
    return {j["x"].get<double>(), j["y"].get<double>()};
  throw InvalidInput(where + ": a point must be [x, y] or {\"x\": .., \"y\": ..}");
}

}  // namespace

void add_picture_options(CLI::App* sub, PictureArgs& args) {
  sub->add_option("--layers", args.layers,
                  "Comma-separated layers to draw (the others are off): " + layer_names() +
                      ". Default: points,curves,features,truth,legend,caption. Example: "
                      "--layers points,curves,fits,noise");
  sub->add_option("--size", args.size, "Longer side of the picture in px (PNG) or pt (SVG, PDF); default 800.")
      ->check(CLI::Range(16, 20000));
  sub->add_option("--color-by", args.color_by,
                  "Colour curves one colour per curve ('curve', the default) or closed blue / open "
                  "orange ('closure').")
      ->check(CLI::IsMember({"curve", "closure"}));
}

RenderOptions picture_options(const PictureArgs& args, const std::string& caption) {
  RenderOptions o;
  if (!args.layers.empty()) o.layers = parse_layers(args.layers);
  o.size = args.size;
  o.coloring = args.color_by == "closure" ? CurveColoring::by_closure : CurveColoring::per_curve;
  o.caption = caption;
  return o;
}

void read_truth(const std::filesystem::path& path, RenderOptions& options) {
  std::ifstream in(path);
  if (!in) throw IoError(path.string() + ": cannot open the truth file");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InvalidInput(path.string() + ": not JSON: " + e.what());
  }
  const std::string name = path.string();
  // Accepted: {"polylines" | "curves" | "truth": [...]} or a bare array; each entry either a list
  // of points or {"points": [...], "closed": bool}.
  const nlohmann::json* list = &doc;
  if (doc.is_object()) {
    list = nullptr;
    for (const char* key : {"polylines", "curves", "truth"})
      if (doc.contains(key)) {
        list = &doc[key];
        break;
      }
    if (!list) throw InvalidInput(name + ": no \"polylines\" (or \"curves\") array");
  }
  if (!list->is_array()) throw InvalidInput(name + ": the polylines must be an array");
  for (std::size_t i = 0; i < list->size(); ++i) {
    const nlohmann::json& e = (*list)[i];
    const std::string where = name + ": polyline " + std::to_string(i);
    const nlohmann::json& pts = e.is_object() ? e.value("points", nlohmann::json()) : e;
    if (!pts.is_array()) throw InvalidInput(where + ": no points array");
    std::vector<Point> line;
    for (const nlohmann::json& p : pts) line.push_back(json_point(p, where));
    options.truth.push_back(std::move(line));
    options.truth_closed.push_back(e.is_object() && e.value("closed", false));
  }
}

Action add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand(
      "render", "Draw a reconstruction over its input points: PNG, SVG or PDF.");
  sub->footer(
      "Fit arcs span the vertex and its two curve neighbours (seen from the fit centre), extended\n"
      "by a quarter of that span on each side; noise bands are radius +- noise along them. Fits\n"
      "and noise need a result written with --details.\n"
      "Examples:\n"
      "  fitconnect reconstruct pts.xy --details -o r.json\n"
      "  fitconnect render r.json --input pts.xy                    # writes r.png\n"
      "  fitconnect render r.json --input pts.xy -o r.svg --layers points,curves,fits,noise\n"
      "  fitconnect render r.json --input pts.xy --truth truth.json -o r.pdf\n"
      "Exit codes: 0 success, 2 bad usage or bad input (message on stderr), 1 internal error.");
  sub->add_option("RESULT", args->result, "Result JSON written by 'fitconnect reconstruct -o X.json'.")
      ->required();
  sub->add_option("--input", args->input, "The point file the result was computed from.")->required();
  sub->add_option("-o,--output", args->output,
                  "Picture file; the format follows the extension (.png .svg .pdf). Default: "
                  "RESULT with the extension .png. Written completely or not at all.");
  sub->add_option("--truth", args->truth,
                  "Ground-truth polylines to draw (dashed green): JSON {\"polylines\": [{\"points\": "
                  "[[x, y], ...], \"closed\": true}, ...]}, as written by 'fitconnect sample --truth'.");
  add_picture_options(sub, args->picture);
  sub->add_flag("-q,--quiet", args->quiet, "Print nothing but errors.");
  return [args] {
    const RenderArgs& a = *args;
    std::filesystem::path out = a.output;
    if (out.empty()) out = std::filesystem::path(a.result).replace_extension(".png");
    image_format_from_path(out);  // an unknown extension fails before any reading
    load_renderer();              // and so does a missing renderer
    RenderOptions options = picture_options(a.picture, std::filesystem::path(a.input).filename().string());
    if (!a.truth.empty()) read_truth(a.truth, options);
    const std::vector<Point> points = read_points(a.input);
    const Result result = read_result_json(a.result);
    draw_picture(out, points, result, options);
    if (!a.quiet) std::cout << "wrote " << out.string() << '\n';
    return kExitOk;
  };
}

}  // namespace fitconnect::cli
