#pragma once
// Photomultiplier signal and noise budget of the starmapper (docs/model.md §4).
//
//   I = (π D²/4) · β · I_m · K · F_s · ρ_k                  star signal current
//   I_bg = same conversion of n_bg · B · I_10               sky: 200 tenth-magnitude stars / deg²
//   I_stray = P_stray · β · K · F_s · ρ_k                   stray light as a current
//   i_x = sqrt(2 e I_x Δf · F_excess) for x = signal, background, dark, stray
//   i = sqrt(Σ i_x²),  S/N = I / i
//
// Stray conversion: P_stray is the focal-plane irradiance (from a lossless ideal-lens trace) times
// the slit's transmitting area, i.e. power that entered the aperture; it meets the same optical
// efficiency β (transmission, filter) and, per docs/model.md, the same luminous conversion K·F_s·ρ_k as
// the star's power (πD²/4)·I_m.
//
// Inputs are a key table (Mitsuba style): every key has a unit, a default (the design case of
// docs/model.md §4 plus the project's stated choices for focal length and spin rate) and a one-line
// description, and can be set by name (`--set KEY=VALUE`).
#include <string>
#include <vector>

#include "sensor/input_keys.h"

namespace stray::sensor {

inline constexpr double kElementaryCharge_C = 1.602176634e-19;

struct StarmapperInputs {
  double aperture_m = 0.056;                         // D
  double optical_efficiency = 0.34;                  // β
  double star_magnitude = 3.5;                       // m_r
  double reference_magnitude = 3.5;                  // magnitude of the reference irradiance
  double reference_irradiance_w_m2 = 1.25e-10;       // I_3.5 = 1.25e-14 W/cm²
  double luminous_efficacy_lm_w = 680.0;             // K
  double luminous_factor = 0.7175;                   // F_s
  double cathode_sensitivity_a_lm = 116e-6;          // ρ_k
  double bandwidth_hz = 10.0;                        // Δf
  double background_star_irradiance_w_m2 = 3.22e-13; // I_10 = 3.22e-17 W/cm²
  double background_stars_per_sr = 200.0 / (3.0461741978670857e-4);  // 200 per deg²
  double slit_solid_angle_sr = 0.54 * 3.0461741978670857e-4;        // B
  double dark_current_a = 1.28e-14;                  // I_t
  double excess_noise_factor = 1.0;                  // PMT gain-noise factor (variance multiplier)
  double band_width_rad = 0.10471975511965977;       // η = 6°
  double slit_spacing_rad = 0.05235987755982988;     // a = 3°
  double focal_length_m = 0.1;                       // project choice (f/1.8 for D = 56 mm)
  double spin_rate_rad_s = 0.005235987755982988;     // project choice: 0.3°/s (20 min period)
};

const std::vector<Key<StarmapperInputs>>& starmapper_keys();
// "KEY=VALUE" in the key's unit; InputError naming the key when unknown or out of range.
void set_starmapper_assignment(StarmapperInputs& in, const std::string& assignment);
// --help text: one line per key with unit and default.
std::string starmapper_keys_help();

struct PmtBudget {
  double star_irradiance_w_m2 = 0;
  double amperes_per_watt = 0;          // β K F_s ρ_k
  double signal_a = 0, background_a = 0, dark_a = 0, stray_a = 0;
  double background_stars = 0;          // tenth-magnitude stars in B
  double shot_signal_a = 0, shot_background_a = 0, shot_dark_a = 0, shot_stray_a = 0;
  double noise_a = 0, snr = 0;
};

// Cathode current of power P [W] collected by the aperture.
double cathode_current_a(const StarmapperInputs& in, double power_w);
// Current of a star of magnitude m.
double star_current_a(const StarmapperInputs& in, double magnitude);
PmtBudget pmt_budget(const StarmapperInputs& in, double stray_power_w);
// Transmitting area of the N-slit at the focal plane [m²] (geometry::FocalMask::nslit).
double slit_area_m2(const StarmapperInputs& in);

}  // namespace stray::sensor
