#pragma once
// Imaging star tracker (pixel array), the second detector model of docs/model.md §4.
//
//   star electrons   S = (πD²/4) · β · I_m · t · QE · λ_eff/(h c)      (I_m as for the PMT)
//   stray electrons  b = E_focal · p² · β · t · QE · λ_eff/(h c)      per pixel per exposure
//   dark electrons   d = i_d · t per pixel;  read noise σ_r per pixel
//   spot window      n_pix = max(1, π (r_spot/p)²) pixels around the centroid
//   S/N = S / sqrt(F·S + n_pix (b + d + σ_r²)),  detected when S/N ≥ threshold.
// Like the PMT's stray conversion, E_focal (a lossless ideal-lens trace) meets the optics'
// efficiency β. Photons are counted at one effective wavelength λ_eff (default 550 nm, V band).
#include <string>
#include <vector>

#include "sensor/input_keys.h"

namespace stray::sensor {

struct ArrayInputs {
  double aperture_m = 0.056;
  double optical_efficiency = 0.34;
  double star_magnitude = 3.5;
  double reference_magnitude = 3.5;
  double reference_irradiance_w_m2 = 1.25e-10;
  double pixel_pitch_m = 15e-6;
  double quantum_efficiency = 0.6;
  double exposure_s = 0.1;
  double dark_e_per_s = 20.0;
  double read_noise_e = 15.0;
  double spot_radius_m = 15e-6;
  double effective_wavelength_m = 550e-9;
  double excess_noise_factor = 1.0;
};

const std::vector<Key<ArrayInputs>>& array_keys();
// "KEY=VALUE"; returns false when the key is not an array key.
bool set_array_assignment(ArrayInputs& in, const std::string& assignment);
std::string array_keys_help();

struct ArrayBudget {
  double star_electrons = 0, stray_electrons_per_pixel = 0, dark_electrons_per_pixel = 0;
  double read_noise_e = 0, spot_pixels = 0, noise_electrons = 0, snr = 0;
  double stray_power_per_pixel_w = 0;
};

ArrayBudget array_budget(const ArrayInputs& in, double stray_irradiance_w_m2);
// Magnitude whose S/N equals k (same background).
double array_limiting_magnitude(const ArrayInputs& in, double stray_irradiance_w_m2, double k);

}  // namespace stray::sensor
