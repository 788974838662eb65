// `stray paths`: the stray-light paths that carry the most light at one source direction
// (issue 17, docs/model.md §1.12, docs/cli.md), as a glTF 2.0 scene, a CSV of their vertices, a
// meridional view (PNG) and a JSON summary.
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "core/error.h"
#include "core/log.h"
#include "core/output_file.h"
#include "core/units.h"
#include "core/work_share.h"
#include "geometry/mesh_io.h"
#include "plot/picture_files.h"
#include "raytrace/material_map.h"
#include "raytrace/top_paths.h"
#include "study/lens_setup.h"
#include "study/paths_output.h"
#include "study/pst_trace.h"
#include "study/run_setup.h"
#include "study/scenario.h"

namespace stray::app {
namespace {

struct PathsOptions {
  std::string baffle, scenario, units = "mm", receiver = "exit", out, csv, plot;
  std::vector<std::string> materials;
  double aperture_radius_mm = 28.0;
  double theta_deg = 0.0, psi_deg = 0.0;
  std::size_t top = 20;
  std::uint64_t rays = 100'000;
  int max_order = 6;
  bool json = false;
};

void run_paths(const PathsOptions& o, const std::function<bool(const char*)>& given, const GlobalOptions& global) {
  // Every input checked before any work or output.
  if (!o.baffle.empty() && !o.scenario.empty())
    throw_input_error("--baffle {} and --scenario {}: give one of them", o.baffle, o.scenario);
  if (o.baffle.empty() && o.scenario.empty()) throw_input_error("stray paths: give --baffle FILE or --scenario FILE");
  if (!given("--theta-deg")) throw_input_error("stray paths: --theta-deg T (the source's off-axis angle, deg) is required");
  if (!(o.theta_deg >= 0 && o.theta_deg <= 90)) throw_input_error("--theta-deg: {} is outside [0°, 90°]", o.theta_deg);
  if (!std::isfinite(o.psi_deg)) throw_input_error("--psi-deg: must be finite");
  if (o.out.empty() && o.csv.empty() && o.plot.empty() && !o.json)
    throw_input_error("stray paths: nothing to write; give --out FILE.glb|.gltf, --csv FILE.csv, --plot FILE.png or --json");
  if (!o.out.empty() && !geometry::is_gltf_path(o.out))
    throw_input_error("--out {}: the paths scene is glTF 2.0: use .glb or .gltf", o.out);
  if (!o.csv.empty() && geometry::lower_extension(o.csv) != ".csv") throw_input_error("--csv {}: use a .csv file", o.csv);
  if (!o.plot.empty() && geometry::lower_extension(o.plot) != ".png")
    throw_input_error("--plot {}: a plot image must be a .png file", o.plot);
  if (work_share().distributed())
    throw_input_error("stray paths: runs in one process; start it without mpirun");

  geometry::Mesh mesh;
  std::vector<raytrace::MaterialRule> rules;
  raytrace::Receiver receiver = raytrace::Receiver::exit_aperture(1.0);
  int max_order = o.max_order;
  std::string source_label;
  if (!o.scenario.empty()) {
    study::Scenario scenario = study::Scenario::load(o.scenario);
    if (given("--units")) scenario.set("baffle.units", fmt::format("\"{}\"", o.units));
    const study::RunSetup setup = study::setup_run(scenario, false, global.seed);
    if (given("--material") || given("--aperture-radius-mm"))
      throw_input_error("--material, --aperture-radius-mm: with --scenario the materials and optics are the scenario's");
    mesh = setup.mesh;
    rules = setup.rules;
    if (o.receiver == "focal" && setup.lens)
      throw_input_error("stray paths --receiver focal: the scenario's traced lens (optics.model = \"lens\") is not "
                        "supported; paths are recorded at the exit receiver or through the ideal lens");
    receiver = o.receiver == "focal" ? setup.focal_receiver : setup.exit_receiver;
    if (!given("--max-order")) max_order = setup.pst_options.max_order;
    source_label = fmt::format("scenario {}: {}", o.scenario, setup.baffle_source);
  } else {
    if (o.receiver == "focal")
      throw_input_error("stray paths --receiver focal: give --scenario (its optics and focal-plane mask); with --baffle "
                        "the receiver is the exit disk");
    if (o.materials.empty())
      throw_input_error("--material: no material rule given; map every part, e.g. --material '*=lambertian:0.04'");
    for (const auto& m : o.materials) rules.push_back(raytrace::parse_material_rule(m, "--material"));
    if (!(o.aperture_radius_mm > 0 && std::isfinite(o.aperture_radius_mm)))
      throw_input_error("--aperture-radius-mm: must be positive and finite (got {})", o.aperture_radius_mm);
    receiver = raytrace::Receiver::exit_aperture(o.aperture_radius_mm * kMmToM);
    mesh = geometry::import_mesh(o.baffle, geometry::parse_length_unit(o.units, "--units"));
    source_label = o.baffle;
  }
  const study::TraceProblem traced = study::trace_problem(mesh, rules, receiver, nullptr);
  const raytrace::PstProblem& problem = traced.problem;
  const raytrace::SourceDirection direction{deg_to_rad(o.theta_deg), deg_to_rad(o.psi_deg)};
  raytrace::PstOptions options;
  options.paths_per_angle = o.rays;
  options.max_order = max_order;
  options.seed = global.seed;

  log_info("paths: θ = {:g}°, ψ = {:g}°, {} forward paths, receiver {}, the {} largest scores kept ({})", o.theta_deg,
           o.psi_deg, o.rays, receiver.name(), o.top, source_label);
  const auto start = std::chrono::steady_clock::now();
  const raytrace::TopPaths top = study::with_progress("paths", options, [&](const raytrace::PstOptions& run_options) {
    return raytrace::trace_top_paths(problem, direction, run_options, o.top);
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log_info("paths: {:.3g} s; PST {:.4g} ± {:.2g}; the {} kept paths carry {:.1f} % of it", seconds, top.pst, top.pst_err,
           top.paths.size(), 100 * top.top_share());

  const std::vector<std::string> part_names = problem.tally_part_names();
  nlohmann::json j;
  j["theta_deg"] = o.theta_deg;
  j["psi_deg"] = o.psi_deg;
  j["receiver"] = receiver.name();
  j["seed"] = global.seed;
  j["rays"] = o.rays;
  j["paths_traced"] = top.paths_traced;
  j["max_order"] = max_order;
  j["pst"] = top.pst;
  j["pst_err"] = top.pst_err;
  j["top"] = o.top;
  j["top_share"] = top.top_share();
  j["seconds"] = seconds;
  nlohmann::json paths = nlohmann::json::array();
  for (std::size_t r = 0; r < top.paths.size(); ++r) {
    const raytrace::RecordedPath& p = top.paths[r];
    nlohmann::json vertices = nlohmann::json::array(), parts = nlohmann::json::array();
    for (const raytrace::PathVertex& v : p.vertices) {
      vertices.push_back({v.point_m.x() * kMToMm, v.point_m.y() * kMToMm, v.point_m.z() * kMToMm});
      if (v.part >= 0) parts.push_back(part_names[static_cast<std::size_t>(v.part)]);
    }
    paths.push_back({{"rank", r + 1}, {"path", p.path}, {"branch", p.branch}, {"order", p.order}, {"pst", p.pst},
                     {"parts", parts}, {"vertices_mm", vertices}});
  }
  j["paths"] = paths;

  if (!o.out.empty()) {
    study::write_paths_scene(o.out, mesh, receiver.aperture_radius_m(), top);
    log_info("paths: wrote {}", o.out);
  }
  if (!o.csv.empty()) {
    study::write_paths_csv(o.csv, top, part_names);
    log_info("paths: wrote {}", o.csv);
  }
  if (!o.plot.empty()) {
    plot::write_figure_png(o.plot, study::paths_figure(mesh, top, direction, receiver.aperture_radius_m()));
    log_info("paths: wrote {}", o.plot);
  }
  if (o.json) fmt::print("{}\n", j.dump(2));
}

void add_paths_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "paths",
      "The stray-light paths that carry the most light to the receiver at one source direction (docs/model.md §1.12):\n"
      "forward paths with next-event estimation, as `stray pst --method forward` traces them; every score is a path\n"
      "(source point, scatter vertices, the point where the light reaches the aperture plane z = 0) and the --top K\n"
      "largest are kept (ties by path index: the same for any thread count). Outputs: --out FILE.glb|.gltf (glTF 2.0:\n"
      "the baffle semi-transparent, the receiver disk, the paths as lines coloured by scatter order, in mm), --csv\n"
      "(one row per vertex), --plot FILE.png (the meridional cut through the axis and the source azimuth), --json.");
  auto o = std::make_shared<PathsOptions>();
  cmd->add_option("--baffle", o->baffle, "Baffle mesh file (any format assimp reads); the receiver is the exit disk");
  cmd->add_option("--scenario", o->scenario, "Scenario file (TOML): baffle, materials, optics and mask from it");
  cmd->add_option("--material", o->materials,
                  "--baffle: PATTERN=MODEL[:PARAMS], repeatable (as `stray pst`); every part must match");
  cmd->add_option("--units", o->units, "Length unit of the mesh file: mm or m")->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  cmd->add_option("--aperture-radius-mm", o->aperture_radius_mm, "--baffle: exit-aperture radius R, mm")->capture_default_str();
  cmd->add_option("--receiver", o->receiver, "exit (the exit disk) or focal (--scenario: its ideal lens and focal-plane mask)")
      ->check(CLI::IsMember({"exit", "focal"}))
      ->capture_default_str();
  cmd->add_option("--theta-deg", o->theta_deg, "Source off-axis angle θ, deg (0…90; required)");
  cmd->add_option("--psi-deg", o->psi_deg, "Source azimuth ψ about the boresight, deg")->capture_default_str();
  cmd->add_option("--top", o->top, "How many paths to keep (the largest scores)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100'000}))
      ->capture_default_str();
  cmd->add_option("--rays", o->rays, "Forward paths traced")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000'000}))
      ->capture_default_str();
  cmd->add_option("--max-order", o->max_order, "Maximum number of scatter events per path (--scenario: default pst.max_order)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Write the glTF 2.0 scene (.glb binary or .gltf text with the buffer embedded)");
  cmd->add_option("--csv", o->csv, "Write the kept paths' vertices: path_rank,path,branch,order,vertex,part,x_mm,y_mm,z_mm,pst");
  cmd->add_option("--plot", o->plot, "Draw the meridional view of the kept paths to FILE.png (1000x650)");
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout (the summary and every kept path)");
  cmd->callback([o, cmd, &global] { run_paths(*o, [cmd](const char* flag) { return cmd->count(flag) > 0; }, global); });
}

const CommandRegistration reg{"paths", 35, &add_paths_command};

}  // namespace
}  // namespace stray::app
