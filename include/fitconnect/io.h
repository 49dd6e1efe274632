/// \file io.h
/// \brief Reading point sets and writing (and reading back) reconstruction results.
///
/// Point files: text with one point per line (`x y`, separated by spaces, tabs or a comma; `#`
/// comments, blank lines and one non-numeric header line skipped; extra columns ignored) or PLY
/// (ascii or binary_little_endian, `element vertex` with float/double `x` and `y`).
/// Result files: JSON (schema in docs/formats.md), OBJ, XY blocks, SVG, GeoJSON.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "fitconnect/errors.h"
#include "fitconnect/types.h"

namespace fitconnect {

/// Output formats of write_result().
enum class Format { json, obj, xy, svg, geojson };

/// Limits of the point readers.
struct ReadOptions {
  /// More points than this are refused with InvalidInput as soon as the reader sees them (a PLY
  /// header's count is checked before anything is allocated). Same default as Options::max_points.
  std::uint64_t max_points = 50'000'000;
};

/// \brief Reads a point file (text or PLY, detected from its first bytes); "-" reads stdin.
/// Memory: the file's bytes plus 16 bytes per point.
/// \throw IoError if the file cannot be opened or read; InvalidInput (file:line: reason) if its
/// contents are malformed, a coordinate is not finite, it holds no point, or more points than
/// options.max_points.
std::vector<Point> read_points(const std::filesystem::path& path, const ReadOptions& options = {});
/// \brief Reads points from a stream; `name` is used in error messages.
std::vector<Point> read_points(std::istream& in, const std::string& name,
                               const ReadOptions& options = {});

/// The format for an output path's extension (.json .obj .xy .txt .svg .geojson); throws
/// InvalidInput for an unknown extension.
Format format_from_path(const std::filesystem::path& path);
/// Parses "json", "obj", "xy", "svg" or "geojson"; throws InvalidInput otherwise.
Format parse_format(const std::string& name);

/// What write_result() includes beyond the curves.
struct WriteOptions {
  bool details = false;  ///< JSON: a `samples` array with class, fit centre, radius and noise
};

/// \brief Writes a result in the given format. `input` is the point set it was computed from
/// (SVG draws it). \throw IoError on a write failure.
void write_result(std::ostream& out, const Result& result, std::span<const Point> input,
                  Format format, const WriteOptions& options = {});
/// \brief Writes a result to a file, completely or not at all (temporary file, then rename);
/// "-" writes to stdout. \throw IoError if the folder is missing or the write fails.
void write_result(const std::filesystem::path& path, const Result& result,
                  std::span<const Point> input, Format format, const WriteOptions& options = {});

/// The JSON document of a result (the same bytes write_result writes for Format::json).
std::string to_json(const Result& result, const WriteOptions& options = {});

/// \brief Reads a result JSON written by write_result (curves, removed samples, stats, and the
/// samples array when present). \throw IoError / InvalidInput naming the file and reason.
Result read_result_json(const std::filesystem::path& path);
/// \brief Reads a result JSON from a stream; `name` is used in error messages.
Result read_result_json(std::istream& in, const std::string& name);

}  // namespace fitconnect
