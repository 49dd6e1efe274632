// Uses the installed headers and library: reconstruct a circle, write and re-read its JSON.
#include <fitconnect/fitconnect.h>
#include <fitconnect/io.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <vector>

int main() {
  std::vector<fitconnect::Point> points;
  for (int i = 0; i < 100; ++i) {
    const double t = 2 * std::numbers::pi * i / 100.0;
    points.push_back({std::cos(t), std::sin(t)});
  }
  fitconnect::Options options;
  options.method = fitconnect::Method::hnn_crust;
  const fitconnect::Result result = fitconnect::reconstruct(points, options);
  std::istringstream json(fitconnect::to_json(result));
  const fitconnect::Result back = fitconnect::read_result_json(json, "memory");
  if (back.curves.size() != 1 || !back.curves[0].closed || back.curves[0].indices.size() != 100) {
    std::cerr << "consumer: unexpected result\n";
    return 1;
  }
  std::cout << "consumer ok: fitconnect " << fitconnect::version() << ", " << back.curves.size()
            << " closed curve of " << back.curves[0].indices.size() << " vertices\n";
  return 0;
}
