// The result JSON (schema in docs/formats.md): writing it and reading it back. Keys are written in
// schema order (ordered_json) and doubles with nlohmann's shortest round-trip representation, so
// the same result always gives the same bytes and reading them back gives the same doubles.
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>

#include "fitconnect/io.h"

namespace fitconnect {
namespace {

using Json = nlohmann::ordered_json;

Json point_json(Point p) { return Json::array({p.x, p.y}); }

Json index_or_null(std::uint32_t i) { return i == Sample::none ? Json(nullptr) : Json(i); }

Json sample_json(const Sample& s) {
  Json j;
  j["class"] = to_string(s.kind);
  j["curve"] = index_or_null(s.curve);
  j["position"] = point_json(s.position);
  if (s.has_fit) {
    Json fit;
    fit["center"] = point_json(s.fit_center);
    fit["radius"] = s.fit_radius;
    fit["line"] = s.fit_is_line;
    fit["normal"] = point_json(s.normal);
    j["fit"] = std::move(fit);
  } else {
    j["fit"] = nullptr;
  }
  j["noise"] = s.noise;
  j["rms"] = s.rms_residual;
  j["duplicate_of"] = index_or_null(s.duplicate_of);
  return j;
}

// ---- reading: every access checked, so a hand-edited file gives a message, not a crash.

[[noreturn]] void bad(const std::string& name, const std::string& where, const std::string& why) {
  throw InvalidInput(name + ": " + where + ": " + why);
}

const Json& member(const Json& obj, const char* key, const std::string& name,
                   const std::string& where) {
  if (!obj.is_object()) bad(name, where, "expected an object");
  const auto it = obj.find(key);
  if (it == obj.end()) bad(name, where, std::string("missing \"") + key + "\"");
  return *it;
}

double number(const Json& j, const std::string& name, const std::string& where) {
  // The writer turns a non-finite double into null (JSON has no NaN); read it back as NaN.
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!j.is_number()) bad(name, where, "expected a number");
  return j.get<double>();
}

std::uint64_t count(const Json& j, const std::string& name, const std::string& where) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0))
    bad(name, where, "expected a non-negative integer");
  return j.get<std::uint64_t>();
}

std::uint32_t index(const Json& j, std::uint64_t n, const std::string& name,
                    const std::string& where) {
  const std::uint64_t i = count(j, name, where);
  if (i >= n)
    bad(name, where,
        "index " + std::to_string(i) + " out of range (input_count " + std::to_string(n) + ")");
  return static_cast<std::uint32_t>(i);
}

std::uint32_t index_or_none(const Json& j, std::uint64_t n, const std::string& name,
                            const std::string& where) {
  return j.is_null() ? Sample::none : index(j, n, name, where);
}

bool boolean(const Json& j, const std::string& name, const std::string& where) {
  if (!j.is_boolean()) bad(name, where, "expected true or false");
  return j.get<bool>();
}

Point point(const Json& j, const std::string& name, const std::string& where) {
  if (!j.is_array() || j.size() != 2) bad(name, where, "expected [x, y]");
  return {number(j[0], name, where), number(j[1], name, where)};
}

const Json& array(const Json& j, const std::string& name, const std::string& where) {
  if (!j.is_array()) bad(name, where, "expected an array");
  return j;
}

SampleClass sample_class(const Json& j, const std::string& name, const std::string& where) {
  if (j.is_string()) {
    const auto s = j.get<std::string>();
    for (SampleClass k :
         {SampleClass::curve, SampleClass::terminus, SampleClass::corner, SampleClass::removed})
      if (to_string(k) == s) return k;
  }
  bad(name, where, "expected \"curve\", \"terminus\", \"corner\" or \"removed\"");
}

Result parse_result_json(std::string_view text, const std::string& name);

}  // namespace

