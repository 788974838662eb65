#include "app/albedo_options.h"

#include <cmath>

#include <fmt/format.h>

#include "albedo/csv_grid.h"
#include "albedo/synthetic_grid.h"
#include "albedo/toms_grid.h"
#include "core/error.h"
#include "core/log.h"
#include "core/output_file.h"
#include "core/units.h"

namespace stray::app {

using namespace stray::albedo;
using nlohmann::json;

albedo::ReflectanceGrid load_reflectance_grid(const std::string& grid_file, const std::string& grid_units,
                                              std::optional<double> uniform, bool synthetic) {
  const int sources = (!grid_file.empty()) + (uniform ? 1 : 0) + (synthetic ? 1 : 0);
  if (sources != 1) throw_input_error("albedo: give exactly one of --grid FILE, --uniform RHO, --synthetic");
  if (!grid_file.empty())
    return albedo::looks_like_toms_file(grid_file)
               ? albedo::read_toms_grid(grid_file)
               : albedo::read_csv_grid(grid_file, albedo::parse_grid_units(grid_units));
  if (synthetic) return albedo::synthetic_grid();
  if (!(*uniform >= 0.0 && *uniform <= 1.0)) throw_input_error("--uniform: {} is outside 0..1", *uniform);
  return albedo::ReflectanceGrid::constant(*uniform, fmt::format("uniform {}", *uniform));
}

void add_common_options(CLI::App* cmd, CommonOptions& o) {
  auto* g = cmd->add_option("--grid", o.grid,
                            "Reflectance map: TOMS level-3 text (docs/model.md §3) or a headerless CSV, rows "
                            "south→north, columns west→east");
  o.uniform_opt = cmd->add_option("--uniform", o.uniform, "Constant reflectance 0..1")->check(CLI::Range(0.0, 1.0));
  auto* s = cmd->add_flag("--synthetic", o.synthetic,
                          "Synthetic map of latitude bands (ice 0.80/0.70, storm-track cloud 0.45, subtropics "
                          "0.22/0.28, ITCZ 0.32)");
  g->excludes(o.uniform_opt)->excludes(s);
  o.uniform_opt->excludes(s);
  cmd->add_option("--grid-units", o.grid_units, "Values of a CSV grid: fraction (0..1.5) or percent (0..150)")
      ->check(CLI::IsMember({"fraction", "percent"}))->capture_default_str();
  cmd->add_option("--fov-deg", o.fov_deg, "Only cells within this half-angle of the boresight [deg]")->capture_default_str();
  cmd->add_option("--step-deg", o.step_deg, "Integration grid step on the visible cap [deg]")->capture_default_str();
  cmd->add_option("--radius-km", o.radius_km, "Earth radius R [km]")->capture_default_str();
  cmd->add_option("--solar-w-m2", o.solar_w_m2, "In-band solar irradiance E_s [W/m²] (E_0 f_band / κ)")->capture_default_str();
  cmd->add_option("--pst", o.pst,
                  "PST curve (the CSV of stray pst) for the receiver --pst-receiver; gives "
                  "E = Σ_θ,ψ E_n(θ,ψ)·PST(θ,ψ), PST log-linear in θ");
  cmd->add_option("--pst-receiver", o.pst_receiver, "Receiver the --pst curve was traced for")
      ->check(CLI::IsMember({"exit", "focal"}))->capture_default_str();
  cmd->add_option("--pst-focal", o.pst_focal, "A second PST curve, for the focal receiver (with --pst for exit)");
  cmd->add_option("--bin-deg", o.bin_deg, "Off-axis bin width of the spectrum [deg]")->capture_default_str();
  cmd->add_option("--psi-bins", o.psi_bins,
                  "Azimuth bins of the spectrum (default 1, or 36 when the PST depends on psi)")
      ->check(CLI::Range(1, 3600));
  cmd->add_option("--write-grid", o.write_grid,
                  "Also write the reflectance map in use (after filling; missing cells as 999) as a TOMS level-3 text file");
  cmd->add_flag("--json", o.json, "Print one JSON object on stdout");
}

void write_grid_if_asked(const CommonOptions& o, const ReflectanceGrid& grid) {
  if (o.write_grid.empty()) return;
  write_file_atomically(o.write_grid, [&](std::ostream& out) {
    write_toms_grid(out, grid, fmt::format("REFLECTIVITY written by stray from {}", grid.source()));
  });
}

void check_finite_positive(double v, const char* flag) {
  if (!std::isfinite(v) || !(v > 0.0)) throw_input_error("{}: must be a positive number, got {}", flag, v);
}

LoadedInputs load_inputs(const CommonOptions& o) {
  LoadedInputs in;
  in.grid = load_reflectance_grid(o.grid, o.grid_units,
                                  o.uniform_opt->count() > 0 ? std::optional<double>(o.uniform) : std::nullopt,
                                  o.synthetic);
  check_finite_positive(o.step_deg, "--step-deg");
  check_finite_positive(o.fov_deg, "--fov-deg");
  check_finite_positive(o.radius_km, "--radius-km");
  check_finite_positive(o.bin_deg, "--bin-deg");
  if (!std::isfinite(o.solar_w_m2) || o.solar_w_m2 < 0) throw_input_error("--solar-w-m2: must be ≥ 0, got {}", o.solar_w_m2);
  if (o.step_deg > 10.0) throw_input_error("--step-deg: {} is coarser than 10°", o.step_deg);
  // Time grows as 1/step² (0.01°: ~1.5 s a case on one core at 500 km; 0.001°: ~150 s); finer
  // than 0.001° would run for hours to days per case (docs/cli.md "Size limits").
  if (o.step_deg < 0.001) throw_input_error("--step-deg: {} is finer than the 0.001° limit", o.step_deg);
  if (o.fov_deg > 180.0) throw_input_error("--fov-deg: {} exceeds 180°", o.fov_deg);
  if (!o.pst_focal.empty() && o.pst_receiver == "focal" && !o.pst.empty())
    throw_input_error("--pst-focal: --pst is already the focal curve (--pst-receiver focal)");
  if (!o.pst.empty()) (o.pst_receiver == "exit" ? in.exit_pst : in.focal_pst) = PstTable::read_csv(o.pst);
  if (!o.pst_focal.empty()) in.focal_pst = PstTable::read_csv(o.pst_focal);
  in.integration.step_rad = deg_to_rad(o.step_deg);
  in.integration.fov_half_rad = deg_to_rad(o.fov_deg);
  in.integration.theta_bin_rad = deg_to_rad(o.bin_deg);
  const bool psi_dependent = (in.exit_pst && !in.exit_pst->axially_symmetric()) ||
                             (in.focal_pst && !in.focal_pst->axially_symmetric());
  in.integration.psi_bins = o.psi_bins > 0 ? o.psi_bins : (psi_dependent ? 36 : 1);
  return in;
}

json grid_json(const ReflectanceGrid& g) {
  return {{"source", g.source()},       {"rows", g.rows()},
          {"columns", g.columns()},     {"missing_cells_filled", g.missing_cells()},
          {"fill_rule", kFillRule},     {"negative_cells_clamped", g.clamped_negative_cells()},
          {"area_weighted_mean_reflectance", g.area_weighted_mean()}};
}

std::string pst_convention() {
  return "exit/focal irradiance = sum over (theta, psi) bins of E_n * PST at the bin centre, with E_n the "
         "normal irradiance (no cos theta_a; docs/model.md §2) and PST per unit irradiance normal to the source; "
         "PST log-linear in theta, linear in psi, held constant outside its theta range; errors 1 sigma from "
         "the PST errors, taken independent. exit/focal_irradiance_w_m2 is the Earth only; the Sun's direct share "
         "E_s*PST(theta_sun, psi_sun) is sun_*_irradiance_w_m2 and the sum *_irradiance_with_sun_w_m2";
}

void refuse_parent_options(const CLI::App& albedo, const char* sub) {
  for (const CLI::Option* opt : albedo.get_options())
    if (opt->count() > 0 && opt->get_name() != "--help")
      throw_input_error("{}: not an option of `stray albedo {}` here (give {} options after '{}')", opt->get_name(),
                        sub, sub, sub);
}

void log_filled_cells(const ReflectanceGrid& grid) {
  if (grid.missing_cells() > 0)
    log_info("{}: {} missing cells filled ({})", grid.source(), grid.missing_cells(), kFillRule);
}

}  // namespace stray::app
