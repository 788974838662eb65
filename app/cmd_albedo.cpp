// stray albedo: Earth-albedo irradiance at the baffle entrance (docs/model.md §2, docs/cli.md), its off-axis
// spectrum, its convolution with a PST curve; `stray albedo orbit` (app/cmd_albedo_orbit.cpp), the
// same along one orbit, and `stray albedo map` (app/cmd_albedo_map.cpp) are registered from here.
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
#include "albedo/entrance_irradiance.h"
#include "albedo/pst_table.h"
#include "app/albedo_options.h"
#include "app/command_registry.h"
#include "core/error.h"
#include "core/output_file.h"
#include "core/units.h"
#include "plot/picture_files.h"
#include "study/albedo_cases.h"
#include "study/albedo_figure.h"
#include "study/range_parse.h"

namespace stray::app {
namespace {

using namespace stray::albedo;
using nlohmann::json;
using study::AlbedoCaseIrradiance;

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
  double requirement_w_m2 = 1e-7;  // docs/model.md §2: the paper's exit-irradiance requirement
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

json case_json(const AlbedoCaseIrradiance& c) {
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
    // docs/cli.md: both keys with --pst; a receiver without a PST curve is null.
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
  const PstTable* exit_pst = in.exit_pst ? &*in.exit_pst : nullptr;
  const PstTable* focal_pst = in.focal_pst ? &*in.focal_pst : nullptr;
  const std::vector<AlbedoCaseIrradiance> cases = study::albedo_cases(scenes, in.grid, in.integration, exit_pst, focal_pst);
  if (!o.spectrum.empty())
    write_file_atomically(o.spectrum, [&](std::ostream& out) {
      study::write_albedo_spectrum_csv(out, cases, exit_pst, focal_pst);
    });
  if (!o.plot.empty()) {
    study::AlbedoFigureSpec spec;
    spec.grid_source = in.grid.source();
    spec.bin_deg = o.common.bin_deg;
    spec.requirement_w_m2 = o.requirement_w_m2;
    spec.exit = exit_pst != nullptr;
    spec.focal = focal_pst != nullptr;
    spec.altitudes_km = altitudes_km;
    spec.elevations_deg = elevations_deg;
    plot::write_figure_png(o.plot, study::albedo_figure(cases, spec));
  }
  write_grid_if_asked(o.common, in.grid);
  log_filled_cells(in.grid);

  if (o.common.json) {
    json j = {{"grid", grid_json(in.grid)},
              {"step_deg", o.common.step_deg},
              {"fov_deg", o.common.fov_deg},
              {"radius_km", o.common.radius_km},
              {"solar_w_m2", o.common.solar_w_m2},
              {"seed", global.seed},
              {"frame", orbit_form ? "orbit frame (docs/model.md §2)" : "Earth-fixed (vector form)"}};
    if (orbit_form) j["sun_deg"] = o.sun_deg;
    if (in.exit_pst || in.focal_pst) j["pst_convention"] = pst_convention();
    if (!o.spectrum.empty()) j["spectrum_file"] = o.spectrum;
    j["cases"] = json::array();
    for (const AlbedoCaseIrradiance& c : cases) j["cases"].push_back(case_json(c));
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
  for (const AlbedoCaseIrradiance& c : cases) {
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

void add_albedo_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "albedo",
      "Earth-albedo irradiance at the baffle entrance (docs/model.md §2): E_G over the sunlit, visible cells in "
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

  CLI::App* orbit = add_albedo_orbit_command(*cmd, global);
  CLI::App* map = add_albedo_map_command(*cmd, global);

  cmd->callback([o, orbit, map, &global] {
    if (orbit->parsed() || map->parsed()) return;  // `stray albedo orbit` or `map` did the work
    run_albedo(*o, global);
  });
}

const CommandRegistration reg{"albedo", 40, &add_albedo_command};

}  // namespace
}  // namespace stray::app
