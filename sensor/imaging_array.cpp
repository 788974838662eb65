#include "sensor/imaging_array.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "sensor/photometry.h"

namespace stray::sensor {
namespace {
constexpr double kPlanckJs = 6.62607015e-34, kLightMs = 299792458.0;

double electrons_per_joule(const ArrayInputs& in) {
  return in.quantum_efficiency * in.effective_wavelength_m / (kPlanckJs * kLightMs);
}
}  // namespace

const std::vector<Key<ArrayInputs>>& array_keys() {
  using A = ArrayInputs;
  constexpr double big = 1e300;
  static const std::vector<Key<A>> keys{
      {"array_aperture_mm", "mm", "aperture diameter", &A::aperture_m, 1e-3},
      {"array_optical_efficiency", "1", "optical efficiency", &A::optical_efficiency, 1, 0, false, 1},
      {"array_star_magnitude", "mag", "magnitude of the star", &A::star_magnitude, 1, -30, false, 30},
      {"array_reference_magnitude", "mag", "magnitude of the reference irradiance", &A::reference_magnitude, 1, -30, false, 30},
      {"array_reference_irradiance_w_cm2", "W/cm2", "irradiance of the reference-magnitude star", &A::reference_irradiance_w_m2, 1e4},
      {"pixel_pitch_um", "um", "pixel pitch", &A::pixel_pitch_m, 1e-6},
      {"quantum_efficiency", "1", "detector quantum efficiency", &A::quantum_efficiency, 1, 0, false, 1},
      {"exposure_s", "s", "exposure time", &A::exposure_s, 1},
      {"dark_e_per_s", "e/s", "dark current per pixel", &A::dark_e_per_s, 1, 0, true, big},
      {"read_noise_e", "e", "read noise per pixel (rms)", &A::read_noise_e, 1, 0, true, big},
      {"spot_radius_um", "um", "star spot radius on the focal plane", &A::spot_radius_m, 1e-6},
      {"effective_wavelength_nm", "nm", "wavelength at which photons are counted", &A::effective_wavelength_m, 1e-9},
      {"array_excess_noise_factor", "1", "signal excess-noise factor", &A::excess_noise_factor, 1, 1, true, big},
  };
  return keys;
}

bool set_array_assignment(ArrayInputs& in, const std::string& a) {
  const auto [key, value] = split_assignment(a);
  return set_key(array_keys(), in, key, value);
}

std::string array_keys_help() { return "Imaging-array keys (--detector array):\n" + keys_help(array_keys(), ArrayInputs{}); }

ArrayBudget array_budget(const ArrayInputs& in, double e_focal) {
  ArrayBudget b;
  const double area = kPi * in.aperture_m * in.aperture_m / 4;
  const double star_w = area * in.optical_efficiency *
                        irradiance_from_magnitude(in.star_magnitude, in.reference_magnitude, in.reference_irradiance_w_m2);
  b.star_electrons = star_w * in.exposure_s * electrons_per_joule(in);
  b.stray_power_per_pixel_w = e_focal * in.pixel_pitch_m * in.pixel_pitch_m * in.optical_efficiency;
  b.stray_electrons_per_pixel = b.stray_power_per_pixel_w * in.exposure_s * electrons_per_joule(in);
  b.dark_electrons_per_pixel = in.dark_e_per_s * in.exposure_s;
  b.read_noise_e = in.read_noise_e;
  const double ratio = in.spot_radius_m / in.pixel_pitch_m;
  b.spot_pixels = std::max(1.0, kPi * ratio * ratio);
  const double per_pixel = b.stray_electrons_per_pixel + b.dark_electrons_per_pixel + in.read_noise_e * in.read_noise_e;
  b.noise_electrons = std::sqrt(in.excess_noise_factor * b.star_electrons + b.spot_pixels * per_pixel);
  b.snr = b.star_electrons / b.noise_electrons;
  return b;
}

double array_limiting_magnitude(const ArrayInputs& in, double e_focal, double k) {
  const ArrayBudget b = array_budget(in, e_focal);
  const double n = b.spot_pixels * (b.stray_electrons_per_pixel + b.dark_electrons_per_pixel + in.read_noise_e * in.read_noise_e);
  const double f = in.excess_noise_factor;
  // S² = k² (F S + n)  ⇒  S = (k² F + sqrt(k⁴F² + 4k² n)) / 2.
  const double s = 0.5 * (k * k * f + std::sqrt(k * k * k * k * f * f + 4 * k * k * n));
  return in.star_magnitude - 2.5 * std::log10(s / b.star_electrons);
}

}  // namespace stray::sensor