std::string to_json(const Result& result, const WriteOptions& options) {
  Json doc;
  doc["format"] = "fitconnect";
  doc["version"] = 1;
  doc["input_count"] = result.samples.size();
  Json curves = Json::array();
  for (const Curve& c : result.curves) {
    Json jc;
    jc["closed"] = c.closed;
    jc["indices"] = c.indices;
    Json pts = Json::array();
    for (const Point& p : c.points) pts.push_back(point_json(p));
    jc["points"] = std::move(pts);
    jc["noise"] = Json{{"max", c.noise.max}, {"mean", c.noise.mean}, {"rms", c.noise.rms}};
    curves.push_back(std::move(jc));
  }
  doc["curves"] = std::move(curves);
  doc["removed"] = result.removed();
  const Stats& s = result.stats;
  doc["stats"] = Json{{"method", s.method},
                      {"seconds", s.seconds},
                      {"passes", s.passes},
                      {"visits", s.visits},
                      {"fits", s.fits},
                      {"operations", s.operations},
                      {"largest_neighbourhood", s.largest_neighbourhood},
                      {"tiles", s.tiles},
                      {"pass_cap_hit", s.pass_cap_hit},
                      {"duplicates", s.duplicates},
                      {"threads", s.threads},
                      {"phases", Json{{"prepare", s.phases.prepare},
                                      {"neighbours", s.phases.neighbours},
                                      {"connect", s.phases.connect},
                                      {"denoise", s.phases.denoise},
                                      {"output", s.phases.output}}}};
  if (options.details) {
    Json samples = Json::array();
    for (const Sample& smp : result.samples) samples.push_back(sample_json(smp));
    doc["samples"] = std::move(samples);
  }
  return doc.dump() + "\n";
}

namespace {

Result parse_result_json(std::string_view text, const std::string& name) {
  Json doc;
  try {
    doc = Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for e.g. 9e5554
    throw InvalidInput(name + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object()) bad(name, "document", "expected a JSON object");
  const Json& format = member(doc, "format", name, "document");
  if (format != "fitconnect") bad(name, "\"format\"", "expected \"fitconnect\"");
  if (count(member(doc, "version", name, "document"), name, "\"version\"") != 1)
    bad(name, "\"version\"", "unsupported version (this reader knows version 1)");
  const std::uint64_t n =
      count(member(doc, "input_count", name, "document"), name, "\"input_count\"");
  if (n >= Sample::none) bad(name, "\"input_count\"", "too large");
  // Every index below input_count is listed in "curves" or "removed" (a few bytes each), so a
  // count beyond the document's length is a lie; refuse it before allocating the samples.
  if (n > text.size())
    bad(name, "\"input_count\"", std::to_string(n) + " is more than the document can list");

  Result r;
  r.samples.resize(static_cast<std::size_t>(n));
  const Json& curves = array(member(doc, "curves", name, "document"), name, "\"curves\"");
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const std::string where = "curves[" + std::to_string(ci) + "]";
    const Json& jc = curves[ci];
    Curve c;
    c.closed = boolean(member(jc, "closed", name, where), name, where + ".closed");
    const Json& idx = array(member(jc, "indices", name, where), name, where + ".indices");
    const Json& pts = array(member(jc, "points", name, where), name, where + ".points");
    if (idx.size() != pts.size()) bad(name, where, "indices and points differ in length");
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const std::string at = where + ".indices[" + std::to_string(k) + "]";
      const std::uint32_t i = index(idx[k], n, name, at);
      if (r.samples[i].curve != Sample::none)
        bad(name, at, "sample " + std::to_string(i) + " is on two curves");
      c.indices.push_back(i);
      c.points.push_back(point(pts[k], name, where + ".points[" + std::to_string(k) + "]"));
      Sample& s = r.samples[i];
      s.curve = static_cast<std::uint32_t>(ci);
      s.position = c.points.back();
      // Without the samples array the class follows from the position on the curve (corners
      // cannot be told apart from interior vertices then).
      const bool end = !c.closed && (k == 0 || k + 1 == idx.size());
      s.kind = end ? SampleClass::terminus : SampleClass::curve;
    }
    if (const auto it = jc.find("noise"); it != jc.end()) {
      c.noise.max = number(member(*it, "max", name, where + ".noise"), name, where + ".noise.max");
      c.noise.mean =
          number(member(*it, "mean", name, where + ".noise"), name, where + ".noise.mean");
      c.noise.rms = number(member(*it, "rms", name, where + ".noise"), name, where + ".noise.rms");
    }
    r.curves.push_back(std::move(c));
  }
  const Json& removed = array(member(doc, "removed", name, "document"), name, "\"removed\"");
  for (std::size_t k = 0; k < removed.size(); ++k) {
    const std::string at = "removed[" + std::to_string(k) + "]";
    const std::uint32_t i = index(removed[k], n, name, at);
    if (r.samples[i].curve != Sample::none)
      bad(name, at, "sample " + std::to_string(i) + " is also on a curve");
  }
  const Json& st = member(doc, "stats", name, "document");
  const std::string sw = "\"stats\"";
  const Json& method = member(st, "method", name, sw);
  if (!method.is_string()) bad(name, sw + ".method", "expected a string");
  r.stats.method = method.get<std::string>();
  r.stats.seconds = number(member(st, "seconds", name, sw), name, sw + ".seconds");
  r.stats.passes = count(member(st, "passes", name, sw), name, sw + ".passes");
  r.stats.visits = count(member(st, "visits", name, sw), name, sw + ".visits");
  r.stats.fits = count(member(st, "fits", name, sw), name, sw + ".fits");
  r.stats.operations = count(member(st, "operations", name, sw), name, sw + ".operations");
  if (const auto it = st.find("largest_neighbourhood"); it != st.end())  // optional: older files
    r.stats.largest_neighbourhood = count(*it, name, sw + ".largest_neighbourhood");
  if (const auto it = st.find("tiles"); it != st.end())  // optional: older files
    r.stats.tiles = count(*it, name, sw + ".tiles");
  r.stats.pass_cap_hit = boolean(member(st, "pass_cap_hit", name, sw), name, sw + ".pass_cap_hit");
  r.stats.duplicates = count(member(st, "duplicates", name, sw), name, sw + ".duplicates");
  r.stats.threads =
      static_cast<unsigned>(count(member(st, "threads", name, sw), name, sw + ".threads"));
  if (const auto ph = st.find("phases"); ph != st.end()) {  // optional: older files lack it
    const std::string pw = sw + ".phases";
    if (!ph->is_object()) bad(name, pw, "expected an object");
    auto phase = [&](const char* key, double& out) {
      if (const auto it = ph->find(key); it != ph->end())
        out = number(*it, name, pw + "." + key);
    };
    phase("prepare", r.stats.phases.prepare);
    phase("neighbours", r.stats.phases.neighbours);
    phase("connect", r.stats.phases.connect);
    phase("denoise", r.stats.phases.denoise);
    phase("output", r.stats.phases.output);
  }

