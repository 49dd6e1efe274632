#include "renderer.h"

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

#include "fitconnect/errors.h"
#include "render_plugin.h"

#ifndef FITCONNECT_PLUGIN_DIR
#define FITCONNECT_PLUGIN_DIR "../lib/fitconnect"
#endif

namespace fitconnect::cli {
namespace {

RenderPluginEntry entry = nullptr;

std::vector<std::filesystem::path> plugin_candidates() {
  if (const char* path = std::getenv("FITCONNECT_RENDER_PLUGIN"); path != nullptr && *path != '\0')
    return {path};
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  const std::filesystem::path dir = error ? std::filesystem::path(".") : exe.parent_path();
  return {dir / kRenderPluginFile, (dir / FITCONNECT_PLUGIN_DIR / kRenderPluginFile).lexically_normal()};
}

}  // namespace

void load_renderer() {
  if (entry != nullptr) return;
  std::string tried;
  for (const std::filesystem::path& candidate : plugin_candidates()) {
    // RTLD_LOCAL: the plugin's copies of the library stay its own.
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      tried += "\n  " + candidate.string() + ": " + (why ? why : "cannot be loaded");
      continue;
    }
    void* symbol = dlsym(handle, kRenderPluginEntry);
    if (symbol == nullptr) {
      tried += "\n  " + candidate.string() + ": no " + kRenderPluginEntry + " (another version?)";
      dlclose(handle);
      continue;
    }
    entry = reinterpret_cast<RenderPluginEntry>(symbol);  // the handle stays open to the end
    return;
  }
  throw IoError(std::string("pictures need the renderer plugin ") + kRenderPluginFile +
                ", which could not be loaded (set FITCONNECT_RENDER_PLUGIN to its path):" + tried);
}

void draw_picture(const std::filesystem::path& path, std::span<const Point> input,
                  const Result& result, const RenderOptions& options) {
  load_renderer();
  RenderOutcome outcome;
  entry(RenderCall{path, input, result, options}, outcome);
  // The plugin's exception, thrown again on this side of the boundary (render_plugin.h).
  switch (outcome.kind) {
    case RenderOutcome::ok: return;
    case RenderOutcome::invalid_input: throw InvalidInput(outcome.message);
    case RenderOutcome::io_error: throw IoError(outcome.message);
    case RenderOutcome::internal_error: break;
  }
  throw InternalError(outcome.message);
}

}  // namespace fitconnect::cli
