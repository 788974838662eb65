// Band scan. Expected physics:
//  - a uniform random sky of m stars: each revolution's count is binomial(m, sin(η/2)) (the band
//    |lat| ≤ η/2 about a great circle covers the fraction sin(η/2) of the sphere), so the mean
//    over independent skies is m·sin(η/2) within 3σ, σ² = m p(1 − p)/skies.
//  - the ecliptic north pole is perpendicular to the Sun line all year: a star there is in the
//    band at every sample; a star at the vernal equinox (1, 0, 0) is in it only when
//    |cos λ| ≤ sin(η/2), i.e. the Sun within η/2 of λ = 90° or 270°.
//  - the Earth disk, centred towards ecliptic north, hides the pole star at any altitude.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/random.h"
#include "core/units.h"
#include "sensor/band_scan.h"

namespace stray::sensor {
namespace {

std::vector<Star> uniform_sky(int m, std::uint64_t seed) {
  Rng rng(seed, 9, 9);
  std::vector<Star> s;
  for (int i = 0; i < m; ++i) s.push_back({2 * kPi * rng.uniform(), std::asin(2 * rng.uniform() - 1), 3.0, ""});
  return s;
}

TEST(BandScan, UniformSkyMeanCount) {
  const int m = 500, skies = 200;
  const double eta = deg_to_rad(8.0), p = std::sin(eta / 2);
  BandScanSettings s;
  s.band_width_rad = eta;
  s.step_rad = 2 * kPi;  // one Sun position per sky
  double sum = 0;
  for (int k = 0; k < skies; ++k) sum += band_scan(uniform_sky(m, k), s).mean;
  const double sigma = std::sqrt(m * p * (1 - p) / skies);
  EXPECT_NEAR(sum / skies, m * p, 3 * sigma);
  // A whole year over one large sky, too (samples correlated: a looser 2 % bound).
  s.step_rad = deg_to_rad(5.0);
  const BandScanResult r = band_scan(uniform_sky(20000, 77), s);
  EXPECT_NEAR(r.mean / r.expected, 1.0, 0.02);
  EXPECT_EQ(r.stars_brighter, 20000);
  EXPECT_EQ(r.samples.size(), 72u);
}

TEST(BandScan, PoleAndEquinoxStars) {
  // Ecliptic north (0, −sin ε, cos ε): RA 270°, Dec 90° − ε.
  std::vector<Star> cat{{deg_to_rad(270.0), kPi / 2 - kObliquityRad, 1.0, "pole"}, {0.0, 0.0, 2.0, "equinox"},
                        {1.0, 0.3, 6.0, "faint"}};
  BandScanSettings s;
  s.band_width_rad = deg_to_rad(6.5);  // edges between samples
  s.step_rad = deg_to_rad(1.0);
  const BandScanResult r = band_scan(cat, s);
  EXPECT_EQ(r.stars_brighter, 2);
  EXPECT_EQ(r.max, 2);
  // Equinox star in the band for |λ − 90°| ≤ 3.25° and |λ − 270°| ≤ 3.25°: 7 + 7 samples.
  EXPECT_EQ(r.histogram.at(2), 14);
  EXPECT_EQ(r.histogram.at(1), 346);
  s.earth_altitude_m = 700e3;
  const BandScanResult e = band_scan(cat, s);
  EXPECT_EQ(e.visible_max, 1);  // the pole star is always behind the Earth
  EXPECT_NEAR(rad_to_deg(e.earth_radius_angle_rad), rad_to_deg(std::asin(6378.3 / 7078.3)), 1e-12);
  s.earth_altitude_m = -1.0;
  EXPECT_THROW(band_scan(cat, s), InputError);
}

}  // namespace
}  // namespace stray::sensor
