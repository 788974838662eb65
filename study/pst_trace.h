#pragma once
// One set-up of a traced PST for every caller (`stray pst`, `stray render`, the chain, the sweep):
// the problem (scene, one scatter model per part from the material rules, the receiver), the
// source directions of an angle × azimuth grid, the estimator options with a progress line on
// stderr, and the curve's points labelled with the angles exactly as the user gave them.
//
//   const raytrace::PstProblem problem = pst_problem(scene, rules, receiver);
//   const auto dirs = source_directions(angles_deg, azimuths_deg);
//   raytrace::PstCurve curve = with_progress("pst", options, [&](const raytrace::PstOptions& o) {
//     return raytrace::compute_pst(problem, dirs, method, o);
//   });
//   label_points(curve, angles_deg, azimuths_deg);
#include <limits>
#include <string_view>
#include <utility>
#include <vector>

#include "core/log.h"
#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"

namespace stray::study {

// first_lens_part: where a traced lens's parts begin (raytrace/pst_problem.h); none by default.
raytrace::PstProblem pst_problem(const raytrace::Scene& scene, const std::vector<raytrace::MaterialRule>& rules,
                                 const raytrace::Receiver& receiver,
                                 std::size_t first_lens_part = std::numeric_limits<std::size_t>::max());

// Every (θ, ψ) pair, θ outer and ψ inner, in radians.
std::vector<raytrace::SourceDirection> source_directions(const std::vector<double>& angles_deg,
                                                         const std::vector<double>& azimuths_deg);

// Points of a curve traced over source_directions(angles_deg, azimuths_deg) get exactly those
// degree values back (no round trip through radians).
void label_points(raytrace::PstCurve& curve, const std::vector<double>& angles_deg,
                  const std::vector<double>& azimuths_deg);

// run(options) with options.progress drawing the progress line `label` (core/log.h), finished
// when run returns or throws.
template <typename Run>
auto with_progress(std::string_view label, raytrace::PstOptions options, Run&& run) {
  Progress progress(label, 1.0);
  options.progress = [&progress](double fraction) { progress.update(fraction); };
  auto result = std::forward<Run>(run)(std::as_const(options));
  progress.finish();
  return result;
}

}  // namespace stray::study
