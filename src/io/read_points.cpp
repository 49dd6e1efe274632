// Point-file readers: whitespace/comma separated text and PLY (ascii, binary_little_endian).
// The whole input is read into memory first, so the PLY reader can check a header's element
// counts against the bytes that actually follow before it reserves anything.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string_view>

#include "fitconnect/io.h"

namespace fitconnect {
namespace {

/// Longest excerpt of offending text quoted in a message: a binary file fed to the text reader
/// must not flood the terminal. Control bytes and non-ASCII bytes (possibly invalid UTF-8) are
/// shown as '?', so a message is always printable ASCII.
constexpr std::size_t kMaxQuoted = 60;

std::string quoted(std::string_view text) {
  std::string out;
  for (char c : text.substr(0, kMaxQuoted)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u >= 0x7f) ? '?' : c;
  }
  if (text.size() > kMaxQuoted) out += "...";
  return "'" + out + "'";
}

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& reason,
                       std::string_view text) {
  throw InvalidInput(name + ":" + std::to_string(line) + ": " + reason + ": " + quoted(text));
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

enum class NumberStatus { ok, not_a_number, out_of_range };

/// Parses the whole token as a double (C locale, independent of the process locale). "nan" and
/// "inf" parse; the callers reject them with their own message.
NumberStatus parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return NumberStatus::not_a_number;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc() || end != token.data() + token.size()) return NumberStatus::not_a_number;
  return NumberStatus::ok;
}

/// Splits a line into fields separated by spaces, tabs or one comma (with optional spaces),
/// stopping after max_fields (a 10 MB line of extra columns must not become millions of views).
std::vector<std::string_view> split_fields(std::string_view line,
                                           std::size_t max_fields = std::size_t(-1)) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size() && fields.size() < max_fields) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_space(line[j]) && line[j] != ',') ++j;
    fields.push_back(line.substr(i, j - i));
    while (j < line.size() && is_space(line[j])) ++j;
    if (j < line.size() && line[j] == ',')
      ++j;  // the comma ends this field; "1,,2" has an empty one
    i = j;
  }
  return fields;
}

[[noreturn]] void too_many(const std::string& where, std::uint64_t max_points) {
  throw InvalidInput(where + ": more than the limit of " + std::to_string(max_points) +
                     " points (ReadOptions::max_points, CLI --max-points)");
}

std::vector<Point> read_text(std::string_view data, const std::string& name,
                             std::uint64_t max_points) {
  std::vector<Point> points;
  bool header_allowed = true;  // only the first content line may be a non-numeric header
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < data.size()) {
    std::size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) eol = data.size();
    std::string_view line = data.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const auto fields = split_fields(line, 2);  // extra columns are ignored
    double xy[2] = {0, 0};
    const NumberStatus first = parse_double(fields[0], xy[0]);
    if (header_allowed && first == NumberStatus::not_a_number) {  // e.g. "x,y" atop a CSV file
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    if (fields.size() < 2) fail(name, line_no, "expected two coordinates 'x y', found one", line);
    for (int c = 0; c < 2; ++c) {
      const NumberStatus status = c == 0 ? first : parse_double(fields[1], xy[1]);
      if (status == NumberStatus::out_of_range)
        fail(name, line_no, "number out of range", fields[c]);
      if (status == NumberStatus::not_a_number)
        fail(name, line_no, "not a number", fields[c].empty() ? line : fields[c]);
      if (!std::isfinite(xy[c])) fail(name, line_no, "coordinate is NaN or infinite", fields[c]);
    }
    if (points.size() >= max_points) too_many(name + ":" + std::to_string(line_no), max_points);
    points.push_back({xy[0], xy[1]});
  }
  if (points.empty())
    throw InvalidInput(name + ": no points" +
                       (data.find_first_not_of(" \t\r\n\v\f") == std::string_view::npos
                            ? std::string(" (the file is empty)")
                            : std::string(" (only comments, blank lines or a header)")));
  return points;
}

