// Ground truth for reconstructions of generated closed curves: a labelled, shuffled point set and a
// check that a Result visits every sample once, curve by curve, in the order of the generator.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fitconnect/types.h"
#include "shapes.h"

namespace fitconnect::test {

/// Points of several closed curves, shuffled: label[i] = {curve id, position along that curve}.
struct LabelledShapes {
  std::vector<Point> points;
  struct Label {
    std::uint32_t shape;
    std::uint32_t position;
  };
  std::vector<Label> labels;
  std::vector<std::uint32_t> shape_sizes;
};

/// Concatenates the closed curves (each given in curve order) and shuffles them with a seeded
/// permutation, so the index order tells the algorithm nothing.
inline LabelledShapes labelled_shapes(const std::vector<std::vector<Point>>& shapes,
                                      std::uint64_t seed) {
  LabelledShapes out;
  for (std::uint32_t s = 0; s < shapes.size(); ++s) {
    out.shape_sizes.push_back(static_cast<std::uint32_t>(shapes[s].size()));
    for (std::uint32_t k = 0; k < shapes[s].size(); ++k) {
      out.points.push_back(shapes[s][k]);
      out.labels.push_back({s, k});
    }
  }
  std::mt19937_64 rng(seed);
  for (std::size_t i = out.points.size(); i > 1; --i) {
    const std::size_t j = rng() % i;
    std::swap(out.points[i - 1], out.points[j]);
    std::swap(out.labels[i - 1], out.labels[j]);
  }
  return out;
}

/// "" if `result` has exactly one closed curve per shape, each visiting every sample of its shape
/// once, consecutive vertices being neighbours along the shape (in one direction); else the reason.
inline std::string check_curve_order(const Result& result, const LabelledShapes& truth) {
  if (result.curves.size() != truth.shape_sizes.size())
    return "expected " + std::to_string(truth.shape_sizes.size()) + " curves, got " +
           std::to_string(result.curves.size());
  std::vector<int> seen(truth.points.size(), 0);
  std::vector<int> shape_done(truth.shape_sizes.size(), 0);
  for (std::size_t c = 0; c < result.curves.size(); ++c) {
    const Curve& curve = result.curves[c];
    const std::string name = "curve " + std::to_string(c);
    if (!curve.closed) return name + " is open";
    if (curve.indices.empty()) return name + " is empty";
    for (std::uint32_t i : curve.indices) {
      if (i >= truth.points.size()) return name + " has an out-of-range index";
      if (seen[i]++) return name + ": sample " + std::to_string(i) + " visited twice";
    }
    const std::uint32_t shape = truth.labels[curve.indices[0]].shape;
    const std::uint32_t n = truth.shape_sizes[shape];
    if (shape_done[shape]++)
      return name + ": shape " + std::to_string(shape) + " split into curves";
    if (curve.indices.size() != n)
      return name + " has " + std::to_string(curve.indices.size()) + " vertices, its shape " +
             std::to_string(n);
    std::int64_t direction = 0;
    for (std::size_t k = 0; k < curve.indices.size(); ++k) {
      const auto& a = truth.labels[curve.indices[k]];
      const auto& b = truth.labels[curve.indices[(k + 1) % curve.indices.size()]];
      if (a.shape != b.shape) return name + " jumps between shapes";
      const std::int64_t step = (static_cast<std::int64_t>(b.position) - a.position + n) % n;
      const std::int64_t d = step == 1 ? 1 : step == n - 1 ? -1 : 0;
      if (d == 0 || (direction != 0 && d != direction))
        return name + ": vertices " + std::to_string(k) + " and " + std::to_string(k + 1) +
               " are not neighbours along the shape";
      direction = d;
    }
  }
  return "";
}

/// The generated shapes the end-to-end tests use, by name: circle, ellipse, two_curves (a circle
/// and an ellipse, disjoint), small_circle (64 points far from the origin).
inline LabelledShapes named_shapes(const std::string& name) {
  if (name == "circle") return labelled_shapes({circle(1000, 1.0, {0.3, -0.2})}, 11);
  if (name == "ellipse") return labelled_shapes({ellipse(1000, 2.0, 1.0, {5, 5})}, 12);
  if (name == "two_curves")
    return labelled_shapes({circle(500, 1.0), ellipse(500, 1.5, 0.75, {4, 0})}, 13);
  if (name == "small_circle") return labelled_shapes({circle(64, 10.0, {100, 200}, 0.1)}, 14);
  return {};
}

}  // namespace fitconnect::test
