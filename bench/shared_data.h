// The shared data files for the bench tools that run on them (output_hash, file_times): where
// they are, which ones, and how REF reads them. Public API only (io.h), so bench/compare.sh can
// compile these tools against older revisions of the library.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "fitconnect/io.h"
#include "fitconnect/types.h"

namespace fitconnect::bench {

/// The shared data folder: the one CMake was given (FITCONNECT_DATA_DIR), else ../shared/data.
inline std::filesystem::path default_data_dir() {
#ifdef FITCONNECT_DATA_DIR
  return FITCONNECT_DATA_DIR;
#else
  return "../shared/data";
#endif
}

struct DataFile {
  std::string folder;           ///< "paper" or "synthetic"
  std::filesystem::path path;
  [[nodiscard]] std::string stem() const { return path.stem().string(); }
};

/// The .txt files of data/paper, then of data/synthetic, each by name; none where a folder is
/// absent.
inline std::vector<DataFile> shared_data_files(const std::filesystem::path& data) {
  std::vector<DataFile> out;
  for (const char* folder : {"paper", "synthetic"}) {
    const std::filesystem::path dir = data / folder;
    if (!std::filesystem::is_directory(dir)) continue;
    std::vector<std::filesystem::path> paths;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".txt") paths.push_back(e.path());
    std::sort(paths.begin(), paths.end());
    for (auto& p : paths) out.push_back({folder, std::move(p)});
  }
  return out;
}

/// The file's points in the frame REF read them in: the paper files with y flipped (data README).
inline std::vector<Point> read_in_ref_frame(const DataFile& file) {
  std::vector<Point> points = read_points(file.path);
  if (file.folder == "paper")
    for (Point& q : points) q.y = -q.y;
  return points;
}

/// For a tool's argument parser: the value after argv[i] (advancing i), or a usage error (exit 2).
inline std::string option_value(int argc, char** argv, int& i, const char* tool, const char* usage) {
  if (i + 1 >= argc) {
    std::cerr << tool << ": " << argv[i] << " needs a value\n" << usage;
    std::exit(2);
  }
  return argv[++i];
}

}  // namespace fitconnect::bench
