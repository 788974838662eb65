#pragma once
// Baffle design evaluation (`stray sweep`): the baffle regenerated for every combination of
// `KEY=START:STOP:STEP` over generator keys of baffle.set, or a list of mesh files (each imported as
// the scenario's baffle.mesh with its baffle.units and materials); each variant's PST curve traced
// with the scenario's estimator, and the variants ranked by a figure of merit (lower is better):
//   pst-exit / pst-focal  PST at at_deg (default: the scenario's exclusion angle)
//   elevation             lowest mounting elevation of the albedo case grid meeting the exit
//                         requirement at altitude_km (default: the first altitude)
//   focal                 worst Earth-albedo focal irradiance over the albedo cases
// A combination the builder refuses (impossible geometry) is kept as invalid with the builder's
// reason, not ranked; a mesh file that cannot be used (unreadable, a part no material rule
// matches) is an InputError naming the file, raised while every variant is set up, before any
// tracing. Pure computation and text: write_sweep_outputs writes the folder.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/mesh.h"
#include "plot/figure.h"
#include "raytrace/pst_problem.h"
#include "study/scenario.h"

namespace stray::study {

struct SweepRequest {
  Scenario base;                       // --set overrides applied
  std::string scenario_label;          // the file, or "built-in default" (for the report)
  std::vector<std::string> vary;       // KEY=START:STOP:STEP over generator keys
  std::vector<std::string> meshes;     // or: one variant per mesh file
  std::string rank_by = "pst-exit";    // pst-exit | pst-focal | elevation | focal
  std::optional<double> at_deg;        // default: the exclusion angle
  std::optional<double> altitude_km;   // default: the first albedo altitude
  bool quick = false;
  std::uint64_t seed = 1;
  std::filesystem::path out_dir;       // checked (not a file) before any tracing; may be empty
};

struct SweepAxis {
  std::string key;
  std::vector<double> values;
};

struct SweepVariant {
  std::vector<double> values;  // one per axis
  std::string mesh_file;       // mesh variants: the file
  bool valid = false;
  std::string reason;          // invalid: the builder's reason
  double figure = std::numeric_limits<double>::infinity();  // the figure of merit (valid variants)
  double pst_exit_at = 0, pst_exit_at_err = 0;
  std::optional<double> required_elevation_deg;
  double worst_focal_w_m2 = 0;
  double exit_at_top_w_m2 = 0;  // elevation figure: exit irradiance at the highest grid elevation
  raytrace::PstCurve curve;     // exit PST
  geometry::Mesh mesh;
};

struct SweepResult {
  SweepRequest request;
  std::vector<SweepAxis> axes;
  std::vector<SweepVariant> variants;  // in combination (or file) order
  std::vector<std::size_t> order;      // ranked valid variants, then the invalid ones
  double at_deg = 0, at_altitude_km = 0;
  bool need_albedo = false;
  // Of the base scenario's set-up.
  std::uint64_t paths_per_curve = 0;
  bool quick = false;
  double exclusion_angle_deg = 0, azimuth_deg = 0;

  bool by_mesh() const { return !request.meshes.empty(); }
  const SweepVariant& best() const { return variants[order.front()]; }
};

// Throws InputError for a bad request (naming --vary/--meshes/--altitude-km) and when the builder
// refuses every combination.
SweepResult run_sweep(const SweepRequest& request);

std::string sweep_csv(const SweepResult& result);
std::string sweep_markdown(const SweepResult& result);
nlohmann::json sweep_summary(const SweepResult& result);
plot::Figure sweep_overlay_figure(const SweepResult& result);  // exit PST of the 8 best variants

// DIR/sweep.csv, sweep.md, summary.json, pst_overlay.png and best_baffle.obj, through DIR.tmp
// replacing DIR at the end (core/output_file.h); under MPI only rank 0 writes.
void write_sweep_outputs(const std::filesystem::path& dir, const SweepResult& result);

}  // namespace stray::study
