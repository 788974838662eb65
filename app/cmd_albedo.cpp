// stray albedo: Earth-albedo irradiance at the baffle entrance (MODEL.md §2, CLI.md), its off-axis
// spectrum, its convolution with a PST curve, and `stray albedo orbit`, the same along one orbit.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "albedo/albedo_scene.h"
#include "albedo/csv_grid.h"
#include "albedo/entrance_irradiance.h"
#include "albedo/orbit.h"
#include "albedo/pst_table.h"
#include "albedo/reflectance_grid.h"
#include "albedo/solar_ephemeris.h"
#include "albedo/synthetic_grid.h"
#include "albedo/toms_grid.h"
#include "app/albedo_map.h"
#include "app/command_registry.h"
#include "core/log.h"
#include "core/output_file.h"
#include "plot/picture_files.h"
#include "study/range_parse.h"
#include "core/error.h"
#include "core/units.h"
#include "plot/figure.h"

namespace stray::app {
namespace {

using namespace stray::albedo;
using nlohmann::json;

constexpr const char* kFillRule =
    "999 cells: zonal mean of the row's valid cells; rows without data copy the nearest row with data";

// Options shared by `stray albedo` and `stray albedo orbit`.
struct CommonOptions {
  std::string grid;
  double uniform = 0.0;
  bool synthetic = false;
  std::string grid_units = "fraction";
  double fov_deg = 90.0, step_deg = 0.2, radius_km = kEarthRadiusM / 1e3;
  double solar_w_m2 = kBandSolarIrradianceW_m2;
  std::string pst, pst_focal, pst_receiver = "exit";
  double bin_deg = 0.25;
  int psi_bins = 0;  // 0: 1, or 36 for a ψ-dependent PST
  std::string write_grid;
  bool json = false;
  CLI::Option* uniform_opt = nullptr;
};

void add_common_options(CLI::App* cmd, CommonOptions& o) {
  auto* g = cmd->add_option("--grid", o.grid,
                            "Reflectance map: TOMS level-3 text (MODEL.md §3) or a headerless CSV, rows "
                            "south→north, columns west→east");
  o.uniform_opt = cmd->add_option("--uniform", o.uniform, "Constant reflectance 0..1")->check(CLI::Range(0.0, 1.0));
  auto* s = cmd->add_flag("--synthetic", o.synthetic,
                          "Synthetic map of latitude bands (ice 0.80/0.70, storm-track cloud 0.45, subtropics "
                          "0.22/0.28, ITCZ 0.32)");
  g->excludes(o.uniform_opt)->excludes(s);
  o.uniform_opt->excludes(s);
  cmd->add_option("--grid-units", o.grid_units, "Values of a CSV grid: fraction (0..1.5) or percent (0..150)")
      ->check(CLI::IsMember({"fraction", "percent"}))->capture_default_str();
  cmd->add_option("--fov-deg", o.fov_deg, "Only cells within this half-angle of the boresight [deg]")->capture_default_str();
  cmd->add_option("--step-deg", o.step_deg, "Integration grid step on the visible cap [deg]")->capture_default_str();
  cmd->add_option("--radius-km", o.radius_km, "Earth radius R [km]")->capture_default_str();
  cmd->add_option("--solar-w-m2", o.solar_w_m2, "In-band solar irradiance E_s [W/m²] (E_0 f_band / κ)")->capture_default_str();
  cmd->add_option("--pst", o.pst,
                  "PST curve (the CSV of stray pst) for the receiver --pst-receiver; gives "
                  "E = Σ_θ,ψ E_n(θ,ψ)·PST(θ,ψ), PST log-linear in θ");
  cmd->add_option("--pst-receiver", o.pst_receiver, "Receiver the --pst curve was traced for")
      ->check(CLI::IsMember({"exit", "focal"}))->capture_default_str();
  cmd->add_option("--pst-focal", o.pst_focal, "A second PST curve, for the focal receiver (with --pst for exit)");
  cmd->add_option("--bin-deg", o.bin_deg, "Off-axis bin width of the spectrum [deg]")->capture_default_str();
  cmd->add_option("--psi-bins", o.psi_bins,
                  "Azimuth bins of the spectrum (default 1, or 36 when the PST depends on psi)")
      ->check(CLI::Range(1, 3600));
  cmd->add_option("--write-grid", o.write_grid,
                  "Also write the reflectance map in use (after filling; missing cells as 999) as a TOMS level-3 text file");
  cmd->add_flag("--json", o.json, "Print one JSON object on stdout");
}

void write_grid_if_asked(const CommonOptions& o, const ReflectanceGrid& grid) {
  if (o.write_grid.empty()) return;
  write_file_atomically(o.write_grid, [&](std::ostream& out) {
    write_toms_grid(out, grid, fmt::format("REFLECTIVITY written by stray from {}", grid.source()));
  });
}

struct LoadedInputs {
  ReflectanceGrid grid;
  std::optional<PstTable> exit_pst, focal_pst;
  IntegrationOptions integration;
};

void check_finite_positive(double v, const char* flag) {
  if (!std::isfinite(v) || !(v > 0.0)) throw_input_error("{}: must be a positive number, got {}", flag, v);
}

LoadedInputs load_inputs(const CommonOptions& o) {
  LoadedInputs in;
  in.grid = load_reflectance_grid(o.grid, o.grid_units,
                                  o.uniform_opt->count() > 0 ? std::optional<double>(o.uniform) : std::nullopt,
                                  o.synthetic);
  check_finite_positive(o.step_deg, "--step-deg");
  check_finite_positive(o.fov_deg, "--fov-deg");
  check_finite_positive(o.radius_km, "--radius-km");
  check_finite_positive(o.bin_deg, "--bin-deg");
  if (!std::isfinite(o.solar_w_m2) || o.solar_w_m2 < 0) throw_input_error("--solar-w-m2: must be ≥ 0, got {}", o.solar_w_m2);
  if (o.step_deg > 10.0) throw_input_error("--step-deg: {} is coarser than 10°", o.step_deg);
  if (o.fov_deg > 180.0) throw_input_error("--fov-deg: {} exceeds 180°", o.fov_deg);
  if (!o.pst_focal.empty() && o.pst_receiver == "focal" && !o.pst.empty())
    throw_input_error("--pst-focal: --pst is already the focal curve (--pst-receiver focal)");
  if (!o.pst.empty()) (o.pst_receiver == "exit" ? in.exit_pst : in.focal_pst) = PstTable::read_csv(o.pst);
  if (!o.pst_focal.empty()) in.focal_pst = PstTable::read_csv(o.pst_focal);
  in.integration.step_rad = deg_to_rad(o.step_deg);
  in.integration.fov_half_rad = deg_to_rad(o.fov_deg);
  in.integration.theta_bin_rad = deg_to_rad(o.bin_deg);
  const bool psi_dependent = (in.exit_pst && !in.exit_pst->axially_symmetric()) ||
                             (in.focal_pst && !in.focal_pst->axially_symmetric());
  in.integration.psi_bins = o.psi_bins > 0 ? o.psi_bins : (psi_dependent ? 36 : 1);
  return in;
}

json grid_json(const ReflectanceGrid& g) {
  return {{"source", g.source()},       {"rows", g.rows()},
          {"columns", g.columns()},     {"missing_cells_filled", g.missing_cells()},
          {"fill_rule", kFillRule},     {"negative_cells_clamped", g.clamped_negative_cells()},
          {"area_weighted_mean_reflectance", g.area_weighted_mean()}};
}

std::string pst_convention() {
  return "exit/focal irradiance = sum over (theta, psi) bins of E_n * PST at the bin centre, with E_n the "
         "normal irradiance (no cos theta_a; MODEL.md §2) and PST per unit irradiance normal to the source; "
         "PST log-linear in theta, linear in psi, held constant outside its theta range; errors 1 sigma from "
         "the PST errors, taken independent. exit/focal_irradiance_w_m2 is the Earth only; the Sun's direct share "
         "E_s*PST(theta_sun, psi_sun) is sun_*_irradiance_w_m2 and the sum *_irradiance_with_sun_w_m2";
}

// ---------------------------------------------------------------- stray albedo
struct AlbedoOptions {
  CommonOptions common;
  std::string altitude_km, elevation_deg;
  std::vector<double> sun_deg{0.0, 20.0};
  std::vector<double> sat_km, sun_dir, boresight;
  std::vector<double> subsat_deg, subsolar_deg;
  double heading_deg = 0.0;
  std::string spectrum;
  std::string plot;
  double requirement_w_m2 = 1e-7;  // MODEL.md §2: the paper's exit-irradiance requirement
};

Eigen::Vector3d vector3(const std::vector<double>& v, const char* flag, bool unit) {
  if (v.size() != 3) throw_input_error("{}: expected X,Y,Z (3 numbers), got {}", flag, v.size());
  const Eigen::Vector3d x(v[0], v[1], v[2]);
  if (!x.allFinite()) throw_input_error("{}: non-finite component", flag);
  if (unit) {
    if (x.norm() < 1e-12) throw_input_error("{}: zero vector has no direction", flag);
    return x.normalized();
  }
  return x;
}

struct CaseOut {
  AlbedoScene scene;
  AlbedoResult result;
  std::optional<PstConvolution> exit, focal, sun_exit, sun_focal;
};

json case_json(const CaseOut& c) {
  const AlbedoScene& s = c.scene;
  const SunView sun = sun_view(s);
  const double elevation = rad_to_deg(std::asin(std::clamp(s.boresight.dot(s.satellite_m.normalized()), -1.0, 1.0)));
  json j = {{"altitude_km", s.altitude_m() / 1e3},
            {"elevation_deg", elevation},
            {"entrance_irradiance_w_m2", c.result.entrance_irradiance_w_m2},
            {"normal_irradiance_w_m2", c.result.normal_irradiance_w_m2},
            {"visible_cap_area_km2", c.result.cap_area_m2 / 1e6},
            {"contributing_area_km2", c.result.contributing_area_m2 / 1e6},
            {"contributing_cells", c.result.contributing_cells},
            {"cap_cells", c.result.cells},
            {"min_earth_off_axis_deg", rad_to_deg(c.result.min_off_axis_rad)},
            {"sun_off_axis_deg", rad_to_deg(sun.off_axis_rad)},
            {"sun_psi_deg", rad_to_deg(sun.psi_rad)},
            {"sun_blocked_by_earth", sun.blocked_by_earth},
            {"sun_in_front_of_entrance", sun.in_front}};
  auto put = [&](const char* key, const std::optional<PstConvolution>& v) {
    if (!v) return;
    j[fmt::format("{}_w_m2", key)] = v->irradiance_w_m2;
    j[fmt::format("{}_err_w_m2", key)] = v->error_w_m2;
  };
  if (c.exit || c.focal) {
    // CLI.md: both keys with --pst; a receiver without a PST curve is null.
    j["exit_irradiance_w_m2"] = nullptr;
    j["focal_irradiance_w_m2"] = nullptr;
    put("exit_irradiance", c.exit);
    put("focal_irradiance", c.focal);
    put("sun_exit_irradiance", c.sun_exit);
    put("sun_focal_irradiance", c.sun_focal);
    // Earth plus the Sun's direct share (zero when blocked or behind the entrance).
    if (c.exit && c.sun_exit) j["exit_irradiance_with_sun_w_m2"] = c.exit->irradiance_w_m2 + c.sun_exit->irradiance_w_m2;
    if (c.focal && c.sun_focal)
      j["focal_irradiance_with_sun_w_m2"] = c.focal->irradiance_w_m2 + c.sun_focal->irradiance_w_m2;
    const auto* any = c.exit ? &*c.exit : &*c.focal;
    j["normal_irradiance_outside_pst_range_w_m2"] = any->normal_outside_range_w_m2;
  }
  return j;
}

void write_spectrum(const std::string& path, const std::vector<CaseOut>& cases, const LoadedInputs& in) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "altitude_km,elevation_deg,theta_min_deg,theta_max_deg,psi_min_deg,psi_max_deg,"
           "entrance_irradiance_w_m2,normal_irradiance_w_m2";
    if (in.exit_pst) out << ",pst_exit,exit_irradiance_w_m2";
    if (in.focal_pst) out << ",pst_focal,focal_irradiance_w_m2";
    out << '\n';
    for (const CaseOut& c : cases) {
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
          for (const auto* curve : {in.exit_pst ? &*in.exit_pst : nullptr, in.focal_pst ? &*in.focal_pst : nullptr}) {
            if (!curve) continue;
            const double v = curve->at(sp.theta_centre_rad(t), sp.psi_centre_rad(p));
            out << fmt::format(",{:.9g},{:.9g}", v, v * en);
          }
          out << '\n';
        }
    }
  });
}

