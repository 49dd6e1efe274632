// fitconnect-render.so: the cairo renderer as a plugin of the CLI, loaded only when a picture is
// drawn (renderer.cpp). It exports nothing but its entry point.
#include "render_plugin.h"

extern "C" __attribute__((visibility("default"))) void fitconnect_render_plugin_v1(
    const fitconnect::cli::RenderCall& call) {
  fitconnect::render(call.path, call.input, call.result, call.options);
}
