#include "study/albedo_orbit_series.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/units.h"

namespace stray::study {

void write_orbit_series_csv(std::ostream& out, const std::vector<albedo::OrbitSample>& series,
                            const OrbitSeriesColumns& columns) {
  out << "time_s,arg_latitude_deg,subsat_lat_deg,subsat_lon_deg," << (columns.spin ? "spin_cone_deg" : "sun_off_axis_deg")
      << ",eclipse,entrance_irradiance_w_m2,entrance_irradiance_max_w_m2";
  if (columns.exit) out << ",exit_irradiance_w_m2,exit_irradiance_max_w_m2,exit_irradiance_err_w_m2,sun_exit_irradiance_w_m2";
  if (columns.focal)
    out << ",focal_irradiance_w_m2,focal_irradiance_max_w_m2,focal_irradiance_err_w_m2,sun_focal_irradiance_w_m2";
  out << '\n';
  for (const albedo::OrbitSample& p : series) {
    out << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.9g},{:.9g}", p.time_s,
                       rad_to_deg(p.arg_latitude_rad), rad_to_deg(p.subsatellite_lat_rad),
                       rad_to_deg(p.subsatellite_lon_rad), rad_to_deg(p.sun_off_axis_rad), p.eclipse ? 1 : 0,
                       p.entrance_w_m2, p.entrance_max_w_m2);
    if (columns.exit)
      out << fmt::format(",{:.9g},{:.9g},{:.3g},{:.9g}", p.exit_w_m2, p.exit_max_w_m2, p.exit_err_w_m2, p.sun_exit_w_m2);
    if (columns.focal)
      out << fmt::format(",{:.9g},{:.9g},{:.3g},{:.9g}", p.focal_w_m2, p.focal_max_w_m2, p.focal_err_w_m2,
                         p.sun_focal_w_m2);
    out << '\n';
  }
}

OrbitSummary summarize_orbit(const std::vector<albedo::OrbitSample>& series) {
  OrbitSummary s;
  for (const albedo::OrbitSample& p : series) {
    s.entrance_max_w_m2 = std::max(s.entrance_max_w_m2, p.entrance_max_w_m2);
    s.entrance_mean_w_m2 += p.entrance_w_m2 / static_cast<double>(series.size());
    s.exit_max_w_m2 = std::max(s.exit_max_w_m2, p.exit_max_w_m2);
    s.focal_max_w_m2 = std::max(s.focal_max_w_m2, p.focal_max_w_m2);
    s.eclipsed_samples += p.eclipse;
  }
  s.eclipse_fraction = static_cast<double>(s.eclipsed_samples) / static_cast<double>(series.size());
  return s;
}

}  // namespace stray::study
