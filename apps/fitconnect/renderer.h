// Pictures from the CLI. The cairo renderer is a plugin, fitconnect-render.so, loaded on first use:
// linked into the program, cairo and the 20 libraries it needs were loaded by every run, pictures
// or not, and starting the program took 14-18 ms instead of 4 (docs/performance.md, seventeenth
// round).
#pragma once

#include <filesystem>
#include <span>

#include "fitconnect/render.h"
#include "fitconnect/types.h"

namespace fitconnect::cli {

/// Loads the renderer plugin now (once; later calls return at once), so that a missing plugin
/// fails before any work. Looks at $FITCONNECT_RENDER_PLUGIN if set, else beside the program,
/// else in the installed plugin folder. Throws IoError naming every place it tried and why.
void load_renderer();

/// fitconnect::render() through the plugin (loading it first if needed).
void draw_picture(const std::filesystem::path& path, std::span<const Point> input,
                  const Result& result, const RenderOptions& options);

}  // namespace fitconnect::cli
