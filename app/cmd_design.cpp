// stray design: baffle design to a requirement (study/design.h). Turns the flags into a
// DesignRequest, runs the optimiser, writes DIR/design.json, design.md (also printed, or the JSON
// with --json), convergence.png, pst_overlay.png, best_baffle.obj and best_scenario.toml.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/checkpoint_options.h"
#include "app/command_registry.h"
#include "core/error.h"
#include "core/log.h"
#include "core/work_share.h"
#include "study/design.h"
#include "study/scenario.h"

namespace stray::app {
namespace {

struct DesignOptions {
  std::string scenario;
  std::vector<std::string> vary, constraints, sets;
  std::string objective = "pst-exit", algorithm = "bobyqa";
  int evaluations = 40;
  double at_deg = -1, altitude_km = -1;
  std::string out = "design";
  bool quick = false, json = false;
  CheckpointFlags checkpoint;
};

void run_design(const DesignOptions& o, const GlobalOptions& global, const std::function<void(double)>& checkpoint_interval) {
  study::DesignRequest q;
  q.base = study::Scenario::from_command_line(o.scenario, o.sets);
  checkpoint_interval(q.base.number("run.checkpoint_minutes"));
  q.scenario_label = o.scenario.empty() ? "built-in default" : o.scenario;
  q.vary = o.vary;
  q.constraints = o.constraints;
  q.objective = o.objective;
  q.algorithm = o.algorithm;
  q.evaluations = o.evaluations;
  if (o.at_deg >= 0) q.at_deg = o.at_deg;
  if (o.altitude_km > 0) q.altitude_km = o.altitude_km;
  q.quick = o.quick || q.base.flag("run.quick");
  q.seed = global.seed;
  q.out_dir = o.out;
  const study::DesignResult result = study::run_design(q);
  study::write_design_outputs(o.out, result);
  if (!work_share().writes_outputs()) return;  // under MPI only rank 0 reports
  if (o.json) fmt::print("{}\n", study::design_json(result).dump(2));
  else fmt::print("{}", study::design_markdown(result));
  log_info("design: wrote {}/design.md, design.json, convergence.png, pst_overlay.png, best_baffle.obj, best_scenario.toml",
           o.out);
}

void add_design_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "design",
      "Baffle design to a requirement: a derivative-free optimiser (NLopt) moves the --vary KEY=MIN:MAX variables\n"
      "inside their bounds to minimise the --objective under --constraint NAME<=LIMIT, every design traced with the\n"
      "same seed (common random numbers); the start and the best are traced again with an independent seed and the\n"
      "best is called better only beyond 3 sigma. Writes design.json/md, convergence.png, pst_overlay.png,\n"
      "best_baffle.obj and best_scenario.toml (ready for stray run) into DIR.");
  auto o = std::make_shared<DesignOptions>();
  cmd->add_option("scenario", o->scenario, "Scenario file (default: the built-in default scenario)");
  cmd->add_option("--vary", o->vary,
                  "KEY=MIN:MAX, repeatable: a baffle generator key (length_mm, radius_mm, front_length_mm, "
                  "bevel_angle_deg, tip_clearance_mm, vanes, ...; vanes and segments are whole numbers, enumerated), "
                  "reflectance:PATTERN (the RHO of the materials.assign rule PATTERN=lambertian:RHO or mirror:R), or "
                  "cl_level / roughness_nm (the ideal lens's optics.lens_scatter terms)")
      ->required();
  cmd->add_option("--objective", o->objective,
                  "What to minimise: pst-exit or pst-focal (PST at --at-deg), exit or focal (the worst Earth-albedo "
                  "irradiance over the albedo cases, W/m^2), elevation (the lowest mounting elevation meeting "
                  "albedo.requirement_w_m2 at --altitude-km, deg, interpolated between the grid elevations)")
      ->check(CLI::IsMember({"pst-exit", "pst-focal", "exit", "focal", "elevation"}))
      ->capture_default_str();
  cmd->add_option("--constraint", o->constraints,
                  "NAME<=LIMIT, repeatable: length_mm, outer_radius_mm (the mesh envelope), wall_area_cm2 (mass proxy: "
                  "half the mesh surface area), pst-exit@DEG, pst-focal@DEG, exit, focal [W/m^2], elevation [deg]");
  cmd->add_option("--algorithm", o->algorithm,
                  "NLopt derivative-free algorithm: bobyqa, cobyla, sbplx, neldermead (with constraints all but "
                  "cobyla run inside NLopt's augmented Lagrangian)")
      ->check(CLI::IsMember({"bobyqa", "cobyla", "sbplx", "neldermead"}))
      ->capture_default_str();
  cmd->add_option("--evaluations", o->evaluations,
                  "Optimiser budget: designs traced (the start and two confirmations come on top)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--at-deg", o->at_deg, "Off-axis angle of the pst objectives [deg] (default: the exclusion angle)")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--altitude-km", o->altitude_km,
                  "Altitude of the elevation figure [km] (default: the first albedo altitude)");
  cmd->add_option("--set", o->sets, "Override one scenario key, KEY=TOML_VALUE, repeatable (e.g. pst.rays=100000)");
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  cmd->add_flag("--quick", o->quick, "Few paths and coarse grids (smoke test)");
  cmd->add_flag("--json", o->json, "Print design.json instead of the markdown table");
  add_checkpoint_options(cmd, o->checkpoint);
  cmd->callback([o, &global] {
    with_checkpoints(o->checkpoint, global, [&](const std::function<void(double)>& interval) { run_design(*o, global, interval); });
  });
}

const CommandRegistration reg{"design", 86, &add_design_command};

}  // namespace
}  // namespace stray::app
