#include "study/run_setup.h"

#include "study/pst_trace.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "albedo/csv_grid.h"
#include "albedo/solar_ephemeris.h"
#include "albedo/synthetic_grid.h"
#include "albedo/toms_grid.h"
#include "core/error.h"
#include "core/units.h"
#include "geometry/mesh_io.h"
#include "raytrace/surface_scatter.h"
#include "study/range_parse.h"

namespace stray::study {
namespace {

// Run `fn`; an InputError it throws is re-thrown prefixed with where `key` was given.
template <typename F>
auto at_key(const Scenario& s, const std::string& key, F&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const InputError& e) {
    throw_input_error("{}: key '{}': {}", s.origin(key), key, e.what());
  }
}

[[noreturn]] void key_error(const Scenario& s, const std::string& key, const std::string& reason) {
  const std::string at = s.origin(key);
  if (at == "default" && !s.file().empty())  // a key not given: name the file it is missing from
    throw_input_error("{}: key '{}' (not given): {}", s.file().string(), key, reason);
  throw_input_error("{}: key '{}': {}", at, key, reason);
}

std::vector<double> range_key(const Scenario& s, const std::string& key, std::size_t max_count) {
  return at_key(s, key, [&] { return parse_range(s.string(key), key, max_count); });
}

void setup_baffle(RunSetup& r) {
  const Scenario& s = r.scenario;
  const auto& set = s.table("baffle.set");
  if (s.has("baffle.mesh")) {
    if (!set.empty()) key_error(s, "baffle.set", "generator keys only apply without baffle.mesh");
    const std::filesystem::path file = s.path("baffle.mesh");
    r.mesh = at_key(s, "baffle.mesh", [&] {
      return geometry::import_mesh(file.string(), geometry::parse_length_unit(s.string("baffle.units"), "baffle.units"));
    });
    r.baffle_source = file.string();
    if (!s.has("pst.exclusion_angle_deg"))
      key_error(s, "pst.exclusion_angle_deg", "required with baffle.mesh (the generator's value is unknown for a mesh file)");
  } else {
    std::vector<std::pair<std::string, std::string>> settings(set.begin(), set.end());
    r.design = at_key(s, "baffle.set", [&] {
      const auto preset = geometry::parse_baffle_preset(s.string("baffle.preset"));
      return geometry::build_baffle(geometry::baffle_spec(preset, settings));
    });
    r.mesh = r.design->mesh;
    r.baffle_source = fmt::format("generated '{}' preset", s.string("baffle.preset"));
    if (r.design->spec.preset != geometry::BafflePreset::tube) {
      r.field_edge_deg = rad_to_deg(r.design->spec.field_half_angle_rad);
      r.exclusion_angle_deg = rad_to_deg(r.design->spec.exclusion_angle_rad);
    }
    if (!s.has("pst.exclusion_angle_deg") && r.design->spec.preset == geometry::BafflePreset::tube)
      key_error(s, "pst.exclusion_angle_deg", "required with the tube preset (it has no exclusion angle)");
  }
  if (s.has("pst.exclusion_angle_deg")) r.exclusion_angle_deg = s.number("pst.exclusion_angle_deg");
  for (const auto& text : s.strings("materials.assign"))
    r.rules.push_back(at_key(s, "materials.assign", [&] { return raytrace::parse_material_rule(text, "materials.assign"); }));
  std::vector<std::string> names;
  for (const auto& p : r.mesh.parts) names.push_back(p.name);
  at_key(s, "materials.assign", [&] { return raytrace::assign_materials(r.rules, names); });  // every part matched
}

void setup_optics(RunSetup& r) {
  const Scenario& s = r.scenario;
  r.aperture_radius_m = s.number("optics.aperture_radius_mm") * kMmToM;
  r.focal_length_m = s.number("optics.focal_length_mm") * kMmToM;
  if (r.design && std::abs(r.design->spec.exit_radius_m - r.aperture_radius_m) > 1e-9 &&
      r.design->spec.preset != geometry::BafflePreset::tube)
    key_error(s, "optics.aperture_radius_mm",
              fmt::format("{} mm differs from the generated baffle's exit_radius_mm {} mm (set both alike)",
                          r.aperture_radius_m * kMToMm, r.design->spec.exit_radius_m * kMToMm));
  if (s.string("optics.model") == "lens") {
    if (!s.has("optics.lens_file")) key_error(s, "optics.lens_file", "required with model = \"lens\"");
    if (s.given("optics.focal_length_mm"))
      key_error(s, "optics.focal_length_mm", "the traced lens (model = \"lens\") has its own EFL; remove this key");
    raytrace::TracedLensOptions lens_options;
    lens_options.wavelength_m = s.number("optics.wavelength_nm") * 1e-9;
    lens_options.detector_reflectance = s.number("optics.detector_reflectance");
    lens_options.gap_m = s.number("optics.lens_gap_mm") * kMmToM;
    lens_options.surface_scatter = s.string("optics.surface_scatter");
    at_key(s, "optics.surface_scatter", [&] {  // checked here, whether or not a surface takes it
      raytrace::SurfaceScatter::parse(lens_options.surface_scatter, "optics.surface_scatter", lens_options.wavelength_m,
                                      s.file().parent_path(), 1.0, 1.5);
      return 0;
    });
    lens_options.surface_scatter_context = "optics.surface_scatter";
    lens_options.surface_scatter_dir = s.file().parent_path();
    at_key(s, "optics.image_plane", [&] {
      raytrace::parse_image_plane(s.string("optics.image_plane"), "optics.image_plane", lens_options);
      return 0;
    });
    const std::string file = s.path("optics.lens_file").lexically_normal().string();
    r.lens = at_key(s, "optics.lens_file", [&] { return load_lens(file, lens_options, r.aperture_radius_m); });
    r.focal_length_m = r.lens->lens.efl_m;  // the mask and the detector budget follow the real EFL
    if (s.given("optics.lens_scatter") && s.string("optics.lens_scatter") != "none")
      key_error(s, "optics.lens_scatter",
                "lumps the scatter of the ideal lens (model = \"ideal\"); a traced lens's surfaces scatter by their "
                "lens-file keys (scatter, roughness_nm, cleanliness_level) or optics.surface_scatter");
  } else {
    for (const std::string& key : lens_model_keys())
      if (s.given(key)) key_error(s, key, "applies to model = \"lens\" only (optics.model is \"ideal\")");
    const std::string model = s.string("optics.lens_scatter");
    if (s.given("optics.wavelength_nm") && model == "none")
      key_error(s, "optics.wavelength_nm", "applies to model = \"lens\" or to a lens_scatter model only");
    r.lens_scatter = at_key(s, "optics.lens_scatter", [&] {
      return std::make_shared<const raytrace::LensScatter>(raytrace::LensScatter::parse(
          model, "optics.lens_scatter", s.number("optics.wavelength_nm") * 1e-9, s.file().parent_path()));
    });
  }
  const double f = r.focal_length_m;
  if (s.string("focal_plane.mask") == "nslit") {
    const geometry::NSlitShape shape = scenario_slit_shape(s);
    r.focal_mask = geometry::FocalMask::nslit(shape, f);
    // The photomultiplier budget takes the slit from the same numbers (its B from the width).
    r.pmt.band_width_rad = shape.length_rad;
    r.pmt.slit_spacing_rad = shape.spacing_rad;
    r.pmt.slit_solid_angle_sr =
        shape.width_rad * (2 * shape.length_rad + std::hypot(shape.length_rad, shape.spacing_rad));
  } else {
    r.focal_mask = scenario_field_rectangle(s, f);
  }
  r.exit_receiver = raytrace::Receiver::exit_aperture(r.aperture_radius_m);
  if (r.lens) fit_lens_to_mask(*r.lens, r.focal_mask, r.aperture_radius_m);
  r.focal_receiver = r.lens ? lens_receiver(*r.lens, r.aperture_radius_m, r.focal_mask)
                            : raytrace::Receiver::focal_plane(r.aperture_radius_m, f, r.focal_mask).with_lens_scatter(r.lens_scatter);
}

void setup_pst(RunSetup& r, std::uint64_t seed) {
  const Scenario& s = r.scenario;
  r.angles_deg = range_key(s, "pst.angles_deg", 20000);
  for (double a : r.angles_deg)
    if (a < 0 || a > 180) key_error(s, "pst.angles_deg", fmt::format("angle {} deg is outside 0..180", a));
  r.azimuths_deg = s.numbers("pst.azimuths_deg");
  if (r.azimuths_deg.empty()) key_error(s, "pst.azimuths_deg", "give at least one azimuth");
  const std::string method = s.string("pst.method");
  r.method = method == "adjoint-binned" ? raytrace::PstMethod::adjoint_binned
             : method == "adjoint"      ? raytrace::PstMethod::adjoint
                                        : raytrace::PstMethod::forward;
  for (const char* key : {"pst.bin_deg", "pst.bin_psi_deg"})
    if (s.has(key) && r.method != raytrace::PstMethod::adjoint_binned)
      key_error(s, key, fmt::format("bins apply to method = \"adjoint-binned\" only (method is \"{}\")", method));
  if (s.has("pst.bin_deg")) r.pst_options.bin_theta_rad = deg_to_rad(s.number("pst.bin_deg"));
  if (s.has("pst.bin_psi_deg")) r.pst_options.bin_psi_rad = deg_to_rad(s.number("pst.bin_psi_deg"));
  r.pst_options.paths_per_angle = static_cast<std::uint64_t>(s.integer("pst.rays"));
  if (s.has("pst.target_rel_err")) r.pst_options.target_rel_err = s.number("pst.target_rel_err");
  r.pst_options.max_order = static_cast<int>(s.integer("pst.max_order"));
  r.pst_options.max_ghost_order = static_cast<int>(s.integer("pst.max_ghost_order"));
  r.pst_options.seed = seed;
  if (r.quick) {
    r.pst_options.paths_per_angle = std::min<std::uint64_t>(r.pst_options.paths_per_angle, 3000);
    // Every second-degree sample of the scenario's range.
    const double lo = r.angles_deg.front(), hi = r.angles_deg.back();
    std::vector<double> coarse;
    for (double a = lo; a <= hi + 1e-9; a += 2.0) coarse.push_back(a);
    if (coarse.back() < hi - 1e-9) coarse.push_back(hi);
    if (coarse.size() < r.angles_deg.size()) r.angles_deg = coarse;
  }
  if (r.angles_deg.size() < 2) key_error(s, "pst.angles_deg", "the PST curve needs at least two angles");
}

void setup_albedo(RunSetup& r) {
  const Scenario& s = r.scenario;
  const std::string source = s.string("earth.reflectance");
  if (source == "file") {
    if (!s.has("earth.grid_file")) key_error(s, "earth.grid_file", "required with reflectance = \"file\"");
    const std::string file = s.path("earth.grid_file").string();
    r.grid = at_key(s, "earth.grid_file", [&] {
      return albedo::looks_like_toms_file(file)
                 ? albedo::read_toms_grid(file)
                 : albedo::read_csv_grid(file, s.flag("earth.grid_percent") ? albedo::GridUnits::percent
                                                                             : albedo::GridUnits::fraction);
    });
  } else if (source == "synthetic") {
    r.grid = albedo::synthetic_grid();
  } else {
    const double rho = s.number("earth.uniform_reflectance");
    r.grid = albedo::ReflectanceGrid::constant(rho, fmt::format("uniform {}", rho));
  }
  r.earth_radius_m = s.number("earth.radius_km") * kKmToM;
  r.solar_w_m2 = s.number("earth.solar_w_m2");
  double step_deg = s.number("earth.step_deg");
  double bin_deg = s.number("albedo.bin_deg");
  if (r.quick) step_deg = std::max(step_deg, 1.0), bin_deg = std::max(bin_deg, 1.0);
  const double pst_step = r.angles_deg[1] - r.angles_deg[0];
  if (bin_deg > pst_step + 1e-9)
    key_error(s, "albedo.bin_deg", fmt::format("{} deg is wider than the PST sampling step {} deg", bin_deg, pst_step));
  r.integration.step_rad = deg_to_rad(step_deg);
  r.integration.theta_bin_rad = deg_to_rad(bin_deg);
  r.integration.fov_half_rad = deg_to_rad(s.number("albedo.fov_deg"));
  r.integration.spectrum = true;
  r.integration.psi_bins = r.azimuths_deg.size() > 1 ? 36 : 1;
  r.altitudes_km = range_key(s, "albedo.altitudes_km", 1000);
  r.elevations_deg = range_key(s, "albedo.elevations_deg", 1000);
  for (double h : r.altitudes_km)
    if (!(h > 0)) key_error(s, "albedo.altitudes_km", fmt::format("altitude {} km must be positive", h));
  for (double e : r.elevations_deg)
    if (e < -90 || e > 90) key_error(s, "albedo.elevations_deg", fmt::format("elevation {} deg is outside -90..90", e));
  const auto& sun = s.numbers("albedo.sun_deg");
  if (sun.size() != 2) key_error(s, "albedo.sun_deg", "expected [theta_sun, Phi_sun]");
  r.sun_theta_rad = deg_to_rad(sun[0]);
  r.sun_phi_rad = deg_to_rad(sun[1]);
  r.requirement_w_m2 = s.number("albedo.requirement_w_m2");
}

void setup_orbit(RunSetup& r) {
  const Scenario& s = r.scenario;
  auto& o = r.orbit;
  o.orbit.altitude_m = s.number("orbit.altitude_km") * kKmToM;
  o.orbit.inclination_rad = deg_to_rad(s.number("orbit.inclination_deg"));
  o.orbit.raan_rad = deg_to_rad(s.number("orbit.raan_deg"));
  r.attitude_name = s.string("orbit.attitude");
  o.attitude.mode = r.attitude_name == "sun-spin" ? albedo::AttitudeMode::spin : albedo::AttitudeMode::orbital;
  o.attitude.elevation_rad = deg_to_rad(s.number("orbit.elevation_deg"));
  o.attitude.azimuth_rad = deg_to_rad(s.number("orbit.azimuth_deg"));
  o.attitude.spin_cone_rad = deg_to_rad(s.number("orbit.spin_cone_deg"));
  o.attitude.spin_phases = static_cast<int>(s.integer("orbit.spin_phases"));
  o.earth_radius_m = r.earth_radius_m;
  o.solar_irradiance_w_m2 = r.solar_w_m2;
  o.julian_date_utc = at_key(s, "orbit.date", [&] { return albedo::parse_utc_date(s.string("orbit.date"), "orbit.date"); });
  o.samples = static_cast<int>(s.integer("orbit.samples"));
  if (r.quick) o.samples = std::min(o.samples, 8);
  if (r.quick) o.attitude.spin_phases = std::min(o.attitude.spin_phases, 4);
  o.integration = r.integration;
}

template <typename T>
void apply_table(const Scenario& s, const std::string& key, const std::vector<sensor::Key<T>>& table, T& target) {
  for (const auto& [k, v] : s.table(key)) {
    const bool known = at_key(s, key, [&, &k = k, &v = v] { return sensor::set_key(table, target, k, v); });
    if (!known) key_error(s, key + "." + k, "unknown detector key (see `stray detect --help`)");
  }
}

void setup_detector(RunSetup& r) {
  const Scenario& s = r.scenario;
  r.detector = s.string("detector.type");
  r.detection.snr_threshold = s.number("detector.snr_threshold");
  r.detection.hv_cut_cathode_current_a = s.number("detector.hv_cut_current_a");
  apply_table(s, "detector.pmt", sensor::starmapper_keys(), r.pmt);
  apply_table(s, "detector.array", sensor::array_keys(), r.array);
  for (const char* k : {"aperture_mm", "focal_length_mm", "band_width_deg", "slit_spacing_deg", "slit_solid_angle_deg2"})
    if (s.table("detector.pmt").count(k))
      key_error(s, std::string("detector.pmt.") + k, "follows [optics] and [focal_plane]; set it there");
  if (s.table("detector.array").count("array_aperture_mm"))
    key_error(s, "detector.array.array_aperture_mm", "follows optics.aperture_radius_mm; set it there");
  // One optical system: the detector sees the aperture and focal length of the ray trace.
  r.pmt.aperture_m = 2 * r.aperture_radius_m;
  r.pmt.focal_length_m = r.focal_length_m;
  r.array.aperture_m = 2 * r.aperture_radius_m;
  if (r.detector == "pmt" && r.scenario.string("focal_plane.mask") != "nslit")
    key_error(s, "detector.type", "the photomultiplier sits behind the N-slit: set focal_plane.mask = \"nslit\"");
}

}  // namespace

