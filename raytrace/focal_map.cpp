#include "raytrace/focal_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "core/error.h"
#include "core/units.h"
#include "raytrace/forward_estimator.h"

namespace stray::raytrace {
namespace {

// At most this many rasters exist at once (one per chunk of consecutive blocks).
constexpr std::size_t kMaxChunks = 32;

struct ChunkTally {
  std::vector<double> power_w;  // per pixel, for E_in = 1 W/m²
  double direct_w = 0.0, scattered_w = 0.0;
};


}  // namespace

double FocalMapResult::integral_w() const {
  double sum = 0.0;
  for (double e : irradiance_w_m2) sum += e;
  return sum * pixel_area_m2();
}

namespace {

// Traces paths [first, last) into `tally`, telling `hook` of every score.
using BlockTracer = std::function<void(std::uint64_t first, std::uint64_t last, Tally& tally, const ForwardScoreHook* hook)>;

PstProblem map_problem(const PstProblem& problem, const FocalMapSpec& spec) {
  STRAY_CHECK(problem.scene != nullptr);
  STRAY_CHECK(problem.materials.size() == problem.scene->part_count());
  STRAY_CHECK(problem.receiver.kind() == Receiver::Kind::focal || problem.receiver.traced());
  STRAY_CHECK(spec.cols > 0 && spec.rows > 0 && spec.width_m > 0 && spec.height_m > 0);
  PstProblem mapped = problem;
  const geometry::FocalMask rectangle = geometry::FocalMask::rectangle(spec.width_m / 2, spec.height_m / 2);
  mapped.receiver = problem.receiver.with_mask(rectangle);
  return mapped;
}

// The one mechanism of both maps: blocks of kPathsPerBlock paths traced by `trace`, their scores
// binned into per-chunk rasters (chunks of consecutive blocks, fixed by N only) merged in chunk
// order, block tallies merged in block order.
FocalMapResult map_paths(const PstProblem& mapped, const PstOptions& options, const FocalMapSpec& spec,
                         const BlockTracer& trace, double theta_deg, double psi_deg) {
  STRAY_CHECK(options.max_order >= 0 && options.paths_per_angle > 0);
  const Receiver& receiver = mapped.receiver;
  const double hx = spec.width_m / 2, hy = spec.height_m / 2;
  const std::size_t parts = mapped.tally_part_count();
  const std::uint64_t n_paths = options.paths_per_angle;
  const std::size_t n_blocks = static_cast<std::size_t>((n_paths + kPathsPerBlock - 1) / kPathsPerBlock);
  const std::size_t blocks_per_chunk = (n_blocks + kMaxChunks - 1) / kMaxChunks;
  const std::size_t n_chunks = (n_blocks + blocks_per_chunk - 1) / blocks_per_chunk;
  const std::size_t pixels = static_cast<std::size_t>(spec.cols) * static_cast<std::size_t>(spec.rows);
  // Watts per unit score: s·A_map/N (A_map = the receiver's averaging area; s in the source's
  // irradiance unit, W/m² for E_in = 1 W/m² or for mixture weights in W/m²).
  const double watts_per_score = receiver.averaging_area_m2() / static_cast<double>(n_paths);
  const double px_w = spec.width_m / spec.cols, px_h = spec.height_m / spec.rows;

  std::vector<Tally> block_tallies(n_blocks, Tally(options.max_order, parts));
  std::vector<ChunkTally> chunks(n_chunks);
  std::atomic<std::size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_chunks, 1), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t chunk = range.begin(); chunk != range.end(); ++chunk) {
      ChunkTally& ct = chunks[chunk];
      ct.power_w.assign(pixels, 0.0);
      const ForwardScoreHook hook = [&](const Eigen::Vector2d& m, double score, int order) {
        // Scores are detected (inside the rectangle) by construction; clamp rounding at the edges.
        const int col = std::clamp(static_cast<int>(std::floor((m.x() + hx) / px_w)), 0, spec.cols - 1);
        const int row = std::clamp(static_cast<int>(std::floor((hy - m.y()) / px_h)), 0, spec.rows - 1);
        const double w = score * watts_per_score;
        ct.power_w[static_cast<std::size_t>(row) * spec.cols + col] += w;
        (order == 0 ? ct.direct_w : ct.scattered_w) += w;
      };
      const std::size_t first_block = chunk * blocks_per_chunk;
      const std::size_t last_block = std::min(n_blocks, first_block + blocks_per_chunk);
      for (std::size_t block = first_block; block < last_block; ++block) {
        const std::uint64_t first = block * kPathsPerBlock;
        const std::uint64_t last = std::min(n_paths, first + kPathsPerBlock);
        trace(first, last, block_tallies[block], &hook);
        const std::size_t finished = ++done;
        if (options.progress) options.progress(static_cast<double>(finished) / static_cast<double>(n_blocks));
      }
    }
  });

  FocalMapResult result;
  result.spec = spec;
  result.focal_length_m = receiver.focal_length_m();
  result.irradiance_w_m2.assign(pixels, 0.0);
  for (const ChunkTally& ct : chunks) {
    for (std::size_t i = 0; i < pixels; ++i) result.irradiance_w_m2[i] += ct.power_w[i];
    result.direct_power_w += ct.direct_w;
    result.scattered_power_w += ct.scattered_w;
  }
  const double pixel_area = px_w * px_h;
  for (double& e : result.irradiance_w_m2) e /= pixel_area;
  Tally total(options.max_order, parts);
  for (const Tally& t : block_tallies) total.merge(t);
  result.pst = finalize(total, theta_deg, psi_deg, mapped.tally_part_names());
  return result;
}

}  // namespace

FocalMapResult estimate_focal_map(const PstProblem& problem, const SourceDirection& direction,
                                  const PstOptions& options, const FocalMapSpec& spec) {
  const PstProblem mapped = map_problem(problem, spec);
  const CollimatedSource source(direction, problem.scene->vertices_m(), mapped.receiver.aperture_radius_m());
  const BlockTracer trace = [&](std::uint64_t first, std::uint64_t last, Tally& tally, const ForwardScoreHook* hook) {
    trace_forward_paths(mapped, source, 0, first, last, options, tally, hook);
  };
  return map_paths(mapped, options, spec, trace, rad_to_deg(direction.theta_rad), rad_to_deg(direction.psi_rad));
}

FocalMapResult estimate_focal_map_mixture(const PstProblem& problem, std::span<const SourceDirection> directions,
                                          std::span<const double> weights, const PstOptions& options,
                                          const FocalMapSpec& spec) {
  const PstProblem mapped = map_problem(problem, spec);
  const MixtureSource source(mapped, directions, weights);
  const BlockTracer trace = [&](std::uint64_t first, std::uint64_t last, Tally& tally, const ForwardScoreHook* hook) {
    trace_forward_mixture_paths(mapped, source, first, last, options, tally, hook);
  };
  return map_paths(mapped, options, spec, trace, 0.0, 0.0);
}

}  // namespace stray::raytrace
