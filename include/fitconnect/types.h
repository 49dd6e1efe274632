/// \file types.h
/// \brief The plain data types of the public API: Point, Options, Result and its parts.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace fitconnect {

/// A 2D point (or vector) in double precision.
struct Point {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Point&, const Point&) = default;
};

/// Which reconstruction algorithm to run.
enum class Method {
  fitconnect,  ///< FitConnect (Ohrhallinger & Wimmer 2018): noisy input, open curves, outliers.
  hnn_crust,   ///< HNN-Crust (Ohrhallinger et al. 2016): the noise-free base case (paper §3).
};

/// Which point the FitConnect visit loop takes next (ALGORITHM.md §5.3).
enum class Schedule {
  /// Passes over the pending points as REF makes them, but tile by tile: the samples are cut
  /// into spatial tiles of at most 8,192 (quadtree cells along a Morton curve), and a pass visits
  /// the tiles one after another, each in index order. The same visits as `reference` on inputs
  /// of up to 8,192 samples (one tile). On larger ones every tile is first reconstructed on its
  /// own, the tiles in parallel on Options::threads, with REF's passes over its samples and every
  /// visit that would need a neighbour outside the tile left for later; then the passes over all
  /// pending samples finish the seams. Tiles cannot influence each other in that first phase, so
  /// the result does not depend on the thread count (docs/algorithm.md "Tiles"; 10^6 samples on
  /// two cores: noise-free 0.57×, noisy 0.48× the time of one tile after another).
  tiled,
  reference,  ///< REF's passes over all pending points in index order.
};

/// What became of an input sample.
enum class SampleClass : std::uint8_t {
  curve,     ///< an interior vertex of a curve (two links)
  terminus,  ///< an end of an open curve (one link)
  corner,    ///< a sharp-corner vertex (two links, paper §4.3)
  removed,   ///< not on any curve: outlier, redundant sample in a noisy cluster, or duplicate
};