// `--plot`: one case → its off-axis spectrum E_G(θ), E_n(θ) (summed over ψ); several → the entrance
// (and exit/focal with --pst) irradiance against elevation, one curve per altitude (against altitude
// when only one elevation is given), with the requirement line on the exit panel.
plot::Figure albedo_plot(const AlbedoOptions& o, const std::vector<CaseOut>& cases, const LoadedInputs& in,
                           const std::vector<double>& altitudes_km, const std::vector<double>& elevations_deg) {
  using plot::AxisScale;
  if (cases.size() == 1) {
    const CaseOut& c = cases.front();
    const auto& sp = c.result.spectrum;
    const double elevation = rad_to_deg(std::asin(std::clamp(c.scene.boresight.dot(c.scene.satellite_m.normalized()), -1.0, 1.0)));
    plot::Figure fig(fmt::format("Albedo spectrum: {}, H = {:g} km, φ = {:.4g}°", in.grid.source(),
                                   c.scene.altitude_m() / 1e3, elevation));
    auto& ax = fig.axes();
    ax.x = {fmt::format("off-axis angle θ [°] (bins of {:g}°)", o.common.bin_deg)};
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
  const bool exit = in.exit_pst.has_value(), focal = in.focal_pst.has_value();
  plot::Figure fig(fmt::format("Earth-albedo irradiance vs {}, {}",
                                 vs_elevation ? "mounting elevation" : "altitude", in.grid.source()),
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
      const CaseOut& c = cases[vs_elevation ? g * ne + k : k * ne + g];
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
      auto& req = ax.add_hline(o.requirement_w_m2, fmt::format("exit requirement {:g} W/m²", o.requirement_w_m2));
      req.colour = cv::Scalar(0, 0, 200);
      // A decade of room below the lower of the requirement and the data, so the line is not the axis.
      double lowest = o.requirement_w_m2;
      for (const auto& s : ax.series)
        for (double v : s.y)
          if (v > 0) lowest = std::min(lowest, v);
      ax.y.min = lowest / 10;
    }
  }
  return fig;
}

