// The renderer's options and names, without cairo: what a program needs to check a picture's
// options before it draws (the CLI, which loads the cairo part only to draw: apps/fitconnect).
#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <string>

#include "fitconnect/errors.h"
#include "fitconnect/render.h"

namespace fitconnect {
namespace {

std::string lower(std::string t) {
  for (char& ch : t) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return t;
}

}  // namespace

ImageFormat image_format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".png") return ImageFormat::png;
  if (ext == ".svg") return ImageFormat::svg;
  if (ext == ".pdf") return ImageFormat::pdf;
  throw InvalidInput(path.string() + ": unknown picture extension '" + ext +
                     "' (use .png, .svg or .pdf)");
}

namespace {
struct LayerName {
  const char* name;
  bool Layers::*field;
};
constexpr std::array<LayerName, 9> kLayerNames{{{"points", &Layers::points},
                                                {"curves", &Layers::curves},
                                                {"vertices", &Layers::vertices},
                                                {"fits", &Layers::fits},
                                                {"noise", &Layers::noise},
                                                {"features", &Layers::features},
                                                {"truth", &Layers::truth},
                                                {"legend", &Layers::legend},
                                                {"caption", &Layers::caption}}};
}  // namespace

Layers parse_layers(const std::string& text) {
  Layers out;
  for (const LayerName& l : kLayerNames) out.*l.field = false;
  std::stringstream in(text);
  std::string item;
  bool any = false;
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : lower(item.substr(b, e - b + 1));
    if (item.empty()) continue;
    any = true;
    if (item == "all") {
      for (const LayerName& l : kLayerNames) out.*l.field = true;
      continue;
    }
    if (item == "default") {
      const Layers d;
      for (const LayerName& l : kLayerNames) out.*l.field = out.*l.field || d.*l.field;
      continue;
    }
    const auto it = std::find_if(kLayerNames.begin(), kLayerNames.end(),
                                 [&](const LayerName& l) { return item == l.name; });
    if (it == kLayerNames.end())
      throw InvalidInput("unknown layer '" + item + "' (layers: " + layer_names() + ")");
    out.*it->field = true;
  }
  if (!any) throw InvalidInput("empty layer list (layers: " + layer_names() + ")");
  return out;
}

std::string layer_names() {
  std::string t;
  for (const LayerName& l : kLayerNames) {
    if (!t.empty()) t += ',';
    t += l.name;
  }
  return t + ",all,default";
}

}  // namespace fitconnect