/// Options of reconstruct(). Every field has a default: FitConnect needs no parameter.
struct Options {
  Method method = Method::fitconnect;  ///< the algorithm
  bool denoise = true;  ///< move output vertices onto the blended fits (paper §4.4)
  /// Safety net on the visit loop (REF's cap); Stats says if hit. On inputs of several tiles it
  /// bounds each tile's own passes and then the passes over all samples.
  std::uint64_t max_passes = 99999;
  std::uint64_t max_points = 50'000'000;  ///< inputs larger than this are refused (InvalidInput)
  /// Work limit: once the fitted neighbourhoods add up to more points than this
  /// (Stats::operations), reconstruct() throws LimitExceeded instead of running on. 0 = none (the
  /// default). A deterministic bound on time for inputs that are not curve samples (filled areas,
  /// grids), where FitConnect's neighbourhoods grow without end in sight.
  std::uint64_t max_operations = 0;
  unsigned threads = 0;  ///< worker threads for the parallel stages; 0 = all the CPUs the process may use
  Schedule schedule = Schedule::tiled;  ///< visit order of the FitConnect loop
  /// Bound the growth of open curve ends at 1,024 neighbours and clear what blocks them (noise
  /// loops, termini out of reach; docs/algorithm.md "Blocked open ends"), bound clean ends (of
  /// noise-free curves) at 8 times their neighbours' fits + 32 ("Clean open ends"), keep groups of
  /// outliers from waiting for each other, and stop unlinked pending points at 1,024 and every
  /// one at 2,048 ("Local exhaustion"). Never reached on the paper's data
  /// (Stats::largest_neighbourhood < 1,024 there); on large noisy inputs it turns REF's quadratic
  /// growth into a linear one.
  /// false: REF's rule, ends grow until K holds the whole input (for comparison).
  bool bound_open_ends = true;
  /// Remove a pending point that lies far outside its own refit: more than 10 times farther from
  /// the circle than the median of its 31 or more fitted neighbours (docs/algorithm.md "Outliers
  /// of their own fit"). REF lets such an outlier beside a curve conform (its projection lies
  /// inside the arc), link and cut the curve, and outliers that linked among themselves grow into
  /// curves of their own; never the case on the paper's data (no shared file changes). Nor is an
  /// isolated point a sharp corner: one whose nearest neighbour lies more than 4 times farther
  /// than its 8 nearest neighbours' spacing (the median of their distances to their 4th
  /// nearest); REF lets an outlier beyond a gap in a curve join the gap's ends as a corner
  /// (docs/algorithm.md "Isolated samples are not corners"; no shared file changes either).
  /// And after the loop no curve ends in an isolated point or passes one on a detour
  /// (docs/algorithm.md "Isolated samples off the curves").
  /// false: REF's rules (for comparison).
  bool remove_fit_outliers = true;
  /// Do not let a linked open end take a larger fit that conforms only by reaching over another
  /// stretch of curve: one of 32 points or more, 4 or more of which lie farther from it than 3
  /// times the noise extent (max |residual|) of the end's last conforming fit of 16 points or
  /// more (or than 3 x 5 % of that fit's reach, on noise-free samples). REF takes it, and its
  /// rule F6 then cuts the curve reached (docs/algorithm.md "Noisier fits of open ends": an open
  /// arc beside a closed curve joined into it, bot.txt's neck shortcut). Of the 29 shared files
  /// only bot changes, towards REF's output count (43 -> 60 vertices, REF 62). Nor a fit that
  /// conforms only across a gap: on one side its nearest fitted point more than 12 local
  /// spacings away, on samples that are not noise-free (docs/algorithm.md "Fits across a gap").
  /// And after the loop, cut the edges that cross empty space (a point along them more than 3
  /// sample spacings from every sample) unless they continue the fits of both their ends: they
  /// join the ends of separate curves (docs/algorithm.md "Edges across empty space"). Neither
  /// changes a shared file.
  /// false: REF's rules (for comparison).
  bool reject_noisier_end_fits = true;
  /// Spare clean curves from fits that are not clean: where rule F6 would cut a curve point whose
  /// own fit is clean (6 points or more, none farther from it than 1e-3 of its reach) for a
  /// purging point whose fit is not, the purging point gives up that link instead; a linked
  /// point does not take a fit that is not clean if that fit would hold such a clean curve point
  /// off its own chain; and a sharp corner beside such a point may not have an edge more than 3
  /// times as long as its run's own (docs/algorithm.md "Clean curves"); and the end of a
  /// noise-free curve (one-sided, its 5 nearest and itself within 0.02 of its spacing of a fit,
  /// or within 0.1 and its neighbour's chain smooth, nothing beyond it on that fit's
  /// continuation) settles at once (D2), instead of conforming
  /// across the gap to what lies beyond ("Ends of noise-free curves"); and a smooth point does
  /// not take a fit of noise-free samples of more than one curve (a fitted point off it by more
  /// than half p's spacing, a quarter of them smooth: "Fits across noise-free curves"), which
  /// would link far across a junction and remove the samples in between; nor does a point
  /// without links, or a smooth chain's linked end, take a fit that is not clean, mostly of
  /// noise-free samples, that would cut a noise-free curve ("Points beside noise-free curves").
  /// REF lets the noisier fit
  /// win, which on noise-free drawings with junctions eats the curves from their ends where the
  /// ends grow far enough (with bound_open_ends = false a T of 1,800 samples keeps 706 of them;
  /// with these rules 1,688). Noisy samples have no clean fits of that size and few noise-free
  /// points: of the shared data files only Cup0 changes (132 vertices instead of 131, REF 136).
  /// false: REF's rule (for comparison).
  bool spare_clean_curves = true;
  /// Blend with local fits only (docs/algorithm.md "Local blending"): a vertex takes no
  /// projection onto the fit of a curve point that grew far past its curve neighbours' fits
  /// (more than 8 times the larger of its CURVE partners' fits + 16 points: an open end that grew
  /// over the bends and was then linked), and on a noise-free stretch of curve none onto a fit
  /// that is not exact. REF blends with every fit, and such a fit, spanning several bends of an
  /// open curve, pulls every vertex it covers towards it (a sine of 500 samples with noise 0.002:
  /// RMS error 0.0135 against its truth, 0.0007 with this rule). Of the shared data files only
  /// the noise-free sine fig14a_features_0 changes: its vertices stay on their samples.
  /// false: REF's blending (for comparison).
  bool local_blend = true;
  /// Called now and then with the fraction of samples settled (0..1), from the calling thread;
  /// never lower than the call before (the highest share so far). May throw to stop the run.
  std::function<void(double)> progress;
};

/// Distances of samples to their own fits, summarised over a curve (noise estimate, paper §5).
struct NoiseSummary {
  double max = 0.0;   ///< largest |(|q - c| - r)| over the curve's vertices' fits
  double mean = 0.0;  ///< mean of the per-vertex noise extents e(p)
  double rms = 0.0;   ///< root mean square of the per-vertex noise extents
};

