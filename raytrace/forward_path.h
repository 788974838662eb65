#pragma once
// The per-path core of the forward estimators (raytrace/forward_estimator.h), shared by the ideal
// receivers (forward_estimator.cpp) and the traced lens (raytrace/lens_path.cpp).
#include "core/random.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/pst_problem.h"
#include "raytrace/surface_scatter.h"
#include "raytrace/top_paths.h"

namespace stray::raytrace {

struct PathContext {
  const PstProblem& problem;
  const PstOptions& options;
  bool nee;
  bool mis;
  double score_scale;  // disk area / averaging area
  const ForwardScoreHook* hook = nullptr;  // optional: told of every score with its landing point
  PathRecorder* recorder = nullptr;        // optional (ideal receivers): records each score's path
};

// Trace one path starting with `ray` (sampled on its source disk) and fold its scores into the
// block tally: trace_ideal_path for the exit and ideal-lens receivers, trace_lens_path for a
// traced lens; trace_path picks by the receiver. Through a traced lens, direct light is split at
// partial reflections up to PstOptions::max_ghost_order (lens_path.cpp): a path's branches all draw
// from `rng` in a fixed order and fold into one path score.
void trace_ideal_path(const PathContext& c, Ray ray, Rng& rng, Tally& tally);
void trace_lens_path(const PathContext& c, Ray ray, Rng& rng, Tally& tally);
inline void trace_path(const PathContext& c, Ray ray, Rng& rng, Tally& tally) {
  if (c.problem.receiver.traced())
    trace_lens_path(c, ray, rng, tally);
  else
    trace_ideal_path(c, ray, rng, tally);
}

// The specular chain through the optics (raytrace/lens_path.cpp): from `ray`, every refraction,
// Fresnel or total internal reflection (raytrace/dielectric_interface.h) and detector reflection is
// followed until the chain meets a mesh part, the detector absorbs it, it escapes, or it exceeds
// kMaxOpticalEvents (truncated). `reflected` is set when any reflection happened. Every event is a
// roulette (one draw; the ghost splitting of trace_lens_path uses the same chain internally, split).
// A surface with scatter (raytrace/surface_scatter.h) passes its specular fraction 1 − TIS −
// absorbed, multiplied into ChainEnd::weight (no draw); with `adjoint` the ray runs against the light
// (from the detector), so each side's incidence is taken from the reversed directions.
// Both receiver-side next-event techniques of lens_path.cpp are recognised on a chain's first
// segment: first_part (the lens's first surface) and first_on_detector.
inline constexpr int kMaxOpticalEvents = 200;
struct ChainEnd {
  // surface_scatter: the chain's light scattered at an optical surface (trace_lens_path only).
  enum class Kind { mesh, detector, escaped, truncated, surface_scatter } kind = Kind::escaped;
  Hit hit;                    // Kind::mesh: the mesh hit of `ray` (left at the segment that meets it);
                              // Kind::surface_scatter: the surface's part
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // Kind::detector: where it is absorbed; Kind::surface_scatter: where it scattered
  bool on_mask = false;       // Kind::detector: the mask transmits there
  int first_part = -1;         // the part the chain's first segment met (-1: none), and where
  double first_distance_m = 0.0;
  bool first_on_detector = false;  // the chain's first segment ended on the detector, absorbed there
  int events = 0;                  // optical events on the way (Kind::mesh: before the mesh hit)
  double weight = 1.0;             // follow_optics: the product of the surfaces' specular fractions
  ScatterSide side;                // Kind::surface_scatter: the side it scattered on
};
ChainEnd follow_optics(const PstProblem& problem, Ray& ray, Rng& rng, bool& reflected, bool adjoint = false);

}  // namespace stray::raytrace
