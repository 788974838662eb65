#include "study/albedo_cases.h"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "core/units.h"

namespace stray::study {

std::vector<AlbedoCaseIrradiance> albedo_cases(const std::vector<albedo::AlbedoScene>& scenes,
                                     const albedo::ReflectanceGrid& grid,
                                     const albedo::IntegrationOptions& integration,
                                     const albedo::PstTable* exit_pst, const albedo::PstTable* focal_pst) {
  std::vector<AlbedoCaseIrradiance> cases;
  for (const albedo::AlbedoScene& scene : scenes) {
    AlbedoCaseIrradiance c{scene, albedo::entrance_irradiance(scene, grid, integration), {}, {}, {}, {}};
    if (exit_pst) c.exit = convolve(c.result.spectrum, *exit_pst), c.sun_exit = sun_through_pst(scene, *exit_pst);
    if (focal_pst) c.focal = convolve(c.result.spectrum, *focal_pst), c.sun_focal = sun_through_pst(scene, *focal_pst);
    cases.push_back(std::move(c));
  }
  return cases;
}

void write_albedo_spectrum_csv(std::ostream& out, const std::vector<AlbedoCaseIrradiance>& cases,
                               const albedo::PstTable* exit_pst, const albedo::PstTable* focal_pst) {
  out << "altitude_km,elevation_deg,theta_min_deg,theta_max_deg,psi_min_deg,psi_max_deg,"
         "entrance_irradiance_w_m2,normal_irradiance_w_m2";
  if (exit_pst) out << ",pst_exit,exit_irradiance_w_m2";
  if (focal_pst) out << ",pst_focal,focal_irradiance_w_m2";
  out << '\n';
  for (const AlbedoCaseIrradiance& c : cases) {
    const auto& sp = c.result.spectrum;
    const double elevation = rad_to_deg(std::asin(c.scene.boresight.dot(c.scene.satellite_m.normalized())));
    for (int t = 0; t < sp.theta_bins; ++t)
      for (int p = 0; p < sp.psi_bins; ++p) {
        const double en = sp.normal_w_m2[sp.index(t, p)];
        if (en == 0.0) continue;
        out << fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.9g},{:.9g}", c.scene.altitude_m() / 1e3,
                           elevation, rad_to_deg(t * sp.theta_bin_rad), rad_to_deg((t + 1) * sp.theta_bin_rad),
                           360.0 * p / sp.psi_bins, 360.0 * (p + 1) / sp.psi_bins,
                           sp.entrance_w_m2[sp.index(t, p)], en);
        for (const albedo::PstTable* curve : {exit_pst, focal_pst}) {
          if (!curve) continue;
          const double v = curve->at(sp.theta_centre_rad(t), sp.psi_centre_rad(p));
          out << fmt::format(",{:.9g},{:.9g}", v, v * en);
        }
        out << '\n';
      }
  }
}

}  // namespace stray::study
