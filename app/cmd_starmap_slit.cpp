// stray starmap slit: a star crossing the N-slit (sensor/slit_simulation.h) — pulses, threshold
// timing, the recovered band latitude R and spin rate ω, noisy trials; --plot draws the waveform
// (plot/slit_waveform.h), --composite the spot on the mask (plot/slit_crossing.h).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "app/starmap_options.h"
#include "core/error.h"
#include "core/log.h"
#include "core/units.h"
#include "plot/picture_files.h"
#include "plot/presets.h"
#include "plot/slit_crossing.h"
#include "plot/slit_waveform.h"
#include "sensor/band_scan.h"
#include "sensor/detection.h"
#include "sensor/photometry.h"
#include "sensor/pmt_budget.h"
#include "sensor/slit_simulation.h"
#include "sensor/star_catalog.h"
#include "sensor/starmapper.h"

namespace stray::app {
namespace {

using nlohmann::json;
using namespace stray::sensor;
using namespace stray::plot;

struct SlitOptions {
  std::vector<std::string> sets;
  double latitude_deg = 0.0, threshold = 0.5, spot_radius_deg = 0.005, magnitude = 3.5;
  std::optional<double> fixed_threshold_magnitude;
  std::string spot = "uniform", integration = "exact";
  int trials = 200;
  bool no_noise = false;
  std::optional<double> bandwidth_hz;
  double sample_rate_hz = 1000.0, stray_w_m2 = 0.0;
  bool json = false;
  std::string plot, composite, composite_size = "1200x760";
};

void run_slit(const SlitOptions& o, const GlobalOptions& global) {
  StarmapperInputs in = parse_sets(o.sets);
  in.star_magnitude = o.magnitude;
  if (!(o.spot_radius_deg > 0 && o.spot_radius_deg < 1))
    throw_input_error("--spot-radius-deg: must be in (0, 1) deg (got {})", o.spot_radius_deg);
  if (!(std::abs(o.latitude_deg) < rad_to_deg(in.band_width_rad) / 2))
    throw_input_error("--latitude-deg: {} is outside the band (|R| < {} deg)", o.latitude_deg, rad_to_deg(in.band_width_rad) / 2);
  if (o.trials < 0 || o.trials > 100000) throw_input_error("--trials: must be in [0, 100000] (got {})", o.trials);
  if (!(o.stray_w_m2 >= 0 && std::isfinite(o.stray_w_m2)))
    throw_input_error("--stray-w-m2: focal irradiance must be finite and >= 0 (got {})", o.stray_w_m2);
  if (!o.plot.empty() && std::filesystem::path(o.plot).extension() != ".png")
    throw_input_error("--plot {}: a plot image must be a .png file", o.plot);
  if (!o.composite.empty() && std::filesystem::path(o.composite).extension() != ".png")
    throw_input_error("--composite {}: the composite image must be a .png file", o.composite);
  const cv::Size composite_size = plot::parse_plot_size(o.composite_size, "--composite-size");
  if (composite_size.width < 700 || composite_size.height < 450)
    throw_input_error("--composite-size {}: must be at least 700x450", o.composite_size);
  NSlitDesign design;
  design.length_rad = in.band_width_rad;
  design.spacing_rad = in.slit_spacing_rad;
  design.width_rad = geometry::nslit_width_from_solid_angle(in.slit_solid_angle_sr, in.band_width_rad, in.slit_spacing_rad);
  design.focal_length_m = in.focal_length_m;
  const PmtBudget b = pmt_budget(in, o.stray_w_m2 * slit_area_m2(in));

  SlitSimulationConfig c;
  c.design = design;
  c.spin_rate_rad_s = in.spin_rate_rad_s;
  c.latitude_rad = deg_to_rad(o.latitude_deg);
  c.spot_profile = o.spot == "gaussian" ? SpotProfile::gaussian : SpotProfile::uniform;
  c.spot_radius_rad = deg_to_rad(o.spot_radius_deg);
  c.integration = o.integration == "raster" ? SpotIntegration::raster : SpotIntegration::exact;
  c.star_current_a = b.signal_a;
  c.constant_current_a = b.background_a + b.dark_a + b.stray_a;
  c.excess_noise_factor = in.excess_noise_factor;
  c.sample_rate_hz = o.sample_rate_hz;
  c.bandwidth_hz = o.bandwidth_hz ? *o.bandwidth_hz : in.bandwidth_hz;
  if (c.bandwidth_hz < 0) throw_input_error("--bandwidth-hz: must be >= 0 (got {})", c.bandwidth_hz);
  c.threshold_fraction = o.threshold;
  double p_eff = o.threshold;
  if (o.fixed_threshold_magnitude) {
    c.fixed_threshold_a = o.threshold * star_current_a(in, *o.fixed_threshold_magnitude);
    p_eff = c.fixed_threshold_a / b.signal_a;
  }
  SlitSimulation sim(c);
  if (sim.spot_wider_than_slit())
    log_warn("spot diameter {:.4f} deg is not below the slit width {:.4f} deg: the threshold law does not apply",
             2 * o.spot_radius_deg, rad_to_deg(design.width_rad));
  c.noise = false;
  const SlitSimulation clean(c);
  const SlitMeasurement m = clean.measure(global.seed, 0);
  if (!m.ok)
    throw_input_error("slit: the noise-free pulse train did not give three timed pulses (threshold {} of peak)", p_eff);
  const SlitTruth truth = sim.truth();
  const double r_true = c.latitude_rad;
  const double omega = in.spin_rate_rad_s;
  log_info("slit: {} trials of {} samples", o.no_noise ? 0 : o.trials, sim.mean_current_a().size());
  const SlitStatistics st = o.no_noise ? SlitStatistics{} : run_slit_trials(sim, o.trials, global.seed);
  const double drdt1 = latitude_per_t1_rad(design, omega);
  json j{{"t1_s", m.t1_s},
         {"t2_s", m.t2_s},
         {"omega_rad_s", m.omega_rad_s},
         {"latitude_first_order_deg", rad_to_deg(m.latitude_first_order_rad)},
         {"latitude_exact_deg", rad_to_deg(m.latitude_exact_rad)},
         {"latitude_mask_inverse_deg", rad_to_deg(m.latitude_mask_inverse_rad)},
         {"latitude_true_deg", o.latitude_deg},
         {"latitude_first_order_error_deg", rad_to_deg(m.latitude_first_order_rad - r_true)},
         {"latitude_exact_error_deg", rad_to_deg(m.latitude_exact_rad - r_true)},
         {"latitude_mask_inverse_error_deg", rad_to_deg(m.latitude_mask_inverse_rad - r_true)},
         {"bias_deg", rad_to_deg(m.latitude_mask_inverse_rad - r_true)},
         {"bias_predicted_deg", rad_to_deg(sim.predicted_bias_rad(p_eff))},
         {"bias_law_applies", c.bandwidth_hz == 0},  // the law is for the optical pulse (no filter)
         {"threshold_fraction", p_eff},
         {"true_t1_s", truth.t1_s},
         {"true_t2_s", truth.t2_s},
         {"true_omega_rad_s", omega},
         {"omega_error_rad_s", m.omega_rad_s - omega},
         {"spin_period_s", 2 * kPi / omega},
         {"pulse_duration_s", design.width_rad / omega},
         {"min_pulse_duration_s", 1 / (2 * in.bandwidth_hz)},
         {"slit_width_deg", rad_to_deg(design.width_rad)},
         {"spot", o.spot},
         {"spot_radius_deg", o.spot_radius_deg},
         {"magnitude", o.magnitude},
         {"star_current_a", b.signal_a},
         {"constant_current_a", c.constant_current_a},
         {"filter_bandwidth_hz", c.bandwidth_hz},
         {"sample_rate_hz", c.sample_rate_hz},
         {"seed", global.seed}};
  if (!o.no_noise) {
    j["noise"] = {{"trials", st.trials},
                  {"failed", st.failed},
                  {"t1_mean_s", st.t1_mean_s},
                  {"t1_std_s", st.t1_std_s},
                  {"t2_std_s", st.t2_std_s},
                  {"omega_std_rad_s", st.omega_std_rad_s},
                  {"latitude_mean_deg", rad_to_deg(st.mask_inverse_mean_rad)},
                  {"latitude_std_deg", rad_to_deg(st.exact_std_rad)},
                  {"bias_deg", rad_to_deg(st.bias_rad)},
                  {"bias_err_deg", rad_to_deg(st.bias_err_rad)},
                  {"dR_from_dt1_deg", rad_to_deg(drdt1 * st.t1_std_s)}};
  }
  if (!o.plot.empty()) {
    plot::write_figure_png(o.plot, slit_waveform_figure(clean, m, p_eff, {o.magnitude, o.latitude_deg, o.spot_radius_deg, o.spot}));
    log_info("slit: wrote {}", o.plot);
  }
  if (!o.composite.empty()) {
    // The spot at the first straight slit, between it and the diagonal, on the diagonal and on the
    // second straight slit (true centre-line crossings), with the star's power on the focal plane.
    const double t0 = clean.first_crossing_time_s();
    const std::vector<double> times{t0, t0 + truth.t1_s / 2, t0 + truth.t1_s, t0 + truth.t2_s};
    const double spot_power_w = b.star_irradiance_w_m2 * kPi * in.aperture_m * in.aperture_m / 4 * in.optical_efficiency;
    const SlitCrossingComposite comp = slit_crossing_composite(
        clean, times, spot_power_w,
        fmt::format("Star of m {:g} ({} spot r = {:g}°) crossing the N-slit at R = {:g}°, ω = {:.3g}°/s", o.magnitude,
                    o.spot, o.spot_radius_deg, o.latitude_deg, rad_to_deg(omega)),
        composite_size);
    plot::write_png_atomically(o.composite, comp.image);
    j["composite"] = {{"file", o.composite}, {"spot_power_w", spot_power_w}, {"frames", json::array()}};
    for (const auto& fr : comp.frames)
      j["composite"]["frames"].push_back({{"time_s", fr.time_s},
                                          {"x_mm", fr.centre_m.x * kMToMm},
                                          {"y_mm", fr.centre_m.y * kMToMm},
                                          {"transmitted_fraction", fr.transmitted}});
    log_info("slit: wrote {}", o.composite);
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  fmt::print("N-slit crossing simulation: eta {:.3f} deg, a {:.3f} deg, w {:.4f} deg, f {:.1f} mm, omega {:.3f} deg/s\n",
             rad_to_deg(design.length_rad), rad_to_deg(design.spacing_rad), rad_to_deg(design.width_rad),
             design.focal_length_m * 1e3, rad_to_deg(omega));
  fmt::print("  star m = {:.2f} ({:.3e} A), {} spot r = {:.4f} deg, threshold p = {:.4f}, filter {:.3g} Hz\n", o.magnitude,
             b.signal_a, o.spot, o.spot_radius_deg, p_eff, c.bandwidth_hz);
  fmt::print("  t1 = {:.6f} s (true {:.6f}), t2 = {:.6f} s (true {:.6f}), omega = {:.6e} rad/s (true {:.6e})\n", m.t1_s,
             truth.t1_s, m.t2_s, truth.t2_s, m.omega_rad_s, omega);
  fmt::print("  R true {:.6f} deg; first order {:.6f}; exact (MODEL) {:.6f}; mask inverse {:.6f} deg\n", o.latitude_deg,
             rad_to_deg(m.latitude_first_order_rad), rad_to_deg(m.latitude_exact_rad), rad_to_deg(m.latitude_mask_inverse_rad));
  fmt::print("  threshold bias {:.6f} deg (predicted (eta/a) u_p (1/cos xi - 1) = {:.6f} deg{})\n",
             rad_to_deg(m.latitude_mask_inverse_rad - r_true), rad_to_deg(sim.predicted_bias_rad(p_eff)),
             c.bandwidth_hz > 0 ? " for the optical pulse; the filter changes it, see --bandwidth-hz 0" : "");
  if (!o.no_noise)
    fmt::print("  noise, {} trials ({} failed): sigma_t1 {:.3e} s, sigma_R {:.5f} deg, (eta/a) omega sigma_t1 = {:.5f} deg, "
               "mean bias {:.5f} +- {:.5f} deg\n",
               st.trials, st.failed, st.t1_std_s, rad_to_deg(st.exact_std_rad), rad_to_deg(drdt1 * st.t1_std_s),
               rad_to_deg(st.bias_rad), rad_to_deg(st.bias_err_rad));
}

}  // namespace

void add_starmap_slit_command(CLI::App& starmap, const GlobalOptions& global) {
  auto slit = std::make_shared<SlitOptions>();
  auto* c3 = starmap.add_subcommand("slit", "Simulate a star crossing the N-slit: pulses, threshold timing, recovered R and omega");
  c3->add_option("--latitude-deg", slit->latitude_deg, "Band latitude R of the star [deg]")->required();
  c3->add_option("--threshold", slit->threshold, "Timing threshold as a fraction p of each pulse's peak")->capture_default_str();
  c3->add_option("--spot-radius-deg", slit->spot_radius_deg, "Star spot radius r [deg] (Gaussian: 1/e^2 radius)")->capture_default_str();
  c3->add_option("--spot", slit->spot, "Spot profile")->check(CLI::IsMember({"uniform", "gaussian"}))->capture_default_str();
  c3->add_option("--magnitude", slit->magnitude, "Star magnitude")->capture_default_str();
  c3->add_option("--fixed-threshold-magnitude", slit->fixed_threshold_magnitude,
                 "Fixed current threshold: p times the peak of a star of this magnitude");
  c3->add_option("--trials", slit->trials, "Noisy realisations")->capture_default_str();
  c3->add_flag("--no-noise", slit->no_noise, "Skip the noisy trials");
  c3->add_option("--bandwidth-hz", slit->bandwidth_hz, "Boxcar filter bandwidth [Hz] (default: bandwidth_hz key; 0: none)");
  c3->add_option("--sample-rate-hz", slit->sample_rate_hz, "Sampling rate [Hz]")->check(CLI::Range(10.0, 1e6))->capture_default_str();
  c3->add_option("--integration", slit->integration, "Spot-on-mask integration")->check(CLI::IsMember({"exact", "raster"}))->capture_default_str();
  c3->add_option("--stray-w-m2", slit->stray_w_m2, "Stray focal irradiance [W/m2] adding to the constant current");
  c3->add_option("--set", slit->sets, "KEY=VALUE design input (see `starmap snr --help`)");
  c3->add_flag("--json", slit->json, "Print one JSON object");
  c3->add_option("--composite", slit->composite,
                 "Draw FILE.png: the N-slit with the star track and, zoomed, the spot (W/m^2) at the first slit, "
                 "between slits, on the diagonal and on the second slit, with the transmitted fraction");
  c3->add_option("--composite-size", slit->composite_size, "--composite image size WIDTHxHEIGHT")->capture_default_str();
  c3->add_option("--plot", slit->plot,
                 "Draw FILE.png (1000x650): the noise-free photocurrent, the threshold, the edge crossings and the true "
                 "slit crossings");
  c3->callback([slit, &global] { run_slit(*slit, global); });
}

}  // namespace stray::app
