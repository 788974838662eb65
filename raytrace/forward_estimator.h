#pragma once
// Forward Monte Carlo PST (docs/model.md §1): paths start on the collimated source disk
// (raytrace/collimated_source.h), weight 1 each, and are traced through the scene:
//  - a segment crossing the receiver's aperture disk ends the path there; it scores in full when
//    it is order 0 (direct), when the previous vertex was specular, or always in analog mode;
//  - at every non-specular vertex (NEE mode) the receiver's sample_connection gives a direction,
//    and an unoccluded shadow ray scores throughput·f·cos θ_s·G (raytrace/receiver.h);
//  - a segment leaving a non-specular vertex that crosses the receiver is the same light NEE
//    already counted: with multiple importance sampling (default) the two share it by the balance
//    heuristic, w_nee = p_nee/(p_nee + p_bsdf), w_bsdf = p_bsdf/(p_nee + p_bsdf), which keeps the
//    variance bounded where G = cos·cos/r² diverges (wall points at the aperture rim); without it
//    such a crossing never scores (NEE only). Either way nothing is counted twice;
//  - the path continues by sampling the scatter model (throughput ·= weight), with Russian
//    roulette below a throughput threshold (survivors divided by the survival probability: unbiased),
//    and is cut after max_order scatter events (the cut power is reported as truncated).
//  - with the ideal lens's lumped scatter (raytrace/lens_scatter.h, docs/model.md §5.3) a crossing
//    scores its specular part × T_s as above, and its scattered part onto the mask by next-event
//    estimation to a uniform mask point and by sampling the lens BSDF (balance heuristic, no ray);
//    light reaches that pupil from a vertex by the continued path or by next-event estimation to a
//    uniform point of the aperture disk (one shadow ray), again by the balance heuristic.
// Scores are normalised by disk_area/averaging_area so that PST = mean path score. Each path uses
// Rng(seed, angle index, path index).
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "raytrace/collimated_source.h"
#include "raytrace/pst_problem.h"
#include "raytrace/pst_tally.h"

namespace stray::raytrace {

class PathRecorder;

PstCurve estimate_forward(const PstProblem& problem, std::span<const SourceDirection> directions,
                          const PstOptions& options, bool next_event_estimation);

// The forward paths of one block of one source direction, as estimate_forward traces them
// (raytrace/block_runner.h schedules the blocks); shared with the adjoint's forward pass.
class ForwardBlocks {
 public:
  ForwardBlocks(const PstProblem& problem, std::span<const SourceDirection> directions, const PstOptions& options,
                bool next_event_estimation);
  // recorder (optional, raytrace/top_paths.h): told of each path's start and of every score's path.
  void trace(std::size_t angle, std::uint64_t block, Tally& tally, PathRecorder* recorder = nullptr) const;

 private:
  const PstProblem& problem_;
  const PstOptions& options_;
  bool nee_;
  std::vector<CollimatedSource> sources_;
};

// The trigger of PstOptions::target_rel_err: every point's 1σ is at most `target` of its PST (a
// point that no path has reached yet, PST = σ = 0, counts as met: at θ = 90° none ever will).
bool relative_error_reached(std::span<const PstPoint> points, double target);

// A mixture of collimated sources (an extended source such as the Earth, seen as many small
// cells): estimates Σ_k w_k·PST(s_k) in one forward run of options.paths_per_angle paths with
// next-event estimation (and MIS per options). Each path picks k with probability w_k/W
// (W = Σ w_k, by a CDF table) and starts uniformly on a disk normal to s_k that covers the
// projection of a bounding cylinder of the scene (axis ∥ z through the vertices' x-y box centre,
// radius covering every vertex and the exit disk); its score is the collimated path's score × W,
// so the mean path score is an unbiased estimate of Σ_k w_k·PST(s_k) and the 1σ error is that of
// the mean. Weights ≥ 0 (finite, W > 0). Path i uses Rng(seed, kMixtureStream, i); blocks of
// kPathsPerBlock paths are merged in block order: bit-identical for any thread count.
// The returned point has theta_deg = psi_deg = 0; every score field (pst, direct, scattered,
// by_order, by_part) is in units of Σ w·PST (e.g. W/m² when w are normal irradiances in W/m²).
inline constexpr std::uint64_t kMixtureStream = 0x6d69787475726531ull;
PstPoint estimate_forward_mixture(const PstProblem& problem, std::span<const SourceDirection> directions,
                                  std::span<const double> weights, const PstOptions& options);

// The sampling table of such a mixture (CDF of the weights, directions towards the sources, the
// scene's bounding cylinder), built once per run and shared read-only by every path.
class MixtureSource {
 public:
  MixtureSource(const PstProblem& problem, std::span<const SourceDirection> directions, std::span<const double> weights);
  double total_weight() const { return total_; }  // W = Σ w_k
  // Path i's source: picks k from rng (one uniform draw) and returns the covering disk normal to s_k.
  CollimatedSource pick(Rng& rng) const;

  struct Bounds {
    double cx = 0, cy = 0, zmin = 0, zmax = 0, radius_m = 0;
  };

 private:
  std::vector<double> cdf_;
  std::vector<Eigen::Vector3d> towards_;
  Bounds bounds_;
  double total_ = 0.0;
};

// For tallies beyond PST (raytrace/focal_map.h): trace paths [first_path, last_path) of `source`
// exactly as estimate_forward with next-event estimation does (path i uses Rng(seed, stream, i);
// estimate_forward's stream is the angle index), folding them into `tally`, and tell `hook` (may be
// null) of every score: where the scored light lands on the focal plane (metres; the ideal lens's
// image of the direction in which it crosses the lens — the path's segment, or the NEE connection —
// or the traced lens's detector point) and the score in PST units (already × disk area/averaging area).
using ForwardScoreHook = std::function<void(const Eigen::Vector2d& landing_m, double score, int order)>;
void trace_forward_paths(const PstProblem& problem, const CollimatedSource& source, std::uint64_t stream,
                         std::uint64_t first_path, std::uint64_t last_path, const PstOptions& options,
                         Tally& tally, const ForwardScoreHook* hook);

// The same for paths [first_path, last_path) of a mixture, exactly as estimate_forward_mixture
// traces them (Rng(seed, kMixtureStream, i); scores already × W·disk area/averaging area).
void trace_forward_mixture_paths(const PstProblem& problem, const MixtureSource& source, std::uint64_t first_path,
                                 std::uint64_t last_path, const PstOptions& options, Tally& tally,
                                 const ForwardScoreHook* hook);

}  // namespace stray::raytrace
