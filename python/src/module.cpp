// fitconnect._core: the pybind11 binding of the public C++ API. Deliberately thin: it takes an
// (N, 2) C-contiguous float64 array without copying, releases the GIL while reconstructing, maps
// the C++ exceptions onto Python's, and hands results back as read-only NumPy arrays. Input
// checking with friendly messages lives in the pure-Python layer (fitconnect/__init__.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fitconnect/fitconnect.h"
#include "fitconnect/io.h"
#include "fitconnect/metrics.h"
#include "fitconnect/sample.h"
#if FITCONNECT_PYTHON_RENDER
#include "fitconnect/render.h"
#endif

namespace py = pybind11;

namespace fitconnect::python {
namespace {

// The (N, 2) float64 buffer is read as N Points in place: that needs Point to be exactly two
// packed doubles.
static_assert(std::is_standard_layout_v<Point> && sizeof(Point) == 2 * sizeof(double) &&
              alignof(Point) == alignof(double) && offsetof(Point, y) == sizeof(double));

/// Exactly a C-contiguous float64 array; with noconvert() pybind11 refuses anything else instead
/// of silently copying, so the Python layer decides when a conversion happens.
using PointArray = py::array_t<double, py::array::c_style>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A reconstruction together with the array it was computed from (write() draws it in SVG) and
/// the per-sample arrays, built on first access.
struct PyResult {
  Result result;
  py::array input;  // read-only view of the caller's array: no copy
  std::optional<py::list> curves;
  std::optional<py::array> sample_class, noise, fit_center, fit_radius, positions, curve_index,
      has_fit, fit_is_line, duplicate_of, removed;
};

/// Marks an array read-only: results are immutable, and views into them must stay so.
py::array read_only(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// A read-only (rows, 2) float64 view of Points owned by `owner` (kept alive as the array's base).
py::array point_view(const std::vector<Point>& points, py::handle owner) {
  const auto rows = static_cast<py::ssize_t>(points.size());
  return read_only(py::array_t<double>({rows, py::ssize_t{2}},
                                       {py::ssize_t{sizeof(Point)}, py::ssize_t{sizeof(double)}},
                                       reinterpret_cast<const double*>(points.data()), owner));
}

/// Builds a fresh 1-D array of `n` values `f(sample)` and caches it.
template <class T, class F>
py::array per_sample(PyResult& r, std::optional<py::array>& cache, F f) {
  if (!cache) {
    py::array_t<T> a(static_cast<py::ssize_t>(r.result.samples.size()));
    auto out = a.template mutable_unchecked<1>();
    for (std::size_t i = 0; i < r.result.samples.size(); ++i)
      out(static_cast<py::ssize_t>(i)) = f(r.result.samples[i]);
    cache = read_only(a);
  }
  return *cache;
}

PyResult run_reconstruct(const PointArray& points, const std::string& method, bool denoise,
                         std::uint64_t max_work, std::uint64_t max_passes, bool ref_open_ends,
                         bool ref_outliers, bool ref_end_fits, bool ref_purges,
                         bool ref_blend, const std::string& schedule,
                         unsigned threads,
                         const py::object& progress) {
  if (points.ndim() != 2 || points.shape(1) != 2)
    throw InvalidInput("points must have shape (N, 2)");
  Options options;
  options.method = parse_method(method);
  options.denoise = denoise;
  options.max_operations = max_work;
  options.max_passes = max_passes;
  options.bound_open_ends = !ref_open_ends;
  options.remove_fit_outliers = !ref_outliers;
  options.reject_noisier_end_fits = !ref_end_fits;
  options.spare_clean_curves = !ref_purges;
  options.local_blend = !ref_blend;
  options.schedule = parse_schedule(schedule);
  options.threads = threads;
  // The library reports progress from this thread, which has released the GIL: take it back to
  // let a pending Ctrl-C (KeyboardInterrupt) stop the run, and to call the caller's callback.
  // Either raising leaves the library by the exception, which comes back here as the original
  // Python exception (tile_phase.h: the other threads finish their tile and are joined first).
  options.progress = [&progress](double settled) {
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(settled);
  };
  const std::span<const Point> input(reinterpret_cast<const Point*>(points.data()),
                                     static_cast<std::size_t>(points.shape(0)));
  PyResult out;
  {
    // The library never touches Python objects, so other Python threads may run meanwhile.
    py::gil_scoped_release release;
    out.result = reconstruct(input, options);
  }
  out.input = read_only(points.attr("view")());
  return out;
}

/// An (N, 2) float64 array that takes ownership of `points` (no copy: the vector's buffer is the
/// array's memory, freed by a capsule when the array goes away).
py::array owning_point_array(std::vector<Point>&& points) {
  auto* owned = new std::vector<Point>(std::move(points));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<Point>*>(p); });
  const auto rows = static_cast<py::ssize_t>(owned->size());
  return py::array_t<double>({rows, py::ssize_t{2}},
                             {py::ssize_t{sizeof(Point)}, py::ssize_t{sizeof(double)}},
                             reinterpret_cast<const double*>(owned->data()), free_when_done);
}

py::array run_read_points(const std::string& path) {
  std::vector<Point> points;
  {
    py::gil_scoped_release release;
    points = read_points(std::filesystem::path(path));
  }
  return owning_point_array(std::move(points));
}

void run_write(const PyResult& r, const std::string& path, const std::optional<std::string>& format,
               bool details) {
  const Format f = format ? parse_format(*format) : path == "-" ? Format::json
                                                                : format_from_path(path);
  const std::span<const Point> input(reinterpret_cast<const Point*>(r.input.data()),
                                     static_cast<std::size_t>(r.input.shape(0)));
  py::gil_scoped_release release;
  write_result(std::filesystem::path(path), r.result, input, f, WriteOptions{.details = details});
}

py::dict stats_dict(const Stats& s) {
  py::dict d;
  d["method"] = s.method;
  d["seconds"] = s.seconds;
  d["passes"] = s.passes;
  d["visits"] = s.visits;
  d["fits"] = s.fits;
  d["operations"] = s.operations;
  d["largest_neighbourhood"] = s.largest_neighbourhood;
  d["tiles"] = s.tiles;
  d["pass_cap_hit"] = s.pass_cap_hit;
  d["duplicates"] = s.duplicates;
  d["threads"] = s.threads;
  py::dict phases;
  phases["prepare"] = s.phases.prepare;
  phases["neighbours"] = s.phases.neighbours;
  phases["connect"] = s.phases.connect;
  phases["denoise"] = s.phases.denoise;
  phases["output"] = s.phases.output;
  d["phases"] = phases;
  return d;
}

// ---- toolkit: sample, truth files, evaluate ------------------------------------------------------

/// A ground truth with how it was sampled (what a truth file holds).
struct PyTruth {
  TruthFile file;
};

/// Sampled points, their provenance, and the truth they came from.
struct PySampling {
  SampleSet set;
  PyTruth truth;
};

/// Reads a Python dict value with a default.
template <class T>
T get_or(const py::dict& d, const char* key, T fallback) {
  return d.contains(key) ? d[key].cast<T>() : fallback;
}

PySampling run_sample(const std::string& shape, const py::dict& p) {
  ShapeSpec spec;
  spec.kind = parse_shape(shape);
  if (p.contains("file") && !p["file"].is_none()) spec.file = p["file"].cast<std::string>();
  const auto center = get_or<std::pair<double, double>>(p, "center", {0.0, 0.0});
  spec.center = {center.first, center.second};
  spec.radius = get_or(p, "radius", spec.radius);
  const auto axes = get_or<std::pair<double, double>>(p, "semi_axes", {spec.a, spec.b});
  spec.a = axes.first, spec.b = axes.second;
  const auto size = get_or<std::pair<double, double>>(p, "size", {spec.width, spec.height});
  spec.width = size.first, spec.height = size.second;
  spec.amplitude = get_or(p, "amplitude", spec.amplitude);
  spec.periods = get_or(p, "periods", spec.periods);
  spec.turns = get_or(p, "turns", spec.turns);

  SampleOptions o;
  o.count = get_or<std::size_t>(p, "count", 0);
  if (p.contains("spacing") && !p["spacing"].is_none())
    o.spacing = parse_amount(p["spacing"].cast<std::string>());
  o.eps = get_or(p, "eps", 0.0);
  o.jitter = get_or(p, "jitter", 0.0);
  o.noise = parse_amount(get_or<std::string>(p, "noise", "0"));
  o.noise_model = get_or<std::string>(p, "noise_model", "paper") == "gauss" ? NoiseModel::gauss
                                                                            : NoiseModel::paper;
  o.noise_profile = get_or<std::string>(p, "noise_profile", "uniform") == "varying"
                        ? NoiseProfile::varying
                        : NoiseProfile::uniform;
  o.outliers = get_or(p, "outliers", 0.0);
  o.seed = get_or<std::uint64_t>(p, "seed", 1);
  o.ordered = get_or(p, "ordered", false);

  PySampling out;
  {
    py::gil_scoped_release release;
    out.truth.file.shape = spec;
    out.truth.file.truth = make_shape(spec);
    out.truth.file.sampling = o;
    out.set = sample_truth(out.truth.file.truth, o);
  }
  out.truth.file.points = out.set.points.size();
  out.truth.file.outliers = out.set.outliers;
  return out;
}

PyTruth run_read_truth(const std::string& path) {
  py::gil_scoped_release release;
  return PyTruth{read_truth(std::filesystem::path(path))};
}

/// Truth polylines from (M, 2) C-contiguous float64 arrays and closed flags (checked in Python).
std::vector<Polyline> polylines(const std::vector<PointArray>& curves, const std::vector<bool>& closed) {
  if (curves.size() != closed.size()) throw InvalidInput("truth: one closed flag per curve");
  std::vector<Polyline> out(curves.size());
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const PointArray& a = curves[k];
    if (a.ndim() != 2 || a.shape(1) != 2) throw InvalidInput("truth curves must have shape (M, 2)");
    const auto* p = reinterpret_cast<const Point*>(a.data());
    out[k].points.assign(p, p + a.shape(0));
    out[k].closed = closed[k];
  }
  return out;
}

