#pragma once
// The direct ray-traced Earth (docs/model.md §2, "Per off-axis angle and through the baffle"): the
// sunlit, visible Earth cells of the albedo integral (albedo/entrance_irradiance.h) as an extended
// source of collimated beams, traced through the meshed baffle to the receiver in one forward run.
//
// Cell k seen from G at off-axis angle θ_k and azimuth ψ_k is a collimated source in the sensor
// frame (boresight +z, ψ = 0 along +x = the scene's psi_reference) from
// s_k = (sin θ_k cos ψ_k, sin θ_k sin ψ_k, cos θ_k), carrying the normal irradiance
// E_n,k = L cos θ_e dA / r_s² (its share of E_n). The receiver irradiance is then
//     E_rx = Σ_k E_n,k · PST_rx(s_k),
// which raytrace::estimate_forward_mixture estimates by sampling cells in proportion to E_n,k.
// It is the same quantity the binned spectrum convolved with a PST curve approximates
// (albedo/pst_table.h convolve()), without binning or interpolation.
#include <cstdint>
#include <vector>

#include "albedo/albedo_scene.h"
#include "albedo/entrance_irradiance.h"
#include "albedo/reflectance_grid.h"
#include "raytrace/collimated_source.h"
#include "raytrace/pst_problem.h"

namespace stray::albedo {

// Cells as sensor-frame source directions with their E_n weights (W/m²), same order.
struct EarthSource {
  std::vector<raytrace::SourceDirection> directions;
  std::vector<double> normal_irradiance_w_m2;
  double total_normal_irradiance_w_m2 = 0.0;  // Σ E_n,k
};
EarthSource earth_source(const std::vector<EarthCell>& cells);

struct EarthTraceResult {
  double irradiance_w_m2 = 0.0;  // Σ_k E_n,k · PST(s_k) at the problem's receiver
  double error_w_m2 = 0.0;       // 1σ (Monte Carlo)
  double direct_w_m2 = 0.0;      // unscattered part
  double scattered_w_m2 = 0.0;   // scattered part
  double total_normal_irradiance_w_m2 = 0.0;  // Σ E_n over the traced cells
  std::size_t cells = 0;
  std::uint64_t paths = 0;
  double truncated_fraction = 0.0;
};

// Trace the sunlit visible cells of `scene` (integration grid and field cut of `integration`;
// its spectrum flag is ignored) with options.paths_per_angle paths in total. No contributing cell
// (e.g. the Earth behind the entrance plane, or the whole view in night) gives zero.
EarthTraceResult trace_earth(const AlbedoScene& scene, const ReflectanceGrid& grid,
                             const IntegrationOptions& integration, const raytrace::PstProblem& problem,
                             const raytrace::PstOptions& options);

}  // namespace stray::albedo
