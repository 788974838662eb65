// stray render: draw a calibrated focal-plane map (32-bit float TIFF in W/m² + its JSON sidecar,
// as written by write_focal_map) as a false-colour PNG: log colour scale with unit and range,
// scale bar in mm and degrees, optional N-slit outline (design case of docs/model.md §4 by default).
// `--pst-map`: ray-trace the focal-plane map of a collimated source at (θ, ψ) through a baffle
// (raytrace/focal_map.h; E_in = 1 W/m², so each pixel is a local PST) and write it with
// write_focal_map: map.png + map.tiff + map.json, the N-slit outline of `stray pst --mask nslit`.
// `--scenario FILE`: the focal-plane map of the Earth source of the scenario's albedo case (its
// first altitude and elevation, or --altitude-km/--elevation-deg), read by setup_run (the same
// interpreter as `stray run`): the sunlit visible cells as collimated sources carrying their
// normal irradiance E_n,k (albedo/earth_source.h), traced through the scenario's baffle and ideal
// lens (raytrace::estimate_focal_map_mixture), each pixel in W/m²; the outline is the scenario's
// focal mask. Writes OUT.png, OUT.tiff, OUT.json as --pst-map. `--source sun`: the same for the
// scenario's Sun alone, a collimated source of E_s from its direction (zero when it is eclipsed or
// behind the entrance), traced as a one-beam mixture.
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "albedo/albedo_scene.h"
#include "albedo/earth_source.h"
#include "albedo/entrance_irradiance.h"
#include "app/command_registry.h"
#include "app/lens_options.h"
#include "core/error.h"
#include "core/log.h"
#include "core/units.h"
#include "geometry/focal_mask.h"
#include "geometry/mesh_io.h"
#include "plot/image_io.h"
#include "plot/maps.h"
#include "plot/picture_files.h"
#include "raytrace/focal_map.h"
#include "raytrace/material_map.h"
#include "raytrace/scene.h"
#include "study/focal_raster.h"
#include "study/lens_setup.h"
#include "study/pst_trace.h"
#include "study/run_setup.h"
#include "study/scenario.h"
#include "study/scenario_focal_map.h"

