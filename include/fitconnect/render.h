/// \file render.h
/// \brief Pictures of a reconstruction: input samples, curves, fits and noise bands, drawn with
/// cairo to PNG, SVG or PDF (library target fitconnect::render).
///
/// The picture keeps the data's aspect ratio with y pointing up, inside a margin; its longer side
/// is RenderOptions::size pixels (PNG) or points (SVG, PDF). Everything is drawn by one code path
/// whatever the format.
///
/// Fit arcs (layer `fits`): each output vertex with a circle fit gets the arc of that circle that
/// spans the angular positions (seen from the fit centre) of the vertex and its curve neighbours,
/// extended on both sides by RenderOptions::fit_arc_extend times that span; a terminus, which has
/// one neighbour, gets the span mirrored to both sides of itself. Result records no fitted
/// neighbourhood, so this is the neighbourhood the curve shows. Line fits are drawn as the segment
/// of the fitted line over the same extent. The noise band (layer `noise`) is the region within
/// Sample::noise of the fit (radius +- noise) along that arc.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "fitconnect/errors.h"
#include "fitconnect/types.h"

namespace fitconnect {

/// Output image formats of render().
enum class ImageFormat { png, svg, pdf };

/// The drawing layers, each switchable. Defaults: what a reader wants at first sight.
struct Layers {
  bool points = true;     ///< input samples as small dots (removed samples grey)
  bool curves = true;     ///< output curves as edges between output vertices
  bool vertices = false;  ///< output vertices (denoised positions) as dots in the curve colour
  bool fits = false;      ///< the circular fit arc of each output vertex
  bool noise = false;     ///< the noise extent as a shaded band (radius +- noise) along each fit
  bool features = true;   ///< termini (squares) and sharp corners (diamonds) marked
  bool truth = true;      ///< the ground-truth polylines of RenderOptions::truth, when given
  bool legend = true;     ///< a small legend of the layers drawn, top left
  bool caption = true;    ///< one caption line at the bottom: file, counts, time
  friend bool operator==(const Layers&, const Layers&) = default;
};

/// How curve edges are coloured.
enum class CurveColoring {
  per_curve,  ///< one colour per curve from a fixed palette (cycled)
  by_closure, ///< closed curves blue, open curves orange
};

/// An RGB colour, components in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// Options of render(). Every field has a default.
struct RenderOptions {
  int size = 800;       ///< length of the picture's longer side in px (PNG) or pt (SVG, PDF)
  double margin = 0.05; ///< blank border on each side, as a fraction of size
  Layers layers;        ///< what to draw
  CurveColoring coloring = CurveColoring::per_curve;  ///< colour of curve edges
  /// Ground-truth polylines drawn by layer `truth` (e.g. from `fitconnect sample --truth`).
  std::vector<std::vector<Point>> truth;
  /// truth_closed[i]: polyline i is closed (its last point joins its first); missing = open.
  std::vector<bool> truth_closed;
  std::string caption;  ///< caption text, e.g. the input file name; counts and time are appended
  double fit_arc_extend = 0.25;  ///< fit arcs reach this fraction of their span past the neighbours
};

/// Where data coordinates land in the picture: image = (x0 + scale * x, y0 - scale * y).
struct RenderFrame {
  int width = 0;       ///< picture width in px / pt
  int height = 0;      ///< picture height in px / pt
  double scale = 1.0;  ///< px per data unit (the same on both axes: aspect ratio kept)
  double x0 = 0.0;     ///< image x of data x = 0
  double y0 = 0.0;     ///< image y of data y = 0 (image y grows downwards)
  /// The image position of a data point (pixel centres are at integer + 0.5).
  [[nodiscard]] Point to_image(Point p) const { return {x0 + scale * p.x, y0 - scale * p.y}; }
};

/// \brief The frame render() uses: bounding box of the input, the output positions and the truth,
/// fitted into size x size minus the margins (a caption strip added below when shown).
/// \throw InvalidInput if size is below 16 or above 20000, or margin is outside [0, 0.4).
RenderFrame render_frame(std::span<const Point> input, const Result& result,
                         const RenderOptions& options = {});

/// \brief Draws `input` and `result` to an image and returns the file's bytes.
/// `input` holds the samples `result` was computed from (result.samples may be empty for a bare
/// point set; when not empty it must have one entry per input point).
/// \throw InvalidInput on bad options or a result that does not match the input
/// \throw InternalError if cairo fails
std::string render_to_string(std::span<const Point> input, const Result& result, ImageFormat format,
                             const RenderOptions& options = {});

/// \brief Draws to a file, the format taken from its extension (.png, .svg, .pdf), written
/// completely or not at all (temporary file in the same folder, then renamed).
/// \throw InvalidInput for an unknown extension or bad options; IoError if the write fails.
void render(const std::filesystem::path& path, std::span<const Point> input, const Result& result,
            const RenderOptions& options = {});

/// The format for an output path's extension (case-insensitive); throws InvalidInput otherwise.
ImageFormat image_format_from_path(const std::filesystem::path& path);

/// \brief Parses a comma-separated layer list ("points,curves,fits,noise"): the listed layers on,
/// all others off. "all" turns every layer on, "default" gives Layers{}; names may be combined.
/// \throw InvalidInput naming an unknown layer.
Layers parse_layers(const std::string& text);

/// The layer names parse_layers() accepts, comma-separated (for help texts).
std::string layer_names();

/// The colour render() gives curve `curve` of `result` under `coloring`.
Rgb curve_color(const Result& result, std::size_t curve, CurveColoring coloring);

/// The background colour of every picture (white).
inline constexpr Rgb kRenderBackground{1.0, 1.0, 1.0};

}  // namespace fitconnect
