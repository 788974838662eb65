// stray.run(...) → dict: the whole chain of `stray run` (study::run_chain) and its summary.json
// (study::summary_json, the same writer), optionally with every output file of the run.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <oneapi/tbb/global_control.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/log.h"
#include "core/output_file.h"
#include "core/work_share.h"
#include "python/bindings.h"
#include "stray/version.h"
#include "study/git_revision.h"
#include "study/chain.h"
#include "study/report.h"
#include "study/report_figures.h"
#include "study/run_setup.h"

namespace stray::python {

void bind_run(py::module_& m) {
  py::options options;  // the docstrings start with their own signature, units named
  options.disable_function_signatures();
  m.def(
      "run",
      [](const py::object& scenario, bool quick, const std::optional<std::filesystem::path>& out, std::uint64_t seed,
         std::optional<int> threads) {
        namespace fs = std::filesystem;
        using Clock = std::chrono::steady_clock;
        const auto t_setup = Clock::now();
        if (out && out->empty()) throw_input_error("--out: empty folder name");
        if (out && fs::exists(*out) && !fs::is_directory(*out)) throw_input_error("--out {}: exists and is not a folder", out->string());
        const study::RunSetup setup = study::setup_run(scenario_arg(scenario), quick, seed);
        study::RunMeta meta;
        meta.version = kVersion;
        meta.seed = seed;
        meta.mpi_ranks = work_share().ranks;
        meta.scenario_file = scenario_label(scenario);
        const study::GitRevision git = study::read_git_revision();  // as stray run reports it
        meta.git_revision = git.revision;
        meta.git_revision_source = git.source;
        meta.setup_seconds = std::chrono::duration<double>(Clock::now() - t_setup).count();
        const nlohmann::json summary = traced_call(threads, [&] {
          meta.threads = static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
          const auto t_start = Clock::now();
          const study::ChainResult result = study::run_chain(setup, [&](int i, int n, const std::string& what) {
            throw_if_stopped();
            log_info("run: [{}/{}] {} (t = {:.1f} s)", i, n, what, std::chrono::duration<double>(Clock::now() - t_start).count());
          });
          std::vector<study::RunFigure> figures;
          const auto t_fig = Clock::now();
          if (out && setup.plots) figures = study::run_figures(setup, result);
          meta.figures_seconds = std::chrono::duration<double>(Clock::now() - t_fig).count();
          if (out)
            replace_folder_atomically(*out, [&](const fs::path& tmp) { study::write_run_outputs(tmp, setup, result, figures, meta); });
          return study::summary_json(setup, result, meta);
        });
        return to_python(summary);
      },
      py::arg("scenario") = py::none(), py::kw_only(), py::arg("quick") = false, py::arg("out") = py::none(),
      py::arg("seed") = 1, py::arg("threads") = py::none(),
      R"(run(scenario=None, *, quick=False, out=None, seed=1, threads=None) -> dict

The whole chain of `stray run`: baffle -> PST (exit and focal) -> albedo cases -> exit/focal
irradiance and the Sun -> orbit -> detection. Returns the summary.json of the run as a dict (the
same writer): 'headline' (pst_exit_at_exclusion, required_elevation, worst_orbit_focal_w_m2 in
W/m^2, detected_everywhere, min_margin, ...), 'cases', 'pst_exit', 'pst_focal', 'scenario', the
seed, threads and timings in s. quick: few paths and coarse grids (run.quick). out: also write the
report, summary.json, CSVs and figures into that folder, as `stray run --out DIR`. git_revision: HEAD of the
source checkout the module was built from, as `stray run` reports it.)");
}

}  // namespace stray::python
