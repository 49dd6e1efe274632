// Result writers (OBJ, XY blocks, SVG, GeoJSON; JSON in result_json.cpp) and the all-or-nothing
// file write: the bytes go to a temporary file in the target folder, which is then renamed over
// the target, so a reader never sees a half-written file.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "fitconnect/fitconnect.h"
#include "fitconnect/io.h"

namespace fitconnect {
namespace {

/// The shortest text that parses back to exactly d (std::to_chars round-trip guarantee).
std::string num(double d) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, d);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

/// Pixel coordinates: three decimals are far below a pixel and keep SVG files small.
std::string px(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", d);
  return buf;
}

void write_obj(std::ostream& out, const Result& r) {
  out << "# fitconnect " << version() << ": " << r.curves.size() << " curves\n";
  std::size_t base = 1;  // OBJ vertex numbers start at 1
  for (std::size_t c = 0; c < r.curves.size(); ++c) {
    const Curve& curve = r.curves[c];
    out << "o curve" << c << (curve.closed ? " # closed" : " # open") << '\n';
    for (const Point& p : curve.points) out << "v " << num(p.x) << ' ' << num(p.y) << " 0\n";
    out << 'l';
    for (std::size_t k = 0; k < curve.points.size(); ++k) out << ' ' << base + k;
    if (curve.closed && !curve.points.empty()) out << ' ' << base;
    out << '\n';
    base += curve.points.size();
  }
}

void write_xy(std::ostream& out, const Result& r) {
  for (std::size_t c = 0; c < r.curves.size(); ++c) {
    const Curve& curve = r.curves[c];
    if (c > 0) out << '\n';
    out << "# curve " << c << ": " << (curve.closed ? "closed" : "open") << ", "
        << curve.points.size() << " vertices\n";
    for (const Point& p : curve.points) out << num(p.x) << ' ' << num(p.y) << '\n';
  }
}

void write_geojson(std::ostream& out, const Result& r) {
  using Json = nlohmann::ordered_json;
  Json features = Json::array();
  for (std::size_t c = 0; c < r.curves.size(); ++c) {
    const Curve& curve = r.curves[c];
    Json coords = Json::array();
    for (const Point& p : curve.points) coords.push_back({p.x, p.y});
    if (curve.closed && !curve.points.empty()) coords.push_back(coords.front());
    features.push_back(Json{
        {"type", "Feature"},
        {"properties", {{"curve", c}, {"closed", curve.closed}, {"vertices", curve.points.size()}}},
        {"geometry", {{"type", "LineString"}, {"coordinates", std::move(coords)}}}});
  }
  out << Json{{"type", "FeatureCollection"}, {"features", std::move(features)}}.dump() << '\n';
}

void write_svg(std::ostream& out, const Result& r, std::span<const Point> input) {
  constexpr double kBox = 800.0, kMargin = 10.0;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  auto extend = [&](const Point& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  };
  for (const Point& p : input) extend(p);
  for (const Curve& c : r.curves)
    for (const Point& p : c.points) extend(p);
  if (!(x0 <= x1)) x0 = x1 = y0 = y1 = 0;  // nothing to draw
  const double extent = std::max(x1 - x0, y1 - y0);
  const double s = extent > 0 ? (kBox - 2 * kMargin) / extent : 1.0;
  const double width = (x1 - x0) * s + 2 * kMargin, height = (y1 - y0) * s + 2 * kMargin;
  // y up: SVG's y axis points down, so flip.
  auto X = [&](const Point& p) { return px(kMargin + (p.x - x0) * s); };
  auto Y = [&](const Point& p) { return px(kMargin + (y1 - p.y) * s); };
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << px(width) << "\" height=\""
      << px(height) << "\" viewBox=\"0 0 " << px(width) << ' ' << px(height) << "\">\n"
      << "<title>fitconnect: " << r.curves.size() << " curves from " << input.size()
      << " points</title>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<g fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" stroke-linejoin=\"round\">\n";
  for (std::size_t c = 0; c < r.curves.size(); ++c) {
    const Curve& curve = r.curves[c];
    out << "<polyline class=\"" << (curve.closed ? "closed" : "open") << "\" points=\"";
    for (std::size_t k = 0; k < curve.points.size(); ++k)
      out << (k ? " " : "") << X(curve.points[k]) << ',' << Y(curve.points[k]);
    if (curve.closed && !curve.points.empty())
      out << ' ' << X(curve.points[0]) << ',' << Y(curve.points[0]);
    out << "\"/>\n";
  }
  out << "</g>\n<g stroke=\"none\">\n";
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (!std::isfinite(input[i].x) || !std::isfinite(input[i].y)) continue;
    const bool removed = i < r.samples.size() && r.samples[i].kind == SampleClass::removed;
    out << "<circle cx=\"" << X(input[i]) << "\" cy=\"" << Y(input[i]) << "\" r=\"2\" fill=\""
        << (removed ? "#d62728" : "#333333") << "\"/>\n";
  }
  out << "</g>\n</svg>\n";
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

Format parse_format(const std::string& name) {
  const std::string n = lower(name);
  if (n == "json") return Format::json;
  if (n == "obj") return Format::obj;
  if (n == "xy" || n == "txt") return Format::xy;
  if (n == "svg") return Format::svg;
  if (n == "geojson") return Format::geojson;
  throw InvalidInput("unknown output format '" + name +
                     "' (expected json, obj, xy, svg or geojson)");
}

Format format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext.size() > 1) {
    try {
      return parse_format(ext.substr(1));
    } catch (const InvalidInput&) {
    }
  }
  throw InvalidInput("cannot tell the output format from '" + path.string() +
                     "' (use a .json .obj .xy .txt .svg .geojson name, or --format)");
}

void write_result(std::ostream& out, const Result& result, std::span<const Point> input,
                  Format format, const WriteOptions& options) {
  switch (format) {
    case Format::json:
      out << to_json(result, options);
      break;
    case Format::obj:
      write_obj(out, result);
      break;
    case Format::xy:
      write_xy(out, result);
      break;
    case Format::svg:
      write_svg(out, result, input);
      break;
    case Format::geojson:
      write_geojson(out, result);
      break;
  }
  out.flush();
  if (!out) throw IoError("write failed");
}

void write_result(const std::filesystem::path& path, const Result& result,
                  std::span<const Point> input, Format format, const WriteOptions& options) {
  namespace fs = std::filesystem;
  if (path == "-") {
    try {
      write_result(std::cout, result, input, format, options);
    } catch (const IoError&) {
      throw IoError("<stdout>: write failed");
    }
    return;
  }
  const std::string name = path.string();
  if (path.filename().empty()) throw IoError(name + ": not a file name");
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw IoError(name + ": cannot write: folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(path, ec)) throw IoError(name + ": cannot write: it is a folder");

  // Render first, so a failure while formatting leaves no file at all.
  std::ostringstream buffer;
  write_result(buffer, result, input, format, options);
  const std::string bytes = std::move(buffer).str();

  static std::atomic<unsigned> counter{0};
  std::string tmp_name = ".";  // appended piecewise: GCC 12 warns falsely on "." + string
  tmp_name += path.filename().string();
  tmp_name += ".tmp";
  tmp_name += std::to_string(std::random_device{}());
  tmp_name += '-';
  tmp_name += std::to_string(counter++);
  const fs::path tmp = folder / tmp_name;
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw IoError(name + ": cannot create a file in '" + folder.string() + "'");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) {
      fs::remove(tmp, ec);
      throw IoError(name + ": write failed (disk full?)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw IoError(name + ": cannot replace the file (" + ec.message() + ")");
  }
}

}  // namespace fitconnect
