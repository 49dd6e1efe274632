// The interface between the CLI and its renderer plugin (fitconnect-render.so, render_plugin.cpp):
// one entry point, looked up by name, taking the arguments of fitconnect::render(). Both sides are
// built together from this tree, so they share these types; the version in the symbol's name
// changes whenever RenderCall or RenderOutcome does.
//
// No exception crosses this boundary. The program carries its own copy of the C++ runtime
// (linked with -static-libstdc++, which saves every run the loading of libstdc++.so), the plugin
// uses the shared one, and an exception thrown by one copy and caught by the other aborts the
// process. So the plugin catches everything and reports it here, and the program throws again.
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

/// How the drawing ended: `ok`, or the kind of exception fitconnect::render() threw and its
/// message (plain bytes, so that neither side frees what the other allocated).
struct RenderOutcome {
  enum Kind : int { ok, invalid_input, io_error, internal_error };
  Kind kind = ok;
  char message[4096] = {};
};

/// The plugin's entry point: fitconnect::render(call.path, call.input, call.result,
/// call.options), with what it throws (InvalidInput, IoError, anything else) in `outcome`.
using RenderPluginEntry = void (*)(const RenderCall& call, RenderOutcome& outcome) noexcept;
inline constexpr const char* kRenderPluginEntry = "fitconnect_render_plugin_v2";
/// The plugin's file name, beside the program in a build tree, or in FITCONNECT_PLUGIN_DIR
/// (relative to the program's folder) once installed.
inline constexpr const char* kRenderPluginFile = "fitconnect-render.so";

}  // namespace fitconnect::cli
