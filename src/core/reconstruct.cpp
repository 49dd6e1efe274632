// reconstruct(): a short orchestration that follows the paper.
//   §9 prepare the input (unit frame, duplicates merged)
//   §3 HNN-Crust, or §4 FitConnect's Algorithm 1 (visit loop with termini, corners, outliers)
//   order the curves and check the manifold guarantees
//   §4.4 blend the fits to denoise the output vertices
//   map everything back to the caller's frame and indices
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>

#include "core/blend.h"
#include "core/connect.h"
#include "core/features.h"
#include "core/pass_fits.h"
#include "core/curves.h"
#include "core/geometry.h"
#include "core/hnn_crust.h"
#include "core/huge_pages.h"
#include "core/neighbors.h"
#include "core/parallel.h"
#include "core/spatial_order.h"
#include "core/tile_phase.h"
#include "core/work_set.h"
#include "fitconnect/fitconnect.h"

namespace fitconnect {
namespace {

using namespace detail;
using Clock = std::chrono::steady_clock;

/// Seconds since `since`, and resets it to now (for Stats::phases).
double lap(Clock::time_point& since) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - since).count();
  since = now;
  return s;
}

/// What a connectivity method produced on the distinct samples.
struct Connection {
  Links links;                // in the internal (spatial) numbering, as `fit` below
  std::vector<State> state;   // empty for HNN-Crust
  // Empty for HNN-Crust. In the internal (spatial) numbering, unlike the rest: sample u of the
  // work set has fit[order.unrank[u]], whose side lists hold internal indices too (only the
  // circle is read from here on).
  std::vector<PointFit> fit;
  std::vector<Point> blended;  // §4.4 output positions (work frame); empty unless denoised
  std::vector<FitResiduals> residuals;  // of each fit over its fitted points (for Sample::noise)
};

/// The residuals of p's final fit over {p} ∪ L0 ∪ L1 (e(p) of ALGORITHM.md §6.5 and the rms).
FitResiduals fit_residuals(const PointFit& f, std::span<const Point> points, std::uint32_t p) {
  const CircleFit& c = f.circle;
  FitResiduals res;
  double sum = 0.0;
  auto add = [&](std::uint32_t q) {
    const double r = c.residual(points[q]);
    res.max_abs = std::max(res.max_abs, std::abs(r));
    sum += r * r;
  };
  add(p);
  for (std::uint32_t q : f.side.all()) add(q);
  res.rms = std::sqrt(sum / static_cast<double>(f.size()));
  return res;
}

