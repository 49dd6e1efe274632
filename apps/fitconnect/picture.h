// The picture options shared by `fitconnect render` and `fitconnect reconstruct --render`
// (implemented in cmd_render.cpp; only built with FITCONNECT_BUILD_RENDER).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "fitconnect/render.h"

namespace fitconnect::cli {

/// The command-line form of RenderOptions.
struct PictureArgs {
  std::string layers;  ///< empty = the default layers
  int size = 800;
  std::string color_by = "curve";
};

/// Adds --layers, --size and --color-by to a subcommand.
void add_picture_options(CLI::App* sub, PictureArgs& args);
/// RenderOptions from the parsed options (throws InvalidInput for an unknown layer).
RenderOptions picture_options(const PictureArgs& args, const std::string& caption);
/// Adds the ground-truth polylines of a truth JSON file to `options`.
void read_truth(const std::filesystem::path& path, RenderOptions& options);

}  // namespace fitconnect::cli
