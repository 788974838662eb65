#include "study/albedo_figure.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <fmt/format.h>

#include "core/units.h"
#include "plot/colour.h"

namespace stray::study {

plot::Figure albedo_figure(const std::vector<AlbedoCaseIrradiance>& cases, const AlbedoFigureSpec& spec) {
  const std::vector<double>& altitudes_km = spec.altitudes_km;
  const std::vector<double>& elevations_deg = spec.elevations_deg;
  using plot::AxisScale;
  if (cases.size() == 1) {
    const AlbedoCaseIrradiance& c = cases.front();
    const auto& sp = c.result.spectrum;
    const double elevation = rad_to_deg(std::asin(std::clamp(c.scene.boresight.dot(c.scene.satellite_m.normalized()), -1.0, 1.0)));
    plot::Figure fig(fmt::format("Albedo spectrum: {}, H = {:g} km, φ = {:.4g}°", spec.grid_source,
                                   c.scene.altitude_m() / 1e3, elevation));
    auto& ax = fig.axes();
    ax.x = {fmt::format("off-axis angle θ [°] (bins of {:g}°)", spec.bin_deg)};
    ax.y = {"irradiance per θ bin [W/m²]", AxisScale::log10};
    std::vector<double> theta, eg, en;
    for (int t = 0; t < sp.theta_bins; ++t) {
      double g = 0, n = 0;
      for (int p = 0; p < sp.psi_bins; ++p) g += sp.entrance_w_m2[sp.index(t, p)], n += sp.normal_w_m2[sp.index(t, p)];
      theta.push_back(rad_to_deg(sp.theta_centre_rad(t)));
      eg.push_back(g);
      en.push_back(n);
    }
    double last_deg = 0;  // x axis up to the last lit bin, rounded up to 10°
    for (std::size_t t = 0; t < en.size(); ++t)
      if (en[t] > 0) last_deg = rad_to_deg((static_cast<double>(t) + 1) * sp.theta_bin_rad);
    ax.x.min = 0;
    ax.x.max = std::clamp(10 * std::ceil(last_deg / 10), 10.0, 180.0);
    ax.add_series("E_G (on the entrance plane)", theta, eg);
    ax.add_series("E_n (normal to the source)", theta, en).line = plot::LineStyle::dashed;
    return fig;
  }
  const bool vs_elevation = elevations_deg.size() > 1;
  const bool exit = spec.exit, focal = spec.focal;
  plot::Figure fig(fmt::format("Earth-albedo irradiance vs {}, {}",
                                 vs_elevation ? "mounting elevation" : "altitude", spec.grid_source),
                     1, (exit || focal) ? 2 : 1);
  auto& entrance_ax = fig.axes(0);
  entrance_ax.title = "baffle entrance E_G";
  for (int i = 0; i < fig.axes_count(); ++i) {
    auto& ax = fig.axes(i);
    ax.x = {vs_elevation ? "mounting elevation φ [°]" : "altitude H [km]"};
    ax.y = {"irradiance [W/m²]", AxisScale::log10};
  }
  // Cases run altitude-major, elevation-minor.
  const std::size_t ne = elevations_deg.size();
  const auto& groups = vs_elevation ? altitudes_km : elevations_deg;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<double> x, e_in, e_exit, e_exit_err, e_focal, e_focal_err;
    const std::size_t count = vs_elevation ? ne : altitudes_km.size();
    for (std::size_t k = 0; k < count; ++k) {
      const AlbedoCaseIrradiance& c = cases[vs_elevation ? g * ne + k : k * ne + g];
      x.push_back(vs_elevation ? elevations_deg[k] : altitudes_km[k]);
      e_in.push_back(c.result.entrance_irradiance_w_m2);
      if (c.exit) e_exit.push_back(c.exit->irradiance_w_m2), e_exit_err.push_back(c.exit->error_w_m2);
      if (c.focal) e_focal.push_back(c.focal->irradiance_w_m2), e_focal_err.push_back(c.focal->error_w_m2);
    }
    const std::string label = vs_elevation ? fmt::format("H = {:g} km", groups[g]) : fmt::format("φ = {:g}°", groups[g]);
    const cv::Scalar colour = plot::palette_colour(static_cast<int>(g));
    auto& s_in = entrance_ax.add_series(label, x, e_in);
    s_in.marker = plot::Marker::circle;
    s_in.colour = colour;
    if (exit || focal) {
      auto& ax = fig.axes(1);
      if (exit) {
        auto& s = ax.add_series(label + (focal ? " exit" : ""), x, e_exit);
        s.err_low = e_exit_err;
        s.marker = plot::Marker::circle;
        s.colour = colour;
      }
      if (focal) {
        auto& s = ax.add_series(label + (exit ? " focal" : ""), x, e_focal);
        s.err_low = e_focal_err;
        s.marker = plot::Marker::square;
        s.line = plot::LineStyle::dashed;
        s.colour = colour;
      }
    }
  }
  if (exit || focal) {
    auto& ax = fig.axes(1);
    ax.title = exit && focal ? "through the PST: exit and focal plane (1σ)"
                             : (exit ? "baffle exit (through the PST, 1σ)" : "focal plane (through the PST, 1σ)");
    if (exit) {
      auto& req = ax.add_hline(spec.requirement_w_m2, fmt::format("exit requirement {:g} W/m²", spec.requirement_w_m2));
      req.colour = cv::Scalar(0, 0, 200);
      // A decade of room below the lower of the requirement and the data, so the line is not the axis.
      double lowest = spec.requirement_w_m2;
      for (const auto& s : ax.series)
        for (double v : s.y)
          if (v > 0) lowest = std::min(lowest, v);
      ax.y.min = lowest / 10;
    }
  }
  return fig;
}

}  // namespace stray::study
