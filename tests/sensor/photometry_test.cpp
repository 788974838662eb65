// Photometry. Expected:
//  - 5 magnitudes are a factor 100 in irradiance; magnitude ↔ irradiance round-trips.
//  - Planck's B_λ peaks at λ_max = b/T (Wien, b = 2.897772e-3 m·K).
//  - the CIE V(λ) table peaks at 1 at 555 nm and integrates to ∫V dλ ≈ 106.86 nm (the standard
//    value for the 5 nm table; ȳ sums to 21.371 × 5 nm).
//  - α = 1 exactly when R_s = R_e (ideal eye-matched filter), for any star pair; without the
//    filter the blue-peaked S-20 sees the cooler star fainter (α < 1 for i hotter than j).
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "sensor/photometry.h"

namespace stray::sensor {
namespace {

TEST(Photometry, Magnitudes) {
  EXPECT_NEAR(irradiance_from_magnitude(6.0, 1.0, 3e-9), 3e-11, 1e-24);
  EXPECT_NEAR(magnitude_from_irradiance(irradiance_from_magnitude(-1.3, 2.2, 7e-10), 2.2, 7e-10), -1.3, 1e-12);
}

TEST(Photometry, WienPeak) {
  for (double t : {4000.0, 6000.0}) {
    const Spectrum s = Spectrum::black_body(t);
    std::size_t imax = 0;
    for (std::size_t i = 0; i < s.values().size(); ++i)
      if (s[i] > s[imax]) imax = i;
    EXPECT_NEAR(Spectrum::grid_m()[imax], 2.897772e-3 / t, 1e-9);
  }
}

TEST(Photometry, PhotopicTable) {
  const Spectrum v = photopic_v();
  EXPECT_DOUBLE_EQ(v.max(), 1.0);
  EXPECT_NEAR(v[555 - 300], 1.0, 1e-12);
  EXPECT_NEAR(v.integral() * 1e9, 106.86, 0.05);
}

TEST(Photometry, IdealFilterGivesAlphaOne) {
  const Spectrum eye = photopic_v(), pm = s20_photocathode();
  const Spectrum optics = Spectrum::from_function([](double l) { return l > 350e-9 ? 0.9 : 0.0; });
  const Spectrum filter = eye_matched_filter(eye, optics, pm);
  EXPECT_LE(filter.max(), 1.0);
  for (const char* pair : {"B5M0", "F0K5", "A0K0"}) {
    const Spectrum wi = Spectrum::black_body(spectral_class_temperature_k(std::string(pair, 2)));
    const Spectrum wj = Spectrum::black_body(spectral_class_temperature_k(std::string(pair + 2, 2)));
    EXPECT_NEAR(colour_ratio(wi, wj, optics * filter * pm, eye), 1.0, 1e-12) << pair;
    const double without = colour_ratio(wi, wj, optics * pm, eye);
    EXPECT_LT(without, 0.97) << pair;
    EXPECT_GT(without, 0.3) << pair;
  }
  EXPECT_THROW(spectral_class_temperature_k("Z9"), InputError);
}

TEST(Photometry, LuminousFactor) {
  // Flat spectrum over [500, 600] nm: F_s = mean of V there.
  const Spectrum flat = Spectrum::constant(1.0);
  const Spectrum v = photopic_v();
  double mean = 0;
  for (int nm = 500; nm <= 600; ++nm) mean += v[nm - 300] * ((nm == 500 || nm == 600) ? 0.5 : 1.0);
  EXPECT_NEAR(luminous_factor(flat, 500e-9, 600e-9), mean / 100, 1e-9);
}

}  // namespace
}  // namespace stray::sensor
