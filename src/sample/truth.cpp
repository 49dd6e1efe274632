// The truth file (JSON) and the points writer. Both write to a temporary file in the target folder
// and rename it, so a file is written completely or not at all.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fitconnect/sample.h"

namespace fitconnect {
namespace {

using nlohmann::json;

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) throw IoError("-: write error on stdout");
    return;
  }
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw IoError(path.string() + ": folder does not exist");
  const std::filesystem::path tmp = path.string() + ".tmp-fitconnect";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path.string() + ": cannot create file");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      throw IoError(path.string() + ": write error");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError(path.string() + ": cannot rename temporary file: " + ec.message());
  }
}

const char* to_string(NoiseModel m) { return m == NoiseModel::paper ? "paper" : "gauss"; }
const char* to_string(NoiseProfile p) { return p == NoiseProfile::uniform ? "uniform" : "varying"; }

json point_json(Point p) { return json::array({p.x, p.y}); }

}  // namespace

std::string to_json(const TruthFile& t) {
  json j;
  j["format"] = "fitconnect-truth";
  j["version"] = 1;
  const ShapeSpec& s = t.shape;
  j["shape"] = {{"kind", to_string(s.kind)}, {"center", point_json(s.center)}, {"radius", s.radius},
                {"a", s.a}, {"b", s.b}, {"width", s.width}, {"height", s.height},
                {"amplitude", s.amplitude}, {"periods", s.periods}, {"turns", s.turns},
                {"file", s.file.string()}};
  const SampleOptions& o = t.sampling;
  j["sampling"] = {{"count", o.count}, {"spacing", to_string(o.spacing)}, {"eps", o.eps}, {"jitter", o.jitter},
                   {"noise", to_string(o.noise)}, {"noise_model", to_string(o.noise_model)},
                   {"noise_profile", to_string(o.noise_profile)}, {"outliers", o.outliers},
                   {"seed", o.seed}, {"ordered", o.ordered}};
  j["points"] = t.points;
  j["outliers"] = t.outliers;
  if (t.truth.is_circle)
    j["circle"] = {{"center", point_json(t.truth.circle_center)}, {"radius", t.truth.circle_radius}};
  json curves = json::array();
  for (const Polyline& l : t.truth.curves) {
    json pts = json::array();
    for (Point p : l.points) pts.push_back(point_json(p));
    curves.push_back({{"closed", l.closed}, {"points", std::move(pts)}});
  }
  j["curves"] = std::move(curves);
  return j.dump() + "\n";
}

void write_truth(const std::filesystem::path& path, const TruthFile& truth) {
  write_atomically(path, to_json(truth));
}

TruthFile read_truth(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(name + ": cannot open truth file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InvalidInput(name + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "fitconnect-truth")
    throw InvalidInput(name + ": not a fitconnect truth file (\"format\": \"fitconnect-truth\" missing)");
  TruthFile t;
  try {
    auto pt = [](const json& a) { return Point{a.at(0).get<double>(), a.at(1).get<double>()}; };
    if (j.contains("shape")) {
      const json& s = j["shape"];
      t.shape.kind = parse_shape(s.value("kind", "polyline"));
      if (s.contains("center")) t.shape.center = pt(s["center"]);
      t.shape.radius = s.value("radius", t.shape.radius);
      t.shape.a = s.value("a", t.shape.a);
      t.shape.b = s.value("b", t.shape.b);
      t.shape.width = s.value("width", t.shape.width);
      t.shape.height = s.value("height", t.shape.height);
      t.shape.amplitude = s.value("amplitude", t.shape.amplitude);
      t.shape.periods = s.value("periods", t.shape.periods);
      t.shape.turns = s.value("turns", t.shape.turns);
      t.shape.file = s.value("file", std::string());
    }
    if (j.contains("sampling")) {
      const json& o = j["sampling"];
      SampleOptions& so = t.sampling;
      so.count = o.value("count", std::size_t{0});
      so.spacing = parse_amount(o.value("spacing", std::string("0")));
      so.eps = o.value("eps", 0.0);
      so.jitter = o.value("jitter", 0.0);
      so.noise = parse_amount(o.value("noise", std::string("0")));
      so.noise_model = o.value("noise_model", std::string("paper")) == "gauss" ? NoiseModel::gauss : NoiseModel::paper;
      so.noise_profile = o.value("noise_profile", std::string("uniform")) == "varying" ? NoiseProfile::varying : NoiseProfile::uniform;
      so.outliers = o.value("outliers", 0.0);
      so.seed = o.value("seed", std::uint64_t{1});
      so.ordered = o.value("ordered", false);
    }
    t.points = j.value("points", std::size_t{0});
    t.outliers = j.value("outliers", std::size_t{0});
    if (j.contains("circle")) {
      t.truth.is_circle = true;
      t.truth.circle_center = pt(j["circle"].at("center"));
      t.truth.circle_radius = j["circle"].at("radius").get<double>();
    }
    const json& curves = j.at("curves");
    for (std::size_t k = 0; k < curves.size(); ++k) {
      Polyline l;
      l.closed = curves[k].at("closed").get<bool>();
      for (const json& p : curves[k].at("points")) {
        l.points.push_back(pt(p));
        if (!std::isfinite(l.points.back().x) || !std::isfinite(l.points.back().y))
          throw InvalidInput(name + ": curve " + std::to_string(k) + " has a non-finite coordinate");
      }
      if (l.points.size() < 2) throw InvalidInput(name + ": curve " + std::to_string(k) + " has fewer than 2 points");
      t.truth.curves.push_back(std::move(l));
    }
  } catch (const json::exception& e) {
    throw InvalidInput(name + ": malformed truth file: " + e.what());
  }
  if (t.truth.curves.empty()) throw InvalidInput(name + ": the truth file has no curve");
  return t;
}

void write_points_xy(const std::filesystem::path& path, std::span<const Point> points) {
  std::string text;
  text.reserve(points.size() * 40);
  char buf[80];
  for (Point p : points) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g\n", p.x, p.y);
    text += buf;
  }
  write_atomically(path, text);
}

}  // namespace fitconnect
