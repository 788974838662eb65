#include "sensor/pmt_budget.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "geometry/focal_mask.h"
#include "sensor/photometry.h"

namespace stray::sensor {
namespace {
constexpr double kDeg2 = kDegToRad * kDegToRad;
}

const std::vector<Key<StarmapperInputs>>& starmapper_keys() {
  using S = StarmapperInputs;
  constexpr double big = 1e300;
  static const std::vector<Key<S>> keys{
      {"aperture_mm", "mm", "aperture diameter D", &S::aperture_m, 1e-3},
      {"optical_efficiency", "1", "optical efficiency beta (optics, filter)", &S::optical_efficiency, 1, 0, false, 1},
      {"star_magnitude", "mag", "magnitude m_r of the star", &S::star_magnitude, 1, -30, false, 30},
      {"reference_magnitude", "mag", "magnitude at which the reference irradiance is given", &S::reference_magnitude, 1, -30, false, 30},
      {"reference_irradiance_w_cm2", "W/cm2", "effective irradiance of the reference-magnitude star", &S::reference_irradiance_w_m2, 1e4},
      {"luminous_efficacy_lm_w", "lm/W", "K", &S::luminous_efficacy_lm_w, 1},
      {"luminous_factor", "1", "F_s, effective luminous factor of the star spectrum", &S::luminous_factor, 1, 0, false, 1},
      {"cathode_sensitivity_ua_lm", "uA/lm", "photocathode luminous sensitivity rho_k", &S::cathode_sensitivity_a_lm, 1e-6},
      {"bandwidth_hz", "Hz", "electronic bandwidth delta f", &S::bandwidth_hz, 1},
      {"background_star_irradiance_w_cm2", "W/cm2", "irradiance I_10 of one tenth-magnitude star", &S::background_star_irradiance_w_m2, 1e4, 0, true, big},
      {"background_stars_per_deg2", "1/deg2", "sky background in tenth-magnitude stars per square degree", &S::background_stars_per_sr, 1 / kDeg2, 0, true, big},
      {"slit_solid_angle_deg2", "deg2", "B, sky solid angle of the slit's transmitting area", &S::slit_solid_angle_sr, kDeg2},
      {"dark_current_a", "A", "cathode dark current I_t", &S::dark_current_a, 1, 0, true, big},
      {"excess_noise_factor", "1", "photomultiplier excess-noise factor (1: docs/model.md formula)", &S::excess_noise_factor, 1, 1, true, big},
      {"band_width_deg", "deg", "eta, scan band width = slit length", &S::band_width_rad, kDegToRad, 0, false, 60},
      {"slit_spacing_deg", "deg", "a, spacing of the straight slits", &S::slit_spacing_rad, kDegToRad, 0, false, 60},
      {"focal_length_mm", "mm", "focal length (project choice: f/1.8)", &S::focal_length_m, 1e-3},
      {"spin_rate_deg_s", "deg/s", "spin rate omega (project choice: 20 min period)", &S::spin_rate_rad_s, kDegToRad},
  };
  return keys;
}

void set_starmapper_assignment(StarmapperInputs& in, const std::string& a) {
  const auto [key, value] = split_assignment(a);
  if (!set_key(starmapper_keys(), in, key, value))
    throw_input_error("--set: unknown key '{}' (see --help for the list)", key);
}

std::string starmapper_keys_help() {
  return "Keys for --set KEY=VALUE [unit] (defaults: design case of docs/model.md 4):\n" +
         keys_help(starmapper_keys(), StarmapperInputs{});
}

double cathode_current_a(const StarmapperInputs& in, double power_w) {
  return power_w * in.optical_efficiency * in.luminous_efficacy_lm_w * in.luminous_factor * in.cathode_sensitivity_a_lm;
}

double star_current_a(const StarmapperInputs& in, double magnitude) {
  const double area = kPi * in.aperture_m * in.aperture_m / 4;
  return cathode_current_a(in, area * irradiance_from_magnitude(magnitude, in.reference_magnitude, in.reference_irradiance_w_m2));
}

PmtBudget pmt_budget(const StarmapperInputs& in, double stray_power_w) {
  if (!(stray_power_w >= 0 && std::isfinite(stray_power_w)))
    throw_input_error("stray power must be finite and non-negative (got {} W)", stray_power_w);
  PmtBudget b;
  const double area = kPi * in.aperture_m * in.aperture_m / 4;
  b.star_irradiance_w_m2 = irradiance_from_magnitude(in.star_magnitude, in.reference_magnitude, in.reference_irradiance_w_m2);
  b.amperes_per_watt = cathode_current_a(in, 1.0);
  b.signal_a = cathode_current_a(in, area * b.star_irradiance_w_m2);
  b.background_stars = in.background_stars_per_sr * in.slit_solid_angle_sr;
  b.background_a = cathode_current_a(in, area * b.background_stars * in.background_star_irradiance_w_m2);
  b.dark_a = in.dark_current_a;
  b.stray_a = cathode_current_a(in, stray_power_w);
  const double c = 2 * kElementaryCharge_C * in.bandwidth_hz * in.excess_noise_factor;
  b.shot_signal_a = std::sqrt(c * b.signal_a);
  b.shot_background_a = std::sqrt(c * b.background_a);
  b.shot_dark_a = std::sqrt(c * b.dark_a);
  b.shot_stray_a = std::sqrt(c * b.stray_a);
  b.noise_a = std::sqrt(c * (b.signal_a + b.background_a + b.dark_a + b.stray_a));
  b.snr = b.signal_a / b.noise_a;
  return b;
}

double slit_area_m2(const StarmapperInputs& in) {
  const geometry::NSlitShape shape{in.band_width_rad, in.slit_spacing_rad,
                                   geometry::nslit_width_from_solid_angle(in.slit_solid_angle_sr, in.band_width_rad,
                                                                          in.slit_spacing_rad)};
  return geometry::FocalMask::nslit(shape, in.focal_length_m).area_m2();
}

}  // namespace stray::sensor
