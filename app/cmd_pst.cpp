// stray pst: point source transmittance of a meshed baffle (docs/cli.md "stray pst", docs/model.md §1).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/checkpoint_options.h"
#include "app/command_registry.h"
#include "raytrace/block_runner.h"
#include "app/lens_options.h"
#include "core/error.h"
#include "core/log.h"
#include "core/output_file.h"
#include "core/units.h"
#include "geometry/focal_mask.h"
#include "geometry/mesh_io.h"
#include "plot/picture_files.h"
#include "plot/presets.h"
#include "raytrace/material_map.h"
#include "raytrace/pst_problem.h"
#include "raytrace/scene.h"
#include "study/lens_setup.h"
#include "study/pst_baffle_mode.h"
#include "study/pst_output.h"
#include "study/pst_trace.h"
#include "study/range_parse.h"
#include "study/run_setup.h"
#include "study/scenario.h"

namespace stray::app {
namespace {

// Defaults of the optics (sensor frame: exit aperture = disk in z = 0, focal plane z = −f).

struct PstOptionsCli {
  std::string baffle, scenario, angles, out, plot, units = "mm";
  double azimuth_deg = 0.0;
  std::vector<std::string> materials;
  CheckpointFlags checkpoint;
  // The defaults of the --baffle mode (study/pst_baffle_mode.h).
  std::string receiver = "exit", mask = "none", method = study::kPstMethod;
  double aperture_radius_mm = study::kPstApertureRadiusMm;
  double focal_length_mm = study::kPstFocalLengthMm;
  double slit_width_deg = 0.0;  // 0: from B = 0.54 deg²
  std::uint64_t rays = study::kPstRays;
  double target_rel_err = 0.0;  // 0: none
  double bin_deg = 0.0, bin_psi_deg = 0.0;  // adjoint-binned bin widths (0: the defaults)
  int max_order = study::kPstMaxOrder;
  int max_ghost_order = study::kPstMaxGhostOrder;
  bool json = false;
  std::optional<double> field_edge_deg, exclusion_deg;  // --plot markers (field edge default: from the field)
  LensFlags lens;  // --lens and its placement
};

// Everything one trace needs, from the flags alone (--baffle) or from a scenario with the flags
// given explicitly on the command line on top (--scenario).
struct PstJob {
  geometry::Mesh mesh;
  std::string mesh_label;  // the --baffle path, or the scenario's baffle source
  std::vector<raytrace::MaterialRule> rules;
  raytrace::Receiver receiver = raytrace::Receiver::exit_aperture(1.0);
  geometry::FocalMask field = geometry::FocalMask::disk(1.0);  // the detector field (plot's field edge)
  double field_focal_length_m = 1.0;
  raytrace::PstMethod method = raytrace::PstMethod::forward;
  std::vector<double> angles_deg, azimuths_deg;
  std::uint64_t rays = 0;
  double target_rel_err = 0.0;
  double bin_theta_rad = 0.0, bin_psi_rad = 0.0;  // adjoint-binned (0: the defaults)
  int max_order = 0;
  int max_ghost_order = 2;
  double aperture_radius_mm = 0.0, focal_length_mm = 0.0;
  std::optional<study::LensSetup> lens;  // --lens / optics.model = "lens": the traced lens
  double checkpoint_minutes = 10.0;       // run.checkpoint_minutes of the scenario
};

raytrace::PstMethod parse_method(const std::string& name) {
  if (name == "forward-analog") return raytrace::PstMethod::forward_analog;
  if (name == "adjoint") return raytrace::PstMethod::adjoint;
  if (name == "adjoint-binned") return raytrace::PstMethod::adjoint_binned;
  return raytrace::PstMethod::forward;
}

// The receiver of `kind` (exit|focal) with the focal-plane `mask` (already built at f).
raytrace::Receiver make_receiver(const std::string& kind, const std::string& mask_name, bool mask_given,
                                 const geometry::FocalMask& mask, double aperture_radius_mm, double focal_length_mm,
                                 std::optional<study::LensSetup>& lens) {
  const double r_m = aperture_radius_mm * kMmToM;
  if (kind == "exit") {
    if (mask_given && mask_name != "none") throw_input_error("--mask {}: a mask needs --receiver focal", mask_name);
    return raytrace::Receiver::exit_aperture(r_m);
  }
  if (lens) {
    study::fit_lens_to_mask(*lens, mask, r_m);
    return study::lens_receiver(*lens, r_m, mask);
  }
  return raytrace::Receiver::focal_plane(r_m, focal_length_mm * kMmToM, mask);
}

// --baffle FILE: every input from the flags and their defaults.
PstJob job_from_flags(const PstOptionsCli& o, const std::function<bool(const char*)>& given) {
  PstJob job;
  job.mesh_label = o.baffle;
  job.method = parse_method(o.method);
  if (o.angles.empty()) throw_input_error("stray pst: --angles A:B:STEP is required with --baffle");
  job.angles_deg = study::parse_range(o.angles, "--angles", 100'000);
  job.azimuths_deg = {o.azimuth_deg};
  job.rays = o.rays;
  job.target_rel_err = o.target_rel_err;
  job.bin_theta_rad = deg_to_rad(o.bin_deg);
  job.bin_psi_rad = deg_to_rad(o.bin_psi_deg);
  job.max_order = o.max_order;
  job.max_ghost_order = o.max_ghost_order;
  job.aperture_radius_mm = o.aperture_radius_mm;
  job.focal_length_mm = o.focal_length_mm;
  if (o.materials.empty())
    throw_input_error("--material: no material rule given; map every part, e.g. --material '*=lambertian:0.04'");
  for (const auto& m : o.materials) job.rules.push_back(raytrace::parse_material_rule(m, "--material"));
  study::check_pst_optics(o.aperture_radius_mm, o.focal_length_mm);
  if (!o.lens.lens.empty()) {
    if (o.receiver != "focal") throw_input_error("--lens {}: a traced lens needs --receiver focal", o.lens.lens);
    if (given("--focal-length-mm"))
      throw_input_error("--focal-length-mm: the traced lens (--lens {}) has its own EFL; drop the flag", o.lens.lens);
    job.lens = study::load_lens(o.lens.lens, lens_options(o.lens, given, {}), o.aperture_radius_mm * kMmToM);
    job.focal_length_mm = job.lens->lens.efl_m * kMToMm;
  } else {
    refuse_lens_flags_without_lens(given, o.receiver == "focal" && given("--lens-scatter"));
  }
  const double f_m = job.focal_length_mm * kMmToM;
  const geometry::FocalMask rectangle = study::pst_field_rectangle(f_m);
  const geometry::FocalMask mask = o.receiver == "focal" ? study::pst_focal_mask(o.mask, f_m, o.slit_width_deg) : rectangle;
  job.receiver = make_receiver(o.receiver, o.mask, true, mask, o.aperture_radius_mm, job.focal_length_mm, job.lens);
  if (auto scatter = lens_scatter_option(o.lens, given, nullptr, 550e-9, {}, job.receiver.kind() == raytrace::Receiver::Kind::focal))
    job.receiver = job.receiver.with_lens_scatter(scatter);
  job.field = o.receiver == "focal" ? mask : rectangle;
  job.field_focal_length_m = f_m;
  job.mesh = geometry::import_mesh(o.baffle, geometry::parse_length_unit(o.units, "--units"));
  return job;
}

// --scenario FILE: the baffle (generated or imported), materials, optics, focal mask, PST angles,
// azimuths, method, rays and max order of the scenario (through setup_run, the one scenario
// interpreter); a flag given explicitly on the command line (`given(flag)`) wins.
PstJob job_from_scenario(const PstOptionsCli& o, const std::function<bool(const char*)>& given,
                         std::uint64_t seed) {
  study::Scenario scenario = study::Scenario::load(o.scenario);
  if (given("--units")) scenario.set("baffle.units", fmt::format("\"{}\"", o.units));
  const study::RunSetup setup = study::setup_run(scenario, false, seed);
  PstJob job;
  job.mesh = setup.mesh;
  job.mesh_label = setup.baffle_source;
  job.checkpoint_minutes = scenario.number("run.checkpoint_minutes");
  job.method = given("--method") ? parse_method(o.method) : setup.method;
  job.angles_deg = given("--angles") ? study::parse_range(o.angles, "--angles", 100'000) : setup.angles_deg;
  job.azimuths_deg = given("--azimuth-deg") ? std::vector<double>{o.azimuth_deg} : setup.azimuths_deg;
  job.rays = given("--rays") ? o.rays : setup.pst_options.paths_per_angle;
  job.target_rel_err = given("--target-rel-err") ? o.target_rel_err : setup.pst_options.target_rel_err;
  job.bin_theta_rad = given("--bin-deg") ? deg_to_rad(o.bin_deg) : setup.pst_options.bin_theta_rad;
  job.bin_psi_rad = given("--bin-psi-deg") ? deg_to_rad(o.bin_psi_deg) : setup.pst_options.bin_psi_rad;
  job.max_order = given("--max-order") ? o.max_order : setup.pst_options.max_order;
  job.max_ghost_order = given("--max-ghost-order") ? o.max_ghost_order : setup.pst_options.max_ghost_order;
  job.aperture_radius_mm = given("--aperture-radius-mm") ? o.aperture_radius_mm : scenario.number("optics.aperture_radius_mm");
  job.focal_length_mm = given("--focal-length-mm") ? o.focal_length_mm : setup.focal_length_m * kMToMm;
  study::check_pst_optics(job.aperture_radius_mm, job.focal_length_mm);
  // The traced lens: --lens, or the scenario's (optics.model = "lens"), with the flags over its keys.
  const std::string lens_file = given("--lens") ? o.lens.lens : setup.lens ? setup.lens->file : std::string();
  if (!lens_file.empty() && o.receiver == "focal") {
    if (given("--focal-length-mm"))
      throw_input_error("--focal-length-mm: the traced lens ({}) has its own EFL; drop the flag", lens_file);
    const bool same = setup.lens && !given("--lens") && !lens_placement_given(given) && !given("--aperture-radius-mm");
    job.lens = same ? *setup.lens
                    : study::load_lens(lens_file, lens_options(o.lens, given, setup.lens ? setup.lens->lens.options
                                                                                     : raytrace::TracedLensOptions{}),
                                       job.aperture_radius_mm * kMmToM);
    job.focal_length_mm = job.lens->lens.efl_m * kMToMm;
  } else if (given("--lens")) {
    throw_input_error("--lens {}: a traced lens needs --receiver focal", o.lens.lens);
  } else if (!setup.lens || o.receiver != "focal") {
    const bool scatter = o.receiver == "focal" && (given("--lens-scatter") || (setup.lens_scatter && !setup.lens_scatter->empty()));
    refuse_lens_flags_without_lens(given, scatter);
  }
  if (given("--material")) {
    for (const auto& m : o.materials) job.rules.push_back(raytrace::parse_material_rule(m, "--material"));
  } else {
    job.rules = setup.rules;
  }
  const double f_m = job.focal_length_mm * kMmToM;
  const std::string mask_name = given("--mask") ? o.mask : scenario.string("focal_plane.mask");
  std::optional<double> width_rad;
  if (given("--slit-width-deg")) {
    width_rad = deg_to_rad(o.slit_width_deg);
    if (!(o.slit_width_deg < scenario.number("focal_plane.slit_spacing_deg")))
      throw_input_error("--slit-width-deg {}: must be smaller than the scenario's slit spacing {} deg", o.slit_width_deg,
                        scenario.number("focal_plane.slit_spacing_deg"));
  }
  const geometry::FocalMask rectangle = study::scenario_field_rectangle(scenario, f_m);
  const geometry::FocalMask mask =
      mask_name == "nslit" ? geometry::FocalMask::nslit(study::scenario_slit_shape(scenario, width_rad), f_m) : rectangle;
  job.receiver = make_receiver(o.receiver, mask_name, given("--mask"), mask, job.aperture_radius_mm, job.focal_length_mm,
                               job.lens);
  if (auto scatter = lens_scatter_option(o.lens, given, setup.lens_scatter, scenario.number("optics.wavelength_nm") * 1e-9,
                                         scenario.file().parent_path(), job.receiver.kind() == raytrace::Receiver::Kind::focal))
    job.receiver = job.receiver.with_lens_scatter(scatter);
  job.field = o.receiver == "focal" ? mask : rectangle;
  job.field_focal_length_m = f_m;
  return job;
}

nlohmann::json json_of(const raytrace::PstCurve& curve, const PstJob& job, const raytrace::Scene& scene,
                       const std::vector<raytrace::ScatterModel>& materials, const std::string& scenario,
                       std::uint64_t seed, double seconds) {
  const nlohmann::json points = study::pst_points_json(curve);
  nlohmann::json parts = nlohmann::json::array();
  for (std::size_t i = 0; i < scene.part_count(); ++i)
    parts.push_back({{"name", scene.part_name(static_cast<int>(i))}, {"material", materials[i].description()}});
  nlohmann::json j = {{"receiver", curve.receiver},
                      {"method", curve.method},
                      {"rays", curve.paths_per_angle},
                      {"target_rel_err", curve.target_rel_err > 0 ? nlohmann::json(curve.target_rel_err) : nlohmann::json(nullptr)},
                      {"target_reached", curve.target_reached},
                      {"bins", curve.bin_theta_rad > 0 ? nlohmann::json{{"theta_deg", rad_to_deg(curve.bin_theta_rad)},
                                                                        {"psi_deg", rad_to_deg(curve.bin_psi_rad)}}
                                                       : nlohmann::json(nullptr)},
                      {"seed", seed},
                      {"seconds", seconds},
                      {"max_order", job.max_order},
                      {"max_ghost_order", job.max_ghost_order},
                      {"aperture_radius_mm", job.aperture_radius_mm},
                      {"parts", parts},
                      {"points", points}};
  if (!scenario.empty()) {
    j["scenario"] = scenario;
    j["baffle"] = job.mesh_label;
  }
  if (job.lens) j["lens"] = study::traced_lens_json(*job.lens);
  if (job.receiver.kind() != raytrace::Receiver::Kind::exit) {
    if (!job.lens) j["lens_scatter"] = study::lens_scatter_json(job.receiver.lens_scatter());
    j["focal_length_mm"] = job.focal_length_mm;
    j["mask"] = job.receiver.mask().describe();
    j["mask_area_mm2"] = job.receiver.mask().area_m2() * 1e6;
  }
  return j;
}

// Off-axis angle [deg] where a source at azimuth ψ leaves the detector field: the focal mask's
// bounds for a focal receiver, the field rectangle (3°×6°, or the scenario's) for the exit aperture.
double field_edge_deg(const PstJob& job, double azimuth_deg) {
  const auto b = job.field.bounds_m();
  const double hx = std::max(std::abs(b[0]), std::abs(b[2])), hy = std::max(std::abs(b[1]), std::abs(b[3]));
  const double c = std::abs(std::cos(deg_to_rad(azimuth_deg))), s = std::abs(std::sin(deg_to_rad(azimuth_deg)));
  const double reach_m = std::min(c > 1e-12 ? hx / c : HUGE_VAL, s > 1e-12 ? hy / s : HUGE_VAL);
  return rad_to_deg(std::atan(reach_m / job.field_focal_length_m));
}

// The curve at the first azimuth (the only one unless a scenario lists several).
plot::Figure pst_plot(const raytrace::PstCurve& curve, const PstOptionsCli& o, const PstJob& job) {
  const double psi_deg = job.azimuths_deg.front();
  plot::PstPlot plot = study::pst_breakdown_plot(
      curve, psi_deg,
      fmt::format("PST of {} ({}, {}, {} paths/angle, psi = {} deg)", std::filesystem::path(job.mesh_label).filename().string(),
                  job.receiver.name(), curve.method, curve.paths_per_angle, psi_deg));
  plot.field_edge_deg = o.field_edge_deg ? *o.field_edge_deg : field_edge_deg(job, psi_deg);
  plot.exclusion_deg = o.exclusion_deg;
  return plot::pst_figure(plot);
}

void run_pst(const PstOptionsCli& o, const std::function<bool(const char*)>& given, const GlobalOptions& global,
             const std::function<void(double)>& checkpoint_interval) {
  // Validate every input before any work or output.
  if (!o.baffle.empty() && !o.scenario.empty())
    throw_input_error("--baffle {} and --scenario {}: give one of them (the scenario names its baffle in [baffle])",
                      o.baffle, o.scenario);
  if (o.baffle.empty() && o.scenario.empty()) throw_input_error("stray pst: give --baffle FILE or --scenario FILE");
  if (!o.plot.empty() && std::filesystem::path(o.plot).extension() != ".png")
    throw_input_error("--plot {}: a plot image must be a .png file", o.plot);
  for (const auto& [flag, v] : {std::pair{"--field-edge-deg", o.field_edge_deg}, std::pair{"--exclusion-deg", o.exclusion_deg}})
    if (v && !(*v >= 0 && *v <= 180)) throw_input_error("{}: {} is outside [0°, 180°]", flag, *v);
  if (!std::isfinite(o.azimuth_deg)) throw_input_error("--azimuth-deg: must be finite");
  std::string out_ext;
  if (!o.out.empty()) {
    out_ext = std::filesystem::path(o.out).extension().string();
    if (out_ext != ".csv" && out_ext != ".json")
      throw_input_error("--out {}: unknown output format '{}' (use .csv or .json)", o.out, out_ext);
  }
  const PstJob job = o.scenario.empty() ? job_from_flags(o, given) : job_from_scenario(o, given, global.seed);
  checkpoint_interval(job.checkpoint_minutes);
  for (double a : job.angles_deg)
    if (a < 0 || a > 180) throw_input_error("--angles: off-axis angle {}° outside [0°, 180°]", a);
  // With a traced lens: one scene of the baffle, the lens's mechanical parts and optical surfaces.
  const study::TraceProblem traced =
      study::trace_problem(job.mesh, job.rules, job.receiver, job.lens ? &*job.lens : nullptr);
  const raytrace::PstProblem& problem = traced.problem;
  const raytrace::Scene& scene = *problem.scene;
  if (!job.lens && (scene.upper_m().z() <= 0 || scene.lower_m().z() < -1e-6))
    log_warn("{}: mesh spans z = {:.4g} … {:.4g} mm; the sensor frame expects the baffle over 0 ≤ z ≤ L",
             job.mesh_label, scene.lower_m().z() * kMToMm, scene.upper_m().z() * kMToMm);

  if ((job.bin_theta_rad > 0 || job.bin_psi_rad > 0) && job.method != raytrace::PstMethod::adjoint_binned)
    throw_input_error("--bin-deg, --bin-psi-deg (pst.bin_deg, pst.bin_psi_deg): bins apply to --method adjoint-binned only "
                      "(method is {})", raytrace::method_name(job.method));
  if (job.method == raytrace::PstMethod::adjoint || job.method == raytrace::PstMethod::adjoint_binned)
    for (std::size_t i = 0; i < scene.part_count(); ++i)
      if (problem.materials[i].is_specular())
        log_warn("--method {}: part '{}' is a mirror; light whose first interaction is a mirror is not "
                 "sampled by the adjoint method (use --method forward)", raytrace::method_name(job.method),
                 scene.part_name(static_cast<int>(i)));
  const std::vector<raytrace::SourceDirection> directions = study::source_directions(job.angles_deg, job.azimuths_deg);
  raytrace::PstOptions options;
  options.paths_per_angle = job.rays;
  options.target_rel_err = job.target_rel_err;
  options.bin_theta_rad = job.bin_theta_rad;
  options.bin_psi_rad = job.bin_psi_rad;
  options.max_order = job.max_order;
  options.max_ghost_order = job.max_ghost_order;
  options.seed = global.seed;

  log_info("pst: {} angle(s) × {} paths, receiver {}, method {}, {} part(s), {} triangles{}", directions.size(), job.rays,
           job.receiver.name(), raytrace::method_name(job.method), scene.part_count(), job.mesh.triangle_count(),
           o.scenario.empty() ? "" : fmt::format(" (scenario {}: {})", o.scenario, job.mesh_label));
  const auto start = std::chrono::steady_clock::now();
  raytrace::PstCurve curve = study::with_progress("pst", options, [&](const raytrace::PstOptions& run_options) {
    return raytrace::compute_pst(problem, directions, job.method, run_options);
  });
  study::label_points(curve, job.angles_deg, job.azimuths_deg);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log_info("pst: {:.3g} s ({:.3g} paths/s)", seconds, static_cast<double>(curve.paths_per_angle * directions.size()) / seconds);
  if (job.target_rel_err > 0) {
    double worst = 0;
    int unlit = 0;
    for (const auto& p : curve.points)
      if (p.pst.mean > 0) worst = std::max(worst, p.pst.std_error / p.pst.mean);
      else ++unlit;
    if (unlit)
      log_info("pst: {} angle(s) received no light at all (PST = 0 ± 0) and count as meeting the target", unlit);
    if (curve.target_reached)
      log_info("pst: target relative error {:g} reached after {} of at most {} paths per angle (worst point {:.3g})",
               job.target_rel_err, curve.paths_per_angle, job.rays, worst);
    else
      log_warn("pst: target relative error {:g} not reached with {} paths per angle (worst point {:.3g}; raise --rays)",
               job.target_rel_err, curve.paths_per_angle, worst);
  }

  const nlohmann::json j = json_of(curve, job, scene, problem.materials, o.scenario, global.seed, seconds);
  if (!o.out.empty()) {
    write_file_atomically(o.out, [&](std::ostream& s) { s << (out_ext == ".csv" ? study::pst_csv(curve) : j.dump(2) + "\n"); });
    log_info("pst: wrote {}", o.out);
  }
  if (!o.plot.empty()) {
    plot::write_figure_png(o.plot, pst_plot(curve, o, job));
    log_info("pst: wrote {}", o.plot);
  }
  if (o.json) {
    fmt::print("{}\n", j.dump(2));
  } else if (o.out.empty()) {
    fmt::print("{}", study::pst_csv(curve));
  }
}

void add_pst_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "pst",
      "Point source transmittance PST(θ, ψ) = E_out/E_in of a meshed baffle (docs/model.md §1), Monte Carlo (forward or adjoint)\n"
      "with 1σ errors, direct and scattered parts, breakdown by scatter order and by the part of the last scatter.\n"
      "Sensor frame: boresight +z out of the entrance; exit aperture (optics clear aperture) = disk of radius\n"
      "--aperture-radius-mm in z = 0; baffle over 0 ≤ z ≤ L; ideal lens in z = 0, focal plane z = −f.\n"
      "Output: CSV theta_deg,psi_deg,pst,pst_err,direct,scattered,order1,order2,order3plus on stdout\n"
      "(or --out FILE.csv|.json), or one JSON object with --json.\n"
      "--scenario FILE takes the baffle (its mesh file or generator preset), materials, optics (aperture, focal\n"
      "length), focal_plane mask, pst angles, azimuths, method, rays and max_order from the scenario (as `stray run`\n"
      "reads it); every flag given explicitly on the command line overrides the scenario's value. The receiver is\n"
      "--receiver (default exit; a scenario defines both: exit = its aperture, focal = its lens + focal_plane mask).\n"
      "--baffle and --scenario are exclusive.");
  auto o = std::make_shared<PstOptionsCli>();
  cmd->add_option("--baffle", o->baffle, "Baffle mesh file (any format assimp reads)");
  cmd->add_option("--scenario", o->scenario,
                  "Scenario file (TOML, `stray run --print-defaults`): baffle, materials, optics, mask and PST settings "
                  "from it, explicit flags override");
  cmd->add_option("--angles", o->angles,
                  "Off-axis angles θ as start:stop:step in degrees (inclusive), or one value; required with --baffle, "
                  "default pst.angles_deg with --scenario");
  cmd->add_option("--azimuth-deg", o->azimuth_deg, "Source azimuth ψ about the boresight, degrees (--scenario: default pst.azimuths_deg)")->capture_default_str();
  cmd->add_option("--material", o->materials,
                  "PATTERN=MODEL[:PARAMS], repeatable; models absorber, mirror:R, lambertian:RHO, "
                  "abg:A,B,G[,RHO_LAMBERT]; `*` wildcards, first match wins, every part must match");
  cmd->add_option("--receiver", o->receiver, "exit (exit-aperture disk) or focal (ideal lens + focal-plane mask)")
      ->check(CLI::IsMember({"exit", "focal"}))
      ->capture_default_str();
  cmd->add_option("--mask", o->mask,
                  "Focal detector region: none (the 3°×6° field rectangle) or nslit (N-slit, η = 6°, a = 3°); --scenario: default "
                  "focal_plane.mask, with its field and slit dimensions")
      ->check(CLI::IsMember({"none", "nslit"}))
      ->capture_default_str();
  cmd->add_option("--slit-width-deg", o->slit_width_deg,
                  "N-slit width w in degrees (default: from B = 0.54 deg², w = B/(2η + √(η²+a²)))")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--aperture-radius-mm", o->aperture_radius_mm, "Exit-aperture / lens clear radius R, mm (--scenario: default optics.aperture_radius_mm)")
      ->capture_default_str();
  cmd->add_option("--focal-length-mm", o->focal_length_mm, "Focal length f of the ideal lens, mm (our default choice; --scenario: optics.focal_length_mm)")
      ->capture_default_str();
  cmd->add_option("--target-rel-err", o->target_rel_err,
                  fmt::format("Stop once every angle's PST has a 1 sigma of at most this fraction of itself (checked after "
                              "each chunk of {} paths per angle (adjoint: per receiver); an angle no light reaches counts as met; --rays is "
                              "then the most traced; --scenario: default "
                              "pst.target_rel_err)", raytrace::kBlocksPerChunk * raytrace::kPathsPerBlock))
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--rays", o->rays, "Paths per angle (--scenario: default pst.rays)")->check(CLI::Range(std::uint64_t{1}, study::kPstMaxRays))
      ->capture_default_str();
  cmd->add_option("--method", o->method,
                  "forward (next-event estimation + MIS), forward-analog (scores only on crossing the receiver), "
                  "adjoint (paths from the receiver, all angles at once, the fast whole curve; direct part: exit receiver "
                  "from the exit side, focal from a forward order-0 pass), "
                  "adjoint-binned (the adjoint with escape directions sampled through the entrance opening and scored "
                  "into bins about each angle: the PST averaged over each bin; direct part as adjoint); "
                  "--scenario: default pst.method")
      ->check(CLI::IsMember({"forward", "forward-analog", "adjoint", "adjoint-binned"}))
      ->capture_default_str();
  cmd->add_option("--bin-deg", o->bin_deg,
                  "--method adjoint-binned: full width of the off-axis bin about each angle, deg (default: the smaller "
                  "of 0.5 and the angle step; --scenario: pst.bin_deg)")
      ->check(CLI::Range(1e-3, 10.0));
  cmd->add_option("--bin-psi-deg", o->bin_psi_deg,
                  "--method adjoint-binned: full width of the azimuth bin about --azimuth-deg, deg (default: 360, the "
                  "whole ring, with an axially symmetric receiver (exit, or a round mask); required otherwise; exact "
                  "only for an axially symmetric baffle; --scenario: pst.bin_psi_deg)")
      ->check(CLI::Range(1e-3, 360.0));
  cmd->add_option("--max-ghost-order", o->max_ghost_order,
                  "Traced lens: direct light splits deterministically at Fresnel and detector reflections until it has "
                  "taken K of them (ghosts sampled in every path), a roulette beyond; 0: roulette only (--scenario: "
                  "default pst.max_ghost_order)")
      ->check(CLI::Range(0, 20))
      ->capture_default_str();
  cmd->add_option("--max-order", o->max_order, "Maximum number of scatter events per path (cut power is reported; --scenario: default pst.max_order)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--units", o->units, "Length unit of the mesh file: mm or m (--scenario: overrides baffle.units)")
      ->check(CLI::IsMember({"mm", "m"}))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Write the curve to FILE (.csv columns as above, or .json)");
  cmd->add_option("--plot", o->plot,
                  "Draw the curve to FILE.png (1000x650): total with 1σ bars, direct, scattered, orders 1, 2, 3+ on a log axis");
  cmd->add_option("--field-edge-deg", o->field_edge_deg,
                  "--plot: off-axis angle of the field edge marker, deg (default: edge of the field/mask along psi)");
  cmd->add_option("--exclusion-deg", o->exclusion_deg, "--plot: mark this exclusion angle, deg (default: not drawn)");
  add_lens_flags(*cmd, o->lens, "--receiver focal");
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  add_checkpoint_options(cmd, o->checkpoint);
  cmd->callback([o, cmd, &global] {
    with_checkpoints(o->checkpoint, global, [&](const std::function<void(double)>& interval) {
      run_pst(*o, [cmd](const char* flag) { return cmd->count(flag) > 0; }, global, interval);
    });
  });
}

const CommandRegistration reg{"pst", 30, &add_pst_command};

}  // namespace
}  // namespace stray::app