std::string run_evaluate(const PyResult& r, const std::vector<PointArray>& curves,
                         const std::vector<bool>& closed, double tolerance,
                         double tolerance_fraction, double step) {
  const std::vector<Polyline> truth = polylines(curves, closed);
  EvalOptions o;
  o.tolerance = tolerance;
  o.tolerance_fraction = tolerance_fraction;
  o.step = step;
  py::gil_scoped_release release;
  return to_json(evaluate(r.result, truth, o));
}

/// The paper's Table 2 measures (ALGORITHM.md §8) against an analytic circle.
py::dict run_circle_errors(const PyResult& r, const PointArray& input, double cx, double cy,
                           double radius, double step) {
  const std::span<const Point> in(reinterpret_cast<const Point*>(input.data()),
                                  static_cast<std::size_t>(input.shape(0)));
  auto stats = [](const ErrorStats& e) {
    py::dict d;
    d["max"] = e.max;
    d["mean"] = e.mean;
    d["rms"] = e.rms;
    d["count"] = e.count;
    return d;
  };
  py::dict d;
  d["input"] = stats(circle_error(in, {cx, cy}, radius));
  d["output"] = stats(curve_circle_error(r.result.curves, {cx, cy}, radius, step));
  d["output_exact_max"] = curve_circle_exact_max(r.result.curves, {cx, cy}, radius);
  d["circle_to_output_max"] = circle_to_curves_max(r.result.curves, {cx, cy}, radius, step);
  return d;
}

