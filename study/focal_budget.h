#pragma once
// What the focal stray light is made of, and how clean the lens must stay (the report's first
// screen, issue 15):
//  - worst_focal_breakdown: the albedo case with the most focal stray irradiance (albedo + Sun),
//    split by mechanism (direct, baffle light, optics scatter, ghosts: docs/cli.md by_mechanism)
//    and by lumped lens-scatter term (a traced lens: by surface and term, lens_sK:TERM, and summed
//    by term), each through the same convolution as the total (the PST
//    table interpolates log-linearly between samples, so the parts add up to the total only to
//    the interpolation's curvature, ~0.1 % on the default 1° grid);
//  - cleanliness_limit: the lowest IEST-STD-CC1246E level at which the design star stops being
//    detected in some albedo case or orbit sample, every cl term (the lumped one, or each traced
//    surface's) set to that level. The traced light is reused: a cl term's share
//    of the focal PST scales exactly with the covered fraction (the size distribution's shape does
//    not depend on the level, raytrace/particle_scatter.h), so the focal curve at level L is
//        PST_focal(L) = PST_focal − Σ_cl PST_cl + Σ_cl PST_cl · PAC(L)/PAC(L_cl)
//    and each trial level reruns only the convolutions, the orbit sweep and the verdicts; a
//    bisection in log L over [1, 1000]. The specular beam's own extra loss at the new level (2·PAC:
//    1.2 % at level 570, 3.3 % at 700, 23 % at 1000) is neglected, on the star's signal and on the
//    specular stray parts alike.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "study/run_setup.h"

namespace stray::study {

struct ChainResult;  // study/chain.h

struct FocalBreakdown {
  bool available = false;
  std::string where;                        // "H = 500 km, φ = 22.5°"
  double total_w_m2 = 0, total_err_w_m2 = 0;  // albedo + Sun
  std::array<double, 4> by_mechanism_w_m2{};  // raytrace::Mechanism order
  std::vector<std::pair<std::string, double>> lens_terms_w_m2;  // "cl:300" (traced: "lens_s3:cl:300") → W/m²
  struct TermTotal {
    std::string term;       // "cl:300"
    double w_m2 = 0;        // summed over the surfaces that have it
    int surfaces = 0;       // 1 for the lumped model
  };
  std::vector<TermTotal> by_term;
};
FocalBreakdown worst_focal_breakdown(const RunSetup& setup, const ChainResult& result);

struct CleanlinessLimit {
  bool computed = false;
  std::string reason;                   // why not, when not computed
  std::vector<double> levels_now;       // the scenario's cl levels
  std::optional<double> failing_level;  // the lowest level with a missed detection (to 0.1 %)
  bool fails_at_every_level = false;    // already missed at level 1
  double margin_at_limit = 0;           // the smallest margin just below the limit
  std::string where;                    // where the detection fails first
  int evaluations = 0;
};
CleanlinessLimit cleanliness_limit(const RunSetup& setup, const ChainResult& result);

}  // namespace stray::study
