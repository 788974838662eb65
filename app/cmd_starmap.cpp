// stray starmap snr|scan|slit|filter: the spinning-satellite starmapper of docs/model.md §4.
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
#include "sensor/band_scan.h"
#include "sensor/detection.h"
#include "sensor/photometry.h"
#include "sensor/pmt_budget.h"
#include "sensor/star_catalog.h"
#include "sensor/starmapper.h"

namespace stray::app {
namespace {

using nlohmann::json;
using namespace stray::sensor;
using namespace stray::plot;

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
  fmt::print("Starmapper photomultiplier budget (docs/model.md 4), star of magnitude {:.2f}\n", in.star_magnitude);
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
  auto* cmd = parent.add_subcommand("starmap", "Spinning starmapper: S/N budget, catalogue band scan, N-slit simulation, eye-matched filter (docs/model.md 4)");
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

  add_starmap_slit_command(*cmd, global);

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