#if FITCONNECT_PYTHON_RENDER
RenderOptions render_options(const py::dict& p, const std::vector<PointArray>& truth,
                             const std::vector<bool>& truth_closed) {
  RenderOptions o;
  o.size = get_or(p, "size", o.size);
  o.margin = get_or(p, "margin", o.margin);
  if (p.contains("layers") && !p["layers"].is_none()) o.layers = parse_layers(p["layers"].cast<std::string>());
  o.coloring = get_or<std::string>(p, "color_by", "curve") == "closure" ? CurveColoring::by_closure
                                                                        : CurveColoring::per_curve;
  o.caption = get_or<std::string>(p, "caption", "");
  o.fit_arc_extend = get_or(p, "fit_arc_extend", o.fit_arc_extend);
  for (const auto& line : polylines(truth, truth_closed)) o.truth.push_back(line.points);
  o.truth_closed = truth_closed;
  return o;
}

/// Renders to a file (path given) or returns the image bytes (format given).
py::object run_render(const PyResult& r, const std::optional<std::string>& path,
                      const std::optional<std::string>& format, const py::dict& p,
                      const std::vector<PointArray>& truth, const std::vector<bool>& truth_closed) {
  const RenderOptions o = render_options(p, truth, truth_closed);
  const std::span<const Point> input(reinterpret_cast<const Point*>(r.input.data()),
                                     static_cast<std::size_t>(r.input.shape(0)));
  if (path) {
    py::gil_scoped_release release;
    render(std::filesystem::path(*path), input, r.result, o);
    return py::none();
  }
  const ImageFormat f = image_format_from_path("x." + format.value_or("png"));
  std::string bytes;
  {
    py::gil_scoped_release release;
    bytes = render_to_string(input, r.result, f, o);
  }
  return py::bytes(bytes);
}
#endif