  if (const auto it = doc.find("samples"); it != doc.end()) {
    const Json& samples = array(*it, name, "\"samples\"");
    if (samples.size() != n) bad(name, "\"samples\"", "length differs from input_count");
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const std::string where = "samples[" + std::to_string(i) + "]";
      const Json& js = samples[i];
      Sample s;
      s.kind = sample_class(member(js, "class", name, where), name, where + ".class");
      s.curve =
          index_or_none(member(js, "curve", name, where), r.curves.size(), name, where + ".curve");
      if (s.curve != r.samples[i].curve)
        bad(name, where + ".curve", "disagrees with the curves array");
      s.position = point(member(js, "position", name, where), name, where + ".position");
      const Json& fit = member(js, "fit", name, where);
      if (!fit.is_null()) {
        s.has_fit = true;
        s.fit_center =
            point(member(fit, "center", name, where + ".fit"), name, where + ".fit.center");
        s.fit_radius =
            number(member(fit, "radius", name, where + ".fit"), name, where + ".fit.radius");
        s.fit_is_line =
            boolean(member(fit, "line", name, where + ".fit"), name, where + ".fit.line");
        if (const auto nit = fit.find("normal"); nit != fit.end())
          s.normal = point(*nit, name, where + ".fit.normal");
      }
      s.noise = number(member(js, "noise", name, where), name, where + ".noise");
      s.rms_residual = number(member(js, "rms", name, where), name, where + ".rms");
      s.duplicate_of =
          index_or_none(member(js, "duplicate_of", name, where), n, name, where + ".duplicate_of");
      r.samples[i] = s;
    }
  }
  return r;
}

}  // namespace

Result read_result_json(std::istream& in, const std::string& name) {
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw IoError(name + ": read error");
  return parse_result_json(text, name);
}

Result read_result_json(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(name + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(name + ": cannot open for reading");
  return read_result_json(in, name);
}

}  // namespace fitconnect
