#include "study/scenario_focal_map.h"

#include <algorithm>
#include <cmath>

#include "core/log.h"
#include "core/units.h"
#include "raytrace/scene.h"
#include "study/pst_trace.h"

namespace stray::study {

double default_map_width_m(const geometry::FocalMask& mask, double focal_length_m, double theta_rad) {
  const auto b = mask.bounds_m();
  const double extent_m = 2 * std::max({std::abs(b[0]), std::abs(b[1]), std::abs(b[2]), std::abs(b[3])});
  return 1.25 * std::max(extent_m, 2 * focal_length_m * std::tan(theta_rad));
}

ScenarioFocalMap scenario_focal_map(const RunSetup& setup, double h_km, double phi_deg, MapSource which,
                                    const raytrace::PstOptions& options, const raytrace::FocalMapSpec& spec) {
  const albedo::AlbedoScene earth =
      albedo::orbit_frame_scene(setup.earth_radius_m, h_km * kKmToM, deg_to_rad(phi_deg), setup.sun_theta_rad,
                                setup.sun_phi_rad, {}, setup.solar_w_m2);
  albedo::IntegrationOptions integration = setup.integration;
  integration.spectrum = false;
  const bool sun = which == MapSource::sun;
  ScenarioFocalMap out;
  out.cell_step_rad = integration.step_rad;
  albedo::EarthSource& source = out.source;
  const albedo::SunView& sun_seen = out.sun_seen = albedo::sun_view(earth);
  if (!sun) {
    source = albedo::earth_source(albedo::sunlit_visible_cells(earth, setup.grid, integration));
  } else if (sun_seen.in_front && !sun_seen.blocked_by_earth) {
    source.directions = {{sun_seen.off_axis_rad, sun_seen.psi_rad}};
    source.normal_irradiance_w_m2 = {setup.solar_w_m2};
    source.total_normal_irradiance_w_m2 = setup.solar_w_m2;
  }

  const raytrace::Scene scene(setup.mesh);
  const TraceProblem focal = focal_trace_problem(setup, scene);
  const raytrace::PstProblem& problem = focal.problem;
  const bool lit = !source.directions.empty() && source.total_normal_irradiance_w_m2 > 0;
  if (lit) {
    out.map = with_progress("render", options, [&](const raytrace::PstOptions& run) {
      return raytrace::estimate_focal_map_mixture(problem, source.directions, source.normal_irradiance_w_m2, run, spec);
    });
  } else {
    if (sun)
      log_warn("render: the Sun is {} (H = {:g} km, φ = {:g}°): the map is zero",
               sun_seen.blocked_by_earth ? "behind the Earth" : "behind the entrance plane", h_km, phi_deg);
    else
      log_warn("render: no sunlit visible Earth cell in front of the entrance (H = {:g} km, φ = {:g}°): the map is zero",
               h_km, phi_deg);
    out.map.spec = spec;
    out.map.focal_length_m = setup.focal_length_m;
  }
  return out;
}

}  // namespace stray::study