void run_albedo(const AlbedoOptions& o, const GlobalOptions& global) {
  if (!o.plot.empty() && std::filesystem::path(o.plot).extension() != ".png")
    throw_input_error("--plot {}: a plot image must be a .png file", o.plot);
  if (!(o.requirement_w_m2 > 0 && std::isfinite(o.requirement_w_m2)))
    throw_input_error("--requirement-w-m2: must be positive and finite (got {})", o.requirement_w_m2);
  LoadedInputs in = load_inputs(o.common);
  const bool orbit_form = !o.altitude_km.empty() || !o.elevation_deg.empty();
  const bool vector_form = !o.sat_km.empty() || !o.sun_dir.empty() || !o.boresight.empty();
  if (orbit_form == vector_form)
    throw_input_error("albedo: give either --altitude-km H --elevation-deg PHI [--sun-deg T,P] or "
                      "--sat-km X,Y,Z --sun-dir X,Y,Z --boresight X,Y,Z");
  in.integration.spectrum = in.exit_pst || in.focal_pst || !o.spectrum.empty() || !o.plot.empty();
  const double radius_m = o.common.radius_km * kKmToM;
  std::vector<AlbedoScene> scenes;
  std::vector<double> altitudes_km, elevations_deg;  // the grid of the orbit form, for --plot
  if (orbit_form) {
    if (o.altitude_km.empty() || o.elevation_deg.empty())
      throw_input_error("albedo: --altitude-km and --elevation-deg go together");
    if (o.sun_deg.size() != 2 || !std::isfinite(o.sun_deg[0]) || !std::isfinite(o.sun_deg[1]))
      throw_input_error("--sun-deg: expected THETA,PHI in degrees");
    MapPlacement place;
    if (!o.subsat_deg.empty()) {
      if (o.subsat_deg.size() != 2) throw_input_error("--subsat-deg: expected LAT,LON");
      place.subsatellite_lat_rad = deg_to_rad(o.subsat_deg[0]);
      place.subsatellite_lon_rad = deg_to_rad(o.subsat_deg[1]);
    }
    if (!o.subsolar_deg.empty()) {
      if (o.subsolar_deg.size() != 2) throw_input_error("--subsolar-deg: expected LAT,LON");
      place.subsolar_lat_rad = deg_to_rad(o.subsolar_deg[0]);
      place.subsolar_lon_rad = deg_to_rad(o.subsolar_deg[1]);
    }
    place.heading_rad = deg_to_rad(o.heading_deg);
    altitudes_km = study::parse_range(o.altitude_km, "--altitude-km", 10000);
    elevations_deg = study::parse_range(o.elevation_deg, "--elevation-deg", 10000);
    for (double h : altitudes_km) {
      if (!(h > 0)) throw_input_error("--altitude-km: altitude {} must be positive", h);
      for (double phi : elevations_deg) {
        if (phi < -90.0 || phi > 90.0) throw_input_error("--elevation-deg: {} is outside -90..90", phi);
        scenes.push_back(orbit_frame_scene(radius_m, h * kKmToM, deg_to_rad(phi), deg_to_rad(o.sun_deg[0]),
                                           deg_to_rad(o.sun_deg[1]), place, o.common.solar_w_m2));
      }
    }
  } else {
    if (!o.subsat_deg.empty() || !o.subsolar_deg.empty())
      throw_input_error("--subsat-deg/--subsolar-deg: only with the orbit-frame form (the vector form is Earth-fixed)");
    scenes.push_back(vector_scene(vector3(o.sat_km, "--sat-km", false) * kKmToM, vector3(o.sun_dir, "--sun-dir", true),
                                  vector3(o.boresight, "--boresight", true), radius_m, o.common.solar_w_m2));
    scenes.back().validate("--sat-km");
  }
  std::vector<CaseOut> cases;
  for (const AlbedoScene& scene : scenes) {
    CaseOut c{scene, entrance_irradiance(scene, in.grid, in.integration), {}, {}, {}, {}};
    if (in.exit_pst) c.exit = convolve(c.result.spectrum, *in.exit_pst), c.sun_exit = sun_through_pst(scene, *in.exit_pst);
    if (in.focal_pst) c.focal = convolve(c.result.spectrum, *in.focal_pst), c.sun_focal = sun_through_pst(scene, *in.focal_pst);
    cases.push_back(std::move(c));
  }
  if (!o.spectrum.empty()) write_spectrum(o.spectrum, cases, in);
  if (!o.plot.empty()) plot::write_figure_png(o.plot, albedo_plot(o, cases, in, altitudes_km, elevations_deg));
  write_grid_if_asked(o.common, in.grid);
  if (in.grid.missing_cells() > 0)
    log_info("{}: {} missing cells filled ({})", in.grid.source(), in.grid.missing_cells(), kFillRule);

  if (o.common.json) {
    json j = {{"grid", grid_json(in.grid)},
              {"step_deg", o.common.step_deg},
              {"fov_deg", o.common.fov_deg},
              {"radius_km", o.common.radius_km},
              {"solar_w_m2", o.common.solar_w_m2},
              {"seed", global.seed},
              {"frame", orbit_form ? "orbit frame (MODEL.md §2)" : "Earth-fixed (vector form)"}};
    if (orbit_form) j["sun_deg"] = o.sun_deg;
    if (in.exit_pst || in.focal_pst) j["pst_convention"] = pst_convention();
    if (!o.spectrum.empty()) j["spectrum_file"] = o.spectrum;
    j["cases"] = json::array();
    for (const CaseOut& c : cases) j["cases"].push_back(case_json(c));
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("# Earth albedo at the baffle entrance; grid {} ({} x {}, {} missing cells filled), step {} deg, "
             "E_s {:.2f} W/m², R {} km\n",
             in.grid.source(), in.grid.rows(), in.grid.columns(), in.grid.missing_cells(), o.common.step_deg,
             o.common.solar_w_m2, o.common.radius_km);
  if (in.exit_pst || in.focal_pst) fmt::print("# {}\n", pst_convention());
  std::string header = fmt::format("{:>9} {:>9} {:>14} {:>14}", "H [km]", "φ [deg]", "E_G [W/m²]", "E_n [W/m²]");
  if (in.exit_pst) header += fmt::format(" {:>14} {:>11}", "E_exit [W/m²]", "± [W/m²]");
  if (in.focal_pst) header += fmt::format(" {:>14} {:>11}", "E_focal [W/m²]", "± [W/m²]");
  header += fmt::format(" {:>12} {}", "θ_sun [deg]", "Sun");
  fmt::print("{}\n", header);
  for (const CaseOut& c : cases) {
    const SunView sun = sun_view(c.scene);
    const double elevation = rad_to_deg(std::asin(c.scene.boresight.dot(c.scene.satellite_m.normalized())));
    std::string row = fmt::format("{:>9.1f} {:>9.2f} {:>14.6g} {:>14.6g}", c.scene.altitude_m() / 1e3, elevation,
                                  c.result.entrance_irradiance_w_m2, c.result.normal_irradiance_w_m2);
    if (c.exit) row += fmt::format(" {:>14.6g} {:>11.3g}", c.exit->irradiance_w_m2, c.exit->error_w_m2);
    if (c.focal) row += fmt::format(" {:>14.6g} {:>11.3g}", c.focal->irradiance_w_m2, c.focal->error_w_m2);
    row += fmt::format(" {:>12.2f} {}", rad_to_deg(sun.off_axis_rad),
                       sun.blocked_by_earth ? "blocked by Earth" : (sun.in_front ? "in front" : "behind entrance"));
    fmt::print("{}\n", row);
  }
}

// ---------------------------------------------------------------- stray albedo orbit
struct OrbitOptions {
  CommonOptions common;
  double altitude_km = 600.0, inclination_deg = 98.0, raan_deg = 0.0, arg_lat_deg = 0.0;
  int samples = 120;
  std::string date;
  std::vector<double> sun_radec_deg;
  double gmst_deg = 0.0;
  std::string attitude = "orbital";
  double elevation_deg = 22.5, azimuth_deg = 0.0, spin_cone_deg = 90.0;
  int spin_phases = 12;
  std::string out;
};

void run_orbit(const OrbitOptions& o, const GlobalOptions& global) {
  LoadedInputs in = load_inputs(o.common);
  OrbitSweepSettings s;
  s.orbit.altitude_m = o.altitude_km * kKmToM;
  s.orbit.inclination_rad = deg_to_rad(o.inclination_deg);
  s.orbit.raan_rad = deg_to_rad(o.raan_deg);
  s.orbit.arg_latitude0_rad = deg_to_rad(o.arg_lat_deg);
  check_finite_positive(o.altitude_km, "--altitude-km");
  s.attitude.mode = o.attitude == "spin" ? AttitudeMode::spin : AttitudeMode::orbital;
  s.attitude.elevation_rad = deg_to_rad(o.elevation_deg);
  s.attitude.azimuth_rad = deg_to_rad(o.azimuth_deg);
  s.attitude.spin_cone_rad = deg_to_rad(o.spin_cone_deg);
  s.attitude.spin_phases = o.spin_phases;
  s.earth_radius_m = o.common.radius_km * kKmToM;
  s.solar_irradiance_w_m2 = o.common.solar_w_m2;
  if (!o.date.empty() && !o.sun_radec_deg.empty()) throw_input_error("--date: give either --date or --sun-radec-deg");
  if (!o.date.empty()) s.julian_date_utc = parse_utc_date(o.date, "--date");
  if (!o.sun_radec_deg.empty()) {
    if (o.sun_radec_deg.size() != 2) throw_input_error("--sun-radec-deg: expected RA,DEC");
    s.sun_dir_eci = direction_of_lat_lon(deg_to_rad(o.sun_radec_deg[1]), deg_to_rad(o.sun_radec_deg[0]));
  }
  s.gmst0_rad = deg_to_rad(o.gmst_deg);
  s.samples = o.samples;
  s.integration = in.integration;
  s.exit_pst = in.exit_pst ? &*in.exit_pst : nullptr;
  s.focal_pst = in.focal_pst ? &*in.focal_pst : nullptr;
  const std::vector<OrbitSample> series = sweep_orbit(in.grid, s);

  const bool spin = s.attitude.mode == AttitudeMode::spin;
  auto csv = [&](std::ostream& out) {
    out << "time_s,arg_latitude_deg,subsat_lat_deg,subsat_lon_deg," << (spin ? "spin_cone_deg" : "sun_off_axis_deg")
        << ",eclipse,entrance_irradiance_w_m2,entrance_irradiance_max_w_m2";
    if (s.exit_pst) out << ",exit_irradiance_w_m2,exit_irradiance_max_w_m2,exit_irradiance_err_w_m2,sun_exit_irradiance_w_m2";
    if (s.focal_pst)
      out << ",focal_irradiance_w_m2,focal_irradiance_max_w_m2,focal_irradiance_err_w_m2,sun_focal_irradiance_w_m2";
    out << '\n';
    for (const OrbitSample& p : series) {
      out << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.9g},{:.9g}", p.time_s,
                         rad_to_deg(p.arg_latitude_rad), rad_to_deg(p.subsatellite_lat_rad),
                         rad_to_deg(p.subsatellite_lon_rad), rad_to_deg(p.sun_off_axis_rad), p.eclipse ? 1 : 0,
                         p.entrance_w_m2, p.entrance_max_w_m2);
      if (s.exit_pst)
        out << fmt::format(",{:.9g},{:.9g},{:.3g},{:.9g}", p.exit_w_m2, p.exit_max_w_m2, p.exit_err_w_m2, p.sun_exit_w_m2);
      if (s.focal_pst)
        out << fmt::format(",{:.9g},{:.9g},{:.3g},{:.9g}", p.focal_w_m2, p.focal_max_w_m2, p.focal_err_w_m2,
                           p.sun_focal_w_m2);
      out << '\n';
    }
  };
  if (!o.out.empty()) write_file_atomically(o.out, csv);
  write_grid_if_asked(o.common, in.grid);
  if (in.grid.missing_cells() > 0)
    log_info("{}: {} missing cells filled ({})", in.grid.source(), in.grid.missing_cells(), kFillRule);
  double max_e = 0, mean_e = 0, max_exit = 0, max_focal = 0;
  int eclipsed = 0;
  for (const OrbitSample& p : series) {
    max_e = std::max(max_e, p.entrance_max_w_m2);
    mean_e += p.entrance_w_m2 / static_cast<double>(series.size());
    max_exit = std::max(max_exit, p.exit_max_w_m2);
    max_focal = std::max(max_focal, p.focal_max_w_m2);
    eclipsed += p.eclipse;
  }
  if (o.common.json) {
    json j = {{"grid", grid_json(in.grid)},
              {"period_s", orbit_period_s(s.earth_radius_m + s.orbit.altitude_m)},
              {"samples", series.size()},
              {"attitude", o.attitude},
              {"sun", s.julian_date_utc ? "low-precision ephemeris (Astronomical Almanac) from --date" : "fixed"},
              {"step_deg", o.common.step_deg},
              {"seed", global.seed},
              {"entrance_irradiance_mean_w_m2", mean_e},
              {"entrance_irradiance_max_w_m2", max_e},
              {"eclipse_fraction", static_cast<double>(eclipsed) / static_cast<double>(series.size())}};
    if (s.exit_pst) j["exit_irradiance_max_w_m2"] = max_exit;
    if (s.focal_pst) j["focal_irradiance_max_w_m2"] = max_focal;
    if (s.exit_pst || s.focal_pst) j["pst_convention"] = pst_convention();
    if (!o.out.empty()) j["out"] = o.out;
    fmt::print("{}\n", j.dump(2));
    return;
  }
  if (o.out.empty()) {
    std::ostringstream text;
    csv(text);
    fmt::print("{}", text.str());
    return;
  }
  fmt::print("orbit: period {:.1f} s, {} samples, entrance irradiance mean {:.6g} W/m², max {:.6g} W/m², "
             "eclipse fraction {:.3f}; series in {}\n",
             orbit_period_s(s.earth_radius_m + s.orbit.altitude_m), series.size(), mean_e, max_e,
             static_cast<double>(eclipsed) / static_cast<double>(series.size()), o.out);
}

