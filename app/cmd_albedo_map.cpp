// `stray albedo map`: the reflectance map (equirectangular, Earth-fixed latitude/longitude) of
// one albedo case with the geometry the entrance-irradiance integral uses drawn over it — the
// visible cap (Ω2, half-angle acos(R/(R+H)) about the sub-satellite point), the night side
// darkened and the terminator (Ω3's edge, 90° from the sub-solar point), the edge of the entrance
// plane's half-space (Ω1) on the ground, and the sub-satellite and sub-solar points — all mapped
// from the orbit frame with the case's own earth_from_frame rotation (albedo/case_geometry.h,
// study/case_map_figure.h).
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "albedo/albedo_scene.h"
#include "albedo/case_geometry.h"
#include "albedo/entrance_irradiance.h"
#include "app/albedo_options.h"
#include "core/error.h"
#include "core/log.h"
#include "core/units.h"
#include "plot/picture_files.h"
#include "study/case_map_figure.h"

namespace stray::app {
namespace {

using albedo::AlbedoScene;

struct MapOptions {
  std::string grid, grid_units = "fraction";
  std::optional<double> uniform;
  bool synthetic = false;
  double altitude_km = 0, elevation_deg = 0;
  std::vector<double> sun_deg{0.0, 20.0};
  std::vector<double> subsat_deg, subsolar_deg;
  double heading_deg = 0.0;
  double radius_km = albedo::kEarthRadiusM / 1e3, step_deg = 0.2, solar_w_m2 = albedo::kBandSolarIrradianceW_m2;
  std::string plot, size = "1000x560";
  int columns = 720;  // resampling of the drawn map (rows = columns / 2)
  bool json = false;
};

AlbedoScene map_scene(const MapOptions& o) {
  if (!(std::isfinite(o.altitude_km) && o.altitude_km > 0))
    throw_input_error("--altitude-km {}: must be a positive altitude", o.altitude_km);
  if (!(std::isfinite(o.elevation_deg) && std::abs(o.elevation_deg) <= 90))
    throw_input_error("--elevation-deg {}: must be within -90..90", o.elevation_deg);
  if (o.sun_deg.size() != 2 || !std::isfinite(o.sun_deg[0]) || !std::isfinite(o.sun_deg[1]))
    throw_input_error("--sun-deg: expected THETA,PHI in degrees");
  if (!(std::isfinite(o.radius_km) && o.radius_km > 0)) throw_input_error("--radius-km {}: must be positive", o.radius_km);
  if (!(std::isfinite(o.step_deg) && o.step_deg > 0 && o.step_deg <= 10))
    throw_input_error("--step-deg {}: must be in (0, 10]", o.step_deg);
  if (o.step_deg < 0.001) throw_input_error("--step-deg: {} is finer than the 0.001° limit", o.step_deg);
  if (!(std::isfinite(o.solar_w_m2) && o.solar_w_m2 >= 0)) throw_input_error("--solar-w-m2: must be >= 0");
  albedo::MapPlacement place;
  if (!o.subsat_deg.empty()) {
    if (o.subsat_deg.size() != 2 || !std::isfinite(o.subsat_deg[0]) || !std::isfinite(o.subsat_deg[1]))
      throw_input_error("--subsat-deg: expected LAT,LON in degrees");
    place.subsatellite_lat_rad = deg_to_rad(o.subsat_deg[0]);
    place.subsatellite_lon_rad = deg_to_rad(o.subsat_deg[1]);
  }
  if (!o.subsolar_deg.empty()) {
    if (o.subsolar_deg.size() != 2 || !std::isfinite(o.subsolar_deg[0]) || !std::isfinite(o.subsolar_deg[1]))
      throw_input_error("--subsolar-deg: expected LAT,LON in degrees");
    place.subsolar_lat_rad = deg_to_rad(o.subsolar_deg[0]);
    place.subsolar_lon_rad = deg_to_rad(o.subsolar_deg[1]);
  }
  if (!std::isfinite(o.heading_deg)) throw_input_error("--heading-deg: must be finite");
  place.heading_rad = deg_to_rad(o.heading_deg);
  return albedo::orbit_frame_scene(o.radius_km * kKmToM, o.altitude_km * kKmToM, deg_to_rad(o.elevation_deg),
                                   deg_to_rad(o.sun_deg[0]), deg_to_rad(o.sun_deg[1]), place, o.solar_w_m2);
}

void run_map(const MapOptions& o, const GlobalOptions& global) {
  if (!o.plot.empty() && std::filesystem::path(o.plot).extension() != ".png")
    throw_input_error("--plot {}: a plot image must be a .png file", o.plot);
  const cv::Size size = plot::parse_plot_size(o.size, "--size");
  const albedo::ReflectanceGrid grid = load_reflectance_grid(o.grid, o.grid_units, o.uniform, o.synthetic);
  const AlbedoScene scene = map_scene(o);
  albedo::IntegrationOptions integration;
  integration.step_rad = deg_to_rad(o.step_deg);
  const albedo::AlbedoResult result = albedo::entrance_irradiance(scene, grid, integration);
  const albedo::CaseGeometry geo = albedo::case_geometry(scene);
  const albedo::LatLonDeg &ss = geo.subsatellite_deg, &sol = geo.subsolar_deg, &pc = geo.plane_centre_deg;
  const double cap_rad = geo.cap_half_angle_rad, plane_rad = geo.plane_radius_rad;

  if (!o.plot.empty()) {
    study::CaseMapSpec spec;
    spec.altitude_km = o.altitude_km;
    spec.elevation_deg = o.elevation_deg;
    spec.sun_theta_deg = o.sun_deg[0];
    spec.sun_phi_deg = o.sun_deg[1];
    spec.entrance_irradiance_w_m2 = result.entrance_irradiance_w_m2;
    spec.columns = o.columns;
    plot::write_figure_png(o.plot, study::case_map_figure(grid, geo, spec), size);
    log_info("albedo map: wrote {}", o.plot);
  }

  nlohmann::json j = {{"grid", grid.source()},
                      {"altitude_km", o.altitude_km},
                      {"elevation_deg", o.elevation_deg},
                      {"sun_deg", o.sun_deg},
                      {"radius_km", o.radius_km},
                      {"subsatellite_lat_deg", ss.lat},
                      {"subsatellite_lon_deg", ss.lon},
                      {"subsolar_lat_deg", sol.lat},
                      {"subsolar_lon_deg", sol.lon},
                      {"cap_half_angle_deg", rad_to_deg(cap_rad)},
                      {"visible_cap_area_km2", result.cap_area_m2 / 1e6},
                      {"contributing_area_km2", result.contributing_area_m2 / 1e6},
                      {"entrance_irradiance_w_m2", result.entrance_irradiance_w_m2},
                      {"step_deg", o.step_deg},
                      {"seed", global.seed}};
  j["entrance_plane_centre_lat_deg"] = pc.lat;
  j["entrance_plane_centre_lon_deg"] = pc.lon;
  j["entrance_plane_radius_deg"] =
      geo.plane_meets_earth ? nlohmann::json(rad_to_deg(plane_rad)) : nlohmann::json(nullptr);
  if (!o.plot.empty()) j["plot"] = o.plot;
  if (o.json) {
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("# Albedo case map: grid {}, H {:g} km, φ {:g}°, Sun ({:g}°, {:g}°) in the orbit frame\n", grid.source(),
             o.altitude_km, o.elevation_deg, o.sun_deg[0], o.sun_deg[1]);
  fmt::print("sub-satellite point  lat {:8.3f}°  lon {:8.3f}°\n", ss.lat, ss.lon);
  fmt::print("sub-solar point      lat {:8.3f}°  lon {:8.3f}°\n", sol.lat, sol.lon);
  fmt::print("visible cap half-angle acos(R/(R+H)) = {:.4f}°, area {:.6g} km²\n", rad_to_deg(cap_rad),
             result.cap_area_m2 / 1e6);
  if (geo.plane_meets_earth)
    fmt::print("entrance plane on the ground: circle of {:.3f}° about lat {:.3f}°, lon {:.3f}°\n",
               rad_to_deg(plane_rad), pc.lat, pc.lon);
  fmt::print("sunlit, visible, in front of the entrance: {:.6g} km²; E_G = {:.6g} W/m²\n",
             result.contributing_area_m2 / 1e6, result.entrance_irradiance_w_m2);
}

}  // namespace

CLI::App* add_albedo_map_command(CLI::App& albedo, const GlobalOptions& global) {
  auto* cmd = albedo.add_subcommand(
      "map",
      "Reflectance map of one albedo case (equirectangular, Earth-fixed) with the visible cap, the night side "
      "and terminator, the entrance plane's edge and the sub-satellite and sub-solar points; --json gives "
      "their latitudes/longitudes and the cap half-angle in degrees");
  auto o = std::make_shared<MapOptions>();
  auto* g = cmd->add_option("--grid", o->grid, "Reflectance map: TOMS level-3 text or a headerless CSV");
  auto* u = cmd->add_option("--uniform", o->uniform, "Constant reflectance 0..1");
  auto* s = cmd->add_flag("--synthetic", o->synthetic, "Synthetic map of latitude bands");
  g->excludes(u)->excludes(s);
  u->excludes(s);
  cmd->add_option("--grid-units", o->grid_units, "Values of a CSV grid: fraction or percent")
      ->check(CLI::IsMember({"fraction", "percent"}))
      ->capture_default_str();
  cmd->add_option("--altitude-km", o->altitude_km, "Altitude H [km]")->required();
  cmd->add_option("--elevation-deg", o->elevation_deg, "Mounting elevation φ above the local horizontal [deg]")
      ->required();
  cmd->add_option("--sun-deg", o->sun_deg, "Sun (θ_sun, Φ_sun) in the orbit frame [deg]")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--subsat-deg", o->subsat_deg, "Earth-fixed LAT,LON of the sub-satellite point [deg] (default 0,0)")
      ->delimiter(',');
  cmd->add_option("--heading-deg", o->heading_deg, "Azimuth of the orbit-frame Z axis, from north to east [deg]")
      ->capture_default_str();
  cmd->add_option("--subsolar-deg", o->subsolar_deg, "Earth-fixed LAT,LON of the sub-solar point [deg] (sets the heading)")
      ->delimiter(',');
  cmd->add_option("--radius-km", o->radius_km, "Earth radius R [km]")->capture_default_str();
  cmd->add_option("--step-deg", o->step_deg, "Integration grid step for E_G and the areas [deg]")->capture_default_str();
  cmd->add_option("--solar-w-m2", o->solar_w_m2, "In-band solar irradiance E_s [W/m²]")->capture_default_str();
  cmd->add_option("--plot", o->plot, "Draw the map as FILE.png");
  cmd->add_option("--size", o->size, "--plot image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--map-columns", o->columns, "Resampling of the drawn map in longitude (rows: half)")
      ->check(CLI::Range(90, 4000))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([o, &albedo, &global] {
    refuse_parent_options(albedo, "map");
    run_map(*o, global);
  });
  return cmd;
}

}  // namespace stray::app
