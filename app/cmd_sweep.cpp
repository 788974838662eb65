// stray sweep: baffle design evaluation (study/sweep.h). Turns the flags into a SweepRequest, runs
// it, writes DIR/sweep.csv, sweep.md (the ranked table, also printed), pst_overlay.png,
// summary.json and the best variant's mesh DIR/best_baffle.obj through DIR.tmp renamed at the end.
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
#include "study/scenario.h"
#include "study/sweep.h"

namespace stray::app {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string scenario;
  std::vector<std::string> vary, sets, meshes;
  std::string rank = "pst-exit";
  double at_deg = -1;
  double altitude_km = -1;
  std::string out = "sweep";
  bool quick = false;
  CheckpointFlags checkpoint;
};

void run_sweep(const SweepOptions& o, const GlobalOptions& global, const std::function<void(double)>& checkpoint_interval) {
  study::SweepRequest q;
  q.base = study::Scenario::from_command_line(o.scenario, o.sets);
  checkpoint_interval(q.base.number("run.checkpoint_minutes"));
  q.scenario_label = o.scenario.empty() ? "built-in default" : o.scenario;
  q.vary = o.vary;
  q.meshes = o.meshes;
  q.rank_by = o.rank;
  if (o.at_deg >= 0) q.at_deg = o.at_deg;
  if (o.altitude_km > 0) q.altitude_km = o.altitude_km;
  q.quick = o.quick;
  q.seed = global.seed;
  const fs::path dir = o.out;
  q.out_dir = dir;
  const study::SweepResult result = study::run_sweep(q);
  study::write_sweep_outputs(dir, result);
  if (!work_share().writes_outputs()) return;  // under MPI only rank 0 reports
  fmt::print("{}", study::sweep_markdown(result));
  log_info("sweep: wrote {}/sweep.md, sweep.csv, pst_overlay.png, best_baffle.obj", dir.string());
}

void add_sweep_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "sweep",
      "Baffle design sweep: regenerate the baffle for every combination of --vary KEY=A:B:STEP (generator keys),\n"
      "or evaluate a list of mesh files (--meshes FILE [FILE ...], each imported as the scenario's baffle.mesh with\n"
      "its baffle.units and materials; the exclusion angle is the scenario's pst.exclusion_angle_deg or its generated\n"
      "baffle's), trace each PST curve and rank the variants; writes sweep.md/csv, pst_overlay.png and best_baffle.obj\n"
      "in DIR. --vary and --meshes are exclusive; give the SCENARIO before --meshes (it takes every following word).");
  auto o = std::make_shared<SweepOptions>();
  cmd->add_option("scenario", o->scenario, "Scenario file (default: the built-in default scenario)");
  auto* vary = cmd->add_option("--vary", o->vary, "KEY=START:STOP:STEP over a baffle generator key, or an optics key: cl_level (the level of optics.lens_scatter's cl terms) or roughness_nm (the sigma of its roughness terms; both need --rank pst-focal or focal), repeatable");
  cmd->add_option("--meshes", o->meshes,
                  "Mesh files to compare (any format assimp reads), one variant each; a file that cannot be used exits 2")
      ->excludes(vary);
  cmd->add_option("--rank", o->rank, "Figure of merit: pst-exit, pst-focal, elevation, focal (all: lower is better)")
      ->check(CLI::IsMember({"pst-exit", "pst-focal", "elevation", "focal"}))
      ->capture_default_str();
  cmd->add_option("--at-deg", o->at_deg, "Off-axis angle of the PST figures (default: the exclusion angle)")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--altitude-km", o->altitude_km, "Altitude of the elevation figure (default: the first albedo altitude)");
  cmd->add_option("--set", o->sets, "Override one scenario key, KEY=TOML_VALUE, repeatable");
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  cmd->add_flag("--quick", o->quick, "Few paths and coarse grids (smoke test)");
  add_checkpoint_options(cmd, o->checkpoint);
  cmd->callback([o, &global] {
    with_checkpoints(o->checkpoint, global, [&](const std::function<void(double)>& interval) { run_sweep(*o, global, interval); });
  });
}

const CommandRegistration reg{"sweep", 85, &add_sweep_command};

}  // namespace
}  // namespace stray::app