void add_albedo_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "albedo",
      "Earth-albedo irradiance at the baffle entrance (MODEL.md §2): E_G over the sunlit, visible cells in "
      "front of the entrance, its off-axis spectrum, and through a PST curve.\n"
      "  stray albedo (--grid FILE | --uniform RHO | --synthetic)\n"
      "               (--altitude-km H --elevation-deg PHI [--sun-deg THETA,PHI]) |\n"
      "               (--sat-km X,Y,Z --sun-dir X,Y,Z --boresight X,Y,Z)  [options]\n"
      "  stray albedo orbit ...   the same along one circular orbit (see stray albedo orbit --help)\n"
      "  stray albedo map ...     the reflectance map of one case with the visible cap, terminator and\n"
      "                           sub-satellite point drawn (see stray albedo map --help)\n"
      "H and PHI take ranges START:STOP:STEP. The vector form is Earth-fixed (x to 0N 0E, z north).");
  auto o = std::make_shared<AlbedoOptions>();
  add_common_options(cmd, o->common);
  cmd->add_option("--altitude-km", o->altitude_km, "Altitude H [km], or a range A:B:STEP");
  cmd->add_option("--elevation-deg", o->elevation_deg,
                  "Mounting elevation φ of the boresight above the local horizontal [deg] (Φ0 = 90° + φ), or a range");
  cmd->add_option("--sun-deg", o->sun_deg, "Sun (θ_sun, Φ_sun) in the orbit frame [deg]")
      ->delimiter(',')->expected(2)->capture_default_str();
  cmd->add_option("--sat-km", o->sat_km, "Satellite position X,Y,Z [km] (Earth-fixed, Earth centre at 0)")->delimiter(',');
  cmd->add_option("--sun-dir", o->sun_dir, "Direction towards the Sun X,Y,Z")->delimiter(',');
  cmd->add_option("--boresight", o->boresight, "Boresight (entrance-plane normal) X,Y,Z")->delimiter(',');
  cmd->add_option("--subsat-deg", o->subsat_deg, "Orbit form: Earth-fixed LAT,LON of the sub-satellite point (default 0,0)")
      ->delimiter(',');
  cmd->add_option("--heading-deg", o->heading_deg,
                  "Orbit form: azimuth of the orbit-frame Z axis at the sub-satellite point, from north to east [deg]")
      ->capture_default_str();
  cmd->add_option("--subsolar-deg", o->subsolar_deg,
                  "Orbit form: Earth-fixed LAT,LON of the sub-solar point (sets the heading; must be consistent with --sun-deg)")
      ->delimiter(',');
  cmd->add_option("--spectrum", o->spectrum,
                  "Write the off-axis spectrum E_G(θ,ψ), E_n(θ,ψ) (and × PST) to this CSV");
  cmd->add_option("--plot", o->plot,
                  "Draw FILE.png (1000x650): one case → E_G(θ), E_n(θ); ranges → entrance (and exit/focal with "
                  "--pst) irradiance against elevation, one curve per altitude (against altitude for one elevation)");
  cmd->add_option("--requirement-w-m2", o->requirement_w_m2, "--plot: exit-irradiance requirement line [W/m²]")
      ->capture_default_str();

  auto* orbit = cmd->add_subcommand("orbit",
                                    "Albedo along one circular orbit: CSV time series of entrance / exit / focal "
                                    "irradiance, Sun angle and eclipse flag");
  auto oo = std::make_shared<OrbitOptions>();
  add_common_options(orbit, oo->common);
  orbit->add_option("--altitude-km", oo->altitude_km, "Circular orbit altitude [km]")->capture_default_str();
  orbit->add_option("--inclination-deg", oo->inclination_deg, "Inclination [deg]")->capture_default_str();
  orbit->add_option("--raan-deg", oo->raan_deg, "Right ascension of the ascending node [deg]")->capture_default_str();
  orbit->add_option("--arg-lat-deg", oo->arg_lat_deg, "Argument of latitude at t = 0 [deg]")->capture_default_str();
  orbit->add_option("--samples", oo->samples, "Time samples over one period")->check(CLI::Range(1, 100000))->capture_default_str();
  orbit->add_option("--date", oo->date, "UTC start YYYY-MM-DD[THH:MM[:SS]]: Sun from the low-precision ephemeris, GMST from the date");
  orbit->add_option("--sun-radec-deg", oo->sun_radec_deg, "Fixed Sun RA,DEC in ECI [deg] (default 0,0)")->delimiter(',');
  orbit->add_option("--gmst-deg", oo->gmst_deg, "Sidereal angle of Greenwich at t = 0 without --date [deg]")->capture_default_str();
  orbit->add_option("--attitude", oo->attitude, "orbital: fixed in the local orbital frame; spin: spin axis to the Sun")
      ->check(CLI::IsMember({"orbital", "spin"}))->capture_default_str();
  orbit->add_option("--elevation-deg", oo->elevation_deg, "orbital: boresight elevation above the local horizontal [deg]")
      ->capture_default_str();
  orbit->add_option("--azimuth-deg", oo->azimuth_deg, "orbital: boresight azimuth from the velocity towards the orbit normal [deg]")
      ->capture_default_str();
  orbit->add_option("--spin-cone-deg", oo->spin_cone_deg, "spin: angle between spin axis (Sun) and boresight [deg]")
      ->capture_default_str();
  orbit->add_option("--spin-phases", oo->spin_phases, "spin: boresight phases per sample (mean and max reported)")
      ->capture_default_str();
  orbit->add_option("--out", oo->out, "Time-series CSV (default: printed on stdout)");
  orbit->callback([oo, cmd, &global] {
    // Options given to `stray albedo` before the word `orbit` (or only known there) would be ignored.
    for (const CLI::Option* opt : cmd->get_options())
      if (opt->count() > 0 && opt->get_name() != "--help")
        throw_input_error("{}: not an option of `stray albedo orbit` here (give orbit options after 'orbit')",
                          opt->get_name());
    run_orbit(*oo, global);
  });

  CLI::App* map = add_albedo_map_command(*cmd, global);

  cmd->callback([o, orbit, map, &global] {
    if (orbit->parsed() || map->parsed()) return;  // `stray albedo orbit` or `map` did the work
    run_albedo(*o, global);
  });
}

const CommandRegistration reg{"albedo", 40, &add_albedo_command};

}  // namespace
}  // namespace stray::app
