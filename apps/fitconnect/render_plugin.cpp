// fitconnect-render.so: the cairo renderer as a plugin of the CLI, loaded only when a picture is
// drawn (renderer.cpp). It exports nothing but its entry point, which lets no exception out
// (render_plugin.h says why).
#include "render_plugin.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <string_view>

#include "fitconnect/errors.h"

namespace {

void report(fitconnect::cli::RenderOutcome& outcome, fitconnect::cli::RenderOutcome::Kind kind,
            std::string_view message) noexcept {
  outcome.kind = kind;
  const std::size_t n = std::min(message.size(), sizeof outcome.message - 1);
  std::memcpy(outcome.message, message.data(), n);
  outcome.message[n] = '\0';
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void fitconnect_render_plugin_v2(
    const fitconnect::cli::RenderCall& call, fitconnect::cli::RenderOutcome& outcome) noexcept {
  using Kind = fitconnect::cli::RenderOutcome::Kind;
  try {
    fitconnect::render(call.path, call.input, call.result, call.options);
    outcome.kind = Kind::ok;
  } catch (const fitconnect::InvalidInput& e) {
    report(outcome, Kind::invalid_input, e.what());
  } catch (const fitconnect::IoError& e) {
    report(outcome, Kind::io_error, e.what());
  } catch (const std::exception& e) {
    report(outcome, Kind::internal_error, e.what());
  } catch (...) {
    report(outcome, Kind::internal_error, "the renderer failed with an unknown exception");
  }
}
