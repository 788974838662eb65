// stray optics inspect: a lens file's first-order figures, real-ray spot, field mapping and ghosts
// (CLI.md "stray optics", docs/model.md §5); the work is in study/lens_inspection.h.
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "core/error.h"
#include "core/log.h"
#include "plot/picture_files.h"
#include "study/lens_inspection.h"
#include "study/scenario.h"
#include "study/lens_layout_figure.h"

namespace stray::app {
namespace {

struct OpticsInspectOptions {
  std::string lens;
  std::string scenario;
  std::optional<double> wavelength_nm;
  std::optional<double> field_deg;
  bool json = false;
  std::string plot;
  std::string plot_size = "1200x700";
};

void run_optics_inspect(OpticsInspectOptions o) {
  // Validate every input before any work or output.
  if (!o.scenario.empty()) {
    // The scenario's traced lens (optics.model = "lens") at its optics.wavelength_nm; the flag overrides.
    if (!o.lens.empty()) throw_input_error("{} and --scenario {}: give one of them", o.lens, o.scenario);
    const study::Scenario scenario = study::Scenario::load(o.scenario);
    if (scenario.string("optics.model") != "lens")
      throw_input_error("--scenario {}: optics.model is \"{}\", not \"lens\": the scenario traces the ideal lens "
                        "and names no lens file", o.scenario, scenario.string("optics.model"));
    if (!scenario.has("optics.lens_file"))
      throw_input_error("--scenario {}: optics.lens_file is required with model = \"lens\"", o.scenario);
    o.lens = scenario.path("optics.lens_file").lexically_normal().string();
    if (!o.wavelength_nm) o.wavelength_nm = scenario.number("optics.wavelength_nm");
  }
  if (o.lens.empty()) throw_input_error("stray optics inspect: give a lens file (LENS.toml or LENS.zmx)");
  if (!std::filesystem::exists(o.lens)) throw_input_error("{}: no such lens file", o.lens);
  if (o.wavelength_nm && !(std::isfinite(*o.wavelength_nm) && *o.wavelength_nm > 0.0))
    throw_input_error("--wavelength-nm {}: the wavelength must be a positive number of nm", *o.wavelength_nm);
  if (!o.plot.empty() && std::filesystem::path(o.plot).extension() != ".png")
    throw_input_error("--plot {}: a plot image must be a .png file", o.plot);
  const cv::Size size = plot::parse_plot_size(o.plot_size, "--plot-size");

  const study::LensInspection inspection = study::inspect_lens({o.lens, o.wavelength_nm, o.field_deg});
  if (!o.plot.empty()) {
    const plot::Figure figure =
        study::lens_layout_figure(inspection.lens, inspection.wavelength_m, inspection.field_edge_rad);
    plot::write_figure_png(o.plot, figure, size);
    log_info("lens layout written to {}", o.plot);
  }
  if (o.json) {
    nlohmann::json j = study::lens_inspection_json(inspection);
    if (!o.plot.empty()) j["plot"] = o.plot;
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("{}", study::lens_inspection_text(inspection));
  if (!o.plot.empty()) fmt::print("lens layout: {}\n", o.plot);
}

void add_optics_command(CLI::App& parent, const GlobalOptions& /*global*/) {
  auto* optics = parent.add_subcommand("optics", "Lens prescriptions: read and analyse lens files");
  optics->require_subcommand(1);

  auto o = std::make_shared<OpticsInspectOptions>();
  auto* cmd = optics->add_subcommand(
      "inspect", "Read a lens file (TOML or Zemax .zmx) and report EFL, BFL, pupil, F/#, spot, field mapping, ghosts");
  cmd->add_option("LENS", o->lens, "Lens file: .toml (CLI.md \"Lens files\") or Zemax .zmx (UTF-8 or UTF-16)");
  cmd->add_option("--scenario", o->scenario,
                  "Scenario file with optics.model = \"lens\": inspect its lens_file at its optics.wavelength_nm");
  cmd->add_option("--wavelength-nm", o->wavelength_nm,
                  "Wavelength, nm (default: the file's primary wavelength: a .zmx PWAV, a TOML wavelength_nm, else 550)");
  cmd->add_option("--field-deg", o->field_deg,
                  fmt::format("Field edge, deg, for the field mapping, vignetting and the plot's off-axis fan "
                              "(default: the largest angle field of a .zmx, else {})",
                              study::kDefaultInspectFieldDeg));
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->add_option("--plot", o->plot,
                  "Draw the lens layout to FILE.png: meridional section, surface profiles, on-axis and field-edge ray fans");
  cmd->add_option("--plot-size", o->plot_size, "--plot image size WxH in pixels")->capture_default_str();
  cmd->footer(
      "JSON keys: lens, name, wavelength_nm, efl_mm, bfl_mm, epd_mm, f_number, total_track_mm, spot_rms_um (on-axis\n"
      "collimated real rays filling the entrance pupil, at the paraxial image plane), spot_rms_best_focus_um,\n"
      "best_focus_shift_mm (best-focus plane minus paraxial image plane), field (angle_deg, chief_ray_height_mm,\n"
      "paraxial_height_mm = EFL tan θ, distortion_pct), vignetting_at_field_edge, ghosts (surfaces [i, j],\n"
      "focus_from_image_mm; surface N+1 is the detector), surfaces (radius_mm, null for a plane; conic, thickness_mm,\n"
      "material, index, semi_diameter_mm).");
  cmd->callback([o] { run_optics_inspect(*o); });
}

const CommandRegistration reg{"optics", 35, &add_optics_command};

}  // namespace
}  // namespace stray::app
