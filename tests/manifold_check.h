// A check of the output guarantees that every test can apply to any Result: each input index on at
// most one curve and at most once, curve ids and classes consistent, closed curves with >= 3
// vertices, points parallel to indices. Returns "" or the first violation.
#pragma once

#include <string>
#include <vector>

#include "fitconnect/types.h"

namespace fitconnect::test {

inline std::string check_manifold(const Result& r, std::size_t input_count) {
  if (r.samples.size() != input_count) return "samples.size() != input size";
  std::vector<int> seen(input_count, 0);
  for (std::size_t c = 0; c < r.curves.size(); ++c) {
    const Curve& curve = r.curves[c];
    const std::string name = "curve " + std::to_string(c);
    if (curve.indices.size() != curve.points.size()) return name + ": points not parallel";
    if (curve.indices.size() < 2) return name + ": fewer than 2 vertices";
    if (curve.closed && curve.indices.size() < 3) return name + ": closed with < 3 vertices";
    for (std::size_t k = 0; k < curve.indices.size(); ++k) {
      const std::uint32_t i = curve.indices[k];
      if (i >= input_count) return name + ": index out of range";
      if (seen[i]++) return name + ": sample " + std::to_string(i) + " used twice";
      const Sample& s = r.samples[i];
      if (s.curve != c) return name + ": sample " + std::to_string(i) + " has the wrong curve id";
      const bool end = !curve.closed && (k == 0 || k + 1 == curve.indices.size());
      if (end && s.kind != SampleClass::terminus)
        return name + ": open end " + std::to_string(i) + " is not a terminus";
      if (!end && s.kind != SampleClass::curve && s.kind != SampleClass::corner)
        return name + ": inner vertex " + std::to_string(i) + " is not curve/corner";
    }
  }
  for (std::size_t i = 0; i < input_count; ++i)
    if (!seen[i] && (r.samples[i].kind != SampleClass::removed || r.samples[i].curve != Sample::none))
      return "sample " + std::to_string(i) + " is on no curve but not removed";
  return "";
}

}  // namespace fitconnect::test
