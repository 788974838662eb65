#include "study/report_figures.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "core/units.h"
#include "plot/figure.h"
#include "plot/presets.h"
#include "study/lens_summary.h"
#include "study/paths_output.h"
#include "study/pst_output.h"

namespace stray::study {
namespace {

using plot::AxisScale;
using plot::Figure;

RunFigure pst_plot(const RunSetup& s, const ChainResult& r) {
  plot::PstPlot plot;
  const double psi = s.azimuths_deg.front();
  plot.title = fmt::format("PST of the baffle (exit) and the system (focal) ({}, {} paths, psi = {} deg)", r.pst_exit.method, r.pst_exit.paths_per_angle, psi);
  plot.curves.push_back(pst_plot_curve(r.pst_exit, psi, "exit aperture (baffle PST)", false, plot::LineStyle::solid,
                                     plot::Marker::circle));
  plot.curves.push_back(pst_plot_curve(r.pst_exit, psi, "exit, scattered only", true, plot::LineStyle::dashed,
                                     plot::Marker::none));
  plot.curves.push_back(pst_plot_curve(r.pst_focal, psi, "focal plane (system PST)", false, plot::LineStyle::solid,
                                     plot::Marker::square));
  const bool lumped = !s.lens && s.lens_scatter && !s.lens_scatter->empty();
  if (s.lens || lumped) {
    // The focal PST's mechanisms (docs/cli.md by_mechanism), no error bars: through the traced lens,
    // or the ideal lens with its lumped scatter (no ghosts there).
    std::vector<std::pair<raytrace::Mechanism, const char*>> shown = {
        {raytrace::Mechanism::baffle, "focal: baffle light"},
        {raytrace::Mechanism::optics_scatter, s.lens ? "focal: lens-part scatter" : "focal: lens scatter"}};
    if (s.lens) shown.push_back({raytrace::Mechanism::ghost, "focal: ghosts"});
    for (const auto& [mechanism, label] : shown) {
      plot::PstPlotCurve c;
      c.label = label;
      c.line = plot::LineStyle::dotted;
      c.marker = plot::Marker::none;
      for (const auto& p : r.pst_focal.points) {
        if (p.psi_deg != psi) continue;
        c.theta_deg.push_back(p.theta_deg);
        c.pst.push_back(p.by_mechanism[static_cast<std::size_t>(mechanism)]);
        c.pst_err.push_back(0.0);
      }
      plot.curves.push_back(std::move(c));
    }
  }
  plot.field_edge_deg = s.field_edge_deg;
  plot.exclusion_deg = s.exclusion_angle_deg;
  return {"pst.png", "PST against off-axis angle at the exit aperture and on the focal-plane mask, 1-sigma error bars",
          plot::pst_figure(plot).render()};
}

RunFigure spectrum_plot(const RunSetup& s, const ChainResult& r) {
  Figure fig(fmt::format("Earth-albedo off-axis spectrum E_n(theta) at H = {} km", s.altitudes_km.front()));
  auto& ax = fig.axes();
  ax.x = {"off-axis angle θ [°]"};
  ax.y = {"E_n per bin [W/m²]", AxisScale::log10};
  ax.x.min = 0;
  ax.x.max = 90;
  for (const auto& c : r.cases) {
    if (c.altitude_km != s.altitudes_km.front()) continue;
    const auto& sp = c.albedo.spectrum;
    std::vector<double> x, y;
    for (int t = 0; t < sp.theta_bins; ++t) {
      double sum = 0;
      for (int p = 0; p < sp.psi_bins; ++p) sum += sp.normal_w_m2[sp.index(t, p)];
      x.push_back(rad_to_deg(sp.theta_centre_rad(t)));
      y.push_back(sum);
    }
    ax.add_series(fmt::format("φ = {}°", c.elevation_deg), x, y);
  }
  if (s.field_edge_deg) ax.add_vline(*s.field_edge_deg, "field edge");
  ax.add_vline(s.exclusion_angle_deg, "exclusion angle");
  return {"albedo_spectrum.png",
          fmt::format("Normal-irradiance spectrum E_n(theta) (bin {:.3g} deg) of the albedo cases at the lowest altitude",
                      rad_to_deg(s.integration.theta_bin_rad)),
          fig.render()};
}

RunFigure exit_plot(const RunSetup& s, const ChainResult& r, bool against_altitude) {
  Figure fig(against_altitude ? "Earth-albedo irradiance at the baffle exit against altitude"
                              : "Earth-albedo irradiance at the baffle exit against mounting elevation");
  auto& ax = fig.axes();
  ax.x = {against_altitude ? "altitude H [km]" : "mounting elevation φ [°]"};
  ax.y = {"exit irradiance [W/m²]", AxisScale::log10};
  const auto& groups = against_altitude ? s.elevations_deg : s.altitudes_km;
  for (double g : groups) {
    std::vector<double> x, y, e;
    for (const auto& c : r.cases) {
      if ((against_altitude ? c.elevation_deg : c.altitude_km) != g) continue;
      x.push_back(against_altitude ? c.altitude_km : c.elevation_deg);
      y.push_back(c.exit.irradiance_w_m2);
      e.push_back(c.exit.error_w_m2);
    }
    auto& series = ax.add_series(against_altitude ? fmt::format("φ = {}°", g) : fmt::format("H = {} km", g), x, y);
    series.err_low = e;
    series.marker = plot::Marker::circle;
  }
  auto& req = ax.add_hline(s.requirement_w_m2, fmt::format("requirement {:g} W/m²", s.requirement_w_m2));
  req.colour = cv::Scalar(0, 0, 200);
  return {against_altitude ? "exit_vs_altitude.png" : "exit_vs_elevation.png",
          "Earth-albedo irradiance at the baffle exit (sum of E_n x PST_exit), with the requirement line", fig.render()};
}

RunFigure orbit_plot(const RunSetup& s, const ChainResult& r) {
  Figure fig(fmt::format("Stray irradiance along the {} km orbit ({})", s.orbit.orbit.altitude_m / 1e3, s.attitude_name));
  auto& ax = fig.axes();
  ax.x = {"time [min]"};
  ax.y = {"irradiance [W/m²]", AxisScale::log10};
  std::vector<double> t, exit, focal, sun_focal;
  for (const auto& o : r.orbit) {
    t.push_back(o.time_s / 60);
    exit.push_back(o.exit_max_w_m2);
    focal.push_back(o.focal_max_w_m2);
    sun_focal.push_back(o.sun_focal_w_m2);
  }
  ax.add_series("albedo at the exit", t, exit).marker = plot::Marker::circle;
  ax.add_series("albedo at the focal plane", t, focal).marker = plot::Marker::square;
  ax.add_series("Sun at the focal plane", t, sun_focal).line = plot::LineStyle::dashed;
  ax.add_hline(s.requirement_w_m2, "exit requirement");
  return {"orbit.png", "Albedo (maximum over spin phases) and Sun stray irradiance over one orbit (zero values not drawn)",
          fig.render()};
}

RunFigure margin_plot(const RunSetup& s, const ChainResult& r) {
  Figure fig(fmt::format("Detection margin of the design star ({})", s.detector));
  auto& ax = fig.axes();
  ax.x = {"time [min]"};
  ax.y = {"margin S/N / threshold", AxisScale::log10};
  std::vector<double> t, m;
  for (std::size_t i = 0; i < r.orbit.size(); ++i) {
    t.push_back(r.orbit[i].time_s / 60);
    m.push_back(r.orbit_verdicts[i].margin);
  }
  ax.add_series("margin over the orbit", t, m).marker = plot::Marker::circle;
  auto& one = ax.add_hline(1.0, "detection threshold");
  one.colour = cv::Scalar(0, 0, 200);
  return {"detection_margin.png", "S/N of the design star over its threshold along the orbit (detected where >= 1)",
          fig.render()};
}

}  // namespace

std::vector<RunFigure> run_figures(const RunSetup& s, const ChainResult& r) {
  std::vector<RunFigure> out;
  out.push_back(pst_plot(s, r));
  const raytrace::TopPaths& top = r.paths_at_exclusion;
  out.push_back({"paths.png",
                 fmt::format("Where the exit's stray light at the exclusion angle θ = {:g}° comes from: the {} forward paths "
                             "carrying the most light ({:.1f} % of the forward PST {:.3g} from {} paths), meridional view",
                             s.exclusion_angle_deg, top.paths.size(), 100 * top.top_share(), top.pst, top.paths_traced),
                 paths_figure(s.mesh, top,
                              {deg_to_rad(s.exclusion_angle_deg), deg_to_rad(s.azimuths_deg.front())},
                              s.exit_receiver.aperture_radius_m())
                     .render()});
  out.push_back(spectrum_plot(s, r));
  out.push_back(exit_plot(s, r, true));
  out.push_back(exit_plot(s, r, false));
  out.push_back(orbit_plot(s, r));
  out.push_back(margin_plot(s, r));
  if (s.lens) {
    const LensSummary lens = summarize_lens(*s.lens, s.focal_mask);
    out.push_back({"lens_layout.png",
                   fmt::format("The traced lens {}: meridional section with real-ray fans on axis and at the detector "
                               "corner ({:.2f}°)",
                               lens.name, rad_to_deg(lens.field_corner_rad)),
                   lens_summary_figure(*s.lens, lens).render()});
  }
  return out;
}

}  // namespace stray::study