/// FitConnect on the internally (spatially) numbered samples; the result in work-set numbering.
Connection run_fitconnect(const NeighborIndex& index, const SpatialOrder& order,
                          const Options& options, Stats& stats) {
  auto t = Clock::now();
  Connection out;
  const std::size_t n = index.size();
  if (n < 3) {
    // Too few samples for a fit (§9.2): two distinct samples make one open edge.
    out.links.assign(n, {kNone, kNone});
    out.state.assign(n, State::removed);
    if (n == 2) {
      out.links[0][0] = 1;
      out.links[1][0] = 0;
      out.state = {State::terminus, State::terminus};
    }
    out.fit.resize(n);
    out.residuals.resize(n);
    return out;
  }
  // The schedule's keys: the work-set index (REF's order), or that order tile by tile.
  std::vector<std::uint32_t> tiled_key, tiled_unkey;
  const bool tiled = options.schedule == Schedule::tiled;
  if (tiled) {
    make_tiled_visit_order(order, tiled_key, tiled_unkey);
    stats.tiles = order.tile_start.size();
  }
  auto schedule = make_schedule(options.schedule, n, options.max_passes,
                                tiled ? std::span<const std::uint32_t>(tiled_key) : order.rank,
                                tiled ? std::span<const std::uint32_t>(tiled_unkey) : order.unrank);
  ConnectState st(index, std::move(schedule), order.rank, order.unrank);
  st.bound_open_ends = options.bound_open_ends;
  st.remove_fit_outliers = options.remove_fit_outliers;
  st.reject_noisier_end_fits = options.reject_noisier_end_fits;
  st.spare_clean_curves = options.spare_clean_curves;
  const unsigned threads = resolve_threads(options.threads);
  // The settled share can fall back a little (a purge makes settled samples pending again); a
  // progress display should not, so the caller sees the highest share so far.
  std::function<void(double)> progress;
  if (options.progress)
    progress = [&options, shown = 0.0](double settled) mutable {
      shown = std::max(shown, settled);
      options.progress(shown);
    };
  TilePhaseCounters tile_phase;
  if (tiled && order.tile_start.size() > 1) {
    stats.phases.neighbours += lap(t);
    // Every tile on its own first, in parallel (tile_phase.h), then the passes over all samples;
    // the tiles' first neighbour lists are fetched there, and the time counts as the visits'.
    tile_phase = run_tile_phase(st, order, TiledOrder{tiled_key, tiled_unkey}, threads,
                                options.max_passes, options.max_operations, progress);
  } else {
    prefetch_neighbours(st, threads);
    stats.phases.neighbours += lap(t);
  }
  {
    // With a second core, each pass's fits are made ahead of its visits (same results).
    std::optional<PassFits> ahead;
    if (threads > 1) st.ahead = &ahead.emplace(st);
    run_visit_loop(st, progress, options.max_operations);
    if (ahead) ahead->finish();
    st.ahead = nullptr;
  }
  // Isolated samples the curves pass on detours or end in (docs/algorithm.md "Isolated samples off
  // the curves"): after the loop, so the run is REF's.
  if (st.remove_fit_outliers) drop_isolated_detours(st);
  // Edges that join separate curves across empty space (docs/algorithm.md "Edges across empty
  // space"), after the loop too.
  if (st.reject_noisier_end_fits) cut_edges_across_empty_space(st);
  check_invariants(st, "reconstruction");
  stats.passes = tile_phase.passes + st.pending->passes() - (st.counters.stalled ? 1 : 0);
  stats.visits = st.counters.visits;
  stats.fits = st.counters.fits;
  stats.operations = st.counters.operations;
  for (const GrowingNeighbors& k : st.knn)
    stats.largest_neighbourhood = std::max<std::uint64_t>(stats.largest_neighbourhood, k.size());
  stats.pass_cap_hit = st.pending->cap_hit() || tile_phase.cap_hit;
  // Which samples lie on noise-free stretches of curve, for the blending (needs K(p)'s cache).
  // Asked only where the loop met a clean fit or neighbourhood: noisy inputs have none.
  std::vector<std::uint8_t> clean;
  if (options.denoise && options.local_blend &&
      (st.clean_fixed_count > 0 || st.local_clean_found > 0))
    clean = clean_samples(st.points, st.state, st.fit, threads, [&st](std::uint32_t k) {
      return !st.local_clean.empty() && st.local_clean[k] != 0 ? st.local_clean[k] == 2
                                                                : clean_neighbourhood(st.index, k, st.knn[k]);
    });
  // Towards the output. The neighbour lists and R(q) are done with: free them
  // first, so that the blending's and the output's arrays can reuse their memory (at 10^6
  // samples each megabyte first touched costs milliseconds, docs/performance.md).
  std::vector<GrowingNeighbors>().swap(st.knn);
  std::vector<std::uint32_t>().swap(st.prefetched);
  st.referrers = ReferrerLists(0);
  if (options.denoise) {
    // Blending reads every fit's neighbours' fits: in the spatial numbering those sit close in
    // memory (in the work set's they are scattered when the input order is); the sums are still
    // made in the work set's order, so the positions are the same bit for bit.
    lap(t);  // the visit loop's time is booked by the caller
    const std::vector<Point> blended =
        blend_positions(st.points, st.state, st.links, st.fit, threads, order.unrank,
                        options.local_blend, clean);
    out.blended = large_vector<Point>(n);
    parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) out.blended[order.rank[i]] = blended[i];
    });
    stats.phases.denoise += lap(t);
  }
  // The residuals read every fit's neighbours too: also in the spatial numbering (no allocation
  // in the loop: it runs on worker threads).
  out.residuals = large_vector<FitResiduals>(n);
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (auto i = static_cast<std::uint32_t>(begin); i < end; ++i)
      if (st.fit[i].exists()) out.residuals[order.rank[i]] = fit_residuals(st.fit[i], st.points, i);
  });
  out.links = std::move(st.links);
  out.state = large_vector<State>(n);
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {  // each i on its own
    for (std::size_t i = begin; i < end; ++i) out.state[order.rank[i]] = st.state[i];
  });
  // The fits stay in the internal numbering: permuting them in place followed the permutation's
  // cycles, one dependent random access per sample (docs/performance.md, fourteenth round).
  out.fit = std::move(st.fit);
  return out;
}

/// Signed area of a closed polygon (positive when counter-clockwise).
double signed_area(const std::vector<std::uint32_t>& cycle, std::span<const Point> pts) {
  double a = 0.0;
  for (std::size_t i = 0; i < cycle.size(); ++i)
    a += cross(pts[cycle[i]], pts[cycle[(i + 1) % cycle.size()]]);
  return 0.5 * a;
}

void fill_sample_fit(Sample& s, const PointFit& f, const FitResiduals& res, std::uint32_t u,
                     const WorkSet& work) {
  if (!f.exists()) return;
  const CircleFit& c = f.circle;
  const Point p = work.points[u];
  s.has_fit = true;
  s.fit_is_line = c.is_line;
  s.fit_center = work.to_original(c.is_line ? c.project(p) : c.center);
  s.fit_radius = c.is_line ? 0.0 : work.to_original(c.radius);
  s.normal = c.normal_at(p);
  s.noise = work.to_original(res.max_abs);
  s.rms_residual = work.to_original(res.rms);
}

}  // namespace