void translate_exceptions() {
  // Registered last, so tried first; anything else falls through to pybind11's defaults.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const LimitExceeded& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(PyExc_RuntimeError,
                      (std::string("fitconnect internal error (a bug, please report it): ") +
                       e.what()).c_str());
    }
  });
}

/// The toolkit (sample.h, metrics.h) and, when built, the renderer (render.h).
void bind_toolkit(py::module_& m) {
  py::class_<PyTruth>(m, "Truth",
                      "A ground truth: dense polylines with closed flags (what `fitconnect eval` "
                      "scores against), and how its samples were made. Arrays are read-only.")
      .def_property_readonly(
          "curves",
          [](py::object self) {
            py::list list;
            for (const Polyline& c : self.cast<const PyTruth&>().file.truth.curves)
              list.append(point_view(c.points, self));
            return list;
          },
          "The dense ground-truth polylines, a list of float64 (M, 2) arrays; a closed curve does "
          "not repeat its first point.")
      .def_property_readonly(
          "closed",
          [](const PyTruth& t) {
            py::list list;
            for (const Polyline& c : t.file.truth.curves) list.append(c.closed);
            return list;
          },
          "closed[i]: curve i is closed (its last point joins its first); a list of bool.")
      .def_property_readonly(
          "circle",
          [](const PyTruth& t) -> py::object {
            if (!t.file.truth.is_circle) return py::none();
            const Point c = t.file.truth.circle_center;
            return py::make_tuple(py::make_tuple(c.x, c.y), t.file.truth.circle_radius);
          },
          "((cx, cy), r) when the shape is an analytic circle (for the paper's Table 2 "
          "measures), else None.")
      .def_property_readonly(
          "shape", [](const PyTruth& t) { return to_string(t.file.shape.kind); },
          "The shape's name: circle, ellipse, rectangle, rhombus, sine, spiral, svg or polyline.")
      .def_property_readonly(
          "seed", [](const PyTruth& t) { return t.file.sampling.seed; }, "The sampling seed.")
      .def("to_json", [](const PyTruth& t) { return to_json(t.file); },
           "to_json() -> str\n\nThe truth file's JSON text, the bytes `fitconnect sample --truth` "
           "writes (format in docs/toolkit.md).")
      .def(
          "_write",
          [](const PyTruth& t, const std::string& path) {
            py::gil_scoped_release release;
            write_truth(std::filesystem::path(path), t.file);
          },
          py::arg("path"), "_write(path)\n\nUnchecked core call behind fitconnect.Truth.write().")
      .def("__repr__", [](const PyTruth& t) {
        return "<fitconnect.Truth " + to_string(t.file.shape.kind) + ": " +
               std::to_string(t.file.truth.curves.size()) + " curves>";
      });

  py::class_<PySampling>(m, "Sampling",
                         "Points sampled from a shape with a known truth: points, per-point "
                         "provenance and the Truth. Arrays are read-only.")
      .def_property_readonly(
          "points", [](py::object self) { return point_view(self.cast<const PySampling&>().set.points, self); },
          "The sampled points (with noise and outliers), float64 (N, 2); shuffled unless "
          "ordered=True.")
      .def_property_readonly(
          "curve",
          [](const PySampling& s) {
            py::array_t<std::int64_t> a(static_cast<py::ssize_t>(s.set.curve.size()));
            auto out = a.mutable_unchecked<1>();
            for (std::size_t i = 0; i < s.set.curve.size(); ++i)
              out(static_cast<py::ssize_t>(i)) =
                  s.set.curve[i] == CurveMatch::none ? -1 : std::int64_t{s.set.curve[i]};
            return read_only(a);
          },
          "Per point, the index of the truth curve it was sampled from, or -1 for an outlier; "
          "int64 (N,).")
      .def_property_readonly("outliers", [](const PySampling& s) { return s.set.outliers; },
                             "How many of the points are outliers.")
      .def_property_readonly(
          "truth", [](py::object self) { return py::cast(&self.cast<PySampling&>().truth,
                                                         py::return_value_policy::reference_internal, self); },
          "The Truth the points were sampled from (evaluate() scores against it).")
      .def("__len__", [](const PySampling& s) { return s.set.points.size(); }, "The number of points.")
      .def("__repr__", [](const PySampling& s) {
        return "<fitconnect.Sampling " + std::to_string(s.set.points.size()) + " points (" +
               std::to_string(s.set.outliers) + " outliers) from " + to_string(s.truth.file.shape.kind) + ">";
      });

  m.def("sample", &run_sample, py::arg("shape"), py::arg("params"),
        "sample(shape, params) -> Sampling\n\nUnchecked core call behind fitconnect.sample().");
  m.def("read_truth", &run_read_truth, py::arg("path"),
        "read_truth(path) -> Truth\n\nUnchecked core call behind fitconnect.read_truth().");
  m.def("evaluate", &run_evaluate, py::arg("result"), py::arg("curves"), py::arg("closed"),
        py::arg("tolerance"), py::arg("tolerance_fraction"), py::arg("step"),
        "evaluate(result, curves, closed, tolerance, tolerance_fraction, step) -> str\n\n"
        "Unchecked core call behind fitconnect.evaluate(): the evaluation as JSON text.");
  m.def("circle_errors", &run_circle_errors, py::arg("result"), py::arg("input"), py::arg("cx"),
        py::arg("cy"), py::arg("radius"), py::arg("step"),
        "circle_errors(result, input, cx, cy, radius, step) -> dict\n\n"
        "Unchecked core call behind fitconnect.circle_errors().");
#if FITCONNECT_PYTHON_RENDER
  m.attr("HAS_RENDER") = true;
  m.attr("LAYER_NAMES") = layer_names();
  m.def("render", &run_render, py::arg("result"), py::arg("path"), py::arg("format"),
        py::arg("params"), py::arg("truth"), py::arg("truth_closed"),
        "render(result, path, format, params, truth, truth_closed) -> bytes | None\n\n"
        "Unchecked core call behind fitconnect.render().");
#else
  m.attr("HAS_RENDER") = false;
  m.attr("LAYER_NAMES") = "";
#endif
}

}  // namespace

