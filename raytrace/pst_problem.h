#pragma once
// What a PST run needs, shared by every estimator: the scene, one scatter model per part, the
// receiver, and the run options. An estimator is a function
//     PstCurve estimate_xxx(const PstProblem&, std::span<const SourceDirection>, const PstOptions&)
// that fills the same Tally/PstPoint breakdowns (raytrace/pst_tally.h); compute_pst() picks one by
// PstMethod: estimate_forward (raytrace/forward_estimator.h) and estimate_adjoint
// (raytrace/adjoint_estimator.h) share Scene, ScatterModel, Receiver and Tally unchanged.
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "raytrace/collimated_source.h"
#include "raytrace/pst_tally.h"
#include "raytrace/receiver.h"
#include "raytrace/scatter_model.h"
#include "raytrace/scene.h"
#include "raytrace/surface_scatter.h"

namespace stray::raytrace {

struct PstProblem {
  const Scene* scene = nullptr;
  std::vector<ScatterModel> materials;  // one per scene part, in part order
  Receiver receiver = Receiver::exit_aperture(1.0);
  // Parts from this index on belong to the lens (its mechanical mesh parts, appended after the
  // baffle's, and the optical surfaces): a scatter there is "optics_scatter" in by_mechanism.
  std::size_t first_lens_part = std::numeric_limits<std::size_t>::max();

  // Tallies' parts: the scene's, then one per term of the receiver's lumped lens scatter
  // ("lens_scatter:TERM", raytrace/lens_scatter.h), then one per term of each traced surface's
  // scatter ("lens_s3:cl:300", raytrace/surface_scatter.h), where a score scattered there last is
  // counted (an optical surface's own part never scores).
  std::size_t tally_part_count() const { return surface_term_part(static_cast<int>(scene->part_count()), 0); }
  std::vector<std::string> tally_part_names() const {
    std::vector<std::string> names = scene->part_names();
    if (const LensScatter* s = receiver.lens_scatter())
      for (std::size_t i = 0; i < s->term_count(); ++i) names.push_back("lens_scatter:" + s->term(i).description);
    for (std::size_t p = scene->mesh_part_count(); p < scene->part_count(); ++p)
      if (const SurfaceScatter* s = surface_scatter(static_cast<int>(p)))
        for (std::size_t i = 0; i < s->transmitted.term_count(); ++i)
          names.push_back(scene->part_name(static_cast<int>(p)) + ":" + s->transmitted.term(i).description);
    return names;
  }
  std::size_t lens_scatter_part(std::size_t term) const { return scene->part_count() + term; }
  // The tally part of term `term` of the scatter of optical surface `part`.
  std::size_t surface_term_part(int part, std::size_t term) const {
    std::size_t k = surface_terms_begin();
    for (int p = static_cast<int>(scene->mesh_part_count()); p < part; ++p)
      if (const SurfaceScatter* s = surface_scatter(p)) k += s->transmitted.term_count();
    return k + term;
  }

 private:
  const SurfaceScatter* surface_scatter(int part) const {
    const OpticalSurface* o = scene->optical(part);
    return o ? o->scatter.get() : nullptr;
  }
  std::size_t surface_terms_begin() const {
    const LensScatter* s = receiver.lens_scatter();
    return scene->part_count() + (s ? s->term_count() : 0);
  }
};

enum class PstMethod {
  forward,         // path tracing from the source, next-event estimation at non-specular vertices
  forward_analog,  // path tracing from the source, scores only when a path crosses the receiver
  adjoint,         // from the receiver, all directions at once (raytrace/adjoint_estimator.h)
  adjoint_binned,  // the adjoint with escape directions sampled through the entrance opening and
                   // scored into solid-angle bins about the directions (raytrace/adjoint_estimator.h)
};
const char* method_name(PstMethod m);

struct PstOptions {
  std::uint64_t paths_per_angle = 100'000;
  int max_order = 6;            // paths are cut after this many scatter events (reported)
  std::uint64_t seed = 1;
  bool russian_roulette = true;
  // Forward with NEE: weight NEE and BSDF-sampled receiver hits by the balance heuristic (MIS).
  // Off: NEE only (BSDF-sampled hits after a non-specular vertex never score).
  bool multiple_importance = true;
  double roulette_threshold = 1e-3;
  // Traced lens, forward only (the adjoint's own forward pass): a path whose first scatter vertex is
  // reached without any optical event (lit directly) ends there, its power counted as truncated;
  // through a lens with surface scatter it goes on but scores only what scatters at a lens surface
  // (raytrace/lens_path.cpp).
  bool first_scatter_through_optics_only = false;  // below this throughput a path survives with p = throughput/threshold
  // Traced lens, forward (and the adjoint's forward pass): direct light (no scatter yet) is split
  // deterministically at each partial reflection (Fresnel, coating, detector) until it has taken this
  // many, then sampled by roulette (raytrace/lens_path.cpp). 0: roulette throughout.
  int max_ghost_order = 2;
  // Called from worker threads with the fraction of work done (0..1); may be empty.
  std::function<void(double)> progress;
  // > 0: stop after the first chunk of blocks (raytrace/block_runner.h) at which every direction's
  // PST has a 1σ of at most this fraction of itself; paths_per_angle is then the most traced.
  double target_rel_err = 0.0;
  // adjoint_binned: the full widths of the bins about each direction (raytrace/direction_bins.h),
  // in θ and in ψ (2π or more: the whole ring of the θ bin). 0: the default, θ the smaller of 0.5°
  // and the closest spacing of the directions' distinct θ, ψ the whole ring when the receiver is
  // axially symmetric (an InputError otherwise: the width must then be given).
  double bin_theta_rad = 0.0;
  double bin_psi_rad = 0.0;
};

struct PstCurve {
  std::string receiver;
  std::string method;
  std::uint64_t paths_per_angle = 0;  // traced (fewer than asked when the target stopped the run)
  std::vector<PstPoint> points;  // one per SourceDirection, in order
  double target_rel_err = 0.0;   // the trigger asked (0: none)
  bool target_reached = false;
  double bin_theta_rad = 0.0, bin_psi_rad = 0.0;  // adjoint_binned: the bins used (0: point estimates)
};

// Paths per block: scores are summed per block and blocks merged in block order, so the result
// is bit-identical for any thread count.
inline constexpr std::uint64_t kPathsPerBlock = 1024;

PstCurve compute_pst(const PstProblem& problem, std::span<const SourceDirection> directions, PstMethod method,
                     const PstOptions& options);

}  // namespace stray::raytrace