geometry::NSlitShape scenario_slit_shape(const Scenario& s, std::optional<double> width_rad) {
  geometry::NSlitShape shape;
  shape.length_rad = deg_to_rad(s.number("focal_plane.slit_length_deg"));
  shape.spacing_rad = deg_to_rad(s.number("focal_plane.slit_spacing_deg"));
  const double b_sr = s.number("focal_plane.slit_solid_angle_deg2") * kDegToRad * kDegToRad;
  shape.width_rad = width_rad                              ? *width_rad
                    : s.has("focal_plane.slit_width_deg") ? deg_to_rad(s.number("focal_plane.slit_width_deg"))
                                                          : geometry::nslit_width_from_solid_angle(b_sr, shape.length_rad,
                                                                                                   shape.spacing_rad);
  if (shape.width_rad >= shape.spacing_rad) {
    if (width_rad) throw_input_error("slit width {} deg must be smaller than the slit spacing {} deg",
                                     rad_to_deg(shape.width_rad), rad_to_deg(shape.spacing_rad));
    key_error(s, "focal_plane.slit_width_deg", "the slit width must be smaller than the slit spacing");
  }
  return shape;
}

TraceProblem focal_trace_problem(const RunSetup& setup, const raytrace::Scene& baffle_scene) {
  return trace_problem(setup.mesh, setup.rules, setup.focal_receiver, setup.lens ? &*setup.lens : nullptr, &baffle_scene);
}

geometry::FocalMask scenario_field_rectangle(const Scenario& s, double focal_length_m) {
  const double f = focal_length_m;
  return geometry::FocalMask::rectangle(f * std::tan(deg_to_rad(s.number("focal_plane.field_x_deg")) / 2),
                                        f * std::tan(deg_to_rad(s.number("focal_plane.field_y_deg")) / 2));
}

RunSetup setup_run(const Scenario& scenario, bool quick, std::uint64_t seed) {
  RunSetup r;
  r.scenario = scenario;
  r.quick = quick || scenario.flag("run.quick");
  setup_baffle(r);
  setup_optics(r);
  setup_pst(r, seed);
  setup_albedo(r);
  setup_orbit(r);
  setup_detector(r);
  r.plots = scenario.flag("outputs.plots");
  return r;
}

}  // namespace stray::study
