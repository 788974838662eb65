#pragma once
// The words shared by `stray albedo`, `stray albedo orbit` and `stray albedo map`: the reflectance
// map flags, the integration and PST flags of the first two, their checks, and the text both print
// about the grid and the PST convention.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "albedo/albedo_scene.h"
#include "albedo/entrance_irradiance.h"
#include "albedo/pst_table.h"
#include "albedo/reflectance_grid.h"
#include "app/command_registry.h"

namespace stray::app {

inline constexpr const char* kFillRule =
    "999 cells: zonal mean of the row's valid cells; rows without data copy the nearest row with data";

// The reflectance map named by exactly one of --grid FILE (TOMS level-3 text or CSV in
// `grid_units`), --uniform RHO, --synthetic; InputError naming the flags otherwise.
albedo::ReflectanceGrid load_reflectance_grid(const std::string& grid_file, const std::string& grid_units,
                                              std::optional<double> uniform, bool synthetic);

// Options shared by `stray albedo` and `stray albedo orbit`.
struct CommonOptions {
  std::string grid;
  double uniform = 0.0;
  bool synthetic = false;
  std::string grid_units = "fraction";
  double fov_deg = 90.0, step_deg = 0.2, radius_km = albedo::kEarthRadiusM / 1e3;
  double solar_w_m2 = albedo::kBandSolarIrradianceW_m2;
  std::string pst, pst_focal, pst_receiver = "exit";
  double bin_deg = 0.25;
  int psi_bins = 0;  // 0: 1, or 36 for a ψ-dependent PST
  std::string write_grid;
  bool json = false;
  CLI::Option* uniform_opt = nullptr;
};

void add_common_options(CLI::App* cmd, CommonOptions& o);

struct LoadedInputs {
  albedo::ReflectanceGrid grid;
  std::optional<albedo::PstTable> exit_pst, focal_pst;
  albedo::IntegrationOptions integration;
};

// The grid and PST curves the options name, and the integration settings; InputError on bad flags.
LoadedInputs load_inputs(const CommonOptions& o);

// InputError "FLAG: must be a positive number, got V" unless v is finite and > 0.
void check_finite_positive(double v, const char* flag);

// --write-grid: the map in use as a TOMS level-3 text file.
void write_grid_if_asked(const CommonOptions& o, const albedo::ReflectanceGrid& grid);

// Logs the filled missing cells of the grid, if any.
void log_filled_cells(const albedo::ReflectanceGrid& grid);

nlohmann::json grid_json(const albedo::ReflectanceGrid& g);

// The convention of the exit/focal irradiance, printed with every PST result.
std::string pst_convention();

// Options given to `stray albedo` before the word `sub` (or only known there) would be ignored:
// InputError naming the first one.
void refuse_parent_options(const CLI::App& albedo, const char* sub);

// `stray albedo orbit` and `stray albedo map` under `stray albedo`; each returns its subcommand
// (the parent skips its own work when one ran).
CLI::App* add_albedo_orbit_command(CLI::App& albedo, const GlobalOptions& global);
CLI::App* add_albedo_map_command(CLI::App& albedo, const GlobalOptions& global);

}  // namespace stray::app
