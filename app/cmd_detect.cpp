// stray detect: the detection verdict of the design star against a stray-light irradiance
// (docs/model.md §4 "Detection against stray light"), for the photomultiplier starmapper or an
// imaging star tracker. With --scenario the detector (type, keys, threshold) is the scenario's and
// the irradiance is the scenario's worst focal-plane stray irradiance: the chain of `stray run`
// (study/chain.h: PST curves → Earth albedo + Sun at the focal plane over every albedo case →
// the orbit sweep) and the maximum of albedo + Sun focal irradiance over the cases and the orbit
// samples (the same numbers `stray run` gives its verdicts for; the lowest margin is there).
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "core/error.h"
#include "core/log.h"
#include "sensor/detection.h"
#include "sensor/imaging_array.h"
#include "sensor/pmt_budget.h"
#include "study/chain.h"
#include "study/detection_json.h"
#include "study/run_setup.h"
#include "study/scenario.h"

namespace stray::app {
namespace {

using nlohmann::json;
using namespace stray::sensor;

struct DetectOptions {
  std::optional<std::string> scenario;
  std::optional<double> stray_w_m2;
  std::string detector = "pmt";
  std::vector<std::string> sets;
  double threshold = DetectionSettings{}.snr_threshold;
  double hv_cut_current_a = DetectionSettings{}.hv_cut_cathode_current_a;
  bool json = false, quick = false;
};

// The scenario's worst focal-plane stray irradiance (Earth albedo + Sun) over its albedo cases and
// its orbit, and where it occurs.
struct WorstStray {
  double total_w_m2 = -1, albedo_w_m2 = 0, sun_w_m2 = 0, albedo_err_w_m2 = 0;
  std::string where;
  json detail;
};

WorstStray worst_focal_stray(const study::RunSetup& setup) {
  const study::ChainResult chain = study::run_chain(setup, [](int i, int n, const std::string& name) {
    log_info("detect: scenario stage {}/{}: {}", i, n, name);
  });
  WorstStray w;
  for (const auto& c : chain.cases) {
    const double e = c.focal.irradiance_w_m2 + c.sun_focal.irradiance_w_m2;
    if (e > w.total_w_m2) {
      w = {e, c.focal.irradiance_w_m2, c.sun_focal.irradiance_w_m2, c.focal.error_w_m2,
           fmt::format("albedo case H = {} km, phi = {} deg", c.altitude_km, c.elevation_deg),
           json{{"kind", "albedo"}, {"altitude_km", c.altitude_km}, {"elevation_deg", c.elevation_deg}}};
    }
  }
  for (const auto& o : chain.orbit) {
    const double e = o.focal_max_w_m2 + o.sun_focal_w_m2;
    if (e > w.total_w_m2) {
      w = {e, o.focal_max_w_m2, o.sun_focal_w_m2, o.focal_err_w_m2, fmt::format("orbit t = {:.0f} s", o.time_s),
           json{{"kind", "orbit"}, {"time_s", o.time_s}, {"altitude_km", setup.orbit.orbit.altitude_m / 1e3}}};
    }
  }
  if (w.total_w_m2 <= 0) {  // no case is worse than another
    w.where = fmt::format("none: zero in all {} albedo case(s) and {} orbit sample(s)", chain.cases.size(), chain.orbit.size());
    w.detail = json{{"kind", "none"}};
    std::size_t scattered = 0;
    for (const auto& p : chain.pst_focal.points) scattered += p.scattered.mean > 0;
    if (scattered == 0)
      log_warn("detect: the focal PST has no scattered part at any angle ({} paths): the detector mask sees no "
               "baffle surface through the ideal lens (see the stray run report)", chain.pst_focal.paths_per_angle);
  }
  return w;
}

void run_detect(const DetectOptions& o, const std::function<bool(const char*)>& given, const GlobalOptions& global) {
  if (!o.scenario && !o.stray_w_m2)
    throw_input_error("detect: give --stray-w-m2 E (focal-plane stray irradiance in W/m2) or --scenario FILE");
  if (o.stray_w_m2 && !(*o.stray_w_m2 >= 0 && std::isfinite(*o.stray_w_m2)))
    throw_input_error("--stray-w-m2: must be finite and >= 0 (got {})", *o.stray_w_m2);
  if (o.quick && !o.scenario) throw_input_error("--quick: only applies with --scenario");
  // The detector: the scenario's (type, keys, threshold, HV cut), or the flags' defaults; an
  // explicit flag wins.
  std::optional<study::RunSetup> setup;
  std::string detector = o.detector;
  double threshold = o.threshold, hv_cut_current_a = o.hv_cut_current_a;
  StarmapperInputs pmt;
  ArrayInputs arr;
  if (o.scenario) {
    setup = study::setup_run(study::Scenario::load(*o.scenario), o.quick, global.seed);
    if (!given("--detector")) detector = setup->detector;
    if (!given("--threshold")) threshold = setup->detection.snr_threshold;
    if (!given("--hv-cut-current-a")) hv_cut_current_a = setup->detection.hv_cut_cathode_current_a;
    pmt = setup->pmt;
    arr = setup->array;
    if (detector == "pmt" && setup->scenario.string("focal_plane.mask") != "nslit")
      log_warn("--detector pmt: the scenario's focal plane has no N-slit (mask \"{}\"); the photomultiplier budget "
               "uses the default slit", setup->scenario.string("focal_plane.mask"));
  }
  if (!(threshold > 0 && std::isfinite(threshold))) throw_input_error("--threshold: S/N threshold must be positive (got {})", threshold);
  if (!(hv_cut_current_a > 0)) throw_input_error("--hv-cut-current-a: must be positive (got {})", hv_cut_current_a);
  for (const auto& s : o.sets) {
    const auto [key, value] = split_assignment(s);
    if (set_key(starmapper_keys(), pmt, key, value)) continue;
    if (set_key(array_keys(), arr, key, value)) continue;
    throw_input_error("--set: unknown key '{}' (see --help for the list)", key);
  }
  // The irradiance: --stray-w-m2 when given (also with --scenario), else the scenario's worst.
  WorstStray worst;
  if (o.stray_w_m2) {
    worst.total_w_m2 = *o.stray_w_m2;
    worst.where = "--stray-w-m2";
  } else {
    worst = worst_focal_stray(*setup);
  }
  const double e = worst.total_w_m2;
  json j;
  if (detector == "pmt") {
    const study::PmtDetectionReport report = study::pmt_detection_report(pmt, {threshold, hv_cut_current_a}, e);
    const PmtDetection& d = report.detection;
    j = report.json;
    if (!o.json) {
      fmt::print("Photomultiplier starmapper, star m = {:.2f}, focal stray irradiance {:.4e} W/m2\n", pmt.star_magnitude, e);
      fmt::print("  stray power {:.4e} W through the slit ({:.4e} m2) -> stray current {:.4e} A\n", d.stray_power_w,
                 d.slit_area_m2, d.budget.stray_a);
      fmt::print("  S/N {:.3f} vs threshold {:.3g} (false pulses {:.2e} /s): {}; margin x{:.3f}, limiting magnitude {:.3f} ({:+.3f} mag)\n",
                 d.snr, d.threshold, d.false_pulse_rate_hz, d.detected ? "DETECTED" : "NOT DETECTED", d.margin,
                 d.limiting_magnitude, d.margin_mag);
      if (d.hv_cut)
        fmt::print("  HIGH-VOLTAGE CUT: stray cathode current {:.3e} A exceeds {:.3e} A\n", d.budget.stray_a, hv_cut_current_a);
    }
  } else {
    const study::ArrayDetectionReport report = study::array_detection_report(arr, threshold, e);
    const ArrayBudget& b = report.budget;
    const bool detected = report.detected;
    const double lim = report.limiting_magnitude;
    j = report.json;
    if (!o.json) {
      fmt::print("Imaging star tracker, star m = {:.2f}, focal stray irradiance {:.4e} W/m2\n", arr.star_magnitude, e);
      fmt::print("  star {:.4e} e, stray {:.4e} e/pixel ({:.4e} W/pixel), dark {:.4e} e/pixel, read {:.3g} e, spot {:.2f} pixels\n",
                 b.star_electrons, b.stray_electrons_per_pixel, b.stray_power_per_pixel_w, b.dark_electrons_per_pixel,
                 b.read_noise_e, b.spot_pixels);
      fmt::print("  S/N {:.3f} vs threshold {:.3g}: {}; limiting magnitude {:.3f}\n", b.snr, threshold,
                 detected ? "DETECTED" : "NOT DETECTED", lim);
    }
  }
  if (o.scenario) {
    j["scenario"] = *o.scenario;
    j["worst_case"] = worst.where;
    if (!o.stray_w_m2) {
      j["worst_case_detail"] = worst.detail;
      j["stray_albedo_w_m2"] = worst.albedo_w_m2;
      j["stray_albedo_err_w_m2"] = worst.albedo_err_w_m2;
      j["stray_sun_w_m2"] = worst.sun_w_m2;
    }
    if (!o.json)
      fmt::print("  scenario {}: {}\n", *o.scenario,
                 o.stray_w_m2 ? std::string("irradiance from --stray-w-m2, detector from the scenario")
                              : fmt::format("worst focal stray irradiance {:.4e} W/m2 (albedo {:.4e} ± {:.2e}, Sun {:.4e}) at {}",
                                            e, worst.albedo_w_m2, worst.albedo_err_w_m2, worst.sun_w_m2, worst.where));
  }
  if (o.json) std::cout << j.dump(2) << "\n";
}

void add_detect_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand(
      "detect",
      "Detection verdict of the design star against focal-plane stray irradiance.\n"
      "--stray-w-m2 E: that irradiance, the detector from the flags.\n"
      "--scenario FILE: the scenario's detector ([detector] type, keys, snr_threshold, hv_cut_current_a; aperture,\n"
      "focal length and slit from [optics]/[focal_plane]) against the scenario's WORST focal-plane stray irradiance:\n"
      "the `stray run` chain (PST curves, Earth albedo + Sun through the focal PST for every albedo case, the orbit\n"
      "sweep) and the maximum of albedo + Sun over the cases and the orbit samples; JSON adds stray_irradiance_w_m2,\n"
      "worst_case (where it occurs), worst_case_detail, stray_albedo_w_m2 (± stray_albedo_err_w_m2), stray_sun_w_m2\n"
      "and scenario. --scenario with --stray-w-m2 E: E against the scenario's detector (no trace). --detector,\n"
      "--threshold, --hv-cut-current-a and --set given explicitly override the scenario.");
  auto o = std::make_shared<DetectOptions>();
  cmd->add_option("--scenario", o->scenario, "Scenario file (TOML): its detector and its worst focal stray irradiance");
  cmd->add_option("--stray-w-m2", o->stray_w_m2, "Stray irradiance at the focal plane [W/m2]");
  cmd->add_option("--detector", o->detector, "Detector model (default pmt, or the scenario's detector.type)")
      ->check(CLI::IsMember({"pmt", "array"}))
      ->capture_default_str();
  cmd->add_option("--threshold", o->threshold,
                  "Detection threshold on S/N (default 6: Rice false-pulse rate ~1e-7/s at 10 Hz; or the scenario's)")
      ->capture_default_str();
  cmd->add_option("--hv-cut-current-a", o->hv_cut_current_a,
                  "Stray cathode current above which the PMT high voltage is cut [A] (1e-10 A = 100 uA anode at gain 1e6)")
      ->capture_default_str();
  cmd->add_option("--set", o->sets, "KEY=VALUE design input (keys below), over the scenario's detector keys");
  cmd->add_flag("--quick", o->quick, "--scenario: few paths and coarse grids, as `stray run --quick`");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->footer(starmapper_keys_help() + array_keys_help());
  cmd->callback([o, cmd, &global] { run_detect(*o, [cmd](const char* flag) { return cmd->count(flag) > 0; }, global); });
}

const CommandRegistration reg{"detect", 60, &add_detect_command};

}  // namespace
}  // namespace stray::app