// ---------------------------------------------------------------- PLY

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view s, PlyType& t) {
  static constexpr std::pair<std::string_view, PlyType> kTypes[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (const auto& [n, v] : kTypes)
    if (n == s) return t = v, true;
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::u8;  // lists only
  PlyType type = PlyType::f32;       // scalar type, or the list's item type
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::size_t header_line = 0;
  std::vector<PlyProperty> properties;
};

/// Reads one little-endian binary value at data[pos] as a double (bounds checked by the caller).
double read_binary(const char* p, PlyType t) {
  static_assert(std::endian::native == std::endian::little ||
                std::endian::native == std::endian::big);
  unsigned char b[8];
  const std::size_t n = ply_size(t);
  std::memcpy(b, p, n);
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + n);
  switch (t) {
    case PlyType::i8: {
      std::int8_t v;
      std::memcpy(&v, b, 1);
      return v;
    }
    case PlyType::u8:
      return b[0];
    case PlyType::i16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case PlyType::u16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case PlyType::i32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::u32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::f32: {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::f64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
  }
  return 0;
}

class PlyReader {
 public:
  PlyReader(std::string_view data, const std::string& name, std::uint64_t max_points)
      : data_(data), name_(name), max_points_(max_points) {}

  std::vector<Point> read() {
    parse_header();
    std::vector<Point> points;
    for (const PlyElement& e : elements_) {
      if (e.name == "vertex") {
        points = read_vertices(e);
        break;  // elements after the vertices (faces, edges) are not needed
      }
      skip_element(e);
    }
    if (points.empty()) throw InvalidInput(name_ + ": no points (the PLY vertex element is empty)");
    return points;
  }

 private:
  std::string_view data_;
  const std::string& name_;
  std::uint64_t max_points_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;        // lines completed so far
  std::size_t token_line_ = 0;  // ascii: the line of the last token read
  bool binary_ = false;
  std::vector<PlyElement> elements_;

  [[noreturn]] void fail_here(const std::string& reason, std::string_view text) const {
    fail(name_, line_, reason, text);
  }

  bool next_line(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    std::size_t eol = data_.find('\n', pos_);
    if (eol == std::string_view::npos) eol = data_.size();
    line = data_.substr(pos_, eol - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = std::min(eol + 1, data_.size());
    ++line_;
    return true;
  }

  void parse_header() {
    std::string_view line;
    next_line(line);  // "ply", checked by the caller
    bool have_format = false;
    for (;;) {
      if (!next_line(line))
        throw InvalidInput(name_ + ": PLY header has no 'end_header' line (truncated file?)");
      const auto words = split_fields(trim(line), 6);  // no header line needs more than 5
      if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
      if (words[0] == "end_header") break;
      if (words[0] == "format") {
        if (words.size() < 2) fail_here("PLY format line is incomplete", line);
        if (words[1] == "ascii")
          binary_ = false;
        else if (words[1] == "binary_little_endian")
          binary_ = true;
        else
          fail_here("unsupported PLY format (only ascii and binary_little_endian)", line);
        have_format = true;
      } else if (words[0] == "element") {
        if (words.size() != 3) fail_here("expected 'element NAME COUNT'", line);
        PlyElement e;
        e.name = std::string(words[1]);
        e.header_line = line_;
        const auto [end, ec] =
            std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
        if (ec != std::errc() || end != words[2].data() + words[2].size())
          fail_here("element count is not a non-negative integer", words[2]);
        elements_.push_back(std::move(e));
      } else if (words[0] == "property") {
        if (elements_.empty()) fail_here("property before any element", line);
        PlyProperty p;
        if (words.size() == 5 && words[1] == "list") {
          p.is_list = true;
          if (!ply_type(words[2], p.count_type) || !ply_type(words[3], p.type))
            fail_here("unknown PLY list type", line);
          if (p.count_type == PlyType::f32 || p.count_type == PlyType::f64)
            fail_here("PLY list count type must be an integer type", line);
          p.name = std::string(words[4]);
        } else if (words.size() == 3) {
          if (!ply_type(words[1], p.type)) fail_here("unknown PLY property type", words[1]);
          p.name = std::string(words[2]);
        } else {
          fail_here("expected 'property TYPE NAME' or 'property list CTYPE TYPE NAME'", line);
        }
        elements_.back().properties.push_back(std::move(p));
      } else {
        fail_here("unknown PLY header line", line);
      }
    }
    if (!have_format) throw InvalidInput(name_ + ": PLY header has no 'format' line");
    const auto vertex = std::find_if(elements_.begin(), elements_.end(),
                                     [](const PlyElement& e) { return e.name == "vertex"; });
    if (vertex == elements_.end()) throw InvalidInput(name_ + ": PLY file has no 'element vertex'");
    int found = 0;
    for (const PlyProperty& p : vertex->properties) {
      if (p.name != "x" && p.name != "y") continue;
      if (p.is_list) throw InvalidInput(name_ + ": PLY vertex property '" + p.name + "' is a list");
      if (p.type != PlyType::f32 && p.type != PlyType::f64)
        throw InvalidInput(name_ + ": PLY vertex property '" + p.name +
                           "' must be float or double");
      ++found;
    }
    if (found != 2)
      throw InvalidInput(name_ + ": PLY vertex element needs properties x and y (once each)");
  }

  /// Bytes (binary) or characters (ascii) that one instance of e needs at the very least.
  static std::size_t min_instance_size(const PlyElement& e, bool binary) {
    std::size_t n = 0;
    for (const PlyProperty& p : e.properties)
      n += binary ? ply_size(p.is_list ? p.count_type : p.type) : 2;  // ascii: a digit + separator
    return std::max<std::size_t>(n, 1);
  }

  /// Rejects a header count that cannot fit in the rest of the file (a lying or corrupt header)
  /// before anything is allocated for it.
  void check_count(const PlyElement& e) const {
    const std::size_t remaining = data_.size() - pos_;
    const std::size_t need = min_instance_size(e, binary_);
    // ascii: the last value need not be followed by a separator.
    const std::size_t slack = binary_ ? 0 : 1;
    if (e.count > (remaining + slack) / need)
      throw InvalidInput(name_ + ":" + std::to_string(e.header_line) + ": PLY header declares " +
                         std::to_string(e.count) + " '" + e.name + "' elements, but only " +
                         std::to_string(remaining) +
                         " bytes follow (truncated file or wrong count)");
  }

  [[noreturn]] void truncated(const PlyElement& e, std::uint64_t i) const {
    throw InvalidInput(name_ + ": PLY file ends inside '" + e.name + "' element " +
                       std::to_string(i) + " of " + std::to_string(e.count) +
                       " (truncated file or wrong count)");
  }

  // ascii: one whitespace-separated token; counts lines for messages.
  bool next_token(std::string_view& token) {
    while (pos_ < data_.size() && (is_space(data_[pos_]) || data_[pos_] == '\n')) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size()) return false;
    const std::size_t start = pos_;
    token_line_ = line_ + 1;
    while (pos_ < data_.size() && !is_space(data_[pos_]) && data_[pos_] != '\n') ++pos_;
    token = data_.substr(start, pos_ - start);
    return true;
  }

  double ascii_value(const PlyElement& e, std::uint64_t i) {
    std::string_view token;
    if (!next_token(token)) truncated(e, i);
    double v = 0;
    if (parse_double(token, v) != NumberStatus::ok) fail(name_, token_line_, "not a number", token);
    return v;
  }

  double binary_value(const PlyElement& e, std::uint64_t i, PlyType t) {
    if (data_.size() - pos_ < ply_size(t)) truncated(e, i);
    const double v = read_binary(data_.data() + pos_, t);
    pos_ += ply_size(t);
    return v;
  }

  /// Reads one property of instance i; lists are read (ascii) or skipped (binary) whole.
  double read_property(const PlyElement& e, std::uint64_t i, const PlyProperty& p) {
    if (!p.is_list) return binary_ ? binary_value(e, i, p.type) : ascii_value(e, i);
    const double count = binary_ ? binary_value(e, i, p.count_type) : ascii_value(e, i);
    if (!(count >= 0) || count != std::floor(count))
      throw InvalidInput(name_ + ": PLY '" + e.name + "' element " + std::to_string(i) +
                         ": bad list length " + std::to_string(count));
    const auto n = static_cast<std::uint64_t>(std::min(count, 1e18));
    if (binary_) {
      if (n > (data_.size() - pos_) / ply_size(p.type)) truncated(e, i);
      pos_ += static_cast<std::size_t>(n) * ply_size(p.type);
    } else {
      for (std::uint64_t k = 0; k < n; ++k) ascii_value(e, i);
    }
    return 0;
  }

  void skip_element(const PlyElement& e) {
    check_count(e);
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) read_property(e, i, p);
  }

  std::vector<Point> read_vertices(const PlyElement& e) {
    check_count(e);  // a count the file cannot hold is a lie, whatever the limit
    if (e.count > max_points_) too_many(name_ + ":" + std::to_string(e.header_line), max_points_);
    std::vector<Point> points;
    points.reserve(static_cast<std::size_t>(e.count));
    for (std::uint64_t i = 0; i < e.count; ++i) {
      Point q;
      std::size_t line = 0;
      for (const PlyProperty& p : e.properties) {
        const double v = read_property(e, i, p);
        if (line == 0) line = token_line_;
        if (p.name == "x")
          q.x = v;
        else if (p.name == "y")
          q.y = v;
      }
      if (!std::isfinite(q.x) || !std::isfinite(q.y)) {
        const std::string where = binary_ ? name_ : name_ + ":" + std::to_string(line);
        throw InvalidInput(where + ": vertex " + std::to_string(i) +
                           " has a NaN or infinite coordinate");
      }
      points.push_back(q);
    }
    return points;
  }
};

bool is_ply(std::string_view data) {
  return data.starts_with("ply\n") || data.starts_with("ply\r\n") || data == "ply";
}

std::vector<Point> read_points_from(std::string_view data, const std::string& name,
                                    const ReadOptions& options) {
  if (data.starts_with("\xEF\xBB\xBF")) data.remove_prefix(3);  // UTF-8 byte order mark
  if (is_ply(data)) return PlyReader(data, name, options.max_points).read();
  return read_text(data, name, options.max_points);
}

}  // namespace

std::vector<Point> read_points(std::istream& in, const std::string& name,
                               const ReadOptions& options) {
  std::string data{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw IoError(name + ": read error");
  return read_points_from(data, name, options);
}

std::vector<Point> read_points(const std::filesystem::path& path, const ReadOptions& options) {
  if (path == "-") return read_points(std::cin, "<stdin>", options);
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(name + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(name + ": is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(name + ": cannot open for reading (" + std::strerror(errno) + ")");
  return read_points(in, name, options);
}

}  // namespace fitconnect
