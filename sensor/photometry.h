#pragma once
// Photometry of stars for the starmapper (docs/model.md §4): magnitudes ↔ irradiance, black-body
// stellar spectra by spectral class, the CIE photopic V(λ), a typical photocathode response, the
// effective luminous factor F_s, the eye-matched filter and the colour ratio α.
//
// Sources:
//  - CIE 1924 photopic luminous efficiency V(λ) (identical to the CIE 1931 2° ȳ), 380–780 nm at
//    5 nm, standard published values.
//  - Effective temperatures of main-sequence (luminosity class V) stars by spectral class after
//    A. N. Cox (ed.), Allen's Astrophysical Quantities, 4th ed. (2000), Table 15.7: A0 9520 K,
//    K0 5250 K, …
//  - Photocathode: S-20 (trialkali Na2KSb:Cs, lime-glass window) relative radiant sensitivity, the
//    typical shape published in the photomultiplier handbooks (RCA/Burle Photomultiplier Handbook;
//    Hamamatsu "Photomultiplier Tubes: Basics and Applications"): peak near 420 nm, half-maximum
//    near 570 nm, cut-off near 850 nm. The 20 nm table here is a typical curve entered to about
//    ±10 % of the peak, not a measured data sheet.
#include <functional>
#include <string>
#include <vector>

namespace stray::sensor {

// I_m = I_ref · 10^(−0.4 (m − m_ref)) and its inverse.
double irradiance_from_magnitude(double magnitude, double reference_magnitude, double reference_irradiance_w_m2);
double magnitude_from_irradiance(double irradiance_w_m2, double reference_magnitude, double reference_irradiance_w_m2);

// Planck spectral radiance B_λ(T) [W m⁻² sr⁻¹ m⁻¹].
double planck_radiance(double wavelength_m, double temperature_k);

struct SpectralClass {
  const char* name;
  double temperature_k;
};
const std::vector<SpectralClass>& spectral_classes();
// Temperature of a class name ("A0", "K0", …); InputError naming the class when unknown.
double spectral_class_temperature_k(const std::string& name);

// A spectral curve sampled on the common wavelength grid (300–900 nm, 1 nm).
class Spectrum {
 public:
  static const std::vector<double>& grid_m();
  Spectrum() : values_(grid_m().size(), 0.0) {}
  static Spectrum from_function(const std::function<double(double wavelength_m)>& f);
  // Linear interpolation of a table (wavelengths in nm, zero outside it).
  static Spectrum from_table_nm(const std::vector<double>& wavelength_nm, const std::vector<double>& value);
  static Spectrum black_body(double temperature_k);
  static Spectrum constant(double value);
  const std::vector<double>& values() const { return values_; }
  double operator[](std::size_t i) const { return values_[i]; }
  Spectrum operator*(const Spectrum& o) const;
  double integral() const;  // ∫ value dλ over the grid, λ in metres (trapezoid)
  double max() const;

 private:
  std::vector<double> values_;
};

Spectrum photopic_v();           // CIE 1924 V(λ), peak 1 at 555 nm
Spectrum s20_photocathode();     // relative radiant sensitivity, peak 1

// Eye-matched filter R_f = R_e / (R_0 · R_pm), scaled to peak transmission 1; zero where the
// optics or photocathode does not respond.
Spectrum eye_matched_filter(const Spectrum& eye, const Spectrum& optics, const Spectrum& photocathode);

// α = [∫W_j R_s / ∫W_i R_s] · [∫W_i R_e / ∫W_j R_e]  (docs/model.md §4).
double colour_ratio(const Spectrum& star_i, const Spectrum& star_j, const Spectrum& system, const Spectrum& eye);

// F_s = ∫W V dλ / ∫W dλ over [lo, hi]: luminous fraction of a star's power in that band.
double luminous_factor(const Spectrum& star, double band_lo_m, double band_hi_m);

}  // namespace stray::sensor
