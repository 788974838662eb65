// stray starmap snr|scan|slit|filter: the spinning-satellite starmapper of MODEL.md §4.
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
#include "core/log.h"
#include "plot/picture_files.h"
#include "core/error.h"
#include "core/units.h"
#include "sensor/band_scan.h"
#include "sensor/detection.h"
#include "sensor/photometry.h"
#include "plot/presets.h"
#include "plot/slit_crossing.h"
#include "sensor/pmt_budget.h"
#include "sensor/slit_simulation.h"
#include "sensor/star_catalog.h"
#include "sensor/starmapper.h"

namespace stray::app {
namespace {

using nlohmann::json;
using namespace stray::sensor;
using namespace stray::plot;

sensor::StarmapperInputs parse_sets(const std::vector<std::string>& sets) {
  sensor::StarmapperInputs in;
  for (const auto& s : sets) set_starmapper_assignment(in, s);
  return in;
}

json inputs_json(const StarmapperInputs& in) {
  json j;
  for (const auto& k : starmapper_keys()) j[k.key] = in.*(k.field) / k.si_per_unit;
  return j;
}

// ---- snr ------------------------------------------------------------------------------------
struct SnrOptions {
  std::vector<std::string> sets;
  double stray_w_m2 = 0.0;
  bool json = false;
};

void run_snr(const SnrOptions& o) {
  const StarmapperInputs in = parse_sets(o.sets);
  if (!(o.stray_w_m2 >= 0 && std::isfinite(o.stray_w_m2)))
    throw_input_error("--stray-w-m2: focal irradiance must be finite and >= 0 (got {})", o.stray_w_m2);
  const double area = slit_area_m2(in), p_stray = o.stray_w_m2 * area;
  const PmtBudget b = pmt_budget(in, p_stray);
  json j{{"signal_a", b.signal_a},
         {"noise_a", b.noise_a},
         {"snr", b.snr},
         {"background_a", b.background_a},
         {"dark_a", b.dark_a},
         {"stray_a", b.stray_a},
         {"shot_signal_a", b.shot_signal_a},
         {"shot_background_a", b.shot_background_a},
         {"shot_dark_a", b.shot_dark_a},
         {"shot_stray_a", b.shot_stray_a},
         {"background_stars", b.background_stars},
         {"star_irradiance_w_m2", b.star_irradiance_w_m2},
         {"amperes_per_watt", b.amperes_per_watt},
         {"stray_irradiance_w_m2", o.stray_w_m2},
         {"slit_area_m2", area},
         {"stray_power_w", p_stray},
         {"inputs", inputs_json(in)}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  fmt::print("Starmapper photomultiplier budget (MODEL.md 4), star of magnitude {:.2f}\n", in.star_magnitude);
  fmt::print("  star irradiance        {:.4e} W/m2\n", b.star_irradiance_w_m2);
  fmt::print("  conversion b*K*Fs*rho  {:.4e} A/W\n", b.amperes_per_watt);
  fmt::print("  signal current I       {:.4e} A\n", b.signal_a);
  fmt::print("  background current     {:.4e} A   ({:.1f} tenth-magnitude stars in B)\n", b.background_a, b.background_stars);
  fmt::print("  dark current I_t       {:.4e} A\n", b.dark_a);
  fmt::print("  stray current          {:.4e} A   (P_stray {:.4e} W = {:.4e} W/m2 x {:.4e} m2)\n", b.stray_a, p_stray,
             o.stray_w_m2, area);
  fmt::print("  shot noise: signal {:.4e} A, background {:.4e} A, dark {:.4e} A, stray {:.4e} A\n", b.shot_signal_a,
             b.shot_background_a, b.shot_dark_a, b.shot_stray_a);
  fmt::print("  total noise i          {:.4e} A   (excess-noise factor {:.3g}, bandwidth {:.3g} Hz)\n", b.noise_a,
             in.excess_noise_factor, in.bandwidth_hz);
  fmt::print("  S/N                    {:.3f}\n", b.snr);
}

// ---- scan -----------------------------------------------------------------------------------
struct ScanOptions {
  std::string catalog = kXplanetBscPath;
  double vmax = 3.5, band_deg = 6.0, step_deg = 1.0;
  std::optional<double> earth_altitude_km;
  double earth_azimuth_deg = 0.0;
  bool json = false;
};

void run_scan(const ScanOptions& o) {
  if (!std::filesystem::exists(o.catalog))
    throw_input_error("--catalog: '{}' does not exist (install the Debian package xplanet or give a CSV)", o.catalog);
  const auto stars = read_star_catalog(o.catalog);
  BandScanSettings s;
  s.v_max = o.vmax;
  s.band_width_rad = deg_to_rad(o.band_deg);
  s.step_rad = deg_to_rad(o.step_deg);
  if (o.earth_altitude_km) s.earth_altitude_m = *o.earth_altitude_km * kKmToM;
  s.earth_azimuth_rad = deg_to_rad(o.earth_azimuth_deg);
  const BandScanResult r = band_scan(stars, s);
  json hist = json::array();
  for (const auto& [count, n] : r.histogram) hist.push_back({{"stars", count}, {"samples", n}});
  json per = json::array();
  for (const auto& smp : r.samples) {
    json e{{"sun_longitude_deg", rad_to_deg(smp.sun_longitude_rad)}, {"stars", smp.stars}};
    if (s.earth_altitude_m) e["visible"] = smp.visible;
    per.push_back(e);
  }
  json j{{"catalog", o.catalog},
         {"catalog_stars", stars.size()},
         {"vmax", o.vmax},
         {"band_deg", o.band_deg},
         {"step_deg", o.step_deg},
         {"obliquity_deg", rad_to_deg(kObliquityRad)},
         {"stars_brighter", r.stars_brighter},
         {"expected", r.expected},
         {"min", r.min},
         {"mean", r.mean},
         {"max", r.max},
         {"stddev", r.stddev},
         {"poisson_stddev", std::sqrt(r.expected)},
         {"samples", r.samples.size()},
         {"histogram", hist},
         {"per_sample", per}};
  if (s.earth_altitude_m) {
    j["earth_altitude_km"] = *o.earth_altitude_km;
    j["earth_angular_radius_deg"] = rad_to_deg(r.earth_radius_angle_rad);
    j["visible_min"] = r.visible_min;
    j["visible_mean"] = r.visible_mean;
    j["visible_max"] = r.visible_max;
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  fmt::print("Band scan: {} ({} stars), V <= {:.2f}: m = {} stars on the sky\n", o.catalog, stars.size(), o.vmax,
             r.stars_brighter);
  fmt::print("Band {:.3f} deg, spin axis to the Sun, {} Sun positions (step {:.3g} deg, obliquity {:.4f} deg)\n",
             o.band_deg, r.samples.size(), o.step_deg, rad_to_deg(kObliquityRad));
  fmt::print("Stars per revolution: min {}  mean {:.2f}  max {}  (std {:.2f}; uniform sky n = m sin(eta/2) = {:.2f}, Poisson std {:.2f})\n",
             r.min, r.mean, r.max, r.stddev, r.expected, std::sqrt(r.expected));
  if (s.earth_altitude_m)
    fmt::print("Not hidden by the Earth (H = {:.0f} km, disk radius {:.2f} deg): min {}  mean {:.2f}  max {}\n",
               *o.earth_altitude_km, rad_to_deg(r.earth_radius_angle_rad), r.visible_min, r.visible_mean, r.visible_max);
  fmt::print("stars  samples\n");
  for (const auto& [count, n] : r.histogram) fmt::print("{:5d}  {:7d}\n", count, n);
  fmt::print("Sun longitudes L and L+180 deg sweep the same band, so counts come in pairs. The spread is the\n"
             "Poisson scatter of a mean-n count (std sqrt(n)) plus the uneven bright-star density (Milky Way).\n");
}

// ---- slit -----------------------------------------------------------------------------------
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

// `--plot`: the noise-free photocurrent of the crossing (SlitSimulation::mean_current_a, plus the
// boxcar filter when one is set), the timing threshold above the baseline, the leading-edge
// threshold crossings found on that waveform and the true slit centre-line crossings.
Figure slit_plot(const SlitOptions& o, const SlitSimulation& clean, const SlitMeasurement& m, double p_eff) {
  const SlitSimulationConfig& c = clean.config();
  const auto& mean = clean.mean_current_a();
  WaveformPlot plot;
  plot.title = fmt::format("N-slit crossing, m {:g}, R {:g}°: t1 {:.4f} s, t2 {:.4f} s (true {:.4f}, {:.4f})",
                           o.magnitude, o.latitude_deg, m.t1_s, m.t2_s, clean.truth().t1_s, clean.truth().t2_s);
  plot.series_label = fmt::format("mean photocurrent, {} spot r = {:g}° (no noise)", o.spot, o.spot_radius_deg);
  plot.signal_label = "cathode current [A]";
  std::vector<double> s(mean.begin(), mean.end());
  if (c.bandwidth_hz > 0) {  // the same zero-phase boxcar the timing sees
    plot.series_label += fmt::format(", {:g} Hz boxcar", c.bandwidth_hz);
    const auto half = static_cast<std::size_t>(std::max(0L, std::lround(c.sample_rate_hz / (2 * c.bandwidth_hz)) / 2));
    std::vector<double> prefix(mean.size() + 1, 0.0);
    for (std::size_t k = 0; k < mean.size(); ++k) prefix[k + 1] = prefix[k] + mean[k];
    for (std::size_t k = 0; k < mean.size(); ++k) {
      const std::size_t lo = k >= half ? k - half : 0, hi = std::min(mean.size(), k + half + 1);
      s[k] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
    }
  }
  for (std::size_t k = 0; k < s.size(); ++k) plot.time_s.push_back(clean.sample_time_s(k));
  plot.signal = s;
  const double base = c.constant_current_a;
  const double peak = *std::max_element(s.begin(), s.end());
  const double level = base + (c.fixed_threshold_a > 0 ? c.fixed_threshold_a : c.threshold_fraction * (peak - base));
  plot.threshold = level;
  plot.threshold_label = c.fixed_threshold_a > 0 ? fmt::format("fixed threshold (p = {:.3g} of the peak)", p_eff)
                                                 : fmt::format("threshold p = {:g} of the peak above baseline", p_eff);
  // Leading-edge crossings of the drawn level, linearly interpolated (the pulse edges the timing uses).
  int pulse = 0;
  for (std::size_t k = 1; k < s.size() && pulse < 3; ++k)
    if (s[k - 1] < level && s[k] >= level) {
      const double t = plot.time_s[k - 1] + (level - s[k - 1]) / (s[k] - s[k - 1]) / c.sample_rate_hz;
      plot.detected.push_back({t, fmt::format("edge {}", pulse + 1)});
      ++pulse;
    }
  // True centre-line crossings: the first slit is met after the pre-roll plus the clearance of the spot.
  const geometry::FocalMask mask = c.design.mask();
  const double f = c.design.focal_length_m;
  const SpotTransmission spot(mask, {c.spot_profile, f * c.spot_radius_rad}, c.integration);
  const double t0 = (mask.slit_width_m() / 2 + spot.extent_m()) / f / c.spin_rate_rad_s + c.pre_roll_s;
  const SlitTruth truth = clean.truth();
  plot.truth = {{t0, "true t0"}, {t0 + truth.t1_s, "true t0+t1"}, {t0 + truth.t2_s, "true t0+t2"}};
  return waveform_figure(plot);
}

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
    plot::write_figure_png(o.plot, slit_plot(o, clean, m, p_eff));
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

// ---- filter ---------------------------------------------------------------------------------
struct FilterOptions {
  std::string star_i = "A0", star_j = "K0";
  double optics_cut_on_nm = 380.0;
  bool json = false;
};

void run_filter(const FilterOptions& o) {
  const double ti = spectral_class_temperature_k(o.star_i), tj = spectral_class_temperature_k(o.star_j);
  const Spectrum wi = Spectrum::black_body(ti), wj = Spectrum::black_body(tj);
  if (!(o.optics_cut_on_nm >= 300 && o.optics_cut_on_nm <= 600))
    throw_input_error("--optics-cut-on-nm: must be in [300, 600] nm (got {})", o.optics_cut_on_nm);
  const double cut_m = o.optics_cut_on_nm * 1e-9;
  const Spectrum eye = photopic_v(), pm = s20_photocathode();
  const Spectrum optics = Spectrum::from_function([cut_m](double l) { return l >= cut_m ? 1.0 : 0.0; });
  const Spectrum flat = Spectrum::constant(1.0);
  const double a_no_cut = colour_ratio(wi, wj, flat * pm, eye);
  const Spectrum filter = eye_matched_filter(eye, optics, pm);
  const double a_without = colour_ratio(wi, wj, optics * pm, eye);
  const double a_with = colour_ratio(wi, wj, optics * filter * pm, eye);
  const double lo = 380e-9, hi = 780e-9;
  json j{{"alpha_without_filter", a_without},
         {"alpha_with_filter", a_with},
         {"delta_mag_without_filter", -2.5 * std::log10(a_without)},
         {"delta_mag_with_filter", -2.5 * std::log10(a_with)},
         {"star_i", o.star_i},
         {"star_j", o.star_j},
         {"temperature_i_k", ti},
         {"temperature_j_k", tj},
         {"photocathode", "S-20 (typical curve)"},
         {"optics_cut_on_nm", o.optics_cut_on_nm},
         {"alpha_without_filter_no_optics_cut", a_no_cut},
         {"luminous_factor_i", luminous_factor(wi, lo, hi)},
         {"luminous_factor_j", luminous_factor(wj, lo, hi)},
         {"luminous_factor_band_nm", {lo * 1e9, hi * 1e9}}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  fmt::print("Eye-matched filter: stars {} ({:.0f} K) and {} ({:.0f} K) of equal V, black bodies; S-20 photocathode\n",
             o.star_i, ti, o.star_j, tj);
  fmt::print("  optics: transmission 1 above {:.0f} nm, 0 below\n", o.optics_cut_on_nm);
  fmt::print("  alpha without filter {:.4f}  ({:+.3f} mag); with optics transmitting down to 300 nm {:.4f} ({:+.3f} mag)\n",
             a_without, -2.5 * std::log10(a_without), a_no_cut, -2.5 * std::log10(a_no_cut));
  fmt::print("  alpha with filter    {:.6f}  ({:+.6f} mag)\n", a_with, -2.5 * std::log10(a_with));
  fmt::print("  F_s over {:.0f}-{:.0f} nm: {} {:.4f}, {} {:.4f}\n", lo * 1e9, hi * 1e9, o.star_i, luminous_factor(wi, lo, hi),
             o.star_j, luminous_factor(wj, lo, hi));
}

void add_starmap_command(CLI::App& parent, const GlobalOptions& global) {
  auto* cmd = parent.add_subcommand("starmap", "Spinning starmapper: S/N budget, catalogue band scan, N-slit simulation, eye-matched filter (MODEL.md 4)");
  cmd->require_subcommand(1);

  auto snr = std::make_shared<SnrOptions>();
  auto* c1 = cmd->add_subcommand("snr", "Photomultiplier signal and noise budget of the design star");
  c1->add_option("--set", snr->sets, "KEY=VALUE design input (keys below)");
  c1->add_option("--stray-w-m2", snr->stray_w_m2, "Stray irradiance at the focal plane [W/m2] (default 0)");
  c1->add_flag("--json", snr->json, "Print one JSON object");
  c1->footer(starmapper_keys_help());
  c1->callback([snr] { run_snr(*snr); });

  auto scan = std::make_shared<ScanOptions>();
  auto* c2 = cmd->add_subcommand("scan", "Catalogue stars per revolution over a year (spin axis to the Sun)");
  c2->add_option("--catalog", scan->catalog, "Star catalogue: xplanet BSC layout or CSV with RA/Dec/V columns")->capture_default_str();
  c2->add_option("--vmax", scan->vmax, "Faintest magnitude V counted")->capture_default_str();
  c2->add_option("--band-deg", scan->band_deg, "Band width eta [deg]")->capture_default_str();
  c2->add_option("--step-deg", scan->step_deg, "Step of the Sun's ecliptic longitude [deg]")->capture_default_str();
  c2->add_option("--earth-altitude-km", scan->earth_altitude_km, "Also count stars not hidden by the Earth disk at this altitude [km]");
  c2->add_option("--earth-azimuth-deg", scan->earth_azimuth_deg, "Earth centre azimuth in the band plane from ecliptic north [deg]")->capture_default_str();
  c2->add_flag("--json", scan->json, "Print one JSON object");
  c2->callback([scan] { run_scan(*scan); });

  auto slit = std::make_shared<SlitOptions>();
  auto* c3 = cmd->add_subcommand("slit", "Simulate a star crossing the N-slit: pulses, threshold timing, recovered R and omega");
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

  auto filter = std::make_shared<FilterOptions>();
  auto* c4 = cmd->add_subcommand("filter", "Colour ratio alpha of two stars of equal V with and without the eye-matched filter");
  c4->add_option("--star-i", filter->star_i, "Spectral class of star i")->capture_default_str();
  c4->add_option("--star-j", filter->star_j, "Spectral class of star j")->capture_default_str();
  c4->add_option("--optics-cut-on-nm", filter->optics_cut_on_nm,
                 "Optics R_0: transmission 1 above this wavelength, 0 below [nm] (visible objective)")->capture_default_str();
  c4->add_flag("--json", filter->json, "Print one JSON object");
  c4->callback([filter] { run_filter(*filter); });
}

const CommandRegistration reg{"starmap", 50, &add_starmap_command};

}  // namespace
}  // namespace stray::app
