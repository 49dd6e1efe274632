// The interface between the CLI and its renderer plugin (fitconnect-render.so, render_plugin.cpp):
// one entry point, looked up by name, taking the arguments of fitconnect::render(). Both sides are
// built together from this tree, so they share these types; the version in the symbol's name
// changes whenever RenderCall does.
#pragma once

#include <filesystem>
#include <span>

#include "fitconnect/render.h"
#include "fitconnect/types.h"

namespace fitconnect::cli {

struct RenderCall {
  const std::filesystem::path& path;
  std::span<const Point> input;
  const Result& result;
  const RenderOptions& options;
};

/// The plugin's entry point: fitconnect::render(call.path, call.input, call.result,
/// call.options); its exceptions (InvalidInput, IoError, InternalError) reach the caller.
using RenderPluginEntry = void (*)(const RenderCall& call);
inline constexpr const char* kRenderPluginEntry = "fitconnect_render_plugin_v1";
/// The plugin's file name, beside the program in a build tree, or in FITCONNECT_PLUGIN_DIR
/// (relative to the program's folder) once installed.
inline constexpr const char* kRenderPluginFile = "fitconnect-render.so";

}  // namespace fitconnect::cli