/// One reconstructed curve: an ordered path (open) or cycle (closed) through input samples.
struct Curve {
  bool closed = false;
  std::vector<std::uint32_t> indices;  ///< input indices in curve order; a cycle does not repeat
  std::vector<Point> points;           ///< output positions, parallel to indices
  NoiseSummary noise;                  ///< noise of the fits along this curve
};

/// Per-input-sample data.
struct Sample {
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  SampleClass kind = SampleClass::removed;
  std::uint32_t curve = none;         ///< index into Result::curves, or none
  std::uint32_t duplicate_of = none;  ///< for a merged duplicate: the sample it was merged into
  Point position;                     ///< output position (denoised when Options::denoise)
  bool has_fit = false;               ///< false for duplicates and for hnn_crust
  bool fit_is_line = false;           ///< the final fit is a straight line (degenerate circle)
  Point fit_center;   ///< circle centre; for a line fit, the sample's projection onto the line
  double fit_radius = 0.0;  ///< circle radius; 0 for a line fit
  Point normal;             ///< unit normal of the fit at the sample
  double noise = 0.0;       ///< noise extent e(p): max |(|q - c| - r)| over the fitted points
  double rms_residual = 0.0;  ///< RMS of (|q - c| - r) over the fitted points
};

/// Counters of a run. `operations` is the paper's Table 1 column: sum of fitted neighbourhood sizes.
/// Wall time of each stage of reconstruct(), in seconds (they add up to about Stats::seconds).
struct PhaseSeconds {
  double prepare = 0.0;     ///< validation, unit frame, duplicates, spatial numbering
  double neighbours = 0.0;  ///< k-d tree and the first k-NN lists
  double connect = 0.0;     ///< the visit loop (or HNN-Crust)
  double denoise = 0.0;     ///< blending (§4.4)
  double output = 0.0;      ///< curves, per-sample records
};

struct Stats {
  std::string method;            ///< "fitconnect" or "hnn-crust"
  double seconds = 0.0;          ///< wall time of reconstruct()
  /// Passes of the visit loop (Table 1 "# Iter"); with the tiled schedule on several tiles, the
  /// most passes one tile took on its own plus the passes over all samples after them.
  std::uint64_t passes = 0;
  std::uint64_t visits = 0;      ///< Visit(p) calls
  std::uint64_t fits = 0;        ///< circle fits computed
  std::uint64_t operations = 0;  ///< sum over visits of 1 + |L0| + |L1|
  /// The largest neighbourhood K(p) any sample grew to (FitConnect; 0 for HNN-Crust): REF's rule
  /// lets open ends and outliers grow to the whole input, the default stops every one at 2,048.
  std::uint64_t largest_neighbourhood = 0;
  /// Spatial tiles the visit loop went by (Schedule::tiled): 1 when the input is one tile (REF's
  /// order exactly), 0 for Schedule::reference and HNN-Crust.
  std::uint64_t tiles = 0;
  bool pass_cap_hit = false;     ///< the loop stopped at Options::max_passes
  std::uint64_t duplicates = 0;  ///< input samples merged into an identical one
  unsigned threads = 1;          ///< threads used
  PhaseSeconds phases;           ///< `seconds` split by stage (last, so aggregate order holds)
};

/// The output of reconstruct().
struct Result {
  std::vector<Curve> curves;    ///< every curve found, closed and open
  std::vector<Sample> samples;  ///< one per input point, in input order
  Stats stats;

  /// Input indices that lie on no curve, ascending.
  [[nodiscard]] std::vector<std::uint32_t> removed() const {
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < samples.size(); ++i)
      if (samples[i].kind == SampleClass::removed) out.push_back(i);
    return out;
  }
};

/// "fitconnect" / "hnn-crust".
std::string to_string(Method method);
/// "curve" / "terminus" / "corner" / "removed".
std::string to_string(SampleClass kind);
/// Parses "fitconnect", "hnn-crust" or "hnn_crust"; throws InvalidInput otherwise.
Method parse_method(const std::string& text);
/// "tiled" / "reference".
std::string to_string(Schedule schedule);
/// Parses "tiled" or "reference"; throws InvalidInput otherwise.
Schedule parse_schedule(const std::string& text);

}  // namespace fitconnect
