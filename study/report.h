#pragma once
// `stray run`, the outputs: report.md and a self-contained report.html (same content, PNG figures
// embedded as base64 data URIs), summary.json (inputs echoed, seed, version, git revision,
// timings, every headline number) and the CSVs (pst_exit.csv, pst_focal.csv, albedo_cases.csv,
// detection.csv, orbit.csv) — every file through the atomic writers into one folder. Every number
// written comes from the ChainResult; nothing is typed in.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/chain.h"
#include "study/pst_output.h"
#include "study/report_figures.h"

namespace stray::study {

struct RunMeta {
  std::string version, git_revision, git_revision_source, scenario_file;
  std::uint64_t seed = 0;
  int threads = 0;
  int mpi_ranks = 1;  // processes sharing the path blocks (mpirun -np N), threads each
  double setup_seconds = 0, figures_seconds = 0;
};

// The CSV texts (also used by the tests' consistency checks); pst_csv is in study/pst_output.h.
std::string albedo_cases_csv(const ChainResult& r);
std::string detection_csv(const ChainResult& r);
std::string orbit_csv(const ChainResult& r);

nlohmann::json summary_json(const RunSetup& s, const ChainResult& r, const RunMeta& meta);

// Write every output into `dir` (which must exist).
void write_run_outputs(const std::filesystem::path& dir, const RunSetup& s, const ChainResult& r,
                       const std::vector<RunFigure>& figures, const RunMeta& meta);

}  // namespace stray::study
