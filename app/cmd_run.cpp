// stray run: the whole chain of a scenario (docs/cli.md "stray run"): baffle → PST (exit and focal) →
// albedo cases → exit/focal irradiance and the Sun → orbit → detection → figures → report.
// Outputs go to DIR.tmp and the folder is renamed onto DIR at the end (core/output_file.h
// replace_folder_atomically), so an interrupted or failed run leaves the previous report intact;
// bad scenarios fail before any folder exists.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "app/checkpoint_options.h"
#include "app/command_registry.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/output_file.h"
#include "core/work_share.h"
#include "stray/version.h"
#include "study/chain.h"
#include "study/git_revision.h"
#include "study/report.h"
#include "study/report_figures.h"
#include "study/run_setup.h"
#include "study/scenario.h"

namespace stray::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct RunOptions {
  std::string scenario;
  std::string out = "out";
  bool quick = false;
  bool print_defaults = false;
  std::vector<std::string> sets;
  CheckpointFlags checkpoint;
};

void run_command(const RunOptions& o, const GlobalOptions& global, const std::function<void(double)>& checkpoint_interval) {
  if (o.print_defaults) {
    fmt::print("{}", study::scenario_reference());
    return;
  }
  const auto t_setup = Clock::now();
  const study::Scenario scenario = study::Scenario::from_command_line(o.scenario, o.sets);
  checkpoint_interval(scenario.number("run.checkpoint_minutes"));
  const fs::path dir = o.out;
  if (dir.empty()) throw_input_error("--out: empty folder name");
  if (fs::exists(dir) && !fs::is_directory(dir)) throw_input_error("--out {}: exists and is not a folder", o.out);
  const study::RunSetup setup = study::setup_run(scenario, o.quick, global.seed);

  study::RunMeta meta;
  meta.version = kVersion;
  meta.seed = global.seed;
  meta.threads = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  meta.mpi_ranks = work_share().ranks;
  meta.scenario_file = o.scenario.empty() ? "built-in default scenario (= assets/scenarios/starmapper.toml)" : o.scenario;
  const study::GitRevision git = study::read_git_revision();
  meta.git_revision = git.revision;
  meta.git_revision_source = git.source;
  meta.setup_seconds = std::chrono::duration<double>(Clock::now() - t_setup).count();
  log_info("run: scenario {}{}, seed {}, {} thread(s)", meta.scenario_file, setup.quick ? " (quick)" : "", meta.seed,
           meta.threads);

  const auto t_start = Clock::now();
  const study::ChainResult result = study::run_chain(setup, [&](int i, int n, const std::string& what) {
    throw_if_stopped();  // between stages (the estimators also stop within a block)
    log_info("run: [{}/{}] {} (t = {:.1f} s)", i, n, what, std::chrono::duration<double>(Clock::now() - t_start).count());
  });
  const auto t_fig = Clock::now();
  std::vector<study::RunFigure> figures;
  if (setup.plots) {
    log_info("run: figures");
    figures = study::run_figures(setup, result);
  }
  meta.figures_seconds = std::chrono::duration<double>(Clock::now() - t_fig).count();

  replace_folder_atomically(dir, [&](const fs::path& tmp) { study::write_run_outputs(tmp, setup, result, figures, meta); });
  log_info("run: wrote {}/report.md, report.html, summary.json and CSVs in {:.1f} s", dir.string(),
           std::chrono::duration<double>(Clock::now() - t_setup).count());
}

void add_run_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "run",
      "Run the whole chain of a scenario and write its report: baffle → PST (exit and focal receivers) → Earth-albedo\n"
      "cases → exit/focal stray irradiance and the Sun → orbit → detection → figures → report.md, report.html,\n"
      "summary.json and CSVs in DIR. Without SCENARIO the built-in default (assets/scenarios/starmapper.toml) runs.");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("scenario", o->scenario, "Scenario file (TOML; every key: stray run --print-defaults)");
  cmd->add_option("--out", o->out, "Output folder (replaced atomically at the end)")->capture_default_str();
  cmd->add_flag("--quick", o->quick, "Fast smoke run: few paths, coarse grids (same as run.quick = true)");
  cmd->add_flag("--print-defaults", o->print_defaults, "Print every scenario key with unit, default and meaning, then exit");
  cmd->add_option("--set", o->sets, "Override one scenario key, KEY=TOML_VALUE (e.g. pst.rays=20000), repeatable");
  add_checkpoint_options(cmd, o->checkpoint);
  cmd->callback([o, &global] {
    with_checkpoints(o->checkpoint, global, [&](const std::function<void(double)>& interval) { run_command(*o, global, interval); });
  });
}

const CommandRegistration reg{"run", 80, &add_run_command};

}  // namespace
}  // namespace stray::app