Result reconstruct(std::span<const Point> input, const Options& options) {
  const auto start = Clock::now();
  auto t = start;
  validate_input(input, options.max_points);
  // One thread asked means one thread, also for faulting in large buffers (huge_pages.h).
  const ParallelFaultsScope faults(resolve_threads(options.threads) > 1);
  const WorkSet work = make_work_set(input);
  // Internally the samples are numbered along a space-filling curve (memory locality only; the
  // results are those of the work set's order, see spatial_order.h).
  const SpatialOrder order = make_spatial_order(work.points);
  const std::vector<Point> local = permute_points(work.points, order);
  Result result;
  result.stats.phases.prepare = lap(t);
  const NeighborIndex index(local, order.rank, order.unrank);
  result.stats.phases.neighbours = lap(t);

  result.stats.method = to_string(options.method);
  const unsigned threads = resolve_threads(options.threads);
  result.stats.threads = threads;
  Connection conn;
  const double tree_seconds = result.stats.phases.neighbours;
  switch (options.method) {
    case Method::hnn_crust: conn.links = hnn_crust(index); break;
    case Method::fitconnect: conn = run_fitconnect(index, order, options, result.stats); break;
  }
  // run_fitconnect() booked its k-NN prefetch under neighbours and its blending under denoise; the
  // rest since the tree is connect.
  result.stats.phases.connect = lap(t) - (result.stats.phases.neighbours - tree_seconds) -
                                result.stats.phases.denoise;
  // Output positions in the work frame: blended (§4.4) or the raw samples.
  const std::vector<Point>& positions = conn.blended.empty() ? work.points : conn.blended;
  auto chains = extract_chains(conn.links, order.rank, order.unrank);

  // Per-sample data in the caller's indices; duplicates point at their representative.
  const auto n = static_cast<std::uint32_t>(input.size());
  result.samples = large_vector<Sample>(n);
  parallel_for(n, threads, [&](std::size_t begin, std::size_t end) {
    for (auto i = static_cast<std::uint32_t>(begin); i < end; ++i) {
      Sample& s = result.samples[i];
      s.position = input[i];
      const std::uint32_t u = work.unique_of[i];
      const std::uint32_t rep = work.original[u];
      if (rep != i) s.duplicate_of = rep;
      else if (!conn.fit.empty())
        fill_sample_fit(s, conn.fit[order.unrank[u]], conn.residuals[u], u, work);
    }
  });
  result.stats.duplicates = n - work.points.size();
  for (auto& chain : chains) {
    // Closed curves wind counter-clockwise, starting at their smallest index.
    if (chain.closed && signed_area(chain.vertices, work.points) < 0)
      std::reverse(chain.vertices.begin() + 1, chain.vertices.end());
    Curve curve;
    curve.closed = chain.closed;
    const auto curve_id = static_cast<std::uint32_t>(result.curves.size());
    double sum = 0.0, sum2 = 0.0;
    const std::size_t m = chain.vertices.size();
    curve.indices.reserve(m);
    curve.points.reserve(m);
    for (std::size_t j = 0; j < m; ++j) {
      const std::uint32_t u = chain.vertices[j];
      const std::uint32_t i = work.original[u];
      Sample& s = result.samples[i];
      s.curve = curve_id;
      // Unmoved vertices keep the caller's exact coordinates (no round trip through the frame).
      if (!(positions[u] == work.points[u])) s.position = work.to_original(positions[u]);
      // §6.4: normals point to the right of the walking direction (outwards on the
      // counter-clockwise closed curves), whichever side each fit's centre lies on.
      if (s.has_fit) {
        const std::uint32_t prev = chain.vertices[j > 0 ? j - 1 : (chain.closed ? m - 1 : 0)];
        const std::uint32_t next = chain.vertices[j + 1 < m ? j + 1 : (chain.closed ? 0 : m - 1)];
        const Point tangent = work.points[next] - work.points[prev];
        if (cross(tangent, s.normal) > 0) s.normal = -1.0 * s.normal;
      }
      const bool corner = !conn.state.empty() && conn.state[u] == State::corner;
      s.kind = corner                                   ? SampleClass::corner
               : degree(conn.links, order.unrank[u]) == 2 ? SampleClass::curve
                                                          : SampleClass::terminus;
      curve.indices.push_back(i);
      curve.points.push_back(s.position);
      curve.noise.max = std::max(curve.noise.max, s.noise);
      sum += s.noise;
      sum2 += s.noise * s.noise;
    }
    curve.noise.mean = sum / static_cast<double>(m);
    curve.noise.rms = std::sqrt(sum2 / static_cast<double>(m));
    result.curves.push_back(std::move(curve));
  }
  result.stats.phases.output = lap(t);
  result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace fitconnect
