#include "study/chain.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "albedo/albedo_scene.h"
#include "core/log.h"
#include "core/units.h"
#include "raytrace/adjoint_estimator.h"
#include "raytrace/material_map.h"
#include "raytrace/scene.h"
#include "study/pst_trace.h"

namespace stray::study {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

albedo::PstTable to_pst_table(const raytrace::PstCurve& c, const std::string& name) {
  std::vector<albedo::PstSample> samples;
  for (const auto& p : c.points)
    samples.push_back({deg_to_rad(p.theta_deg), deg_to_rad(p.psi_deg), p.pst.mean, p.pst.std_error});
  return albedo::PstTable(std::move(samples), name);
}

raytrace::PstCurve trace_pst(const RunSetup& s, const raytrace::Scene& scene, const raytrace::Receiver& receiver,
                             const std::string& label) {
  return trace_pst(s, pst_problem(scene, s.rules, receiver), label);
}

raytrace::PstCurve trace_focal_pst(const RunSetup& s, const raytrace::Scene& scene, const std::string& label) {
  const TraceProblem focal = focal_trace_problem(s, scene);
  return trace_pst(s, focal.problem, label);
}

raytrace::PstCurve trace_pst(const RunSetup& s, const raytrace::PstProblem& problem, const std::string& label) {
  const std::vector<raytrace::SourceDirection> directions = source_directions(s.angles_deg, s.azimuths_deg);
  raytrace::PstCurve curve = with_progress(label, s.pst_options, [&](const raytrace::PstOptions& options) {
    return raytrace::compute_pst(problem, directions, s.method, options);
  });
  label_points(curve, s.angles_deg, s.azimuths_deg);
  return curve;
}

std::pair<double, double> pst_at(const albedo::PstTable& c, double theta_deg, double psi_deg) {
  std::vector<double> grad(c.samples().size(), 0.0);
  const double v = c.at(deg_to_rad(theta_deg), deg_to_rad(psi_deg), &grad);
  return {v, c.error_of(grad)};
}


Verdict detect(const RunSetup& s, double focal_irradiance_w_m2) {
  Verdict v;
  v.focal_irradiance_w_m2 = focal_irradiance_w_m2;
  v.threshold = s.detection.snr_threshold;
  if (s.detector == "pmt") {
    const sensor::PmtDetection d = sensor::detect_pmt(s.pmt, s.detection, focal_irradiance_w_m2);
    v.stray_power_w = d.stray_power_w;
    v.snr = d.snr;
    v.margin = d.margin;
    v.limiting_magnitude = d.limiting_magnitude;
    v.detected = d.detected;  // false when the high voltage is cut (sensor/detection.h)
    v.hv_cut = d.hv_cut;
  } else {
    const sensor::ArrayBudget b = sensor::array_budget(s.array, focal_irradiance_w_m2);
    v.stray_power_w = b.stray_power_per_pixel_w;
    v.snr = b.snr;
    v.margin = b.snr / v.threshold;
    v.limiting_magnitude = sensor::array_limiting_magnitude(s.array, focal_irradiance_w_m2, v.threshold);
    v.detected = b.snr >= v.threshold;
  }
  return v;
}

std::vector<AlbedoCase> albedo_spectra(const RunSetup& s) {
  std::vector<AlbedoCase> cases;
  for (double h : s.altitudes_km)
    for (double phi : s.elevations_deg) {
      AlbedoCase c;
      c.altitude_km = h;
      c.elevation_deg = phi;
      const albedo::AlbedoScene scene = albedo::orbit_frame_scene(s.earth_radius_m, h * kKmToM, deg_to_rad(phi),
                                                                  s.sun_theta_rad, s.sun_phi_rad, {}, s.solar_w_m2);
      c.albedo = albedo::entrance_irradiance(scene, s.grid, s.integration);
      const albedo::SunView sun = albedo::sun_view(scene);
      c.sun_blocked = sun.blocked_by_earth;
      c.sun_off_axis_deg = rad_to_deg(sun.off_axis_rad);
      cases.push_back(std::move(c));
    }
  return cases;
}

void convolve_cases(const RunSetup& s, std::vector<AlbedoCase>& cases, const albedo::PstTable& exit,
                    const albedo::PstTable& focal) {
  for (auto& c : cases) {
    const albedo::AlbedoScene scene = albedo::orbit_frame_scene(s.earth_radius_m, c.altitude_km * kKmToM,
                                                                deg_to_rad(c.elevation_deg), s.sun_theta_rad,
                                                                s.sun_phi_rad, {}, s.solar_w_m2);
    c.exit = albedo::convolve(c.albedo.spectrum, exit);
    c.focal = albedo::convolve(c.albedo.spectrum, focal);
    c.sun_exit = albedo::sun_through_pst(scene, exit);
    c.sun_focal = albedo::sun_through_pst(scene, focal);
    c.meets_requirement = c.exit.irradiance_w_m2 <= s.requirement_w_m2;
  }
}

std::vector<RequiredElevation> required_elevations(const RunSetup& s, const std::vector<AlbedoCase>& cases) {
  std::vector<RequiredElevation> out;
  for (double h : s.altitudes_km) {
    RequiredElevation req;
    req.altitude_km = h;
    std::vector<const AlbedoCase*> row;
    for (const auto& c : cases)
      if (c.altitude_km == h) row.push_back(&c);
    std::sort(row.begin(), row.end(), [](auto* a, auto* b) { return a->elevation_deg < b->elevation_deg; });
    // Walk down from the highest elevation while the requirement holds.
    const AlbedoCase* lowest = nullptr;
    for (auto it = row.rbegin(); it != row.rend() && (*it)->meets_requirement; ++it) lowest = *it;
    const AlbedoCase* shown = lowest ? lowest : row.back();
    if (lowest) req.elevation_deg = lowest->elevation_deg;
    req.exit_irradiance_w_m2 = shown->exit.irradiance_w_m2;
    req.exit_irradiance_err_w_m2 = shown->exit.error_w_m2;
    out.push_back(req);
  }
  return out;
}

ChainResult run_chain(const RunSetup& s, const std::function<void(int, int, const std::string&)>& stage) {
  ChainResult r;
  constexpr int kStages = 5;
  auto t0 = Clock::now();
  auto lap = [&](const std::string& name) {
    const auto now = Clock::now();
    r.timings.push_back({name, std::chrono::duration<double>(now - t0).count()});
    t0 = now;
  };

  stage(1, kStages, fmt::format("baffle: {} ({} parts)", s.baffle_source, s.mesh.parts.size()));
  const raytrace::Scene scene(s.mesh);
  r.part_names = scene.part_names();
  r.triangles = s.mesh.triangle_count();
  lap("baffle");

  stage(2, kStages, fmt::format("PST ({}, {} paths, {} directions): exit and focal receivers",
                                raytrace::method_name(s.method), s.pst_options.paths_per_angle, s.angles_deg.size() * s.azimuths_deg.size()));
  r.pst_exit = trace_pst(s, scene, s.exit_receiver, "pst exit");
  r.pst_focal = trace_focal_pst(s, scene, "pst focal");
  r.exit_table = to_pst_table(r.pst_exit, "pst_exit");
  r.focal_table = to_pst_table(r.pst_focal, "pst_focal");
  std::tie(r.pst_exit_at_exclusion, r.pst_exit_at_exclusion_err) =
      pst_at(r.exit_table, s.exclusion_angle_deg, s.azimuths_deg.front());
  std::tie(r.pst_focal_at_exclusion, r.pst_focal_at_exclusion_err) =
      pst_at(r.focal_table, s.exclusion_angle_deg, s.azimuths_deg.front());
  lap("pst");
  {
    raytrace::PstOptions options = s.pst_options;
    options.paths_per_angle = std::min(options.paths_per_angle, kPathsRays);
    options.target_rel_err = 0;
    const raytrace::PstProblem problem = pst_problem(scene, s.rules, s.exit_receiver);
    const raytrace::SourceDirection at{deg_to_rad(s.exclusion_angle_deg), deg_to_rad(s.azimuths_deg.front())};
    r.paths_at_exclusion = with_progress("paths at the exclusion angle", options, [&](const raytrace::PstOptions& o) {
      return raytrace::trace_top_paths(problem, at, o, kPathsTop);
    });
  }
  lap("paths");

  stage(3, kStages, fmt::format("albedo: {} altitude(s) x {} elevation(s), grid {}", s.altitudes_km.size(),
                                s.elevations_deg.size(), s.grid.source()));
  r.cases = albedo_spectra(s);
  convolve_cases(s, r.cases, r.exit_table, r.focal_table);
  r.required = required_elevations(s, r.cases);
  lap("albedo");

  stage(4, kStages, fmt::format("orbit: {} km, {} samples, attitude {}", s.orbit.orbit.altitude_m / 1e3,
                                s.orbit.samples, s.attitude_name));
  albedo::OrbitSweepSettings orbit = s.orbit;
  orbit.exit_pst = &r.exit_table;
  orbit.focal_pst = &r.focal_table;
  r.orbit = albedo::sweep_orbit(s.grid, orbit);
  lap("orbit");

  stage(5, kStages, fmt::format("detection: {} detector, S/N threshold {}", s.detector, s.detection.snr_threshold));
  r.detected_everywhere = true;
  r.min_margin = 1e308;
  for (auto& c : r.cases) {
    c.verdict = detect(s, c.focal.irradiance_w_m2 + c.sun_focal.irradiance_w_m2);
    r.detected_everywhere = r.detected_everywhere && c.verdict.detected;
    if (c.verdict.margin < r.min_margin)
      r.min_margin = c.verdict.margin,
      r.min_margin_where = fmt::format("albedo case H = {} km, phi = {} deg", c.altitude_km, c.elevation_deg);
  }
  double worst = -1;
  for (std::size_t i = 0; i < r.orbit.size(); ++i) {
    const auto& o = r.orbit[i];
    const double focal = o.focal_max_w_m2 + o.sun_focal_w_m2;
    r.orbit_verdicts.push_back(detect(s, focal));
    const Verdict& v = r.orbit_verdicts.back();
    r.detected_everywhere = r.detected_everywhere && v.detected;
    if (v.margin < r.min_margin)
      r.min_margin = v.margin, r.min_margin_where = fmt::format("orbit t = {:.0f} s", o.time_s);
    if (focal > worst) {
      worst = focal;
      r.worst_orbit_index = i;
      r.worst_orbit_focal_w_m2 = focal;
    }
    if (o.exit_max_w_m2 + o.sun_exit_w_m2 > r.worst_orbit_exit_w_m2) {
      r.worst_orbit_exit_index = i;
      r.worst_orbit_exit_w_m2 = o.exit_max_w_m2 + o.sun_exit_w_m2;
      r.worst_orbit_exit_albedo_w_m2 = o.exit_max_w_m2;
    }
  }
  r.worst_focal = worst_focal_breakdown(s, r);
  r.cleanliness = cleanliness_limit(s, r);
  lap("detection");
  return r;
}

}  // namespace stray::study