namespace stray::app {
namespace {

struct RenderOptions {
  std::string scenario, map, sidecar, out, title, mask = "none", size = "900x760", range;
  double dynamic_range_decades = 0;  // 0: the full range of the positive pixels
  double slit_length_deg = 6.0, slit_spacing_deg = 3.0, slit_solid_angle_deg2 = 0.54;
  bool json = false;
  // --pst-map (optics defaults as `stray pst`)
  bool pst_map = false;
  std::string baffle, units = "mm";
  std::optional<double> theta_deg;
  double psi_deg = 0.0, aperture_radius_mm = 28.0, focal_length_mm = 100.0, size_mm = 0.0;  // size 0: automatic
  std::vector<std::string> materials;
  int pixels = 256, max_order = 6;
  std::uint64_t rays = 100'000;
  // --scenario (Earth source)
  std::optional<double> altitude_km, elevation_deg;
  std::string source = "earth";  // earth | sun
  CLI::Option* max_order_opt = nullptr;
  CLI::Option* rays_opt = nullptr;
  LensFlags lens;  // --pst-map --lens: through a traced lens
  std::function<bool(const char*)> given;
  static constexpr std::uint64_t kScenarioRays = 1'000'000;  // --scenario default: most paths never reach the map
};

// Checks of the map flags shared by --pst-map and --scenario (before any tracing).
void check_map_flags(const RenderOptions& o) {
  if (o.pixels < 8 || o.pixels > 4096) throw_input_error("--pixels {}: must be between 8 and 4096", o.pixels);
  if (!(o.size_mm >= 0 && std::isfinite(o.size_mm))) throw_input_error("--size-mm {}: must be positive", o.size_mm);
  if (std::filesystem::path(o.out).extension() != ".png")
    throw_input_error("--out {}: the map image must be a .png file", o.out);
  if (o.dynamic_range_decades < 0)
    throw_input_error("--dynamic-range-decades {}: must be positive (or 0 for the full range)", o.dynamic_range_decades);
}

geometry::FocalMask nslit_mask(const RenderOptions& o, double focal_length_m) {
  const double eta = deg_to_rad(o.slit_length_deg), a = deg_to_rad(o.slit_spacing_deg);
  const double w = geometry::nslit_width_from_solid_angle(o.slit_solid_angle_deg2 * kDegToRad * kDegToRad, eta, a);
  return geometry::FocalMask::nslit({eta, a, w}, focal_length_m);
}

std::pair<double, double> parse_pair(const std::string& text, const std::string& flag) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw_input_error("{} {}: expected LOW,HIGH", flag, text);
  try {
    std::size_t n1 = 0, n2 = 0;
    const double lo = std::stod(text.substr(0, comma), &n1), hi = std::stod(text.substr(comma + 1), &n2);
    if (n1 != comma || n2 != text.size() - comma - 1) throw std::invalid_argument("trailing text");
    if (!(lo > 0 && hi > lo && std::isfinite(hi)))
      throw_input_error("{} {}: need 0 < LOW < HIGH (a log colour scale)", flag, text);
    return {lo, hi};
  } catch (const std::logic_error&) {
    throw_input_error("{} {}: expected two numbers LOW,HIGH", flag, text);
  }
}


void run_pst_map(const RenderOptions& o, const GlobalOptions& global) {
  namespace fs = std::filesystem;
  // Validate everything before tracing (and long before writing).
  if (o.baffle.empty()) throw_input_error("--pst-map: give the baffle mesh with --baffle FILE");
  if (!o.map.empty() || !o.scenario.empty()) throw_input_error("--pst-map: cannot be combined with --map or --scenario");
  if (!o.theta_deg) throw_input_error("--pst-map: give the source off-axis angle with --theta-deg");
  const double theta = *o.theta_deg;
  if (!(std::isfinite(theta) && theta >= 0 && theta < 90))
    throw_input_error("--theta-deg {}: off-axis angle must be in [0°, 90°) (the source must face the entrance)", theta);
  if (!std::isfinite(o.psi_deg)) throw_input_error("--psi-deg: must be finite");
  if (o.materials.empty())
    throw_input_error("--material: no material rule given; map every part, e.g. --material '*=lambertian:0.04'");
  check_map_flags(o);
  if (!(o.aperture_radius_mm > 0 && std::isfinite(o.aperture_radius_mm)))
    throw_input_error("--aperture-radius-mm {}: must be positive and finite", o.aperture_radius_mm);
  if (!(o.focal_length_mm > 0 && std::isfinite(o.focal_length_mm)))
    throw_input_error("--focal-length-mm {}: must be positive and finite", o.focal_length_mm);
  std::optional<std::pair<double, double>> range;
  if (!o.range.empty()) range = parse_pair(o.range, "--range-w-m2");
  const cv::Size size = plot::parse_plot_size(o.size, "--size");
  std::vector<raytrace::MaterialRule> rules;
  for (const auto& m : o.materials) rules.push_back(raytrace::parse_material_rule(m, "--material"));
  std::optional<study::LensSetup> lens;
  if (!o.lens.lens.empty()) {
    if (o.given("--focal-length-mm"))
      throw_input_error("--focal-length-mm: the traced lens (--lens {}) has its own EFL; drop the flag", o.lens.lens);
    lens = study::load_lens(o.lens.lens, lens_options(o.lens, o.given, {}), o.aperture_radius_mm * kMmToM);
  } else {
    refuse_lens_flags_without_lens(o.given, o.given("--lens-scatter"));
  }
  const auto lens_scatter = lens_scatter_option(o.lens, o.given, nullptr, 550e-9, {}, !lens);
  const double f_m = lens ? lens->lens.efl_m : o.focal_length_mm * kMmToM;
  const geometry::FocalMask mask = nslit_mask(o, f_m);

  // Automatic size: the slit pattern with a 25 % margin, or the direct spot −f·tanθ with the same.
  const double width_m = o.size_mm > 0 ? o.size_mm * kMmToM : study::default_map_width_m(mask, f_m, deg_to_rad(theta));

  const geometry::Mesh mesh = geometry::import_mesh(o.baffle, geometry::parse_length_unit(o.units, "--units"));
  const double r_m = o.aperture_radius_mm * kMmToM;
  if (lens) study::fit_lens_to_mask(*lens, mask, r_m);
  const study::TraceProblem traced =
      study::trace_problem(mesh, rules,
                           lens ? study::lens_receiver(*lens, r_m, mask)
                                : raytrace::Receiver::focal_plane(r_m, f_m, mask).with_lens_scatter(lens_scatter),
                           lens ? &*lens : nullptr);
  const raytrace::PstProblem& problem = traced.problem;
  raytrace::PstOptions options;
  options.paths_per_angle = o.rays;
  options.max_order = o.max_order;
  options.seed = global.seed;
  raytrace::FocalMapSpec spec;
  spec.cols = spec.rows = o.pixels;
  spec.width_m = spec.height_m = width_m;
  const raytrace::SourceDirection dir{deg_to_rad(theta), deg_to_rad(o.psi_deg)};
  const raytrace::FocalMapResult map = study::with_progress("render", options, [&](const raytrace::PstOptions& run) {
    return raytrace::estimate_focal_map(problem, dir, run, spec);
  });

  const plot::FocalRaster raster = study::raster_of(map);
  plot::FocalMapStyle style;
  style.title = o.title.empty() ? fmt::format("{}: θ = {:g}°, ψ = {:g}°, {} rays", fs::path(o.baffle).filename().string(),
                                              theta, o.psi_deg, o.rays)
                                : o.title;
  style.quantity = "focal irradiance for E_in = 1 W/m²";
  style.focal_length_m = f_m;
  style.mask = mask;
  style.range_w_m2 = range;
  study::fit_single_valued_range(raster, f_m, style);
  if (o.dynamic_range_decades > 0) style.dynamic_range_decades = o.dynamic_range_decades;
  const std::string description =
      fmt::format("a collimated source at theta = {:g} deg, psi = {:g} deg with E_in = 1 W/m2 on a plane normal to it "
                  "(so each pixel is a local PST), traced through {} with {} forward paths (seed {})",
                  theta, o.psi_deg, fs::path(o.baffle).filename().string(), o.rays, global.seed);
  const plot::FocalRasterCalibration k = plot::write_focal_map(o.out, raster, style, size, description);
  const double power_w = map.direct_power_w + map.scattered_power_w;
  log_info("render: wrote {} (+ .tiff, .json), {}x{} px over {:.4g} mm, E_in = 1 W/m²: landing power {:.4g} W "
           "(direct {:.4g} W, scattered {:.4g} W), map integral {:.4g} W",
           o.out, spec.cols, spec.rows, width_m * kMToMm, power_w, map.direct_power_w, map.scattered_power_w,
           k.integral_w);
  if (o.json) {
    const nlohmann::json j = {{"out", o.out},
                              {"theta_deg", theta},
                              {"psi_deg", o.psi_deg},
                              {"rays", o.rays},
                              {"entrance_irradiance_w_m2", 1.0},
                              {"landing_power_w", power_w},
                              {"direct_power_w", map.direct_power_w},
                              {"scattered_power_w", map.scattered_power_w},
                              {"map_pst", map.pst.pst.mean},
                              {"map_pst_err", map.pst.pst.std_error},
                              {"map", plot::calibration_json(k, description)}};
    fmt::print("{}\n", j.dump());
  }
}

void run_scenario_map(const RenderOptions& o, const GlobalOptions& global) {
  namespace fs = std::filesystem;
  if (!o.map.empty() || o.pst_map) throw_input_error("--scenario: cannot be combined with --map or --pst-map");
  if (!o.baffle.empty() || !o.materials.empty() || o.theta_deg)
    throw_input_error("--scenario: the baffle, materials and source come from the scenario (drop --baffle, "
                      "--material, --theta-deg)");
  check_map_flags(o);
  std::optional<std::pair<double, double>> range;
  if (!o.range.empty()) range = parse_pair(o.range, "--range-w-m2");
  const cv::Size size = plot::parse_plot_size(o.size, "--size");
  if (o.altitude_km && !(std::isfinite(*o.altitude_km) && *o.altitude_km > 0))
    throw_input_error("--altitude-km {}: must be a positive altitude", *o.altitude_km);
  if (o.elevation_deg && !(std::isfinite(*o.elevation_deg) && std::abs(*o.elevation_deg) <= 90))
    throw_input_error("--elevation-deg {}: must be within -90..90", *o.elevation_deg);

  const study::RunSetup setup = study::setup_run(study::Scenario::load(o.scenario), false, global.seed);
  const double h_km = o.altitude_km.value_or(setup.altitudes_km.front());
  const double phi_deg = o.elevation_deg.value_or(setup.elevations_deg.front());
  const bool sun = o.source == "sun";
  const double f_m = setup.focal_length_m;
  const double width_m = o.size_mm > 0 ? o.size_mm * kMmToM : study::default_map_width_m(setup.focal_mask, f_m);
  raytrace::FocalMapSpec spec;
  spec.cols = spec.rows = o.pixels;
  spec.width_m = spec.height_m = width_m;
  raytrace::PstOptions options = setup.pst_options;
  const std::uint64_t rays = o.rays_opt && o.rays_opt->count() > 0 ? o.rays : RenderOptions::kScenarioRays;
  options.paths_per_angle = rays;
  if (o.max_order_opt && o.max_order_opt->count() > 0) options.max_order = o.max_order;
  const double sun_theta_deg = rad_to_deg(setup.sun_theta_rad), sun_phi_deg = rad_to_deg(setup.sun_phi_rad);
  const study::ScenarioFocalMap traced = study::scenario_focal_map(
      setup, h_km, phi_deg, sun ? study::MapSource::sun : study::MapSource::earth, options, spec);
  const raytrace::FocalMapResult& map = traced.map;
  const albedo::EarthSource& source = traced.source;
  const albedo::SunView& sun_seen = traced.sun_seen;

  const plot::FocalRaster raster = study::raster_of(map);
  plot::FocalMapStyle style;
  style.title = o.title.empty()
                    ? (sun ? fmt::format("Sun at θ = {:.4g}°, ψ = {:.4g}° (H = {:g} km, φ = {:g}°), {:.3g} rays",
                                         rad_to_deg(sun_seen.off_axis_rad), rad_to_deg(sun_seen.psi_rad), h_km, phi_deg,
                                         static_cast<double>(rays))
                           : fmt::format("Earth albedo: H = {:g} km, φ = {:g}°, Sun ({:g}°, {:g}°), {}, {:.3g} rays",
                                         h_km, phi_deg, sun_theta_deg, sun_phi_deg, setup.grid.source(),
                                         static_cast<double>(rays)))
                    : o.title;
  style.quantity = sun ? "focal irradiance (Sun)" : "focal irradiance (Earth albedo)";
  style.focal_length_m = f_m;
  style.mask = setup.focal_mask;
  style.range_w_m2 = range;
  study::fit_single_valued_range(raster, f_m, style);
  if (o.dynamic_range_decades > 0) style.dynamic_range_decades = o.dynamic_range_decades;
  const std::string description = sun ? fmt::format(
      "the Sun of the albedo case of {}: altitude {:g} km, mounting elevation {:g} deg, Sun at (theta_sun, Phi_sun) = "
      "({:g}, {:g}) deg in the orbit frame, i.e. a collimated source at theta = {:.6g} deg, psi = {:.6g} deg with "
      "E_in = E_s = {:g} W/m2 on a plane normal to it ({}), traced through the baffle {} and the ideal lens (f = {:g} mm, "
      "R = {:g} mm) with {} forward paths (seed {})",
      o.scenario, h_km, phi_deg, sun_theta_deg, sun_phi_deg, rad_to_deg(sun_seen.off_axis_rad),
      rad_to_deg(sun_seen.psi_rad), setup.solar_w_m2,
      sun_seen.blocked_by_earth ? "blocked by the Earth: zero" : (sun_seen.in_front ? "in front of the entrance" : "behind the entrance plane: zero"),
      setup.baffle_source, f_m * kMToMm, setup.aperture_radius_m * kMToMm, rays, global.seed) : fmt::format(
      "the Earth-albedo case of {}: altitude {:g} km, mounting elevation {:g} deg, Sun at (theta_sun, Phi_sun) = "
      "({:g}, {:g}) deg in the orbit frame, reflectance {}, E_s = {:g} W/m2, {} sunlit visible cells (step {:g} deg) "
      "as collimated sources carrying their normal irradiance E_n,k (sum {:.6g} W/m2), traced through the baffle {} "
      "and the ideal lens (f = {:g} mm, R = {:g} mm) with {} forward paths (seed {})",
      o.scenario, h_km, phi_deg, sun_theta_deg, sun_phi_deg, setup.grid.source(), setup.solar_w_m2,
      source.directions.size(), rad_to_deg(traced.cell_step_rad), source.total_normal_irradiance_w_m2,
      setup.baffle_source, f_m * kMToMm, setup.aperture_radius_m * kMToMm, rays, global.seed);
  const plot::FocalRasterCalibration k = plot::write_focal_map(o.out, raster, style, size, description);
  const double power_w = map.direct_power_w + map.scattered_power_w;
  log_info("render: wrote {} (+ .tiff, .json), {}x{} px over {:.4g} mm: {} H {:g} km, φ {:g}°, {} beams; "
           "landing power {:.4g} W (direct {:.4g} W, scattered {:.4g} W), map integral {:.4g} W",
           o.out, spec.cols, spec.rows, width_m * kMToMm, sun ? "Sun," : "Earth albedo", h_km, phi_deg,
           source.directions.size(), power_w,
           map.direct_power_w, map.scattered_power_w, k.integral_w);
  if (o.json) {
    const nlohmann::json j = {{"out", o.out},
                              {"scenario", o.scenario},
                              {"source", o.source},
                              {"sun_off_axis_deg", rad_to_deg(sun_seen.off_axis_rad)},
                              {"sun_psi_deg", rad_to_deg(sun_seen.psi_rad)},
                              {"sun_blocked_by_earth", sun_seen.blocked_by_earth},
                              {"altitude_km", h_km},
                              {"elevation_deg", phi_deg},
                              {"sun_deg", {sun_theta_deg, sun_phi_deg}},
                              {"earth_cells", source.directions.size()},
                              {"normal_irradiance_w_m2", source.total_normal_irradiance_w_m2},
                              {"rays", rays},
                              {"seed", global.seed},
                              {"landing_power_w", power_w},
                              {"direct_power_w", map.direct_power_w},
                              {"scattered_power_w", map.scattered_power_w},
                              {"map_mean_irradiance_w_m2", map.pst.pst.mean},
                              {"map_mean_irradiance_err_w_m2", map.pst.pst.std_error},
                              {"map", plot::calibration_json(k, description)}};
    fmt::print("{}\n", j.dump());
  }
}

void run_render(const RenderOptions& o) {
  if (o.map.empty()) throw_input_error("--map: give the focal-plane map to render (FILE.tiff)");
  namespace fs = std::filesystem;
  fs::path sidecar = o.sidecar.empty() ? fs::path(o.map).replace_extension(".json") : fs::path(o.sidecar);
  double focal_length_m = 0;
  const plot::FocalRaster raster = plot::raster_from_files(o.map, sidecar, &focal_length_m);
  const cv::Size size = plot::parse_plot_size(o.size, "--size");

  plot::FocalMapStyle style;
  style.title = o.title.empty() ? fs::path(o.map).filename().string() : o.title;
  style.focal_length_m = focal_length_m;
  if (!o.range.empty()) style.range_w_m2 = parse_pair(o.range, "--range-w-m2");
  if (o.dynamic_range_decades < 0)
    throw_input_error("--dynamic-range-decades {}: must be positive (or 0 for the full range)", o.dynamic_range_decades);
  if (o.dynamic_range_decades > 0) style.dynamic_range_decades = o.dynamic_range_decades;
  if (o.mask == "nslit") {
    if (!(focal_length_m > 0))
      throw_input_error("--mask nslit: the sidecar {} gives no focal length (focal_length_mm), needed to place the "
                        "slits", sidecar.string());
    style.mask = nslit_mask(o, focal_length_m);
  }
  const plot::Figure fig = plot::focal_map_figure(raster, style);
  const plot::ColorScale& scale = fig.axes().colour_bar->scale;
  plot::write_png_atomically(o.out, fig.render(size));
  const plot::FocalRasterCalibration k = plot::calibration_of(raster, focal_length_m);
  log_info("render: wrote {} ({}x{} px), map {}x{} px, integral {:.4g} W", o.out, size.width, size.height, k.cols,
           k.rows, k.integral_w);
  if (o.json) {
    const nlohmann::json j = {{"out", o.out},
                              {"width_px", size.width},
                              {"height_px", size.height},
                              {"map", plot::calibration_json(k)},
                              {"colour_min_w_m2", scale.empty ? 0.0 : scale.min},
                              {"colour_max_w_m2", scale.empty ? 0.0 : scale.max}};
    fmt::print("{}\n", j.dump());
  }
}

void add_render_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand("render", "Draw a calibrated focal-plane map (float TIFF + JSON sidecar) as PNG");
  auto o = std::make_shared<RenderOptions>();
  cmd->add_option("--scenario", o->scenario,
                  "Scenario file: ray-trace the focal-plane map (W/m^2) of the Earth source of its albedo case "
                  "through its baffle and lens; writes OUT.png, OUT.tiff, OUT.json with the focal mask outline");
  cmd->add_option("--source", o->source,
                  "--scenario: earth (the albedo cells) or sun (a collimated source of E_s at the scenario's Sun)")
      ->check(CLI::IsMember({"earth", "sun"}))
      ->capture_default_str();
  cmd->add_option("--altitude-km", o->altitude_km, "--scenario: altitude H [km] (default: the first of albedo.altitudes_km)");
  cmd->add_option("--elevation-deg", o->elevation_deg,
                  "--scenario: mounting elevation phi [deg] (default: the first of albedo.elevations_deg)");
  cmd->add_option("--map", o->map, "Focal-plane irradiance map, 32-bit float TIFF in W/m^2");
  cmd->add_option("--sidecar", o->sidecar, "Its calibration JSON (default: the map's name with .json)");
  cmd->add_option("--out", o->out, "Output image (.png)")->required();
  cmd->add_option("--title", o->title, "Title (default: the map's file name)");
  cmd->add_option("--mask", o->mask, "Outline to overlay: none or nslit")
      ->check(CLI::IsMember({"none", "nslit"}))
      ->capture_default_str();
  cmd->add_option("--slit-length-deg", o->slit_length_deg, "N-slit length eta [deg]")->capture_default_str();
  cmd->add_option("--slit-spacing-deg", o->slit_spacing_deg, "N-slit spacing a [deg]")->capture_default_str();
  cmd->add_option("--slit-solid-angle-deg2", o->slit_solid_angle_deg2, "N-slit transmitting solid angle B [deg^2]")
      ->capture_default_str();
  cmd->add_option("--range-w-m2", o->range, "Colour range LOW,HIGH in W/m^2 (default: the positive pixels)");
  cmd->add_option("--dynamic-range-decades", o->dynamic_range_decades,
                  "Raise the colour floor to max/10^D (0: full range of the positive pixels)")
      ->capture_default_str();
  cmd->add_option("--size", o->size, "Image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->add_flag("--pst-map", o->pst_map,
                "Ray-trace the focal-plane map of a collimated source (E_in = 1 W/m^2) through --baffle; writes "
                "OUT.png, OUT.tiff, OUT.json with the N-slit outline");
  cmd->add_option("--baffle", o->baffle, "--pst-map: baffle mesh file (any format assimp reads)");
  cmd->add_option("--units", o->units, "--pst-map: length unit of the mesh file: mm or m")->capture_default_str();
  cmd->add_option("--theta-deg", o->theta_deg, "--pst-map: source off-axis angle theta, deg, in [0, 90)");
  cmd->add_option("--psi-deg", o->psi_deg, "--pst-map: source azimuth psi about the boresight, deg")
      ->capture_default_str();
  cmd->add_option("--material", o->materials, "--pst-map: material rules PATTERN=MODEL as `stray pst`");
  cmd->add_option("--pixels", o->pixels, "--pst-map, --scenario: map size in pixels (square)")->capture_default_str();
  cmd->add_option("--size-mm", o->size_mm,
                  "--pst-map, --scenario: map width = height on the focal plane, mm (default: the focal mask, or the "
                  "direct spot of --pst-map, "
                  "with 25 % margin)");
  o->rays_opt = cmd->add_option("--rays", o->rays, "--pst-map, --scenario: paths traced (--scenario default: 1000000)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000'000}))
      ->capture_default_str();
  o->max_order_opt = cmd->add_option("--max-order", o->max_order,
                                     "--pst-map, --scenario: maximum scatter events per path (--scenario default: "
                                     "pst.max_order)")
                         ->check(CLI::Range(0, 50))
                         ->capture_default_str();
  cmd->add_option("--aperture-radius-mm", o->aperture_radius_mm, "--pst-map: lens clear radius R, mm")
      ->capture_default_str();
  cmd->add_option("--focal-length-mm", o->focal_length_mm, "--pst-map: focal length f, mm")->capture_default_str();
  add_lens_flags(*cmd, o->lens, "--pst-map");
  o->given = [cmd](const char* flag) { return cmd->count(flag) > 0; };
  cmd->callback([o, &global] {
    if (o->pst_map) run_pst_map(*o, global);
    else if (!o->scenario.empty()) run_scenario_map(*o, global);
    else run_render(*o);
  });
}

const CommandRegistration reg{"render", 70, &add_render_command};

}  // namespace
}  // namespace stray::app