void bind(py::module_& m) {
  m.doc() = "The compiled core of fitconnect. Use the fitconnect package, which checks its input.";
  m.attr("__version__") = version();
  py::tuple names(4);
  for (std::uint8_t k = 0; k < 4; ++k) names[k] = to_string(static_cast<SampleClass>(k));
  m.attr("SAMPLE_CLASS_NAMES") = names;
  translate_exceptions();

  py::class_<Curve>(m, "Curve", "One reconstructed curve: an ordered path (open) or cycle (closed) "
                                "through input samples. Its arrays are read-only views.")
      .def_readonly("closed", &Curve::closed,
                    "True for a closed curve (a cycle; the first index is not repeated at the end).")
      .def_property_readonly(
          "indices",
          [](py::object self) {
            const auto& c = self.cast<const Curve&>();
            return read_only(py::array_t<std::uint32_t>(static_cast<py::ssize_t>(c.indices.size()),
                                                        c.indices.data(), self));
          },
          "Input indices of the curve's vertices in curve order, numpy.uint32 array of shape (M,).")
      .def_property_readonly(
          "points",
          [](py::object self) { return point_view(self.cast<const Curve&>().points, self); },
          "Output positions of the vertices (denoised unless denoise=False), float64 (M, 2).")
      .def_property_readonly(
          "noise",
          [](const Curve& c) {
            py::dict d;
            d["max"] = c.noise.max;
            d["mean"] = c.noise.mean;
            d["rms"] = c.noise.rms;
            return d;
          },
          "Noise of the fits along the curve: dict with 'max', 'mean' and 'rms' distances.")
      .def("__len__", [](const Curve& c) { return c.indices.size(); },
           "The number of vertices.")
      .def("__repr__", [](const Curve& c) {
        return "<fitconnect.Curve " + std::string(c.closed ? "closed" : "open") + ", " +
               std::to_string(c.indices.size()) + " vertices>";
      });

  py::class_<PyResult>(m, "Result",
                       "The output of reconstruct(): curves, per-sample arrays (one entry per "
                       "input point, in input order) and run statistics. Arrays are read-only.")
      .def_property_readonly(
          "curves",
          [](py::object self) {
            auto& r = self.cast<PyResult&>();
            if (!r.curves) {
              py::list list;
              for (const Curve& c : r.result.curves)
                list.append(py::cast(&c, py::return_value_policy::reference_internal, self));
              r.curves = list;
            }
            return py::list(*r.curves);  // a new list: the caller may sort or pop it freely
          },
          "Every curve found, closed and open: a list of Curve.")
      .def_property_readonly(
          "removed",
          [](PyResult& r) {
            if (!r.removed) {
              const auto removed = r.result.removed();
              r.removed = read_only(py::array_t<std::uint32_t>(
                  static_cast<py::ssize_t>(removed.size()), removed.data()));
            }
            return *r.removed;
          },
          "Input indices on no curve (outliers, redundant noisy samples, duplicates), ascending, "
          "numpy.uint32 array.")
      .def_property_readonly(
          "sample_class",
          [](PyResult& r) {
            return per_sample<std::uint8_t>(r, r.sample_class, [](const Sample& s) {
              return static_cast<std::uint8_t>(s.kind);
            });
          },
          "What became of each sample, numpy.uint8 array of shape (N,) holding fitconnect."
          "SampleClass values: 0 curve, 1 terminus, 2 corner, 3 removed.")
      .def_property_readonly(
          "noise",
          [](PyResult& r) {
            return per_sample<double>(r, r.noise, [](const Sample& s) {
              return s.has_fit ? s.noise : kNaN;
            });
          },
          "Noise extent e(p) of each sample's fit (max distance of its fitted points to the "
          "circle), float64 (N,); NaN where the sample has no fit (duplicates, hnn-crust).")
      .def_property_readonly(
          "fit_center",
          [](PyResult& r) {
            if (!r.fit_center) {
              py::array_t<double> a({static_cast<py::ssize_t>(r.result.samples.size()),
                                     py::ssize_t{2}});
              auto out = a.mutable_unchecked<2>();
              for (std::size_t i = 0; i < r.result.samples.size(); ++i) {
                const Sample& s = r.result.samples[i];
                const auto row = static_cast<py::ssize_t>(i);
                out(row, 0) = s.has_fit ? s.fit_center.x : kNaN;
                out(row, 1) = s.has_fit ? s.fit_center.y : kNaN;
              }
              r.fit_center = read_only(a);
            }
            return *r.fit_center;
          },
          "Centre of each sample's final circle fit, float64 (N, 2); for a straight-line fit "
          "(see fit_is_line) the sample's projection onto the line; NaN where there is no fit.")
      .def_property_readonly(
          "fit_radius",
          [](PyResult& r) {
            return per_sample<double>(r, r.fit_radius, [](const Sample& s) {
              return s.has_fit ? s.fit_radius : kNaN;
            });
          },
          "Radius of each sample's final circle fit, float64 (N,); 0 for a straight-line fit, "
          "NaN where there is no fit.")
      .def_property_readonly(
          "fit_is_line",
          [](PyResult& r) {
            return per_sample<bool>(r, r.fit_is_line,
                                    [](const Sample& s) { return s.has_fit && s.fit_is_line; });
          },
          "True where the sample's final fit is a straight line (a degenerate circle), bool (N,).")
      .def_property_readonly(
          "has_fit",
          [](PyResult& r) {
            return per_sample<bool>(r, r.has_fit, [](const Sample& s) { return s.has_fit; });
          },
          "True where the sample has a fit (False for duplicates and for method hnn-crust), "
          "bool (N,).")
      .def_property_readonly(
          "positions",
          [](PyResult& r) {
            if (!r.positions) {
              std::vector<Point> p(r.result.samples.size());
              for (std::size_t i = 0; i < p.size(); ++i) p[i] = r.result.samples[i].position;
              r.positions = read_only(py::array_t<double>(
                  {static_cast<py::ssize_t>(p.size()), py::ssize_t{2}},
                  reinterpret_cast<const double*>(p.data())));
            }
            return *r.positions;
          },
          "Output position of each sample (denoised unless denoise=False), float64 (N, 2).")
      .def_property_readonly(
          "curve_index",
          [](PyResult& r) {
            return per_sample<std::int64_t>(r, r.curve_index, [](const Sample& s) {
              return s.curve == Sample::none ? std::int64_t{-1} : std::int64_t{s.curve};
            });
          },
          "Index into curves of the curve each sample lies on, int64 (N,); -1 if on none.")
      .def_property_readonly(
          "duplicate_of",
          [](PyResult& r) {
            return per_sample<std::int64_t>(r, r.duplicate_of, [](const Sample& s) {
              return s.duplicate_of == Sample::none ? std::int64_t{-1}
                                                    : std::int64_t{s.duplicate_of};
            });
          },
          "For an exact duplicate, the index of the sample it was merged into, int64 (N,); -1 "
          "otherwise.")
      .def_property_readonly(
          "stats", [](const PyResult& r) { return stats_dict(r.result.stats); },
          "Counters of the run as a dict: method, seconds, passes, visits, fits, operations "
          "(the paper's Table 1 column), largest_neighbourhood, tiles, pass_cap_hit, duplicates, threads, phases (seconds per stage: "
          "prepare, neighbours, connect, denoise, output).")
      .def(
          "to_json",
          [](const PyResult& r, bool details) {
            return to_json(r.result, WriteOptions{.details = details});
          },
          py::arg("details") = false,
          "to_json(details=False) -> str\n\n"
          "The result as the JSON document the CLI writes (`fitconnect reconstruct IN -o "
          "OUT.json`, with --details when details=True: a 'samples' array with each sample's "
          "class, fit and noise). Schema: docs/formats.md.")
      .def_readonly("input_points", &PyResult::input,
                    "The points the result was computed from: a read-only view of the array "
                    "reconstruct() read (the caller's array itself when it was C-contiguous "
                    "float64), float64 (N, 2).")
      .def("__repr__", [](const PyResult& r) {
        std::size_t closed = 0;
        for (const Curve& c : r.result.curves) closed += c.closed ? 1 : 0;
        return "<fitconnect.Result " + r.result.stats.method + ": " +
               std::to_string(r.result.curves.size()) + " curves (" + std::to_string(closed) +
               " closed), " + std::to_string(r.result.removed().size()) + " of " +
               std::to_string(r.result.samples.size()) + " samples removed>";
      });

  m.def("reconstruct", &run_reconstruct, py::arg("points").noconvert(), py::arg("method"),
        py::arg("denoise"), py::arg("max_work") = 0, py::arg("max_passes") = Options{}.max_passes,
        py::arg("ref_open_ends") = false, py::arg("ref_outliers") = false,
        py::arg("ref_end_fits") = false, py::arg("ref_purges") = false, py::arg("ref_blend") = false, py::arg("schedule") = "tiled", py::arg("threads") = 0u, py::arg("progress") = py::none(),
        "reconstruct(points, method, denoise, max_work=0, max_passes=99999, ref_open_ends=False, "
        "ref_outliers=False, ref_end_fits=False, ref_purges=False, ref_blend=False, schedule='tiled', threads=0, "
        "progress=None) -> "
        "Result\n\n"
        "The unchecked core call: points must be a C-contiguous float64 array of shape (N, 2). "
        "Use fitconnect.reconstruct(), which accepts any array-like and explains bad input.");

  m.def(
      "reserve_heap", [](std::size_t points) { return reserve_heap(points); }, py::arg("points"),
      "reserve_heap(points) -> int\n\nThe C++ fitconnect::reserve_heap(), behind "
      "fitconnect.reserve_heap().");
  m.def("read_points", &run_read_points, py::arg("path"),
        "read_points(path) -> numpy.ndarray\n\nUnchecked core call behind fitconnect.read_points().");
  m.def("write", &run_write, py::arg("result"), py::arg("path"), py::arg("format"),
        py::arg("details"),
        "write(result, path, format, details)\n\nUnchecked core call behind fitconnect.write().");

  bind_toolkit(m);
}

}  // namespace fitconnect::python

PYBIND11_MODULE(_core, m) { fitconnect::python::bind(m); }
